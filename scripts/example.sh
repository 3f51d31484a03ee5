#!/usr/bin/env bash
# Quick start, part 1: install, build, and run the bundled example — eight drawn keyframes of a jumping jack.
# With a display, the desktop app opens the example project (examples/jumping-jacks.keysketch). Without one, the
# batch output: the command-line reconstruction (each keyframe's labeling, valid-pose count and chosen 3D pose,
# optimized together, written as out/poses.json and exported as out/jumping-jacks.glb and .bvh), and the app's
# own batch run on the project (a picture of its window, out/app.png, and its export, out/app-jumping-jacks.glb).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
if [[ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" && "${KEYSKETCH_BATCH:-}" != 1 ]]; then
  echo "opening examples/jumping-jacks.keysketch in keysketch-app (KEYSKETCH_BATCH=1 for the batch output)"
  exec build/app/keysketch-app examples/jumping-jacks.keysketch
fi
mkdir -p out
build/cli/keysketch reconstruct examples/jumping-jacks/*.json --lengths longest -o out/poses.json
build/cli/keysketch export out/poses.json -o out/jumping-jacks.glb
build/cli/keysketch export out/poses.json -o out/jumping-jacks.bvh
QT_QPA_PLATFORM=offscreen build/app/keysketch-app examples/jumping-jacks.keysketch \
  --screenshot out/app.png --export out/app-jumping-jacks.glb 2> >(grep -v '^QStandardPaths\|propagateSizeHints' >&2)
echo "wrote out/poses.json, out/jumping-jacks.glb, out/jumping-jacks.bvh, out/app.png and out/app-jumping-jacks.glb"
