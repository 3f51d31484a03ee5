add_library(keysketch_solve
  brute_force.cc
  pose_model.cc
  plausible_labeling.cc
  pose_search.cc
  reconstruction.cc
  sequence.cc
)
target_include_directories(keysketch_solve PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(keysketch_solve PUBLIC keysketch_core keysketch_label)

# Keyframe optimization (eqs. 4–9) on Ceres Solver, a private dependency: its public header is Ceres-free.
add_library(keysketch_optimize keyframe_optimizer.cc keyframe_problem.cc)
target_include_directories(keysketch_optimize PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(keysketch_optimize PUBLIC keysketch_solve PRIVATE Ceres::ceres)
