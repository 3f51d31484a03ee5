cmake_minimum_required(VERSION 3.25)
# Line tables (-g1) are what backtraces, sanitizer reports and profilers need, and build in half the time of full
# debug info (keyframe_problem.cc: 16 s against 32). For a debugger session configure with
# -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g -DNDEBUG", or the Debug build type. Set before project() so that it is
# the cache's default and a value given on the command line still wins.
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g1 -DNDEBUG" CACHE STRING "Flags for RelWithDebInfo builds")
project(KeySketch VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(KEYSKETCH_BUILD_TESTS "Build the tests" ON)
option(KEYSKETCH_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(KEYSKETCH_UNITY_CLI "Compile the command line's files four to a unity file (cli/CMakeLists.txt)" ON)
option(KEYSKETCH_FUZZ "Build the libFuzzer targets in fuzz/ (clang; scripts/fuzz.sh)" OFF)

option(KEYSKETCH_WERROR "Treat warnings as errors (scripts/build.sh, so CI, turns it on)" OFF)
add_compile_options(-Wall -Wextra -Wpedantic)
if(KEYSKETCH_WERROR)
  add_compile_options(-Werror)
endif()

# lld links when it is installed: some eighty programs with their debug info took ld 176 of a cold build's
# 1139 CPU seconds.
include(CheckLinkerFlag)
check_linker_flag(CXX -fuse-ld=lld KEYSKETCH_HAVE_LLD)
if(KEYSKETCH_HAVE_LLD)
  add_link_options(-fuse-ld=lld)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Ceres 2.1 REQUIRED)  # keysketch_optimize only, privately: no public header includes Ceres
# OpenCV for the scan reader (src/scan) only. Debian ships OpenCVConfig.cmake in libopencv-dev (all modules); with
# just libopencv-imgproc-dev and libopencv-imgcodecs-dev the headers and libraries are found directly.
find_package(OpenCV 4 QUIET COMPONENTS core imgproc imgcodecs)
if(OpenCV_FOUND)
  set(KEYSKETCH_OPENCV_LIBS opencv_core opencv_imgproc)
else()
  find_path(OpenCV_INCLUDE_DIRS opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
  foreach(module core imgproc)
    find_library(OpenCV_${module}_LIBRARY opencv_${module} REQUIRED)
    list(APPEND KEYSKETCH_OPENCV_LIBS ${OpenCV_${module}_LIBRARY})
  endforeach()
endif()
add_library(keysketch_opencv INTERFACE)  # OpenCV's headers as system headers: their warnings are not ours
target_include_directories(keysketch_opencv SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(keysketch_opencv INTERFACE ${KEYSKETCH_OPENCV_LIBS})
# The image codecs are not linked into the programs but opened by the scan reader when it first reads a page
# (src/scan/image_codec.cc): by the name in their library's SONAME, which the Debian package depends on.
find_library(KEYSKETCH_IMGCODECS_FILE opencv_imgcodecs REQUIRED)
execute_process(COMMAND ${CMAKE_OBJDUMP} -p ${KEYSKETCH_IMGCODECS_FILE} OUTPUT_VARIABLE imgcodecs_headers)
if(NOT imgcodecs_headers MATCHES "SONAME +([^\n]+)")
  message(FATAL_ERROR "cannot read the SONAME of ${KEYSKETCH_IMGCODECS_FILE} with ${CMAKE_OBJDUMP}")
endif()
set(KEYSKETCH_IMGCODECS_SONAME ${CMAKE_MATCH_1})
# Tests, benchmarks and fuzz targets that write images themselves link the codecs.
add_library(keysketch_opencv_codecs INTERFACE)
target_link_libraries(keysketch_opencv_codecs INTERFACE keysketch_opencv ${KEYSKETCH_IMGCODECS_FILE})

# Where the bundled templates and the shared motion-capture data live; the CLI and the tests look there.
set(KEYSKETCH_TEMPLATE_DIR "${CMAKE_SOURCE_DIR}/templates")
set(KEYSKETCH_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "The shared data folder (motion capture)")

include(GNUInstallDirs)

# Every test runs with glibc's malloc asking for transparent huge pages (glibc 2.35 and later; the sanitizers'
# allocators ignore it). The page generators and the scan reader allocate images of 10-150 MB, which glibc maps
# afresh each time; faulting them in 4 KiB at a time was most of a scan test's time (ScanAccuracy.PhonePhotoSize:
# 26 s wall and 16 s system time without it, 9 s and 3 s with it).
set(KEYSKETCH_TEST_ENVIRONMENT GLIBC_TUNABLES=glibc.malloc.hugetlb=1)

# Test labels: `quick` (the edit loop: ctest -L quick), `slow` (tests of seconds each: scan accuracy, the app, the
# monkey, interrupted writes), `clients` (Blender and the glTF validator). Gives every test added so far in the
# calling directory the test environment, and the label to those that have none yet.
function(keysketch_label_tests label)
  get_property(tests DIRECTORY PROPERTY TESTS)
  foreach(test IN LISTS tests)
    get_test_property(${test} LABELS labels)
    if(NOT labels)
      set_tests_properties(${test} PROPERTIES LABELS ${label})
    endif()
    set_property(TEST ${test} APPEND PROPERTY ENVIRONMENT ${KEYSKETCH_TEST_ENVIRONMENT})
  endforeach()
endfunction()

add_subdirectory(src)
if(KEYSKETCH_FUZZ)
  # A fuzzing build holds the libraries and the fuzz targets only: the program and its tests are built elsewhere.
  add_subdirectory(fuzz)
  return()
endif()
add_subdirectory(cli)
add_subdirectory(tools)

# Installed: the programs in bin/, and in share/keysketch what they read (templates, bone maps, the example),
# where io::DataFolder() finds it beside bin/. `cmake --build build --target package` makes a .deb
# (scripts/package-test.sh installs it and runs it).
install(DIRECTORY templates data examples DESTINATION ${CMAKE_INSTALL_DATADIR}/keysketch)
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME keysketch)
set(CPACK_PACKAGE_CONTACT "KeySketch developers <keysketch@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Turn drawn stick figures into 3D keyframe animation")
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # Depends from the libraries the programs link (dpkg-shlibdeps),
set(CPACK_DEBIAN_PACKAGE_DEPENDS qt6-qpa-plugins)  # and Qt's plugins for a desktop's display
# and the image codecs the scan reader opens (not linked, so not seen by dpkg-shlibdeps)
file(REAL_PATH ${KEYSKETCH_IMGCODECS_FILE} imgcodecs_file)
execute_process(COMMAND dpkg-query --search ${imgcodecs_file} OUTPUT_VARIABLE imgcodecs_package ERROR_QUIET)
if(imgcodecs_package MATCHES "^([^:]+):")
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", ${CMAKE_MATCH_1}")
endif()
set(CPACK_STRIP_FILES ON)
include(CPack)

if(KEYSKETCH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
  add_subdirectory(fuzz)  # the fuzz targets replayed over their corpora
endif()
if(KEYSKETCH_BUILD_BENCHMARKS AND KEYSKETCH_BUILD_TESTS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# The desktop app last: its tests need enable_testing() and the test support library above.
add_subdirectory(app)
