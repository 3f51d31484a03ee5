# Blender imports each character KeySketch retargeted the example onto and checks, at every keyframe, against the
# poses file itself (not KeySketch's code): each limb and neck bone of the character points along the pose's bone
# within 1°; bones the template does not know (fingers, toes, twist bones) stay at rest; the mesh's vertices move
# with their bones; the bone names and hierarchy are the character's own.
#
#   blender -b --factory-startup --python-exit-code 1 --python check_retarget.py -- POSES.json MAPS_DIR \
#       RIG.glb RETARGETED.glb MAP [RIG.glb RETARGETED.glb MAP ...]     (MAP: a name in MAPS_DIR, or a .json file)
import json
import math
import os
import sys

import bpy
import numpy
from mathutils import Matrix, Vector

if "bool" not in numpy.__dict__:  # Debian 12's Blender 3.4 glTF importer uses numpy.bool, gone from numpy 1.24
    numpy.bool = bool

TOLERANCE_DEG = 1.0
TEMPLATE_BONES = [  # template bone: (parent joint, child joint); the limbs and the neck, whose chains start at the
    # parent joint's bone
    ("l_shoulder", "l_elbow"), ("l_elbow", "l_wrist"), ("r_shoulder", "r_elbow"), ("r_elbow", "r_wrist"),
    ("l_hip", "l_knee"), ("l_knee", "l_ankle"), ("r_hip", "r_knee"), ("r_knee", "r_ankle"), ("neck", "head")]

args = sys.argv[sys.argv.index("--") + 1:]
poses = json.load(open(args[0]))
maps_dir = args[1]
keys = [k["joints"] for k in poses["keyframes"]]
KEY_STEP = 12  # keysketch export's default --timing


def load(path):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.context.scene.render.fps = 24
    bpy.ops.import_scene.gltf(filepath=path)
    armatures = [o for o in bpy.context.scene.objects if o.type == "ARMATURE"]
    if len(armatures) != 1:
        raise RuntimeError(f"{path}: {len(armatures)} armatures")
    return armatures[0]


def hierarchy(armature):
    return {b.name: (b.parent.name if b.parent else None) for b in armature.data.bones}


def angle(a, b):
    return math.degrees(a.angle(b)) if a.length > 0 and b.length > 0 else 180.0


def check(rig_path, out_path, map_name):
    map_path = map_name if map_name.endswith(".json") else os.path.join(maps_dir, map_name + ".json")
    bone_of = json.load(open(map_path))["joints"]
    rest_tree = hierarchy(load(rig_path))
    armature = load(out_path)
    tree = hierarchy(armature)
    if tree != rest_tree:
        raise RuntimeError(f"{out_path}: bone names or hierarchy differ from {rig_path}")

    def bone(joint):
        plain = bone_of[joint]
        return next(b for b in armature.pose.bones if b.name.split(":")[-1] == plain)

    known = set()
    for parent, child in TEMPLATE_BONES:
        if bone(parent) not in bone(child).parent_recursive:
            raise RuntimeError(f"{out_path}: {bone(child).name} does not hang from {bone(parent).name}")
    for joint in bone_of:
        b = bone(joint)
        known.add(b.name)
        # Bones between mapped ones share the turn (spine segments, clavicles).
        for up in b.parent_recursive:
            if any(up.name == bone(j).name for j in bone_of):
                break
            known.add(up.name)
    unknown = [b for b in armature.pose.bones if b.name not in known and b.parent is not None]
    mesh = next(o for o in bpy.context.scene.objects if o.type == "MESH")
    scene = bpy.context.scene
    scene.frame_set(0)
    worst = 0.0
    checked = 0
    skin_worst = 0.0
    rest_mesh = None
    for k, joints in enumerate(keys):
        scene.frame_set(k * KEY_STEP)
        world = armature.matrix_world
        for parent, child in TEMPLATE_BONES:
            p, c = Vector(joints[parent]), Vector(joints[child])
            d = c - p
            expected = Vector((d.x, -d.z, d.y))  # glTF Y up, Blender Z up
            shown = world @ bone(child).head - world @ bone(parent).head
            worst = max(worst, angle(shown, expected))
            checked += 1
        for b in unknown:
            if not numpy.allclose(numpy.array(b.matrix_basis), numpy.eye(4), atol=1e-4):
                raise RuntimeError(f"{out_path}: {b.name}, which the template does not know, moved at key {k}")
        # Skinning: a vertex wholly in one bone's group moves as that bone does.
        evaluated = mesh.evaluated_get(bpy.context.evaluated_depsgraph_get())
        vertices = [evaluated.matrix_world @ v.co for v in evaluated.data.vertices]
        if rest_mesh is None:
            rest_mesh = [mesh.matrix_world @ v.co for v in mesh.data.vertices]
        for group in mesh.vertex_groups:
            pose_bone = armature.pose.bones.get(group.name)
            if pose_bone is None:
                continue
            moved = world @ pose_bone.matrix @ pose_bone.bone.matrix_local.inverted() @ world.inverted()
            for v in mesh.data.vertices:
                if any(g.group == group.index and g.weight > 0.99 for g in v.groups):
                    skin_worst = max(skin_worst, (moved @ rest_mesh[v.index] - vertices[v.index]).length)
    print(f"{out_path}: {checked} bone directions, worst {worst:.4f} degrees; {len(unknown)} bones at rest; "
          f"skinned vertices within {skin_worst:.5f} of their bones")
    if worst > TOLERANCE_DEG:
        raise RuntimeError(f"{out_path}: FAILED: a bone is {worst:.3f} degrees off its pose")
    if skin_worst > 1e-3:
        raise RuntimeError(f"{out_path}: FAILED: the mesh does not follow its bones ({skin_worst})")


rest = args[2:]
if len(rest) % 3 != 0 or not rest:
    raise RuntimeError("expected RIG RETARGETED MAP triples")
for i in range(0, len(rest), 3):
    check(rest[i], rest[i + 1], rest[i + 2])
