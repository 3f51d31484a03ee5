add_library(keysketch_io
  bvh.cc
  choices_file.cc
  figure_file.cc
  json_file.cc
  mocap_map.cc
  poses_file.cc
  prior_file.cc
  template_file.cc
)
target_include_directories(keysketch_io PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(keysketch_io PUBLIC keysketch_core keysketch_solve Eigen3::Eigen nlohmann_json::nlohmann_json)
