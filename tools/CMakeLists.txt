add_executable(figures_from_mocap figures_from_mocap.cc)
target_link_libraries(figures_from_mocap PRIVATE keysketch_io CLI11::CLI11)
target_compile_definitions(figures_from_mocap PRIVATE
  KEYSKETCH_TEMPLATE_DIR="${KEYSKETCH_TEMPLATE_DIR}"
  KEYSKETCH_MOCAP_MAP_DIR="${CMAKE_SOURCE_DIR}/data/mocap_maps")

# Generated pen-on-paper pages (the scan reader's test pages); uses the test support library.
if(KEYSKETCH_BUILD_TESTS)
  add_executable(draw_pages draw_pages.cc)
  target_link_libraries(draw_pages PRIVATE keysketch_scan_pages keysketch_io CLI11::CLI11)
endif()
