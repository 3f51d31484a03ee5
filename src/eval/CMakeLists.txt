add_library(keysketch_eval drawing_noise.cc evaluation.cc report.cc simulated_user.cc)
target_include_directories(keysketch_eval PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(keysketch_eval PUBLIC keysketch_solve keysketch_label keysketch_io PRIVATE keysketch_shot keysketch_optimize nlohmann_json::nlohmann_json)
