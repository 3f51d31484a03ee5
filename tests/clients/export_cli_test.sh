#!/usr/bin/env bash
# The command line end to end: `keysketch reconstruct` straight to .bvh/.glb/.gltf and to a poses file,
# `keysketch export` of that poses file and of the example project, and bad input refused with no file left behind. Then the manifest of what
# the files must show (export_fixtures --expect), for the Blender and validator tests.
#   export_cli_test.sh KEYSKETCH EXPORT_FIXTURES SOURCE_DIR OUT_DIR
set -euo pipefail
keysketch=$1 fixtures=$2 src=$3 out=$4
rm -rf "$out"
mkdir -p "$out"
figures=("$src"/examples/jumping-jacks/*.json)
fail() { echo "FAILED: $*" >&2; exit 1; }

"$keysketch" reconstruct "${figures[@]}" --lengths longest -q -o "$out/poses.json"
"$keysketch" reconstruct "${figures[@]}" --lengths longest -q -o "$out/reconstruct.glb"
"$keysketch" reconstruct "${figures[@]}" --lengths longest -q -o "$out/reconstruct.bvh"
# The example project holds the same figures, frames 0-84 every 12 at 24 fps, longest drawn lengths: exported as the
# app exports it, it must show what the poses file says.
"$keysketch" export "$src/examples/jumping-jacks.keysketch" -q -o "$out/project.glb"
"$keysketch" export "$src/examples/jumping-jacks.keysketch" -q -o "$out/project.bvh"
message=$("$keysketch" export "$out/poses.json" -o "$out/export.gltf")
[[ $message == "wrote 8 keyframes, frames 0-84 at 24 fps (linear root), to $out/export.gltf" ]] || fail "export said: $message"
"$keysketch" export "$out/poses.json" -q -o "$out/timed.glb" --fps 30 --timing 0,10,20,35,40,50,65,70 --interpolation spline
"$keysketch" export "$out/poses.json" -q -o "$out/timed.bvh" --fps 30 --timing 0,10,20,35,40,50,65,70 --interpolation spline
head -c 4 "$out/reconstruct.glb" | grep -q glTF || fail "reconstruct.glb is no GLB"
grep -q "^HIERARCHY" "$out/reconstruct.bvh" || fail "reconstruct.bvh is no BVH"
grep -q '"keysketch_poses": 1' "$out/poses.json" || fail "reconstruct -o poses.json did not write the poses file"
# A name that is neither an animation's nor JSON's is refused, not given JSON under it.
if "$keysketch" reconstruct "${figures[@]}" -q -o "$out/anim.fbx" 2> "$out/err.txt"; then fail "reconstruct -o anim.fbx wrote"; fi
grep -q "anim.fbx: not a name for a poses file, which is JSON (.json); an animation is .bvh, .glb or .gltf" "$out/err.txt" ||
  fail "reconstruct -o anim.fbx said: $(cat "$out/err.txt")"
[[ ! -e $out/anim.fbx ]] || fail "reconstruct -o anim.fbx left a file"
grep -q "CHANNELS 3 Zrotation Xrotation Yrotation" "$out/timed.bvh" || fail "timed.bvh states no rotation order"
grep -q "^Frame Time: 0.0333" "$out/timed.bvh" || fail "timed.bvh is not at 30 fps"

# Bad input: exit status 2, one line naming the problem, and no file (not even a temporary one).
expect_refusal() {
  local target=$1 pattern=$2; shift 2
  local status=0 err
  err=$("$@" 2>&1 >/dev/null) || status=$?
  [[ $status == 2 ]] || fail "$* exited $status, not 2"
  [[ $err == *"$pattern"* ]] || fail "$* said '$err', not '$pattern'"
  local leftovers=("$(dirname "$target")"/.$(basename "$target").*)  # a temporary: .NAME.XXXXXX
  [[ ! -e $target && ! -e ${leftovers[0]} ]] || fail "$* left $target behind"
}
expect_refusal "$out/bad.glb" "must increase" "$keysketch" export "$out/poses.json" -o "$out/bad.glb" --timing 0,5,5,9,10,11,12,13
expect_refusal "$out/bad.glb" "8 keyframes" "$keysketch" export "$out/poses.json" -o "$out/bad.glb" --timing 0,5
expect_refusal "$out/bad.glb" "--timing" "$keysketch" export "$out/poses.json" -o "$out/bad.glb" --timing often
expect_refusal "$out/bad.fbx" "not an animation file" "$keysketch" export "$out/poses.json" -o "$out/bad.fbx"
expect_refusal "$out/bad.glb" "missing.json" "$keysketch" export "$out/missing.json" -o "$out/bad.glb"
expect_refusal "$out/none/bad.glb" "none does not exist" "$keysketch" export "$out/poses.json" -o "$out/none/bad.glb"

"$fixtures" --expect "$out/poses.json" 24 12 linear "$out" reconstruct.glb reconstruct.bvh export.gltf \
  project.glb project.bvh
mv "$out/manifest.json" "$out/manifest-default.json"
"$fixtures" --expect "$out/poses.json" 30 0,10,20,35,40,50,65,70 spline "$out" timed.glb timed.bvh
python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
files = json.load(open(f"{out}/manifest-default.json"))["files"] + json.load(open(f"{out}/manifest.json"))["files"]
json.dump({"files": files}, open(f"{out}/manifest.json", "w"))
PY
rm "$out/manifest-default.json"
echo "export_cli: 1 passed, 0 failed"
