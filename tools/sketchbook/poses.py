"""A small 3D human with the `human` template's bone lengths, posed by joint angles and seen orthographically.

Body frame: x is the figure's left, y up, z forward (the template's rest frame). Angles are in degrees.
"""

import json
import math
import os

import numpy as np

TEMPLATE_PATH = os.path.join(os.path.dirname(__file__), "..", "..", "templates", "human.json")


def load_template(path=TEMPLATE_PATH):
    """Joint names, bones (parent, child) and bone lengths in metres of the human template."""
    with open(path) as f:
        template = json.load(f)
    bones = [(b["parent"], b["child"]) for b in template["bones"]]
    lengths = {b["child"]: b["length"] for b in template["bones"]}
    return template["joints"], bones, lengths


JOINTS, BONES, LENGTHS = load_template()
# The stick figure people draw without dots: arms from the neck, legs from the pelvis (templates/stick.json); its
# joints are the human's but the shoulders and hips.
STICK_JOINTS, STICK_BONES, _ = load_template(os.path.join(os.path.dirname(TEMPLATE_PATH), "stick.json"))


def rot_x(deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rot_z(deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


DOWN = np.array([0.0, -1.0, 0.0])


def limb(side, flexion, abduction, twist, bend, bend_forward):
    """Directions of a limb's upper and lower bone. Flexion swings it forward, abduction out to its side, twist
    turns the plane in which the middle joint bends (forward for an elbow, backward for a knee)."""
    sign = 1 if side == "l" else -1
    upper = rot_x(-flexion) @ rot_z(sign * abduction) @ rot_y(sign * twist)
    lower = upper @ rot_x(-bend if bend_forward else bend)
    return upper @ DOWN, lower @ DOWN


def joints_3d(p):
    """Joint positions in metres (body frame, pelvis at the origin) for the angle set p (see FAMILIES)."""
    hips = rot_y(p["hip_yaw"])
    chest = hips @ rot_x(p["lean_forward"]) @ rot_z(p["lean_side"]) @ rot_y(p["twist"])
    j = {"pelvis": np.zeros(3)}
    j["neck"] = chest @ np.array([0, LENGTHS["neck"], 0])
    j["head"] = j["neck"] + LENGTHS["head"] * (chest @ rot_x(p["nod"]) @ np.array([0, 1.0, 0]))
    for side, sign in (("l", 1), ("r", -1)):
        clavicle = np.array([sign, -p["shoulder_drop"], 0.0])
        shoulder = j["neck"] + LENGTHS[side + "_shoulder"] * (chest @ (clavicle / np.linalg.norm(clavicle)))
        arm = p[side + "_arm"]
        upper, lower = limb(side, arm[0], arm[1], arm[2], arm[3], bend_forward=True)
        j[side + "_shoulder"] = shoulder
        j[side + "_elbow"] = shoulder + LENGTHS[side + "_elbow"] * (chest @ upper)
        j[side + "_wrist"] = j[side + "_elbow"] + LENGTHS[side + "_wrist"] * (chest @ lower)
        pelvis_side = np.array([sign, -0.5, 0.0])
        hip = LENGTHS[side + "_hip"] * (hips @ (pelvis_side / np.linalg.norm(pelvis_side)))
        leg = p[side + "_leg"]
        upper, lower = limb(side, leg[0], leg[1], leg[2], leg[3], bend_forward=False)
        j[side + "_hip"] = hip
        j[side + "_knee"] = hip + LENGTHS[side + "_knee"] * (hips @ upper)
        j[side + "_ankle"] = j[side + "_knee"] + LENGTHS[side + "_ankle"] * (hips @ lower)
    return j


def u(rng, lo, hi):
    return float(rng.uniform(lo, hi))


def relaxed_arm(rng):
    # flexion, abduction, twist, elbow bend
    return [u(rng, -15, 25), u(rng, 8, 35), u(rng, -10, 40), u(rng, 0, 40)]


def straight_leg(rng):
    return [u(rng, -5, 10), u(rng, 3, 15), u(rng, -10, 15), u(rng, 0, 15)]


def torso(rng, lean=(-5, 8)):
    return {"hip_yaw": u(rng, -10, 10), "lean_forward": u(rng, *lean), "lean_side": u(rng, -6, 6),
            "twist": u(rng, -12, 12), "nod": u(rng, -10, 15), "shoulder_drop": u(rng, 0.15, 0.45)}


def standing(rng):
    return {**torso(rng), "l_arm": relaxed_arm(rng), "r_arm": relaxed_arm(rng),
            "l_leg": straight_leg(rng), "r_leg": straight_leg(rng)}


def walking(rng):
    swing = u(rng, 15, 35)
    front, back = ("l", "r") if rng.random() < 0.5 else ("r", "l")
    p = {**torso(rng, (0, 10))}
    p[front + "_leg"] = [swing, u(rng, 3, 10), u(rng, -10, 10), u(rng, 0, 20)]
    p[back + "_leg"] = [-u(rng, 5, 25), u(rng, 3, 10), u(rng, -10, 10), u(rng, 10, 50)]
    p[front + "_arm"] = [-u(rng, 10, 35), u(rng, 8, 20), u(rng, 0, 30), u(rng, 10, 50)]
    p[back + "_arm"] = [u(rng, 10, 40), u(rng, 8, 20), u(rng, 0, 30), u(rng, 10, 60)]
    return p


def reaching(rng):
    reach = "l" if rng.random() < 0.5 else "r"
    other = "r" if reach == "l" else "l"
    p = {**torso(rng, (0, 20))}
    p[reach + "_arm"] = [u(rng, 70, 170), u(rng, 0, 60), u(rng, -20, 20), u(rng, 0, 30)]
    p[other + "_arm"] = ([u(rng, 60, 160), u(rng, 0, 60), u(rng, -20, 20), u(rng, 0, 40)]
                         if rng.random() < 0.4 else relaxed_arm(rng))
    p["l_leg"], p["r_leg"] = straight_leg(rng), straight_leg(rng)
    return p


def kicking(rng):
    kick = "l" if rng.random() < 0.5 else "r"
    stand = "r" if kick == "l" else "l"
    p = {**torso(rng, (-15, 5))}
    p[kick + "_leg"] = [u(rng, 45, 100), u(rng, 0, 25), u(rng, -15, 15), u(rng, 0, 50)]
    p[stand + "_leg"] = [u(rng, -10, 5), u(rng, 3, 12), u(rng, -10, 10), u(rng, 0, 15)]
    for side in "lr":
        p[side + "_arm"] = [u(rng, -20, 40), u(rng, 30, 90), u(rng, -10, 30), u(rng, 10, 60)]
    return p


def sitting(rng):
    p = {**torso(rng, (0, 20))}
    for side in "lr":
        p[side + "_leg"] = [u(rng, 75, 100), u(rng, 5, 20), u(rng, -10, 10), u(rng, 70, 100)]
        p[side + "_arm"] = [u(rng, 10, 50), u(rng, 10, 30), u(rng, 0, 30), u(rng, 30, 90)]
    return p


def jumping(rng):
    p = {**torso(rng, (-5, 10))}
    if rng.random() < 0.5:  # a star jump
        for side in "lr":
            p[side + "_arm"] = [u(rng, -10, 20), u(rng, 110, 170), u(rng, -10, 10), u(rng, 0, 25)]
            p[side + "_leg"] = [u(rng, -5, 10), u(rng, 15, 35), u(rng, -10, 10), u(rng, 0, 20)]
    else:  # a tuck jump, arms thrown up
        for side in "lr":
            p[side + "_arm"] = [u(rng, 60, 160), u(rng, 10, 40), u(rng, -10, 20), u(rng, 0, 40)]
            p[side + "_leg"] = [u(rng, 30, 70), u(rng, 5, 20), u(rng, -10, 10), u(rng, 40, 90)]
    return p


FAMILIES = {"standing": standing, "walking": walking, "reaching": reaching, "kicking": kicking,
            "sitting": sitting, "jumping": jumping}


def project(joints, azimuth, elevation):
    """Orthographic view from the given azimuth (about the vertical) and elevation: 2D points, x right, y down."""
    view = rot_x(elevation) @ rot_y(azimuth)
    return {name: np.array([(view @ p)[0], -(view @ p)[1]]) for name, p in joints.items()}


def point_to_segment(p, a, b):
    ab = b - a
    t = np.clip(np.dot(p - a, ab) / max(np.dot(ab, ab), 1e-12), 0.0, 1.0)
    return float(np.linalg.norm(p - (a + t * ab)))


def readable(points, dot_radius, bones=BONES, min_angle_deg=15.0):
    """The paper's drawing rule, in the units of points: dots at least 3 radii apart, no dot within 2 radii of a
    bone not its own, and bones meeting at a joint at least min_angle_deg apart (else their strokes merge)."""
    names = list(points)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            if np.linalg.norm(points[a] - points[b]) < 3 * dot_radius:
                return False
    for j in names:
        for a, b in bones:
            if j not in (a, b) and a in points and b in points:
                if point_to_segment(points[j], points[a], points[b]) < 2 * dot_radius:
                    return False
    for j in names:
        rays = [points[b if a == j else a] - points[j] for a, b in bones if j in (a, b) and a in points and b in points]
        for i, r in enumerate(rays):
            for s in rays[i + 1:]:
                cos = np.dot(r, s) / (np.linalg.norm(r) * np.linalg.norm(s))
                if math.degrees(math.acos(np.clip(cos, -1, 1))) < min_angle_deg:
                    return False
    return True


def random_view(rng):
    return u(rng, 0, 360), u(rng, -8, 15)


def posed_figure(rng, family=None):
    """A random pose of a family (random when None) seen from a random view: (2D joints in metres, y down, pose
    description). Readability is checked later, at the size the figure is drawn."""
    family = family or str(rng.choice(list(FAMILIES)))
    azimuth, elevation = random_view(rng)
    points = project(joints_3d(FAMILIES[family](rng)), azimuth, elevation)
    return points, {"family": family, "azimuth": round(azimuth, 2), "elevation": round(elevation, 2)}
