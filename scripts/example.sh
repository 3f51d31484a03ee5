#!/usr/bin/env bash
# Quick start, part 1: install, build, and reconstruct the bundled example — eight drawn keyframes of a jumping
# jack — printing each keyframe's labeling, valid-pose count and chosen 3D pose, and writing out/poses.json.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
mkdir -p out
build/cli/keysketch reconstruct examples/jumping-jacks/*.json --lengths longest -o out/poses.json
