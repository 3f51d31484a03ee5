#!/usr/bin/env bash
# Quick start, part 2: install, build, and run every test (unit, brute-force cross-checks, the motion-capture
# culling check, the command-line tests and a benchmark smoke run).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
cd build
ctest --output-on-failure --parallel "$(nproc)"
