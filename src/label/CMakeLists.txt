add_library(keysketch_label labeling.cc figure_difference.cc figure_tree.cc template_choice.cc rest_drawing.cc)
target_include_directories(keysketch_label PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(keysketch_label PUBLIC keysketch_core PRIVATE Boost::boost)
