# The bounded file reader alone, so the scan reader can read page images through it without linking the rest of
# keysketch_io (it needs core alone: the limits are in keysketch/core/limits.h).
add_library(keysketch_read_file read_file.cc)
target_include_directories(keysketch_read_file PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(keysketch_read_file PUBLIC keysketch_core)

add_library(keysketch_io
  bvh.cc
  bvh_write.cc
  choices_file.cc
  choices_json.cc
  data_folder.cc
  drawn_joints_json.cc
  figure_file.cc
  json_file.cc
  message_text.cc
  output_check.cc
  mocap_map.cc
  poses_file.cc
  project_file.cc
  prior_file.cc
  template_file.cc
  template_folders.cc
)
target_include_directories(keysketch_io PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(keysketch_io PUBLIC keysketch_core keysketch_animate keysketch_read_file Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json)  # JSON stays inside io's .cc files

# Animation export (docs/export.md). glTF is written with tinygltf (Debian's shared build), private to
# gltf_export.cc.
target_sources(keysketch_io PRIVATE
  atomic_file.cc
  bvh_export.cc
  euler_angles.cc
  export_rig.cc
  gltf_character.cc
  gltf_skinned_mesh.cc
  gltf_export.cc
  poses_reader.cc
)
find_package(TinyGLTF REQUIRED)
target_link_libraries(keysketch_io PRIVATE TinyGLTF::TinyGLTF)

# The source tree, where a program run from its build tree finds templates/, data/ and examples/ (data_folder.cc).
set_source_files_properties(data_folder.cc PROPERTIES COMPILE_DEFINITIONS KEYSKETCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
