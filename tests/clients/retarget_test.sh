#!/usr/bin/env bash
# Retargeting end to end (docs/retargeting.md): Blender builds three characters (make_rigs.py), KeySketch drives
# each with the example, and bad characters are refused with a message and no file. check_retarget.py then checks
# the results in Blender, and validate.js with the Khronos validator.
#   retarget_test.sh KEYSKETCH SOURCE_DIR OUT_DIR
set -euo pipefail
keysketch=$1 source=$2 out=$3
rm -rf "$out" && mkdir -p "$out/rigs"
blender -b --factory-startup --python-exit-code 1 --python "$source/tests/clients/make_rigs.py" -- "$out/rigs" \
  >"$out/make_rigs.log" 2>&1 || { tail -20 "$out/make_rigs.log"; exit 1; }
"$keysketch" reconstruct "$source"/examples/jumping-jacks/0*.json --lengths longest -q -o "$out/poses.json"
for rig in mixamo character-creator unreal rigify-metarig; do
  message=$("$keysketch" export "$out/poses.json" --rig "$out/rigs/$rig.glb" -o "$out/$rig.glb" --print-map)
  grep -q "bone map: $rig" <<<"$message" || { echo "$rig: chose the wrong map: $message"; exit 1; }
done
"$keysketch" export "$out/poses.json" --rig "$out/rigs/mixamo.glb" -q -o "$out/mixamo-text.gltf"
# Bone names no map knows: the map comes from the tree's shape, and must be the one the rig was built with.
message=$("$keysketch" export "$out/poses.json" --rig "$out/rigs/anonymous.glb" -o "$out/anonymous.glb" --print-map)
grep -q "bone map: by the tree's shape" <<<"$message" || { echo "anonymous: not mapped by shape: $message"; exit 1; }
python3 "$source/tests/clients/same_map.py" "$out/rigs/anonymous-truth.json" <<<"$message"
# A BVH capture skeleton with its joints renamed bone_01…: mapped by its shape, it moves exactly as the named one.
capture="$source/../shared/data/mocap/bandai/dataset-1_punch_normal_001.bvh"
if [[ -f $capture ]]; then
  awk '/^MOTION/ { body = 1 } !body && ($1 == "ROOT" || $1 == "JOINT") { $2 = sprintf("bone_%02d", ++n) } { print }' \
    "$capture" >"$out/rigs/anonymous-capture.bvh"
  message=$("$keysketch" export "$out/poses.json" --rig "$out/rigs/anonymous-capture.bvh" -o "$out/capture-by-shape.bvh" \
    --print-map)
  grep -q "bone map: by the tree's shape" <<<"$message" || { echo "BVH: not mapped by shape: $message"; exit 1; }
  "$keysketch" export "$out/poses.json" --rig "$capture" -q -o "$out/capture-by-name.bvh"
  cmp <(sed -n '/^MOTION/,$p' "$out/capture-by-shape.bvh") <(sed -n '/^MOTION/,$p' "$out/capture-by-name.bvh") ||
    { echo "BVH: the shape's map moves the skeleton otherwise than its names' map"; exit 1; }
else
  echo "SKIPPED LOUDLY: the shared motion capture is absent; the BVH shape map is not checked end to end"
fi
# reconstruct takes --rig too: straight from the drawings onto the character.
"$keysketch" reconstruct "$source"/examples/jumping-jacks/0*.json --lengths longest -q --rig "$out/rigs/unreal.glb" \
  -o "$out/unreal-reconstructed.glb"

fails() {  # fails EXPECTED_MESSAGE_PART ARGS...: the command fails, says so in one line, and writes no file
  local expected=$1
  shift
  local output status=0
  output=$("$keysketch" "$@" 2>&1) || status=$?
  [[ $status -ne 0 ]] || { echo "accepted: $*"; exit 1; }
  [[ $(wc -l <<<"$output") -eq 1 ]] || { echo "more than one line: $output"; exit 1; }
  grep -qF -- "$expected" <<<"$output" || { echo "unexpected message for $*: $output"; exit 1; }
  [[ ! -e "$out/bad.glb" && ! -e "$out/bad.bvh" && ! -e "$out/bad.json" ]] || { echo "a file was left by: $*"; exit 1; }
}
# A skinned skeleton of two bones: no names any map knows, and no body's shape.
cp "$source/fuzz/corpus/character/tiny.gltf" "$out/rigs/tiny.gltf"
fails "no bone map knows this rig's bone names" export "$out/poses.json" --rig "$out/rigs/tiny.gltf" -o "$out/bad.glb"
fails "its limbs cannot be told by the tree's shape (it has 1 end, a body has five)" \
  export "$out/poses.json" --rig "$out/rigs/tiny.gltf" -o "$out/bad.glb"
printf 'not a glTF file' >"$out/rigs/text.glb"
fails "not a glTF file that can be read" export "$out/poses.json" --rig "$out/rigs/text.glb" -o "$out/bad.glb"
fails "a glTF character is written as .glb or .gltf" export "$out/poses.json" --rig "$out/rigs/mixamo.glb" -o "$out/bad.bvh"
printf '{"name": "half", "template": "human", "joints": {"pelvis": "Hips"}}' >"$out/rigs/half.json"
fails "bone map half names no bone for the template's joint neck" \
  export "$out/poses.json" --rig "$out/rigs/mixamo.glb" --map "$out/rigs/half.json" -o "$out/bad.glb"
fails "--rig writes an animation" reconstruct "$source"/examples/jumping-jacks/0*.json --rig "$out/rigs/mixamo.glb" \
  -o "$out/bad.json"
# A rig Rigify generated: its map's names are all there, but its DEF- bones do not hang from one another.
fails "bone map rigify does not fit this rig" export "$out/poses.json" --rig "$out/rigs/rigify-generated.glb" \
  -o "$out/bad.glb"
fails "is also an input" export "$out/poses.json" --rig "$out/rigs/mixamo.glb" -o "$out/rigs/mixamo.glb"
# The rigs themselves are inputs, not outputs: keep only what KeySketch wrote in the validator's way.
rm "$out/rigs/text.glb" "$out/rigs/rigify-generated.glb"
echo "retarget_test: 7 glTF characters written (one mapped by its shape), a renamed BVH capture skeleton mapped by its shape as by its names, 8 bad inputs refused"
