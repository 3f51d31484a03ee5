# QtTest: the app driven by synthetic mouse and key events, offscreen.
add_executable(app_test app_test.cc)
target_link_libraries(app_test PRIVATE keysketch_app_lib Qt6::Test keysketch_test_support)
target_compile_definitions(app_test PRIVATE APP_TEST_ARTEFACT_DIR="${CMAKE_BINARY_DIR}/test-artefacts")
add_test(NAME app_test COMMAND app_test)
set_tests_properties(app_test PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 600)
