#!/usr/bin/env bash
# Quick start, part 1: install, build, and reconstruct the bundled example — eight drawn keyframes of a jumping
# jack — printing each keyframe's labeling, valid-pose count and chosen 3D pose; the keyframes are optimized
# together and written as out/poses.json, then exported as an animation for Blender, Maya or a game engine
# (out/jumping-jacks.glb and out/jumping-jacks.bvh, 24 fps, a key every 12 frames).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
mkdir -p out
build/cli/keysketch reconstruct examples/jumping-jacks/*.json --lengths longest -o out/poses.json
build/cli/keysketch export out/poses.json -o out/jumping-jacks.glb
build/cli/keysketch export out/poses.json -o out/jumping-jacks.bvh
echo "wrote out/poses.json, out/jumping-jacks.glb and out/jumping-jacks.bvh"
