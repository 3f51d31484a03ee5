#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang, AddressSanitizer and UndefinedBehaviorSanitizer in ./build-fuzz
# and runs each for a fixed time from its seed corpus (fuzz/corpus/NAME), as many at once as there are cores. Any
# crash, sanitizer report, failed check or leak fails the run and leaves the input in build-fuzz/findings/NAME/ —
# add it to fuzz/regressions/NAME/ with the fix. Usage: scripts/fuzz.sh [SECONDS_PER_TARGET (default 30)] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
shift || true
targets=("$@")
((${#targets[@]})) || targets=(template figure choices bvh poses project scan_image scan_pixels character)
bash scripts/install-deps.sh
dir=build-fuzz
sanitize="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all"
source scripts/compiler-cache.sh
if [[ ! -f $dir/CMakeCache.txt ]]; then
  # Asserts stay on (no NDEBUG): a broken invariant is a finding too.
  cmake -S . -B $dir -G Ninja "${launcher[@]}" -DKEYSKETCH_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
    -DCMAKE_CXX_FLAGS="$sanitize -fno-omit-frame-pointer" -DCMAKE_EXE_LINKER_FLAGS="$sanitize" \
    -DKEYSKETCH_BUILD_TESTS=OFF -DKEYSKETCH_BUILD_BENCHMARKS=OFF >/dev/null
fi
cmake --build $dir --parallel "$(nproc)" --target keysketch_fuzzers >$dir.log 2>&1 ||
  { tail -n 40 $dir.log >&2; echo "fuzz build failed (see $dir.log)" >&2; exit 1; }

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
# One target: its result ("ok EXECS" or "finding") goes to $dir/NAME.result.
fuzz_one() {
  local name=$1
  # New inputs go to the build folder's corpus; the repository's seeds are only read. Past findings
  # (fuzz/regressions/) are not seeds: the fuzz_replay tests run them in every build, the sanitizers' included, and
  # as seeds the slow ones took most of scan_pixels' time (37 runs in 30 s).
  mkdir -p $dir/corpus/$name $dir/findings/$name
  local inputs=($dir/corpus/$name fuzz/corpus/$name) log=$dir/$name.log
  # A run over 20 s is a hang. The slowest past finding, a 6000 x 800 px page (fuzz/regressions/scan_pixels), takes
  # 4.5 s with the sanitizers and coverage on a 2-core machine (it once took 17 s, and 10 s left too little room).
  if $dir/fuzz/${name}_fuzzer -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 -max_len=65536 \
      -print_final_stats=1 -artifact_prefix=$dir/findings/$name/ "${inputs[@]}" >$log 2>&1; then
    echo "ok $(grep -o 'stat::number_of_executed_units: *[0-9]*' $log | grep -o '[0-9]*$')" >$dir/$name.result
  else
    echo finding >$dir/$name.result
  fi
}
# As many targets at once as there are cores.
for name in "${targets[@]}"; do
  while (($(jobs -rp | wc -l) >= $(nproc))); do wait -n || true; done
  fuzz_one "$name" &
done
wait
failed=()
for name in "${targets[@]}"; do
  read -r result execs <$dir/$name.result
  if [[ $result == ok ]]; then
    echo "fuzz $name: $execs inputs in ${seconds} s ($((execs / seconds))/s), no finding"
  else
    echo "fuzz $name: FINDING (see $dir/$name.log, input in $dir/findings/$name/)" >&2
    grep -m3 -E 'ERROR|runtime error|check failed|SUMMARY' $dir/$name.log >&2 || tail -n 5 $dir/$name.log >&2
    failed+=("$name")
  fi
done
((${#failed[@]} == 0)) || { echo "fuzz: findings in ${failed[*]}" >&2; exit 1; }
