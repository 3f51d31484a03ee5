add_library(keysketch_io
  animation.cc
  atomic_file.cc
  bvh.cc
  bvh_export.cc
  choices_file.cc
  export_rig.cc
  figure_file.cc
  gltf_export.cc
  inbetween.cc
  json_file.cc
  mocap_map.cc
  poses_file.cc
  poses_reader.cc
  rotations_from_positions.cc
  template_file.cc
)
target_include_directories(keysketch_io PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(keysketch_io PUBLIC keysketch_core keysketch_solve Eigen3::Eigen nlohmann_json::nlohmann_json)
# glTF export writes with tinygltf (Debian's shared build); it stays private to gltf_export.cc.
find_package(TinyGLTF REQUIRED)
target_link_libraries(keysketch_io PRIVATE TinyGLTF::TinyGLTF)
