#!/usr/bin/python3
"""sketchbook: pages of stick figures drawn the paper's way (a thick dot at every joint, thin lines between), in
the styles people bring to `keysketch scan`, each with a truth JSON beside it. Written apart from tools/draw_pages
so the reader is tried on pages it was not tuned on (issue #15, item 6). See README.md beside this file."""

import argparse
import json
import math
import os
import sys
import time

import cv2
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import drawing  # noqa: E402
import papers  # noqa: E402
import pens  # noqa: E402
import poses  # noqa: E402

COORDINATES = "pixel centres at integer coordinates; x right, y down; joint = area centroid of the drawn dot"
INKS = {"red": (0.80, 0.13, 0.14), "blue": (0.12, 0.28, 0.78), "green": (0.10, 0.52, 0.24)}


class Sheet:
    """What one page is being made of: its geometry, paper, pen and the truth gathered while drawing."""

    def __init__(self, rng, style, capture="scan", paper="copy", landscape=None, sizes=("A4", "A5", "letter"),
                 max_rotation_deg=1.0):
        self.rng, self.style = rng, style
        if capture == "photo":  # an A5 page filling a phone's frame would be over 300 dpi
            sizes = tuple(s for s in sizes if s != "A5")
        paper_mm = papers.paper_size(rng, sizes, landscape)
        if capture == "scan":
            dpi = int(rng.choice([150, 200, 250, 300]))
            size, h, camera = papers.scan_geometry(rng, paper_mm, dpi, max_rotation_deg)
            approximate = False
        else:
            frame = [(1536, 2048), (1728, 2304), (2016, 2688)][int(rng.integers(3))]
            size = frame if paper_mm[1] > paper_mm[0] else frame[::-1]
            h, camera, dpi = papers.photo_geometry(rng, paper_mm, size, rng.uniform(0.78, 0.88))
            approximate = True
        self.page = drawing.Page(size, h, paper_mm)
        self.capture, self.paper_kind = capture, paper
        self.texture = papers.texture(rng, self.page, paper)
        self.truth = {"image": None, "style": style, "generator": "tools/sketchbook", "template": "human",
                      "dpi": round(float(dpi), 1), "dpi_is_approximate": approximate, "capture": capture,
                      "size": list(size), "paper_mm": list(paper_mm), "paper": paper, "camera": camera,
                      "image_from_paper": [[round(float(v), 8) for v in row] for row in h], "scan_args": "",
                      "expect_failure": False, "coordinates": COORDINATES, "extras": {}, "figures": []}

    def visible_box_mm(self, margin_mm=14.0):
        """The part of the paper to draw in: inside the margins, and for a photo inside what the frame shows."""
        w, h = self.page.paper_mm
        box = np.array([margin_mm, margin_mm, w - margin_mm, h - margin_mm])
        if self.capture == "photo":
            corners = np.array([[0, 0], [self.page.width, 0], [self.page.width, self.page.height],
                                [0, self.page.height]], float)
            seen = drawing.apply_homography(np.linalg.inv(self.page.h), corners)
            inset = 0.06 * (seen.max(0) - seen.min(0))
            box = np.r_[np.maximum(box[:2], seen.min(0) + inset), np.minimum(box[2:], seen.max(0) - inset)]
        return box

    def refuse(self, reason):
        self.truth["expect_failure"] = True
        self.truth["refuse_reason"] = reason


def fit_figure(points_m, box_mm, height_fraction):
    """Figure points from metres to paper mm, from the figure's top left: height_fraction of the box's height
    (less when its width does not fit). Returns the points, their extent and the figure's height in mm."""
    p = np.array(list(points_m.values()))
    lo, hi = p.min(0), p.max(0)
    extent = np.maximum(hi - lo, 1e-6)
    room = box_mm[2:] - box_mm[:2]
    scale = min(height_fraction * room[1] / extent[1], 0.95 * room[0] / extent[0])
    return {k: (v - lo) * scale for k, v in points_m.items()}, extent * scale, scale * extent[1]


