#!/usr/bin/env bash
# A project exported from the command line is the app's export, byte for byte: `keysketch export P.keysketch` and
# `keysketch-app P.keysketch --export` on the example, as .glb, .gltf and .bvh, and on a project whose character
# (a Mixamo rig) sits beside it. A keyframe with no pose is left out with a warning, as the app leaves it out; what a
# project fixes itself (its frames, its template) is refused as an option.
#   project_export_test.sh KEYSKETCH KEYSKETCH_APP SOURCE_DIR OUT_DIR
set -euo pipefail
keysketch=$1 app=$2 src=$3 out=$4
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAILED: $*" >&2; exit 1; }
app_export() { QT_QPA_PLATFORM=offscreen "$app" "$1" --export "$2" 2>/dev/null >/dev/null || fail "the app did not export $2"; }

project=$src/examples/jumping-jacks.keysketch
for ext in glb gltf bvh; do
  "$keysketch" export "$project" -q -o "$out/cli.$ext"
  app_export "$project" "$out/app.$ext"
  cmp "$out/cli.$ext" "$out/app.$ext" || fail "keysketch export and the app's export differ (.$ext)"
done

# The character is named relative to the project's folder; run from elsewhere, the command finds it there.
mkdir -p "$out/hero"
cp "$src/fuzz/corpus/character/mixamo.glb" "$out/hero/"
python3 - "$project" "$out/hero/hero.keysketch" <<'PY'
import json, sys
project = json.load(open(sys.argv[1]))
project["character"] = "mixamo.glb"
json.dump(project, open(sys.argv[2], "w"))
PY
message=$(cd / && "$keysketch" export "$out/hero/hero.keysketch" -o "$out/hero-cli.glb")
[[ $message == *"on $out/hero/mixamo.glb, to $out/hero-cli.glb" ]] || fail "export on the character said: $message"
app_export "$out/hero/hero.keysketch" "$out/hero-app.glb"
cmp "$out/hero-cli.glb" "$out/hero-app.glb" || fail "the character's exports differ"
cmp -s "$out/hero-cli.glb" "$out/cli.glb" && fail "the character's export is the template's"
# --map maps the project's character by that file: Mixamo's own map is the one its bone names chose.
"$keysketch" export "$out/hero/hero.keysketch" -q -o "$out/hero-map.glb" --map "$src/data/rig_maps/mixamo.json"
cmp "$out/hero-cli.glb" "$out/hero-map.glb" || fail "--map mixamo.json is not the map the names chose"

# Keyframe 3 loses a bone: it has no pose, and both leave it out.
python3 - "$project" "$out/broken.keysketch" <<'PY'
import json, sys
project = json.load(open(sys.argv[1]))
del project["keyframes"][2]["bones"][-1]
project["keyframes"][2].pop("strokes", None)
json.dump(project, open(sys.argv[2], "w"))
PY
err=$("$keysketch" export "$out/broken.keysketch" -o "$out/broken-cli.glb" 2>&1 >/dev/null)
[[ $err == *"broken.keysketch: keyframe 3 has no pose and is left out: "* ]] || fail "no warning for keyframe 3: $err"
app_export "$out/broken.keysketch" "$out/broken-app.glb"
cmp "$out/broken-cli.glb" "$out/broken-app.glb" || fail "the exports without keyframe 3 differ"

refused() {
  local pattern=$1; shift
  local status=0 err
  err=$("$@" 2>&1 >/dev/null) || status=$?
  [[ $status == 2 && $err == *"$pattern"* ]] || fail "$* exited $status saying '$err', not '$pattern'"
}
refused "gives each keyframe its own frame" "$keysketch" export "$project" -o "$out/x.glb" --timing 6
refused "names its own template" "$keysketch" export "$project" -o "$out/x.glb" -t stick
refused "a glTF character is written as .glb or .gltf" "$keysketch" export "$out/hero/hero.keysketch" -o "$out/x.bvh"
refused "has no character; give --rig too" "$keysketch" export "$project" -o "$out/x.glb" --map "$src/data/rig_maps/mixamo.json"
[[ ! -e $out/x.glb && ! -e $out/x.bvh ]] || fail "a refused export left a file"
# --fps is the one setting an export may change, as the app's export dialog does.
"$keysketch" export "$project" -q -o "$out/30.bvh" --fps 30
grep -q "^Frame Time: 0.0333" "$out/30.bvh" || fail "--fps 30 did not give 30 fps"

# The batch run writes over nothing it reads, nothing read-only without --force, and nothing at all when it fails.
app_refused() {
  local pattern=$1; shift
  local status=0 err
  err=$(QT_QPA_PLATFORM=offscreen "$app" "$@" 2>&1 >/dev/null) || status=$?
  [[ $status == 2 && $err == *"$pattern"* ]] || fail "keysketch-app $* exited $status saying '$err', not '$pattern'"
}
cp "$project" "$out/mine.keysketch"
before=$(md5sum < "$out/mine.keysketch")
app_refused "not a PNG file name" "$out/mine.keysketch" --screenshot "$out/mine.keysketch"
cp "$src/examples/scans/a4-ballpoint.jpg" "$out/page.png"
app_refused "is also an input" "$out/page.png" --screenshot "$out/page.png"
app_refused "is also an input" "$out/hero/hero.keysketch" --export "$out/hero/mixamo.glb"
app_refused "is also an input" "$project" --character "$out/hero/mixamo.glb" --export "$out/hero/mixamo.glb"
app_refused "each needs its own file" "$project" --export "$out/both.png" --screenshot "$out/both.png"
echo keep > "$out/kept.png"
chmod 444 "$out/kept.png"
app_refused "is read-only; pass --force" "$project" --screenshot "$out/kept.png"
app_refused "no-folder does not exist" "$project" --screenshot "$out/no-folder/x.png"
[[ $(md5sum < "$out/mine.keysketch") == "$before" ]] || fail "a refused screenshot changed the project"
[[ $(cat "$out/kept.png") == keep ]] || fail "a refused screenshot changed a read-only file"
cmp -s "$src/examples/scans/a4-ballpoint.jpg" "$out/page.png" || fail "a refused screenshot changed its page image"
cmp -s "$src/fuzz/corpus/character/mixamo.glb" "$out/hero/mixamo.glb" || fail "a refused export changed the character"
QT_QPA_PLATFORM=offscreen "$app" "$project" --screenshot "$out/kept.png" --force > /dev/null 2>&1 ||
  fail "--force did not replace a read-only picture"
[[ $(head -c 8 "$out/kept.png" | od -An -c | tr -d ' ') == '211PNG\r\n032\n' ]] || fail "the picture is not a PNG"
echo "project_export: 1 passed, 0 failed"
