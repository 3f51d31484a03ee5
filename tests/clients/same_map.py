# Exits 1 unless the bone map printed by `keysketch export --print-map` (on stdin) is the one in MAP.json.
#   keysketch export ... --print-map | python3 same_map.py MAP.json
import json
import sys

truth = json.load(open(sys.argv[1]))["joints"]
shown = {}
for line in sys.stdin.read().splitlines():
    if "<-" in line:
        joint, bone = line.split("<-")
        shown[joint.strip()] = bone.strip()
wrong = {joint: (shown.get(joint), bone) for joint, bone in truth.items() if shown.get(joint) != bone}
if wrong:
    sys.exit(f"the printed bone map differs from {sys.argv[1]} (printed, truth): {wrong}")
