add_library(keysketch_io
  bvh.cc
  mocap_map.cc
)
target_include_directories(keysketch_io PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(keysketch_io PUBLIC keysketch_core Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
