#!/usr/bin/env bash
# Installs, with apt-get, exactly the Debian 12 packages KeySketch needs that are not yet installed.
# Idempotent: when everything is there it only runs dpkg-query and exits in well under a second.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config ccache
  lld                    # links several times faster than ld (CMakeLists.txt uses it when installed)
  libeigen3-dev libboost-graph-dev nlohmann-json3-dev libcli11-dev
  libtinygltf-dev        # glTF export
  blender python3-numpy  # the export tests import every file in Blender (tests/clients)
  python3-opencv         # tools/sketchbook, the second page generator and its check (test sketchbook_pages)
  libgtest-dev libgmock-dev libbenchmark-dev
  libceres-dev
  libopencv-imgproc-dev libopencv-imgcodecs-dev
  libpng-dev libjpeg-dev  # PNG and JPEG pages (src/scan/png_codec.cc, jpeg_codec.cc)
  qt6-base-dev fonts-dejavu-core  # the desktop app (app/); its tests run offscreen
  zlib1g-dev             # the scan CLI test checks the debug PNG with zlib
  clang-14 libclang-rt-14-dev  # the fuzz targets (scripts/fuzz.sh): libFuzzer and clang's sanitizer runtimes
  clang-format-14 clang-tidy-14  # the style and lint checks (scripts/format.sh, scripts/tidy.sh)
)
# The glTF validator is an npm package that the tests install with `npm ci` (tests/clients); Node.js and npm are
# the machine's own, not Debian's (whose npm would not fit that Node.js).
command -v node >/dev/null && command -v npm >/dev/null ||
  echo "install-deps: node and npm are missing: the glTF validator test will fail" >&2

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done

if ((${#missing[@]} == 0)); then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
sudo=""
if [[ $(id -u) -ne 0 ]]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
