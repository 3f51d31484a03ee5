// The one file of keysketch_test_pch, which builds the test programs' precompiled header (tests/CMakeLists.txt).
