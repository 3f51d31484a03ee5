# Blender imports every exported file and must show every joint where KeySketch put it: within 0.1% of the figure's
# height at the keyframes and within 0.5% at the in-betweens (docs/export.md says why the in-betweens may differ).
#
#   blender -b --factory-startup --python-exit-code 1 --python check_blender.py -- MANIFEST.json...
#
# Each manifest (written by export_fixtures) lists files, their frame rate, and per frame every joint's position
# (Y up) with the Blender bone whose head or tail shows it. One Blender launch checks every file.
import builtins
import json
import math
import os
import sys

import bpy
import numpy

# Shims for Debian 12's Blender 3.4, which runs Python 3.11 and numpy 1.24:
# - its BVH importer opens files with mode 'rU', and Python 3.11 no longer accepts 'U': drop the U;
_builtin_open = builtins.open


def _open_without_u(file, mode="r", *args, **kwargs):
    if isinstance(mode, str) and "U" in mode:
        mode = mode.replace("U", "") or "r"
    return _builtin_open(file, mode, *args, **kwargs)


builtins.open = _open_without_u
# - its glTF importer uses numpy.bool, which numpy 1.24 removed: alias it to bool.
if "bool" not in numpy.__dict__:
    numpy.bool = bool

KEY_TOLERANCE = 0.001     # of the figure's height
INBETWEEN_TOLERANCE = 0.005


def check(manifest_path, entry):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    fps = entry["fps"]
    scene.render.fps = int(round(fps))
    scene.render.fps_base = scene.render.fps / fps
    path = os.path.join(os.path.dirname(manifest_path), entry["file"])
    if entry["format"] == "bvh":
        # Y up and -Z forward are the importer's defaults; say them anyway.
        bpy.ops.import_anim.bvh(filepath=path, axis_forward="-Z", axis_up="Y", rotate_mode="NATIVE")
    else:
        bpy.ops.import_scene.gltf(filepath=path)
    armatures = [o for o in scene.objects if o.type == "ARMATURE"]
    if len(armatures) != 1:
        raise RuntimeError(f"{path}: {len(armatures)} armatures imported, expected 1")
    armature = armatures[0]
    if entry["format"] == "gltf":
        # The stick-figure mesh comes in skinned to the armature.
        meshes = [o for o in scene.objects if o.type == "MESH"]
        if len(meshes) != 1 or not any(m.type == "ARMATURE" and m.object == armature for m in meshes[0].modifiers):
            raise RuntimeError(f"{path}: expected one mesh deformed by the armature")
    missing = [j["bone"] for j in entry["joints"] if j["bone"] not in armature.pose.bones]
    if missing:
        raise RuntimeError(f"{path}: no bones {missing} in Blender's armature")
    height = entry["height"]
    worst = {True: (0.0, ""), False: (0.0, "")}  # key or not → (error, where)
    for frame in entry["frames"]:
        scene.frame_set(frame["blender_frame"])
        for joint, ours in zip(entry["joints"], frame["joints"]):
            bone = armature.pose.bones[joint["bone"]]
            p = armature.matrix_world @ (bone.head if joint["end"] == "head" else bone.tail)
            # Blender is Z up with -Y forward; the files (and ours) are Y up with +Z towards the viewer.
            error = math.dist((p.x, p.z, -p.y), ours) / height
            if error > worst[frame["key"]][0]:
                worst[frame["key"]] = (error, f"frame {frame['frame']} {joint['name']}")
    held = entry.get("check_inbetweens", True)  # False: keys-only glTF, in-betweens Blender's own (reported)
    ok = worst[True][0] <= KEY_TOLERANCE and (not held or worst[False][0] <= INBETWEEN_TOLERANCE)
    print(f"{'ok    ' if ok else 'FAILED'} {entry['file']:40s} keys {100 * worst[True][0]:.5f}% ({worst[True][1]}), "
          f"in-betweens {100 * worst[False][0]:.5f}% ({worst[False][1] or 'none'}) of height {height:.3f}{'' if held else ' (in-betweens not held: keys only)'}")
    return ok, worst, held


def main():
    manifests = sys.argv[sys.argv.index("--") + 1:]
    passed = failed = 0
    worst = {(fmt, key): 0.0 for fmt in ("bvh", "gltf") for key in (True, False)}
    for manifest in manifests:
        with open(manifest) as f:
            entries = json.load(f)["files"]
        for entry in entries:
            ok, errors, held = check(manifest, entry)
            passed += ok
            failed += not ok
            for key in (True, False) if held else (True,):
                worst[entry["format"], key] = max(worst[entry["format"], key], errors[key][0])
    for fmt in ("bvh", "gltf"):
        print(f"largest {fmt} error: keys {100 * worst[fmt, True]:.5f}%, in-betweens {100 * worst[fmt, False]:.5f}% "
              "of figure height")
    print(f"blender {bpy.app.version_string}: {passed} passed, {failed} failed")
    if failed or not passed:
        sys.exit(1)


main()
