#!/usr/bin/env bash
# Builds everything CMake configures with AddressSanitizer and UndefinedBehaviorSanitizer in ./build-asan and runs
# the whole test suite there. Any sanitizer report (memory error, leak, undefined behaviour) aborts the test that
# hit it, so the run fails.
#
# RelWithDebInfo, not Debug: an unoptimized ASan build makes the brute-force cross-checks far too slow. Skipped
# here: the tests of the real clients alone (gltf_validator_install, gltf_validator, blender_import, blender_retarget) — they run
# npm, Node.js and Blender on files our code already wrote in this pass (export_fixtures, export_cli), so the
# sanitizers would watch only programs that are not ours.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
dir=build-asan
sanitize="-fsanitize=address,undefined -fno-sanitize-recover=all"
# Under ASan, Eigen switches to its own aligned allocator (it tests __SANITIZE_ADDRESS__), so matrices that
# Debian's unsanitized libceres allocates would be freed the other way (a heap-buffer-overflow report in
# ceres::GradientChecker). glibc's and ASan's malloc both align to 16 bytes: keep Eigen on plain malloc.
eigen="-DEIGEN_MALLOC_ALREADY_ALIGNED=1"
# Configured every time, so a change of flags here reaches an existing build folder. The command line's files are
# compiled each alone here (not as unity files), so that one missing an include of its own fails.
source scripts/compiler-cache.sh
cmake -S . -B $dir -G Ninja "${launcher[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="$sanitize -fno-omit-frame-pointer $eigen" \
  -DCMAKE_EXE_LINKER_FLAGS="$sanitize" -DCMAKE_SHARED_LINKER_FLAGS="$sanitize" \
  -DKEYSKETCH_UNITY_CLI=OFF \
  -DKEYSKETCH_BUILD_BENCHMARKS=OFF >/dev/null  # timings mean nothing here; their smoke runs are in scripts/test.sh
cmake --build $dir --parallel "$(nproc)" -- -k 0 >$dir.log 2>&1 ||
  { tail -n 40 $dir.log >&2; echo "sanitizer build failed (see $dir.log)" >&2; exit 1; }

# halt_on_error and abort: the first report ends the test with a failure; leaks are reported at exit.
export ASAN_OPTIONS=halt_on_error=1:abort_on_error=1:detect_leaks=1:detect_stack_use_after_return=1:strict_init_order=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
# The monkey: 5,000 actions under ASan and UBSan from another seed than scripts/test.sh's 10,000, so the two runs
# try different actions (a sanitized action costs about five plain ones: some two minutes, beside the other tests
# on the second core).
export KEYSKETCH_MONKEY_ACTIONS=${KEYSKETCH_MONKEY_ACTIONS:-5000}
export KEYSKETCH_MONKEY_SEED=${KEYSKETCH_MONKEY_SEED:-2}
# The scan accuracy tests on a fifth of their pages (tests/scan/scan_accuracy_test.cc): every kind of page still,
# four minutes less. The plain build holds the accuracy on all of them.
export KEYSKETCH_SCAN_ACCURACY_PERCENT=${KEYSKETCH_SCAN_ACCURACY_PERCENT:-20}
cd $dir
ctest --output-on-failure --parallel "$(nproc)" -E '^(gltf_validator_install|gltf_validator|blender_import|blender_retarget)$'
