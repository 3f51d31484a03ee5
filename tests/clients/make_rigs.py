# Blender builds the test characters for retargeting (docs/retargeting.md), each an armature with a skinned mesh,
# exported as .glb:
#
#   blender -b --factory-startup --python-exit-code 1 --python make_rigs.py -- OUTPUT_FOLDER
#
# - mixamo.glb: Mixamo's bone names (mixamorig:), a T-pose, three spine segments, fingers;
# - character-creator.glb: Character Creator's names, an A-pose, twist bones in the arms, odd rolls;
# - unreal.glb: the Unreal mannequin's names, arms reaching forward, a root bone on the floor, rolls on every bone.
# - rigify-metarig.glb: Blender's Rigify human metarig, face and finger bones included, automatic weights.
# - rigify-generated.glb: the rig Rigify generates from it, deform bones only (refused, see rigify_generated).
# - anonymous.glb: the Character Creator rig with bones named bone.000, ...; anonymous-truth.json its map.
# The mesh is not parented to the armature (only deformed by it), so the files validate without warnings.
import json
import math
import os
import sys

import bpy
from mathutils import Vector

out = sys.argv[sys.argv.index("--") + 1]
os.makedirs(out, exist_ok=True)


def arm_direction(pose, side):
    if pose == "T":
        return Vector((side, 0, 0))
    if pose == "A":
        return Vector((side, 0, -1)).normalized()
    return Vector((side * 0.2, -1, 0)).normalized()  # reaching forward (Blender's front is -Y)


def build(name, names, pose, roll, extra):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    armature = bpy.data.armatures.new(name)
    rig = bpy.data.objects.new(name, armature)
    bpy.context.scene.collection.objects.link(rig)
    bpy.context.view_layer.objects.active = rig
    bpy.ops.object.mode_set(mode="EDIT")
    bones = {}

    def bone(key, parent, head, tail, r=0.0):
        b = armature.edit_bones.new(names[key])
        b.head, b.tail, b.roll = Vector(head), Vector(tail), r
        if parent:
            b.parent = bones[parent]
        bones[key] = b
        return b

    top = None
    if "root" in names:
        top = "root"
        bone("root", None, (0, 0, 0), (0, 0.2, 0))
    bone("hips", top, (0, 0, 1.0), (0, 0, 1.1), roll * 0.3)
    parent = "hips"
    for i in range(3):
        key = f"spine{i}"
        bone(key, parent, (0, 0.01 * i, 1.1 + 0.13 * i), (0, 0.01 * (i + 1), 1.1 + 0.13 * (i + 1)), roll * (i - 1))
        parent = key
    bone("neck", "spine2", (0, 0.03, 1.49), (0, 0.02, 1.58), roll)
    bone("head", "neck", (0, 0.02, 1.58), (0, 0.02, 1.78), -roll)
    for side, s in (("l", 1), ("r", -1)):
        d = arm_direction(pose, s)
        shoulder = Vector((s * 0.18, 0.02, 1.44))
        bone(f"{side}_clavicle", "spine2", (s * 0.03, 0.02, 1.42), shoulder, roll * s)
        elbow = shoulder + 0.28 * d
        wrist = elbow + 0.25 * d
        bone(f"{side}_upper_arm", f"{side}_clavicle", shoulder, elbow, roll * 2 * s)
        if extra:
            bone(f"{side}_arm_twist", f"{side}_upper_arm", (shoulder + elbow) / 2, elbow, roll)
        bone(f"{side}_forearm", f"{side}_upper_arm", elbow, wrist, -roll * s)
        bone(f"{side}_hand", f"{side}_forearm", wrist, wrist + 0.08 * d, roll)
        bone(f"{side}_finger", f"{side}_hand", wrist + 0.08 * d, wrist + 0.16 * d, 0.0)
        hip = Vector((s * 0.1, 0, 0.95))
        knee = Vector((s * 0.11, -0.01, 0.52))
        ankle = Vector((s * 0.12, 0.01, 0.1))
        bone(f"{side}_thigh", "hips", hip, knee, roll * s)
        bone(f"{side}_shin", f"{side}_thigh", knee, ankle, -roll)
        bone(f"{side}_foot", f"{side}_shin", ankle, ankle + Vector((0, -0.15, -0.08)), roll)
        bone(f"{side}_toe", f"{side}_foot", ankle + Vector((0, -0.15, -0.08)), ankle + Vector((0, -0.22, -0.08)))
    bpy.ops.object.mode_set(mode="OBJECT")

    # A mesh: a thin box along every bone, each box's vertices wholly in its bone's group.
    verts, faces, groups = [], [], []
    for b in armature.bones:
        head, tail = b.head_local, b.tail_local
        axis = (tail - head).normalized()
        side = axis.orthogonal().normalized() * 0.02
        other = axis.cross(side).normalized() * 0.02
        start = len(verts)
        for end in (head, tail):
            for a, c in ((1, 1), (-1, 1), (-1, -1), (1, -1)):
                verts.append(end + a * side + c * other)
        for i in range(4):
            j = (i + 1) % 4
            faces.append((start + i, start + j, start + 4 + j, start + 4 + i))
        faces.append((start, start + 1, start + 2, start + 3))
        faces.append((start + 7, start + 6, start + 5, start + 4))
        groups.append((b.name, range(start, start + 8)))
    mesh = bpy.data.meshes.new(name + "_body")
    mesh.from_pydata(verts, [], faces)
    body = bpy.data.objects.new(name + "_body", mesh)
    bpy.context.scene.collection.objects.link(body)
    for bone_name, indices in groups:
        group = body.vertex_groups.new(name=bone_name)
        group.add(list(indices), 1.0, "REPLACE")
    modifier = body.modifiers.new("Armature", "ARMATURE")
    modifier.object = rig
    material = bpy.data.materials.new(name + "_skin")
    material.diffuse_color = (0.8, 0.5, 0.3, 1)
    mesh.materials.append(material)
    path = os.path.join(out, name + ".glb")
    bpy.ops.export_scene.gltf(filepath=path, export_format="GLB", export_animations=False, export_yup=True)
    print("made", path)


