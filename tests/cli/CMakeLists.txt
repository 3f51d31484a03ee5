# The keysketch program run as a user runs it: the test is told where the built binary is.
keysketch_test(cli_test cli_test.cc)
target_compile_definitions(cli_test PRIVATE KEYSKETCH_CLI="$<TARGET_FILE:keysketch>")
add_dependencies(cli_test keysketch)

# keysketch scan and reconstruct on the example pages in examples/scans; zlib checks the debug PNG.
find_package(ZLIB REQUIRED)
keysketch_test(scan_cli_test scan_cli_test.cc LABEL slow ZLIB::ZLIB keysketch_scan_pages)
target_compile_definitions(scan_cli_test PRIVATE KEYSKETCH_CLI="$<TARGET_FILE:keysketch>")
add_dependencies(scan_cli_test keysketch)

# Nothing lost: keysketch killed in the middle of writing leaves the old file or none (docs/limits.md).
add_test(NAME interrupted_write
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interrupted_write_test.sh $<TARGET_FILE:keysketch> ${CMAKE_SOURCE_DIR})
set_tests_properties(interrupted_write PROPERTIES TIMEOUT 300 LABELS slow)

# Two writers to one target, 50 times: the file left is whole and is the file of a writer that exited 0.
add_test(NAME concurrent_write
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/concurrent_write_test.sh $<TARGET_FILE:keysketch> ${CMAKE_SOURCE_DIR}
                 50)
set_tests_properties(concurrent_write PROPERTIES TIMEOUT 120 LABELS slow)
# The version shown is the project's (include/keysketch/version.h.in).
add_test(NAME keysketch_version COMMAND keysketch --version)
set_tests_properties(keysketch_version PROPERTIES PASS_REGULAR_EXPRESSION "^keysketch ${PROJECT_VERSION}\n$")
keysketch_label_tests(quick)