def place(rng, figure_mm, size_mm, box_mm):
    slack = np.maximum(box_mm[2:] - box_mm[:2] - size_mm, 0)
    origin = box_mm[:2] + rng.uniform(0, 1, 2) * slack
    return {k: v + origin for k, v in figure_mm.items()}


def readable_figure(rng, hand_for, box_mm, height_fraction, family=None, tries=300, bones=poses.BONES):
    """A random pose that can be drawn readably at its size in box_mm: (joints in mm, hand, pose, height). With
    `bones` of another template (the stick figure's), only the joints on them."""
    kept = {j for bone in bones for j in bone}
    for _ in range(tries):
        points, pose = poses.posed_figure(rng, family)
        points = {k: v for k, v in points.items() if k in kept}
        fitted, size, height = fit_figure(points, box_mm, height_fraction)
        hand = hand_for(height)
        if poses.readable(fitted, hand.dot_radius, bones):
            return place(rng, fitted, size, box_mm), hand, pose, height
    raise RuntimeError("no readable pose found")


def figure_truth(joints_px, bones, hand, page, pose, **extra):
    scale = page.px_per_mm()
    return {"joints": {k: [round(float(v[0]), 3), round(float(v[1]), 3)] for k, v in joints_px.items()},
            "bones": [list(b) for b in bones], "dot_radius_px": round(hand.dot_radius * scale, 2),
            "line_half_width_px": round(hand.line_width / 2 * scale, 2),
            "dot_to_line": round(2 * hand.dot_radius / hand.line_width, 2), "pose": pose, **extra}


def pen_layer(sheet, pen, rgb=None):
    spec = pens.PENS[pen]
    grain = papers.pencil_tooth(sheet.rng, sheet.page) if spec["grainy"] else None
    return sheet.page.layer(rgb or spec["rgb"], grain)


def draw_figures(sheet, pen, boxes, height_fraction, rgb=None, dotless=False, family=None):
    """One readable figure in each box (in reading order), all drawn by one hand. Returns their joints (mm) and
    the ink layer."""
    rng, page = sheet.rng, sheet.page
    layer = pen_layer(sheet, pen, rgb)
    hand_seed = rng.integers(1 << 30)
    all_joints = []
    for box in boxes:
        bones = poses.STICK_BONES if dotless else poses.BONES
        joints, hand, pose, _ = readable_figure(
            rng, lambda height: pens.Hand(np.random.default_rng(hand_seed), pen, height), box, height_fraction, family,
            bones=bones)
        draw = pens.draw_dotless_figure if dotless else pens.draw_figure
        centres = draw(rng, page, layer, hand, joints, bones)
        extra = {"dotless": True, "template": "stick"} if dotless else {}
        sheet.truth["figures"].append(figure_truth(centres, bones, hand, page, pose, **extra))
        all_joints.append(joints)
    sheet.truth["pen"] = pen
    return all_joints, layer


def single_box(sheet):
    return [sheet.visible_box_mm()]


def grid_boxes(sheet, count):
    """Cells of a sheet of count figures in reading order (rows top to bottom, left to right)."""
    box = sheet.visible_box_mm(10.0)
    w, h = box[2:] - box[:2]
    cols = {4: 4 if w > 1.6 * h else 2, 5: 3, 6: 3 if w > h else 2}[count]
    rows = math.ceil(count / cols)
    cell = np.array([w / cols, h / rows])
    boxes = []
    for k in range(count):
        r, c = divmod(k, cols)
        lo = box[:2] + cell * [c, r]
        boxes.append(np.r_[lo + 0.08 * cell, lo + 0.92 * cell])
    return boxes


# ---- finishing touches shared by several styles

