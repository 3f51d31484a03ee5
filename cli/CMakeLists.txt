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
# Every command includes CLI11 2.1, which costs about 4.5 s of compiling a file (parsing it, and the validators it
# defines in each): built as one unity file per four commands it is parsed three times instead of twelve. The
# sanitizer build compiles each file alone, so that a file missing an include of its own is still found.
if(KEYSKETCH_UNITY_CLI)
  set_target_properties(keysketch PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)
endif()
