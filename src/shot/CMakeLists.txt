# The shot: a project's keyframes and what they become, recomputed incrementally (include/keysketch/shot/shot.h).
add_library(keysketch_shot pose_drawings.cc shot.cc shot_export.cc shot_poses.cc template_for_drawings.cc
  template_from_drawing.cc)
target_include_directories(keysketch_shot PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(keysketch_shot PUBLIC keysketch_io keysketch_solve keysketch_label keysketch_optimize keysketch_retarget)