MIXAMO = {k: "mixamorig:" + v for k, v in dict(
    hips="Hips", spine0="Spine", spine1="Spine1", spine2="Spine2", neck="Neck", head="Head",
    l_clavicle="LeftShoulder", l_upper_arm="LeftArm", l_forearm="LeftForeArm", l_hand="LeftHand",
    l_finger="LeftHandIndex1", r_clavicle="RightShoulder", r_upper_arm="RightArm", r_forearm="RightForeArm",
    r_hand="RightHand", r_finger="RightHandIndex1", l_thigh="LeftUpLeg", l_shin="LeftLeg", l_foot="LeftFoot",
    l_toe="LeftToeBase", r_thigh="RightUpLeg", r_shin="RightLeg", r_foot="RightFoot", r_toe="RightToeBase").items()}
CC = {k: "CC_Base_" + v for k, v in dict(
    hips="Hip", spine0="Waist", spine1="Spine01", spine2="Spine02", neck="NeckTwist01", head="Head",
    l_clavicle="L_Clavicle", l_upper_arm="L_Upperarm", l_arm_twist="L_UpperarmTwist01", l_forearm="L_Forearm",
    l_hand="L_Hand", l_finger="L_Index1", r_clavicle="R_Clavicle", r_upper_arm="R_Upperarm",
    r_arm_twist="R_UpperarmTwist01", r_forearm="R_Forearm", r_hand="R_Hand", r_finger="R_Index1",
    l_thigh="L_Thigh", l_shin="L_Calf", l_foot="L_Foot", l_toe="L_ToeBase", r_thigh="R_Thigh", r_shin="R_Calf",
    r_foot="R_Foot", r_toe="R_ToeBase").items()}
UNREAL = dict(
    root="root", hips="pelvis", spine0="spine_01", spine1="spine_02", spine2="spine_03", neck="neck_01", head="head",
    l_clavicle="clavicle_l", l_upper_arm="upperarm_l", l_forearm="lowerarm_l", l_hand="hand_l",
    l_finger="index_01_l", r_clavicle="clavicle_r", r_upper_arm="upperarm_r", r_forearm="lowerarm_r",
    r_hand="hand_r", r_finger="index_01_r", l_thigh="thigh_l", l_shin="calf_l", l_foot="foot_l", l_toe="ball_l",
    r_thigh="thigh_r", r_shin="calf_r", r_foot="foot_r", r_toe="ball_r")

def rigify(generated):
    """Blender's own Rigify human metarig (Add > Armature > Human), or the rig Rigify generates from it with its
    deform bones exported as a Rigify user exports them, each with a body bound by automatic weights. The
    generated rig's DEF- bones hang from ORG- and MCH- bones and the root, not from one another: KeySketch must
    refuse it, saying why, rather than drive a spine that its limbs do not hang from."""
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.preferences.addon_enable(module="rigify")
    bpy.ops.object.armature_human_metarig_add()
    rig = bpy.context.object
    bpy.ops.object.mode_set(mode="OBJECT")
    if generated:
        bpy.ops.pose.rigify_generate()
        metarig, rig = rig, bpy.context.view_layer.objects.active
        bpy.data.objects.remove(metarig)
    bpy.ops.mesh.primitive_cylinder_add(radius=0.15, depth=1.6, location=(0, 0, 0.9), vertices=12)
    body = bpy.context.object
    body.select_set(True)
    rig.select_set(True)
    bpy.context.view_layer.objects.active = rig
    bpy.ops.object.parent_set(type="ARMATURE_AUTO")
    body.parent = None  # deformed by the armature, not its child (no validator warning)
    path = os.path.join(out, "rigify-generated.glb" if generated else "rigify-metarig.glb")
    bpy.ops.export_scene.gltf(filepath=path, export_format="GLB", export_animations=False, export_yup=True,
                              export_def_bones=generated)
    print("made", path)


# The Character Creator rig again with names no map knows, and the map its construction gives, as the truth for
# the bone map read from the tree's shape.
ANONYMOUS = {k: f"bone.{i:03d}" for i, k in enumerate(CC)}
TRUTH = dict(pelvis="hips", neck="neck", head="head", l_shoulder="l_upper_arm", l_elbow="l_forearm",
             l_wrist="l_hand", r_shoulder="r_upper_arm", r_elbow="r_forearm", r_wrist="r_hand", l_hip="l_thigh",
             l_knee="l_shin", l_ankle="l_foot", r_hip="r_thigh", r_knee="r_shin", r_ankle="r_foot")
with open(os.path.join(out, "anonymous-truth.json"), "w") as f:
    json.dump({"name": "anonymous-truth", "template": "human",
               "joints": {joint: ANONYMOUS[key] for joint, key in TRUTH.items()}}, f, indent=2)

build("mixamo", MIXAMO, "T", 0.0, False)
build("character-creator", CC, "A", 0.7, True)
build("unreal", UNREAL, "forward", 1.3, False)
build("anonymous", ANONYMOUS, "A", 0.7, True)
rigify(generated=False)
rigify(generated=True)
