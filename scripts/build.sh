#!/usr/bin/env bash
# Installs what is missing, then configures and builds KeySketch in ./build (Release with debug info).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
source scripts/compiler-cache.sh
if [[ ! -f build/CMakeCache.txt ]]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DKEYSKETCH_WERROR=ON "${launcher[@]}" >/dev/null
fi
cmake --build build --parallel "$(nproc)" -- -k 0 >build.log 2>&1 || { tail -n 40 build.log >&2; echo "build failed (see build.log)" >&2; exit 1; }
