# zlib writes the palette PNGs OpenCV cannot.
find_package(ZLIB REQUIRED)
keysketch_test(scan_test scan_test.cc LABEL slow keysketch_scan keysketch_scan_pages keysketch_label keysketch_opencv_codecs ZLIB::ZLIB)
keysketch_test(dotless_test dotless_test.cc keysketch_scan keysketch_opencv_codecs)
# GCC 12 sees a 16-byte SSE store into 8 bytes inside Eigen::umeyama on 2D points (a false positive in Eigen's
# own code, reported from its inlined intrinsics); the test's shape error uses umeyama.
set_source_files_properties(scan_test.cc PROPERTIES COMPILE_OPTIONS -Wno-stringop-overread)
# The reader's stages (scan_internal.h), for the distance transform of wide ink.
target_include_directories(scan_test PRIVATE ${CMAKE_SOURCE_DIR}/src/scan)

# 240 generated A4 and phone pages: minutes on a busy machine, so a longer timeout than the others.
add_executable(scan_accuracy_test scan_accuracy_test.cc)
target_link_libraries(scan_accuracy_test PRIVATE keysketch_scan keysketch_scan_pages keysketch_label
                      keysketch_test_support GTest::gtest GTest::gtest_main)
gtest_discover_tests(scan_accuracy_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1800 LABELS slow
                     ENVIRONMENT ${KEYSKETCH_TEST_ENVIRONMENT})
