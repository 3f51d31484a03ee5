#!/usr/bin/env bash
# Nothing lost: a real `keysketch` killed (SIGKILL) halfway through writing its output, or after writing it but
# before the rename, leaves the old file byte for byte, or no file when there was none; the next run writes the new
# file whole. A failed export (bad input found midway, a folder that cannot hold the file) leaves the target as it
# was and no temporary. KEYSKETCH_TEST_PAUSE_WRITE makes keysketch stop at the named point (src/io/atomic_file.cc).
#   interrupted_write_test.sh KEYSKETCH SOURCE_DIR
set -euo pipefail
keysketch=$1 src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
figures=("$src"/examples/jumping-jacks/*.json)
fail() { echo "FAILED: $*" >&2; exit 1; }
passed=0

# Runs keysketch paused at $1 (half or rename) with the remaining arguments, waits until it says it is paused,
# and kills it; $temporary is then the temporary it was writing, as its "paused writing" line names it (a new
# ".NAME.XXXXXX" beside the target for every write).
kill_while_writing() {
  local when=$1; shift
  rm -f paused.err  # else the last run's "paused" line could be read before this run truncates the file
  KEYSKETCH_TEST_PAUSE_WRITE=$when "$keysketch" "$@" 2>paused.err >/dev/null &
  local pid=$! waited=0
  until grep -q "paused writing" paused.err 2>/dev/null; do
    kill -0 $pid 2>/dev/null || fail "$* ended before pausing: $(cat paused.err)"
    ((waited++ < 1200)) || fail "$* did not pause within 120 s"
    sleep 0.1
  done
  kill -KILL $pid
  wait $pid 2>/dev/null && fail "$* was not killed"
  temporary=$(sed -n 's/^keysketch: paused writing \(.*\) ([a-z]*)$/\1/p' paused.err)
  [[ -f $temporary ]] || fail "$* paused writing '$temporary', which is not there: $(cat paused.err)"
  true
}

size() { stat -c %s "$1"; }

for target in poses.json anim.glb anim.bvh; do
  # The whole output, written normally, to compare against.
  "$keysketch" reconstruct "${figures[@]}" -q -o "full-$target"
  full=$(size "full-$target")

  # Killed halfway through the temporary: the old file stays, the temporary is a part.
  printf 'the old %s\n' "$target" >"$target"
  cp "$target" old
  kill_while_writing half reconstruct "${figures[@]}" -q -o "$target"
  cmp -s "$target" old || fail "$target changed after a kill halfway through writing"
  [[ $(basename "$temporary") == .$target.?????? ]] || fail "the temporary $temporary is not .$target.XXXXXX"
  part=$(size "$temporary")
  ((part > 0 && part < full)) || fail "$temporary is $part bytes of $full: the kill did not come halfway"
  half=$temporary

  # Killed after the temporary is complete, before the rename: the old file still stays.
  kill_while_writing rename reconstruct "${figures[@]}" -q -o "$target"
  cmp -s "$target" old || fail "$target changed after a kill before the rename"
  (($(size "$temporary") == full)) || fail "$temporary is not complete before the rename"
  [[ $temporary != "$half" && -f $half ]] || fail "the second write reused the first one's temporary $half"
  rm -f "$half" "$temporary"  # a killed run leaves its temporary; nothing else removes it

  # The next run replaces the old file with the whole new one and leaves no temporary.
  "$keysketch" reconstruct "${figures[@]}" -q -o "$target"
  cmp -s "$target" "full-$target" || fail "$target is not the whole new file after a normal run"
  leftovers=(.$target.*)
  [[ ! -e ${leftovers[0]} ]] || fail "${leftovers[*]} left behind by a normal run"

  # Killed while writing a file that did not exist: nothing appears under its name.
  kill_while_writing half reconstruct "${figures[@]}" -q -o "new-$target"
  [[ ! -e new-$target ]] || fail "new-$target appeared after a kill"
  rm -f "$temporary"
  passed=$((passed + 1))
done

# export, killed halfway: the old animation stays.
"$keysketch" reconstruct "${figures[@]}" -q -o poses.json
cp anim.glb old.glb
kill_while_writing half export poses.json -q -o anim.glb --fps 30
cmp -s anim.glb old.glb || fail "anim.glb changed after export was killed"
passed=$((passed + 1))
rm -f "$temporary"  # what the kill left; the failed runs below must leave none of their own

# A failed export: exit status 2, one line, the old file untouched and no temporary, or no file at all.
expect_refusal() {
  local target=$1 pattern=$2; shift 2
  local status=0 err
  [[ -e $target ]] && cp "$target" before || rm -f before
  err=$("$@" 2>&1 >/dev/null) || status=$?
  [[ $status == 2 ]] || fail "$* exited $status, not 2"
  [[ $err == *"$pattern"* && $(printf '%s\n' "$err" | wc -l) == 1 ]] || fail "$* said '$err', not one line with '$pattern'"
  if [[ -e before ]]; then cmp -s "$target" before || fail "$* changed $target"; else [[ ! -e $target ]] || fail "$* left $target"; fi
  local leftovers=("$(dirname "$target")"/.$(basename "$target").*)
  [[ ! -e ${leftovers[0]} ]] || fail "$* left ${leftovers[*]}"
  passed=$((passed + 1))
}
# The last keyframe lacks a joint: found only after every other keyframe was read.
python3 - poses.json broken.json <<'PY'
import json, sys
poses = json.load(open(sys.argv[1]))
del poses["keyframes"][-1]["joints"]["r_ankle"]
json.dump(poses, open(sys.argv[2], "w"))
PY
expect_refusal anim.glb "broken.json: /keyframes/7/joints/r_ankle: missing" "$keysketch" export broken.json -o anim.glb
expect_refusal fresh.bvh "broken.json: /keyframes/7/joints/r_ankle: missing" "$keysketch" export broken.json -o fresh.bvh
# Into a "folder" that is a file, and into one that does not exist.
echo "not a folder" >file.txt
expect_refusal file.txt/anim.bvh "file.txt/anim.bvh: cannot write the file (Not a directory)" \
  "$keysketch" export poses.json -o file.txt/anim.bvh
expect_refusal none/anim.glb "none/anim.glb: the folder none does not exist" \
  "$keysketch" export poses.json -o none/anim.glb
[[ $(cat file.txt) == "not a folder" && ! -e none ]] || fail "an unwritable target changed what was there"
echo "interrupted_write: $passed passed, 0 failed"
