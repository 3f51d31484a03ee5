# QtTest: the app driven by synthetic mouse and key events, offscreen.
add_executable(app_test app_test.cc)
target_link_libraries(app_test PRIVATE keysketch_app_lib Qt6::Test keysketch_test_support keysketch_scan_pages)
target_compile_definitions(app_test PRIVATE APP_TEST_ARTEFACT_DIR="${CMAKE_BINARY_DIR}/test-artefacts")
add_test(NAME app_test COMMAND app_test)
set_tests_properties(app_test PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 600 LABELS slow)

# The monkey: random actions on the real window (monkey_test.cc says which and what must hold). CI runs a fixed
# seed; longer runs by hand: KEYSKETCH_MONKEY_SEED=N KEYSKETCH_MONKEY_ACTIONS=100000 build/app/tests/monkey_test
add_executable(monkey_test monkey_test.cc)
target_link_libraries(monkey_test PRIVATE keysketch_app_lib Qt6::Test keysketch_test_support)
add_test(NAME app_monkey COMMAND monkey_test)
# The artist's template folder (XDG_DATA_HOME) is the build's, never the real home's.
set_tests_properties(app_monkey PROPERTIES
  ENVIRONMENT "QT_QPA_PLATFORM=offscreen;XDG_DATA_HOME=${CMAKE_CURRENT_BINARY_DIR}/monkey-user-data" TIMEOUT 900
  LABELS slow)

# The command line's export of a project against the app's own (--export), byte for byte.
add_test(NAME project_export
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/project_export_test.sh $<TARGET_FILE:keysketch>
                 $<TARGET_FILE:keysketch-app> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-artefacts/project-export)
keysketch_label_tests(slow)  # labelled above; this gives them the test environment
