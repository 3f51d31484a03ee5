add_executable(keysketch
  main.cc
  export_command.cc
  export_options.cc
  cli_options.cc
  eval_command.cc
  fit_prior_command.cc
  poses_command.cc
  reconstruct_command.cc
  scan_command.cc
  template_command.cc
  report.cc
)
target_link_libraries(keysketch PRIVATE keysketch_scan keysketch_eval keysketch_io keysketch_solve keysketch_label keysketch_retarget keysketch_shot CLI11::CLI11)
# Keyframe optimization (Ceres, through keysketch_optimize).
target_sources(keysketch PRIVATE optimization_report.cc)
target_link_libraries(keysketch PRIVATE keysketch_optimize)
install(TARGETS keysketch RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