def pencil_marks(sheet, figure_joints, layer):
    """Smudges from the drawing hand and an eraser patch with the faint ghost of a first try of a limb."""
    rng, page = sheet.rng, sheet.page
    joints = figure_joints[int(rng.integers(len(figure_joints)))]
    middle = np.mean(list(joints.values()), axis=0)
    papers.smudge(rng, page, sheet.page.layer(pens.PENS["pencil"]["rgb"]), middle, int(rng.integers(1, 4)))
    ghosts = []
    for _ in range(int(rng.integers(0, 3))):
        a, b = poses.BONES[int(rng.integers(len(poses.BONES)))]
        shift = rng.normal(0, 1, 2)
        shift = shift / np.linalg.norm(shift) * rng.uniform(4, 9)
        start, end = joints[a] + shift, joints[b] + shift * rng.uniform(0.6, 1.4)
        papers.erase(rng, page, sheet.texture, (start + end) / 2, np.linalg.norm(end - start) / 2 + 4)
        ghost = pens.Hand(rng, "pencil", 100)
        ghost.darkness = rng.uniform(0.08, 0.16)
        pens.draw_bone(rng, page, layer, ghost, start, end)
        drawing.fill_polygon(page, layer, pens.hand_drawn_dot(rng, end, ghost.dot_radius), ghost.darkness)
        ghosts.append([round(float(v), 1) for v in page.px([(start + end) / 2])[0]])
    sheet.truth["extras"]["eraser_ghosts_px"] = ghosts


def add_specks(sheet):
    count = int(sheet.rng.integers(3, 20))
    papers.specks(sheet.rng, sheet.page, sheet.page.layer((0.2, 0.2, 0.22)), count)
    sheet.truth["extras"]["specks"] = count


def construction_sketch(sheet, joints):
    """A grey pencil under-drawing: the stick figure roughed in beside the final one, ovals for the head and
    the body's masses, a centre line and shoulder and hip guides."""
    rng, page = sheet.rng, sheet.page
    layer = pen_layer(sheet, "pencil")
    hand = pens.Hand(rng, "pencil", 100)
    hand.line_width *= 0.6
    hand.darkness = rng.uniform(0.3, 0.55)
    hand.breaks = None
    drift = rng.normal(0, 0.5, 2)
    for a, b in poses.BONES:
        pens.draw_bone(rng, page, layer, hand, joints[a] + drift, joints[b] + drift + rng.normal(0, 0.4, 2))
    for a, b in poses.BONES:
        sketch_oval(rng, page, layer, hand, joints[a], joints[b])
    top, bottom = min(p[1] for p in joints.values()), max(p[1] for p in joints.values())
    x = joints["pelvis"][0] + rng.normal(0, 1)
    sketch_line(rng, page, layer, hand, np.array([x, top - 10]), np.array([x + rng.normal(0, 2), bottom + 10]))
    for a, b in (("l_shoulder", "r_shoulder"), ("l_hip", "r_hip")):
        d = joints[b] - joints[a]
        sketch_line(rng, page, layer, hand, joints[a] - 0.4 * d, joints[b] + 0.4 * d)


def sketch_line(rng, page, layer, hand, a, b):
    path, _ = pens.bone_path(rng, a, b, 0, 0)
    drawing.draw_stroke(page, layer, path, np.full(len(path), hand.line_width / 2), np.full(len(path), hand.darkness))


def sketch_oval(rng, page, layer, hand, a, b):
    """A loose oval around a bone, gone over once or twice as a sketcher does."""
    centre, d = (a + b) / 2, b - a
    length = float(np.linalg.norm(d))
    if length < 3:
        return
    angle = math.atan2(d[1], d[0])
    half_long, half_short = length / 2 * rng.uniform(1.0, 1.2), length * rng.uniform(0.12, 0.3) + 2
    for _ in range(int(rng.integers(1, 3))):
        t = np.linspace(0, 2 * math.pi * rng.uniform(0.9, 1.1), 120) + rng.uniform(0, 2 * math.pi)
        jitter = 1 + rng.uniform(-0.05, 0.05)
        x, y = half_long * jitter * np.cos(t), half_short * jitter * np.sin(t)
        path = centre + np.c_[x * math.cos(angle) - y * math.sin(angle), x * math.sin(angle) + y * math.cos(angle)]
        drawing.draw_stroke(page, layer, path, np.full(len(path), hand.line_width / 2),
                            np.full(len(path), hand.darkness * 0.8))


