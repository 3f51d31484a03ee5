# The desktop app (Qt 6 Widgets). Qt stays here: the libraries it uses are Qt-free.
find_package(Qt6 6.2 COMPONENTS Widgets Test Concurrent)
if(NOT Qt6_FOUND)
  message(STATUS "Qt 6 not found: keysketch-app is not built (apt-get install qt6-base-dev)")
  return()
endif()
set(CMAKE_AUTOMOC ON)

# The app's Qt-free logic (stroke editing, evaluation) and its widgets, as one library the tests link too.
add_library(keysketch_app_lib STATIC
  canvas_paint.cc
  canvas_widget.cc
  document.cc
  export_dialog.cc
  figure_editing.cc
  keyframe_strip.cc
  autosave.cc
  main_window.cc
  main_window_actions.cc
  main_window_files.cc
  main_window_keyframes.cc
  main_window_layout.cc
  onion_skin_menu.cc
  page_reader.cc
  pose_painter.cc
  pose_view.cc
  suggestion_strip.cc
  template_menu.cc
  timeline_widget.cc
)
target_include_directories(keysketch_app_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(keysketch_app_lib PUBLIC Qt6::Widgets Qt6::Concurrent keysketch_shot keysketch_io keysketch_solve keysketch_label
  keysketch_optimize keysketch_scan keysketch_retarget)

add_executable(keysketch-app main.cc)
target_link_libraries(keysketch-app PRIVATE keysketch_app_lib)
install(TARGETS keysketch-app RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${CMAKE_SOURCE_DIR}/packaging/keysketch.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES ${CMAKE_SOURCE_DIR}/packaging/keysketch.svg DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)

if(KEYSKETCH_BUILD_TESTS)
  add_subdirectory(tests)
endif()

if(KEYSKETCH_BUILD_BENCHMARKS AND KEYSKETCH_BUILD_TESTS)
  find_package(benchmark REQUIRED)
  add_executable(app_benchmark bench/app_benchmark.cc)
  target_link_libraries(app_benchmark PRIVATE keysketch_app_lib Qt6::Test benchmark::benchmark)
  target_compile_definitions(app_benchmark PRIVATE KEYSKETCH_TEMPLATE_DIR="${KEYSKETCH_TEMPLATE_DIR}"
    KEYSKETCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  # A smoke run in the test suite, one iteration each: every benchmark runs and reports its counters, the playback
  # its 85 frames with some painted (none painted fails it). How many are dropped depends on the machine's load, so
  # it is reported, not asserted; the numbers come from running it by hand (docs/app.md).
  add_test(NAME app_benchmark_smoke COMMAND app_benchmark --benchmark_min_time=0.001)
  set_tests_properties(app_benchmark_smoke PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" LABELS slow
    PASS_REGULAR_EXPRESSION "BM_PlaybackAt60fps[^\n]*dropped_frames=[0-9]+ frames=85 painted_per_frame=(1|0[.][0-9]*[1-9])[^\n]*\n(.*\n)*BM_RepaintEach/3"
    FAIL_REGULAR_EXPRESSION "ERROR OCCURRED")
endif()
keysketch_label_tests(slow)  # gives app_benchmark_smoke the test environment
