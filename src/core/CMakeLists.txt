add_library(keysketch_core
  check.cc
  direction_prior.cc
  direction_prior_fitter.cc
  figure.cc
  joint_limits.cc
  skeleton.cc
  skeleton_builder.cc
  skeleton_limits.cc
)
target_include_directories(keysketch_core PUBLIC ${CMAKE_SOURCE_DIR}/include ${CMAKE_BINARY_DIR}/include)
configure_file(${CMAKE_SOURCE_DIR}/include/keysketch/version.h.in ${CMAKE_BINARY_DIR}/include/keysketch/version.h @ONLY)
target_link_libraries(keysketch_core PUBLIC Eigen3::Eigen)
