# The keysketch program run as a user runs it: the test is told where the built binary is.
keysketch_test(cli_test cli_test.cc)
target_compile_definitions(cli_test PRIVATE KEYSKETCH_CLI="$<TARGET_FILE:keysketch>")
add_dependencies(cli_test keysketch)
