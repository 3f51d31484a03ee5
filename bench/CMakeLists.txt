add_executable(pose_search_benchmark pose_search_benchmark.cc)
target_link_libraries(pose_search_benchmark PRIVATE keysketch_test_support benchmark::benchmark)

# A short run in the test suite keeps the benchmark building and running; measure with the full program.
if(KEYSKETCH_BUILD_TESTS)
  add_test(NAME pose_search_benchmark_smoke
           COMMAND pose_search_benchmark --benchmark_min_time=0.01 --benchmark_filter=BM_DynamicProgramme/14|BM_BruteForce/14)
endif()

add_executable(optimizer_benchmark optimizer_benchmark.cc)
target_link_libraries(optimizer_benchmark PRIVATE keysketch_optimize keysketch_test_support benchmark::benchmark
                      Ceres::ceres)  # the whole-objective baseline's GradientProblemSolver
if(KEYSKETCH_BUILD_TESTS)
  add_test(NAME optimizer_benchmark_smoke
           COMMAND optimizer_benchmark --benchmark_min_time=0.01 --benchmark_filter=BM_Optimize/keyframes:10/|SliderTick/10$)
endif()

add_executable(scan_benchmark scan_benchmark.cc)
target_include_directories(scan_benchmark PRIVATE ${CMAKE_SOURCE_DIR}/src/scan)
target_link_libraries(scan_benchmark PRIVATE keysketch_scan keysketch_scan_pages keysketch_opencv_codecs benchmark::benchmark)
if(KEYSKETCH_BUILD_TESTS)
  # All but the 600 dpi page, which takes seconds to draw: a smoke test is kept under 5 s.
  add_test(NAME scan_benchmark_smoke COMMAND scan_benchmark --benchmark_min_time=0.01 --benchmark_filter=-AtDpi/600)
  set_tests_properties(scan_benchmark_smoke PROPERTIES FAIL_REGULAR_EXPRESSION "ERROR OCCURRED")
endif()

add_executable(retarget_benchmark retarget_benchmark.cc)
target_link_libraries(retarget_benchmark PRIVATE keysketch_retarget keysketch_test_support benchmark::benchmark)
if(KEYSKETCH_BUILD_TESTS)
  add_test(NAME retarget_benchmark_smoke COMMAND retarget_benchmark --benchmark_min_time=0.01)
  set_tests_properties(retarget_benchmark_smoke PROPERTIES FAIL_REGULAR_EXPRESSION "ERROR OCCURRED|wrong result")
endif()
keysketch_label_tests(quick)
