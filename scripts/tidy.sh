#!/usr/bin/env bash
# clang-tidy-14 with the project's short list of checks (.clang-tidy) over every source file of the libraries, the
# command line and the app, from the compile commands of ./build (scripts/build.sh makes them). Any finding fails.
# The command line is compiled as unity files (cli/CMakeLists.txt): their findings are reported in the files they
# include, which .clang-tidy's header filter takes in.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
log=build/tidy.log
if ! run-clang-tidy-14 -p build -quiet -j "$(nproc)" "$PWD/((src|cli|app)/.*\.cc|build/.*/Unity/.*\.cxx)$" >"$log" 2>&1 ||
    grep -q "error:" "$log"; then
  grep -A3 "error:" "$log" >&2 || tail -n 20 "$log" >&2
  echo "tidy: findings (see $log)" >&2
  exit 1
fi
echo "tidy: $(grep -c '^clang-tidy-14' "$log") files clean"