def handwriting(sheet, pen):
    """Lines of cursive-like scribble with i-dots and full stops, as on a page of notes."""
    rng, page = sheet.rng, sheet.page
    layer = pen_layer(sheet, pen)
    box = sheet.visible_box_mm(18.0)
    x_height = rng.uniform(2.2, 3.5)
    spacing = sheet.truth["extras"].get("ruling", {}).get("spacing_mm", x_height * 3)
    width_px = max(1.0, pens.PENS[pen]["width"][0] * page.px_per_mm())
    y = box[1] + spacing
    while y < box[3]:
        x = box[0] + rng.uniform(0, 10)
        while x < box[2] - 15:
            letters = int(rng.integers(2, 9))
            t = np.linspace(0, letters, letters * 24)
            loops = x_height * (0.5 + 0.5 * np.sin(2 * math.pi * t + rng.uniform(0, 6)))
            tall = np.where(rng.random(letters) < 0.25, 1.8, 1.0).repeat(24)
            xs = x + t * x_height * 0.9 + 0.35 * x_height * np.cos(2 * math.pi * t)
            path = np.c_[xs, y - loops * tall]
            drawing.draw_thin_polyline(page, layer, path, width_px, rng.uniform(0.7, 0.95))
            if rng.random() < 0.4:
                dot = np.array([xs[int(rng.integers(len(xs)))], y - 2.2 * x_height])
                drawing.fill_polygon(page, layer, pens.hand_drawn_dot(rng, dot, rng.uniform(0.25, 0.6)), 0.9)
            x = xs[-1] + rng.uniform(2, 5) * x_height * 0.5
        y += spacing


# ---- the styles

def style_pencil(rng):
    sheet = Sheet(rng, "pencil", paper="sketch")
    joints, layer = draw_figures(sheet, "pencil", single_box(sheet), rng.uniform(0.45, 0.75))
    pencil_marks(sheet, joints, layer)
    return sheet


def style_ballpoint(rng, squared):
    sheet = Sheet(rng, "ballpoint_squared" if squared else "ballpoint_ruled", paper="notebook",
                  sizes=("A4", "A5"), landscape=False, max_rotation_deg=1.5)
    sheet.truth["extras"]["ruling"] = papers.rule(rng, sheet.page, squared)
    draw_figures(sheet, "ballpoint", single_box(sheet), rng.uniform(0.4, 0.7))
    return sheet


def style_felt_photo(rng):
    sheet = Sheet(rng, "felt_photo", capture="photo")
    draw_figures(sheet, "felt", single_box(sheet), rng.uniform(0.45, 0.75))
    return sheet


def style_ink_over_pencil(rng):
    sheet = Sheet(rng, "ink_over_pencil", paper=str(rng.choice(["sketch", "copy"])))
    ink = str(rng.choice(list(INKS), p=[0.6, 0.25, 0.15]))
    # the under-drawing goes first, so sketch a pose, then ink it (same joints)
    joints, hand, pose, _ = readable_figure(rng, lambda h: pens.Hand(rng, "gel", h), single_box(sheet)[0],
                                            rng.uniform(0.45, 0.75))
    construction_sketch(sheet, joints)
    centres = pens.draw_figure(rng, sheet.page, sheet.page.layer(INKS[ink]), hand, joints, poses.BONES)
    sheet.truth["figures"].append(figure_truth(centres, poses.BONES, hand, sheet.page, pose))
    sheet.truth.update({"pen": "gel", "ink": ink, "scan_args": "--ink " + ink})
    return sheet


