#!/usr/bin/env bash
# Two writers to one target (issue 13): both `keysketch reconstruct ... -o same.json` at once, with options that
# make their files differ, RUNS times. Each writes a temporary of its own and renames it, so after both have ended
# the target is whole and true to the exit codes: the file of a writer that exited 0 (either, when both did), and
# never a mix. No temporary is left behind.
#   concurrent_write_test.sh KEYSKETCH SOURCE_DIR [RUNS]
set -euo pipefail
keysketch=$1 src=$2 runs=${3:-50}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
figures=("$src"/examples/jumping-jacks/01.json)  # one figure: the time is the two processes starting
fail() { echo "FAILED: $*" >&2; exit 1; }
a=(reconstruct "${figures[@]}" -q --no-optimize --lengths template)
b=(reconstruct "${figures[@]}" -q --no-optimize --lengths longest)
"$keysketch" "${a[@]}" -o a.json
"$keysketch" "${b[@]}" -o b.json
! cmp -s a.json b.json || fail "the two writers' files are the same: the test would tell nothing"

both=0 start=$SECONDS
for ((run = 1; run <= runs; run++)); do
  printf 'old\n' >same.json
  status_a=0 status_b=0
  "$keysketch" "${a[@]}" -o same.json 2>a.err & pid_a=$!
  "$keysketch" "${b[@]}" -o same.json 2>b.err & pid_b=$!
  wait $pid_a || status_a=$?
  wait $pid_b || status_b=$?
  if ((status_a == 0 && status_b == 0)); then
    cmp -s same.json a.json || cmp -s same.json b.json || fail "run $run: both exited 0, the file is neither's"
    both=$((both + 1))
  elif ((status_a == 0)); then
    cmp -s same.json a.json || fail "run $run: only the first exited 0 ($(cat b.err)), the file is not its"
  elif ((status_b == 0)); then
    cmp -s same.json b.json || fail "run $run: only the second exited 0 ($(cat a.err)), the file is not its"
  else
    [[ $(cat same.json) == old ]] || fail "run $run: both failed ($(cat a.err) / $(cat b.err)), the file changed"
  fi
  leftovers=(.same.json.*)
  [[ ! -e ${leftovers[0]} ]] || fail "run $run left ${leftovers[*]}"
done
echo "concurrent_write: $runs runs of 2 writers in $((SECONDS - start)) s, both succeeded in $both"
