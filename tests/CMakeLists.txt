include(GoogleTest)

# keysketch_test(NAME SOURCE [LABEL slow] LIBS...): one test program per source file, registered with CTest under
# a label: `quick` (the default: the edit loop, `ctest -L quick`), `slow` (programs with tests of seconds each),
# or `clients` (Blender and the glTF validator, tests/clients).
# gtest and gmock compiled once, into a precompiled header every test program reuses: they cost about 1.7 s of
# each test file's compile. Through a precompiled header GCC 12 no longer treats libstdc++ as a system header and
# reports its own std::string copies as out of bounds (-Warray-bounds, -Wstringop-overflow/-overread false
# positives): the test programs turn those three off; the sanitizer build checks bounds for real. ccache caches
# these compiles with -fpch-preprocess and its pch_defines,time_macros sloppiness (scripts/compiler-cache.sh).
set(KEYSKETCH_TEST_OPTIONS $<$<CONFIG:RelWithDebInfo,Release>:-O1> -Wno-array-bounds -Wno-stringop-overflow
  -Wno-stringop-overread -fpch-preprocess)
add_library(keysketch_test_pch OBJECT support/test_pch.cc)
target_link_libraries(keysketch_test_pch PRIVATE keysketch_test_support GTest::gtest GTest::gmock)
target_compile_options(keysketch_test_pch PRIVATE ${KEYSKETCH_TEST_OPTIONS})
target_precompile_headers(keysketch_test_pch PRIVATE <gtest/gtest.h> <gmock/gmock.h>)

function(keysketch_test name source)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "LABEL" "")
  if(NOT arg_LABEL)
    set(arg_LABEL quick)
  endif()
  add_executable(${name} ${source})
  # -O1 for the tests' own code: it drives the libraries (built -O2) and compiles about a fifth faster.
  target_compile_options(${name} PRIVATE ${KEYSKETCH_TEST_OPTIONS})
  target_precompile_headers(${name} REUSE_FROM keysketch_test_pch)
  target_link_libraries(${name} PRIVATE ${arg_UNPARSED_ARGUMENTS} keysketch_test_support GTest::gtest GTest::gmock
    GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS ${arg_LABEL}
                       ENVIRONMENT ${KEYSKETCH_TEST_ENVIRONMENT})
endfunction()

add_library(keysketch_test_support STATIC support/synthetic.cc support/mocap_fixture.cc)
target_sources(keysketch_test_support PRIVATE support/keyframes_fixture.cc)  # keyframes for the optimizer tests
target_include_directories(keysketch_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(keysketch_test_support PUBLIC keysketch_io keysketch_solve keysketch_label keysketch_core
  nlohmann_json::nlohmann_json)  # tests write JSON inputs of their own
target_compile_definitions(keysketch_test_support PUBLIC
  KEYSKETCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  KEYSKETCH_TEMPLATE_DIR="${KEYSKETCH_TEMPLATE_DIR}"
  KEYSKETCH_SHARED_DATA_DIR="${KEYSKETCH_SHARED_DATA_DIR}")

add_subdirectory(core)
add_subdirectory(label)
add_subdirectory(solve)
add_subdirectory(export)
add_subdirectory(clients)
add_subdirectory(io)
add_subdirectory(shot)
add_subdirectory(eval)
add_subdirectory(retarget)
add_subdirectory(cli)
add_subdirectory(sketchbook)

# Page generator for the scan reader's tests, tool and benchmark (links OpenCV; test support only).
add_library(keysketch_scan_pages STATIC support/scan_pages.cc)
target_link_libraries(keysketch_scan_pages PUBLIC keysketch_test_support PRIVATE keysketch_opencv_codecs)
add_subdirectory(scan)