def style_sheet(rng):
    medium = str(rng.choice(["pencil", "ballpoint", "felt_photo"]))
    count = int(rng.integers(4, 7))
    sheet = Sheet(rng, "sheet", capture="photo" if medium == "felt_photo" else "scan",
                  paper="sketch" if medium == "pencil" else "copy", landscape=count == 4 or rng.random() < 0.6,
                  sizes=("A4", "letter"))
    pen = "felt" if medium == "felt_photo" else medium
    family = str(rng.choice(list(poses.FAMILIES)))
    joints, layer = draw_figures(sheet, pen, grid_boxes(sheet, count), 0.95, family=family)
    if pen == "pencil":
        pencil_marks(sheet, joints, layer)
    sheet.truth["sheet"] = {"count": count, "order": "reading order: rows top to bottom, left to right"}
    return sheet


def style_dotless(rng):
    sheet = Sheet(rng, "dotless", paper="sketch")
    draw_figures(sheet, "pencil", single_box(sheet), rng.uniform(0.45, 0.75), dotless=True)
    sheet.truth["dotless"] = True
    return sheet


def any_medium_sheet(rng, style):
    """A page for a refusal, in one of the ordinary media."""
    medium = str(rng.choice(["pencil", "ballpoint", "felt"]))
    capture = "photo" if medium == "felt" else "scan"
    sheet = Sheet(rng, style, capture=capture, paper={"pencil": "sketch", "ballpoint": "notebook"}.get(medium, "copy"))
    if medium == "ballpoint":
        sheet.truth["extras"]["ruling"] = papers.rule(rng, sheet.page, rng.random() < 0.4)
    return sheet, medium


def style_refuse_stacked_dots(rng):
    sheet, pen = any_medium_sheet(rng, "refuse_stacked_dots")
    joints, hand, pose, _ = readable_figure(rng, lambda h: pens.Hand(rng, pen, h), single_box(sheet)[0],
                                            rng.uniform(0.45, 0.7))
    moved = str(rng.choice(["l_wrist", "r_wrist", "l_ankle", "r_ankle"]))
    parent = {a: b for b, a in poses.BONES}[moved]
    target = str(rng.choice([j for j in poses.JOINTS if j not in (moved, parent)]))
    angle = rng.uniform(0, 2 * math.pi)
    joints[moved] = joints[target] + rng.uniform(0, 0.1) * hand.dot_radius * np.array([math.cos(angle), math.sin(angle)])
    centres = pens.draw_figure(rng, sheet.page, pen_layer(sheet, pen), hand, joints, poses.BONES)
    sheet.truth["figures"].append(figure_truth(centres, poses.BONES, hand, sheet.page, pose))
    sheet.truth["pen"] = pen
    sheet.refuse(f"the dots of {moved} and {target} are drawn on top of each other")
    return sheet


def style_refuse_missing_limb(rng):
    sheet, pen = any_medium_sheet(rng, "refuse_missing_limb")
    joints, hand, pose, _ = readable_figure(rng, lambda h: pens.Hand(rng, pen, h), single_box(sheet)[0],
                                            rng.uniform(0.45, 0.7))
    side, limb = str(rng.choice(["l", "r"])), str(rng.choice(["arm", "leg"]))
    lost = [side + ("_wrist" if limb == "arm" else "_ankle")]
    if rng.random() < 0.5:
        lost.append(side + ("_elbow" if limb == "arm" else "_knee"))
    kept = {k: v for k, v in joints.items() if k not in lost}
    bones = [b for b in poses.BONES if b[0] in kept and b[1] in kept]
    centres = pens.draw_figure(rng, sheet.page, pen_layer(sheet, pen), hand, kept, bones)
    sheet.truth["figures"].append(figure_truth(centres, bones, hand, sheet.page, pose))
    sheet.truth["pen"] = pen
    sheet.refuse(f"a limb is missing: {', '.join(lost)} not drawn ({len(kept)} joints, the template has 15)")
    return sheet


