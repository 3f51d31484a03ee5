"""Stick figures drawn by hand with a pen or pencil: hand-made dots at the joints, wobbly bones of varying
pressure that overshoot a little, pencil lift-offs and ballpoint skips. Sizes are in millimetres on the paper."""

import math

import numpy as np

import drawing

# rgb at full coverage, line width range (mm), darkness range, and how the pen breaks its strokes
PENS = {
    "pencil": {"rgb": (0.30, 0.30, 0.33), "width": (0.45, 0.75), "darkness": (0.75, 0.92), "grainy": True,
               "breaks": "lifts"},
    "ballpoint": {"rgb": (0.10, 0.20, 0.56), "width": (0.32, 0.48), "darkness": (0.85, 0.97), "grainy": False,
                  "breaks": "skips"},
    "felt": {"rgb": (0.06, 0.06, 0.07), "width": (0.70, 1.05), "darkness": (0.95, 1.0), "grainy": False,
             "breaks": None},
    "gel": {"rgb": None, "width": (0.50, 0.75), "darkness": (0.9, 1.0), "grainy": False,  # rgb: the ink chosen
            "breaks": None},
}
DOT_TO_LINE = (2.5, 4.0)  # dot diameter over line width
MAX_DOT_RADIUS_OF_HEIGHT = 0.015


class Hand:
    """One drawer's pen on one page: line width, dot size and darkness, drawn once per page."""

    def __init__(self, rng, pen, figure_height_mm):
        spec = PENS[pen]
        self.pen = pen
        self.breaks = spec["breaks"]
        self.line_width = float(rng.uniform(*spec["width"]))
        self.dot_radius = self.line_width * float(rng.uniform(*DOT_TO_LINE)) / 2
        # a small figure is drawn with a finer hand: its hips (5% of its height from the pelvis) stay 3 radii away
        finer = min(1.0, MAX_DOT_RADIUS_OF_HEIGHT * figure_height_mm / self.dot_radius)
        self.line_width *= finer
        self.dot_radius *= finer
        self.darkness = float(rng.uniform(*spec["darkness"]))
        self.figure_height = figure_height_mm


def hand_drawn_dot(rng, centre, radius):
    """A filled dot as a hand makes it: a little oval and lumpy, not quite where the lines meet."""
    theta = np.linspace(0, 2 * math.pi, 48, endpoint=False)
    r = 1 + rng.uniform(0, 0.12) * np.cos(2 * (theta - rng.uniform(0, math.pi)))
    for harmonic in (3, 4, 5):
        r += rng.uniform(0, 0.04) * np.cos(harmonic * theta - rng.uniform(0, 2 * math.pi))
    r *= radius * rng.uniform(0.88, 1.12)
    offset = rng.uniform(0, 0.15 * radius) * np.array([math.cos(a := rng.uniform(0, 2 * math.pi)), math.sin(a)])
    return np.c_[centre[0] + offset[0] + r * np.cos(theta), centre[1] + offset[1] + r * np.sin(theta)]


def line_end_extension(rng, dot_radius):
    """How far past the joint's centre a bone's stroke runs: usually it stops under the dot, sometimes it pokes
    a little out of the far side."""
    if rng.random() < 0.25:
        return dot_radius * rng.uniform(1.05, 1.6)
    return dot_radius * rng.uniform(-0.3, 0.8)


def bone_path(rng, a, b, extend_a, extend_b, step_mm=0.35):
    """Points along a hand-drawn line from a to b, extended past each end, bowing and wobbling (zero at the
    joints so the line still meets them)."""
    length = float(np.linalg.norm(b - a))
    d = (b - a) / length
    n = np.array([-d[1], d[0]])
    t = np.linspace(-extend_a / length, 1 + extend_b / length, max(8, int(length / step_mm)))
    envelope = np.sin(math.pi * np.clip(t, 0, 1))
    lateral = rng.uniform(-0.012, 0.012) * length * envelope
    for _ in range(2):
        lateral += rng.uniform(0, 0.003) * length * envelope * np.sin(
            2 * math.pi * rng.uniform(1, 4) * t + rng.uniform(0, 2 * math.pi))
    return a + np.outer(t * length, d) + np.outer(lateral, n), t * length


def dip(s, centre, span, depth, ramp):
    """A smooth dip of the pressure to (1 - depth) over span, reached over ramp at each side (arc length s)."""
    x = np.abs(s - centre) - span / 2
    inside = np.clip(1 - x / max(ramp, 1e-6), 0, 1)
    return 1 - depth * (0.5 - 0.5 * np.cos(math.pi * inside))


