# Retargeting onto a character's own rig (include/keysketch/retarget, docs/retargeting.md). glTF characters are
# read and written by keysketch_io (io/gltf_character.h), which keeps tinygltf to itself.
add_library(keysketch_retarget character_rig.cc bone_map.cc shape_map.cc retarget.cc bvh_character.cc character.cc character_pose.cc)
target_include_directories(keysketch_retarget PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(keysketch_retarget PUBLIC keysketch_io keysketch_core)