def style_refuse_overlapping_figures(rng):
    sheet, pen = any_medium_sheet(rng, "refuse_overlapping_figures")
    box = single_box(sheet)[0]
    half = np.r_[box[:2], box[0] + 0.62 * (box[2] - box[0]), box[3]]
    layer = pen_layer(sheet, pen)
    hand_seed = rng.integers(1 << 30)
    first, hand, pose, _ = readable_figure(rng, lambda h: pens.Hand(np.random.default_rng(hand_seed), pen, h), half, 0.6)
    xs = [p[0] for p in first.values()]
    shift = np.array([(max(xs) - min(xs)) * rng.uniform(0.3, 0.55), rng.uniform(-10, 10)])
    second, _, pose2, _ = readable_figure(rng, lambda h: pens.Hand(np.random.default_rng(hand_seed), pen, h), half, 0.6)
    second = {k: v - min(p[0] for p in second.values()) + min(xs) + shift for k, v in second.items()}
    for joints, p in ((first, pose), (second, pose2)):
        centres = pens.draw_figure(rng, sheet.page, layer, hand, joints, poses.BONES)
        sheet.truth["figures"].append(figure_truth(centres, poses.BONES, hand, sheet.page, p))
    sheet.truth["pen"] = pen
    sheet.refuse("two figures are drawn over each other: their lines cross")
    return sheet


def style_refuse_blank(rng):
    sheet, _ = any_medium_sheet(rng, "refuse_blank")
    if sheet.paper_kind == "sketch":
        papers.smudge(rng, sheet.page, sheet.page.layer(pens.PENS["pencil"]["rgb"]),
                      np.array(sheet.page.paper_mm) / 2, int(rng.integers(0, 3)))
    sheet.refuse("a blank page: no figure")
    return sheet


def style_refuse_text(rng):
    sheet, pen = any_medium_sheet(rng, "refuse_text")
    handwriting(sheet, pen)
    sheet.truth["pen"] = pen
    sheet.refuse("a page of handwriting, no figure")
    return sheet


STYLES = {  # name: (maker, share of the default mix, what it draws)
    "pencil": (style_pencil, 26, "soft pencil on cream sketch paper: grain, lift-offs, smudges, eraser ghosts"),
    "ballpoint_ruled": (lambda rng: style_ballpoint(rng, squared=False), 24,
                        "ballpoint on ruled notebook paper (7-8 mm, red margin), turned, skipping"),
    "ballpoint_squared": (lambda rng: style_ballpoint(rng, squared=True), 18, "the same on 5 mm squared paper"),
    "felt_photo": (style_felt_photo, 24, "felt-tip, phone photo: tilt, roll, light, shadow, defocus, JPEG"),
    "ink_over_pencil": (style_ink_over_pencil, 18, "coloured ink over a grey pencil construction sketch (--ink)"),
    "sheet": (style_sheet, 30, "4-6 figures of one kind of pose: pencil, ballpoint or photographed felt-tip"),
    "dotless": (style_dotless, 10, "a pencil stick figure without dots (the stick template: arms from the neck, legs from the pelvis)"),
}
REFUSALS = {  # name: (maker, what it draws); every one must be refused
    "refuse_stacked_dots": (style_refuse_stacked_dots, "two dots drawn on top of each other"),
    "refuse_missing_limb": (style_refuse_missing_limb, "a forearm or shin, or a whole arm or leg, not drawn"),
    "refuse_overlapping_figures": (style_refuse_overlapping_figures, "two figures drawn over each other"),
    "refuse_blank": (style_refuse_blank, "a blank page (paper, ruling, specks, smudges)"),
    "refuse_text": (style_refuse_text, "a page of handwriting-like scribble with i-dots"),
}


def allocate(count, names):
    """count pages shared among the named styles by their shares (largest remainder), so the mix is exact."""
    shares = {n: STYLES[n][1] for n in names}
    total = sum(shares.values())
    exact = {n: count * s / total for n, s in shares.items()}
    pages = {n: int(v) for n, v in exact.items()}
    for n in sorted(exact, key=lambda n: pages[n] - exact[n])[:count - sum(pages.values())]:
        pages[n] += 1
    return pages


