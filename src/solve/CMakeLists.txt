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