def pressure_along(rng, hand, s, bone_length, keep_clear):
    """Pressure from 0 to 1 along a stroke (s: arc length from the first joint): slow variation, tapered ends,
    and the pen's breaks, kept keep_clear away from the dots."""
    total = s[-1] - s[0]
    p = 0.9 + 0.1 * np.sin(2 * math.pi * rng.uniform(0.3, 1.2) * (s - s[0]) / total + rng.uniform(0, 6.3))
    taper = np.minimum(s - s[0], s[-1] - s) / (2 * hand.line_width)
    p *= np.clip(0.4 + 0.6 * taper, 0, 1)
    room = (keep_clear, bone_length - keep_clear)
    if hand.breaks == "lifts" and rng.random() < 0.5:
        span = hand.figure_height * rng.uniform(0.01, 0.03)
        if room[1] - room[0] > 2.5 * span:
            p *= dip(s, rng.uniform(room[0] + span, room[1] - span), span * 0.5, rng.uniform(0.65, 1.0), span * 0.25)
    elif hand.breaks == "skips":
        for _ in range(rng.poisson(0.7)):
            span = hand.figure_height * rng.uniform(0.003, 0.012)
            if room[1] - room[0] > 3 * span:
                p *= dip(s, rng.uniform(room[0] + span, room[1] - span), span, rng.uniform(0.8, 1.0), span * 0.1)
    return p


def draw_bone(rng, page, coverage, hand, a, b, ends=None):
    """One bone's stroke from joint a to joint b (mm). ends overrides how far it runs past each joint."""
    ext_a, ext_b = ends or (line_end_extension(rng, hand.dot_radius), line_end_extension(rng, hand.dot_radius))
    path, s = bone_path(rng, a, b, ext_a, ext_b)
    p = pressure_along(rng, hand, s, float(np.linalg.norm(b - a)), 2 * hand.dot_radius)
    half_width = hand.line_width / 2 * (0.7 + 0.3 * p)
    drawing.draw_stroke(page, coverage, path, half_width, hand.darkness * p)


def draw_dots(rng, page, coverage, hand, joints_mm):
    """Each joint's dot; returns the dots' ink centres in pixels."""
    centres = {}
    for name, centre in joints_mm.items():
        polygon = hand_drawn_dot(rng, centre, hand.dot_radius)
        drawing.fill_polygon(page, coverage, polygon, min(1.0, hand.darkness * 1.08))
        centres[name] = drawing.polygon_centroid(page.px(polygon))
    return centres


def draw_figure(rng, page, coverage, hand, joints_mm, bones):
    """A dotted stick figure, bones first then the dots over them (as people draw). Returns the dot centres."""
    for a, b in bones:
        draw_bone(rng, page, coverage, hand, joints_mm[a], joints_mm[b])
    return draw_dots(rng, page, coverage, hand, joints_mm)


def draw_dotless_figure(rng, page, coverage, hand, joints_mm, bones):
    """A plain stick figure: lines meeting at the joints and a loop for the head, no dots. Returns the joints in
    pixels (the head's is the loop's centre)."""
    head, neck = joints_mm["head"], joints_mm["neck"]
    radius = max(0.45 * float(np.linalg.norm(head - neck)), 4 * hand.line_width)
    for a, b in bones:
        small = hand.line_width * rng.uniform(0.2, 1.5), hand.line_width * rng.uniform(0.2, 1.5)
        if "head" in (a, b):  # the neck line stops at the loop
            toward = (head - neck) / np.linalg.norm(head - neck)
            draw_bone(rng, page, coverage, hand, neck, head - toward * radius, (small[0], 0.0))
        else:
            draw_bone(rng, page, coverage, hand, joints_mm[a], joints_mm[b], small)
    theta = np.linspace(0, 2 * math.pi * rng.uniform(1.02, 1.12), 90) + rng.uniform(0, 2 * math.pi)
    r = radius * (1 + rng.uniform(-0.04, 0.04) * np.sin(2 * theta))
    loop = np.c_[head[0] + r * np.cos(theta), head[1] + r * np.sin(theta)]
    drawing.draw_stroke(page, coverage, loop, np.full(len(loop), hand.line_width / 2), np.full(len(loop), hand.darkness))
    return {name: page.px([p])[0] for name, p in joints_mm.items()}
