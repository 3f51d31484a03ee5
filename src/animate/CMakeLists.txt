# Animation math (include/keysketch/animate): keyframe joint positions to rotations, placed on the ground, and the
# in-betweens between keys. Below io, whose exporters write it, and above core alone.
add_library(keysketch_animate animation.cc inbetween.cc rotations_from_positions.cc)
target_include_directories(keysketch_animate PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(keysketch_animate PUBLIC keysketch_core Eigen3::Eigen)