def page_plan(count, styles):
    """The list of styles, page by page: count drawing pages in the mix, then one refusal page of each chosen
    kind per 20 (at least one)."""
    drawing_styles = [s for s in styles if s in STYLES]
    refusal_styles = [s for s in styles if s in REFUSALS]
    plan = []
    if drawing_styles:
        for name, n in allocate(count, drawing_styles).items():
            plan += [name] * n
    for name in refusal_styles:
        plan += [name] * max(1, count // 20)
    return plan


def finish(sheet):
    """The page's pixels and encoding: a phone photo's light, focus and JPEG; a scan as PNG (a few as JPEG)."""
    rng = sheet.rng
    image = drawing.compose(sheet.page, papers.PAPERS[sheet.paper_kind]["rgb"], sheet.texture)
    if sheet.capture == "photo":
        image, light = papers.photograph(rng, image)
        sheet.truth["extras"]["lighting"] = light
        quality = int(rng.integers(65, 76))
        sheet.truth["extras"]["jpeg_quality"] = quality
        return drawing.to_bgr8(image), ".jpg", [cv2.IMWRITE_JPEG_QUALITY, quality]
    image = cv2.GaussianBlur(image, (0, 0), 0.5)  # a scanner's optics
    if sheet.truth["style"].startswith("ballpoint") and rng.random() < 0.3:
        quality = int(rng.integers(85, 95))
        sheet.truth["extras"]["jpeg_quality"] = quality
        return drawing.to_bgr8(image), ".jpg", [cv2.IMWRITE_JPEG_QUALITY, quality]
    return drawing.to_bgr8(image), ".png", [cv2.IMWRITE_PNG_COMPRESSION, 1]  # lossless: the fastest level


def make_page(style, seed, index, out_dir):
    rng = np.random.default_rng([seed, index])
    maker = STYLES[style][0] if style in STYLES else REFUSALS[style][0]
    sheet = maker(rng)
    add_specks(sheet)
    pixels, ext, params = finish(sheet)
    stem = f"{index:04d}-{style}"
    sheet.truth["image"] = stem + ext
    sheet.truth["seed"] = [seed, index]
    cv2.imwrite(os.path.join(out_dir, stem + ext), pixels, params)
    with open(os.path.join(out_dir, stem + ".json"), "w") as f:
        json.dump(sheet.truth, f, indent=1)
    return sheet.truth


def parse_args(argv):
    all_styles = list(STYLES) + list(REFUSALS)
    styles = "\n".join(f"  {name:<28}{entry[-1]}" for name, entry in {**STYLES, **REFUSALS}.items())
    parser = argparse.ArgumentParser(
        description=__doc__,
        epilog="styles:\n" + styles + "\n\nBy default all of them: --count drawing pages shared among the drawing "
               "styles in a fixed mix,\nthen per 20 drawing pages one page of each refusal kind. The same seed "
               "gives the same pages.\nExample: sketchbook.py --out /tmp/pages --count 200 --seed 1",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", required=True, help="folder to write NNNN-STYLE.png|jpg and NNNN-STYLE.json into")
    parser.add_argument("--count", type=int, default=200, help="drawing pages (default 200); refusal pages come on top")
    parser.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    parser.add_argument("--styles", default=",".join(all_styles), help="comma-separated styles to draw")
    parser.add_argument("--quiet", action="store_true", help="print only the summary")
    args = parser.parse_args(argv)
    args.styles = [s.strip() for s in args.styles.split(",") if s.strip()]
    unknown = [s for s in args.styles if s not in all_styles]
    if unknown:
        parser.error("unknown style " + ", ".join(unknown) + "; styles are " + ", ".join(all_styles))
    return args


def main(argv=None):
    args = parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    start, figures = time.time(), 0
    plan = page_plan(args.count, args.styles)
    for index, style in enumerate(plan):
        truth = make_page(style, args.seed, index, args.out)
        figures += len(truth["figures"])
        if not args.quiet:
            print(f"{truth['image']}: {len(truth['figures'])} figure(s)", flush=True)
    print(f"sketchbook: {len(plan)} pages, {figures} figures in {args.out} ({time.time() - start:.1f} s)")


if __name__ == "__main__":
    main()
