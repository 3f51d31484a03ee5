"""Paper and what happens to it: sizes, scanner and camera geometry, texture, printed ruling, smudges, eraser
patches, specks, and a phone photo's light, focus and JPEG."""

import math

import cv2
import numpy as np

import drawing

SIZES_MM = {"A4": (210.0, 297.0), "A5": (148.0, 210.0), "letter": (215.9, 279.4)}
PAPERS = {  # base colour and texture strength (fine grain, slow unevenness)
    "sketch": {"rgb": (0.955, 0.925, 0.845), "grain": 0.03, "cloud": 0.008},
    "notebook": {"rgb": (0.965, 0.965, 0.955), "grain": 0.012, "cloud": 0.005},
    "copy": {"rgb": (0.975, 0.975, 0.97), "grain": 0.008, "cloud": 0.004},
}


def paper_size(rng, sizes=("A4", "A5", "letter"), landscape=None):
    w, h = SIZES_MM[str(rng.choice(sizes))]
    if landscape is None:
        landscape = rng.random() < 0.25
    return (h, w) if landscape else (w, h)


def scan_geometry(rng, paper_mm, dpi, max_rotation_deg):
    """A flatbed scan: the page at dpi, turned a little about its centre and shifted a pixel or two."""
    s = dpi / 25.4
    size = (int(round(paper_mm[0] * s)), int(round(paper_mm[1] * s)))
    angle = math.radians(rng.uniform(-max_rotation_deg, max_rotation_deg))
    c, sn = math.cos(angle), math.sin(angle)
    centre_mm = np.array(paper_mm) / 2
    centre_px = (np.array(size) - 1) / 2 + rng.uniform(-2, 2, 2)
    h = np.array([[s * c, -s * sn, 0], [s * sn, s * c, 0], [0, 0, 1.0]])
    h[:2, 2] = centre_px - h[:2, :2] @ centre_mm
    return size, h, {"rotation_deg": round(math.degrees(angle), 3)}


def photo_geometry(rng, paper_mm, frame_px, fill, max_tilt_deg=4.0, max_roll_deg=3.0):
    """A phone held over the page: a pinhole camera tilted by up to max_tilt_deg (towards a random direction) and
    rolled, close enough that the page's middle fill of it fills the frame's long side."""
    w, h = frame_px
    f = math.hypot(w, h) * rng.uniform(0.8, 1.0)
    scale = max(w, h) / (fill * max(paper_mm))  # px per mm at the page's centre
    tilt, direction, roll = rng.uniform(0, max_tilt_deg), rng.uniform(0, 360), rng.uniform(-max_roll_deg, max_roll_deg)
    axis = np.array([math.cos(math.radians(direction)), math.sin(math.radians(direction)), 0.0])
    rotation = rotation_matrix(np.array([0, 0, 1.0]), roll) @ rotation_matrix(axis, tilt)
    camera = np.array([[f, 0, (w - 1) / 2], [0, f, (h - 1) / 2], [0, 0, 1]])
    distance = f / scale
    centre = np.array(paper_mm) / 2
    to_camera = np.c_[rotation[:, 0], rotation[:, 1], [0, 0, distance]]
    hom = camera @ to_camera @ np.array([[1, 0, -centre[0]], [0, 1, -centre[1]], [0, 0, 1.0]])
    hom /= hom[2, 2]
    info = {"tilt_deg": round(tilt, 2), "tilt_direction_deg": round(direction, 1), "roll_deg": round(roll, 2)}
    return hom, info, scale * 25.4


def rotation_matrix(axis, deg):
    return cv2.Rodrigues((axis / np.linalg.norm(axis) * math.radians(deg)).reshape(3, 1))[0]


def texture(rng, page, kind):
    """The paper's brightness, about 1: fine grain and a slow unevenness."""
    spec = PAPERS[kind]
    px_mm = page.px_per_mm()
    t = 1 + spec["grain"] * noise(rng, page, 0.12 * px_mm) + spec["cloud"] * noise(rng, page, 25 * px_mm)
    return t.astype(np.float32)


def noise(rng, page, cell_px):
    return drawing.noise_field(rng, page.height, page.width, max(cell_px, 1.0))


def pencil_tooth(rng, page):
    """How much graphite the paper's tooth takes at each pixel: a pencil stroke is grainy, never solid."""
    fine = noise(rng, page, 0.08 * page.px_per_mm())
    return np.clip(0.82 + 0.22 * fine, 0.25, 1.0).astype(np.float32)


def rule(rng, page, squared):
    """Printed notebook ruling across the whole sheet, into its edges: light-blue lines 7-8 mm apart (or a 5 mm
    grid) and a red margin line."""
    w, h = page.paper_mm
    blue = page.layer((0.50, 0.68, 0.92))
    spacing = 5.0 if squared else float(rng.uniform(7.0, 8.0))
    width_px = max(1.0, (0.12 if squared else 0.2) * page.px_per_mm())
    darkness = float(rng.uniform(0.45, 0.7) if squared else rng.uniform(0.4, 0.8))
    y = float(rng.uniform(8, 25)) if not squared else float(rng.uniform(0, spacing))
    while y < h:
        drawing.draw_thin_polyline(page, blue, np.array([[-5, y], [w + 5, y]]), width_px, darkness)
        y += spacing
    if squared:
        x = float(rng.uniform(0, spacing))
        while x < w:
            drawing.draw_thin_polyline(page, blue, np.array([[x, -5], [x, h + 5]]), width_px, darkness)
            x += spacing
    margin = float(rng.uniform(18, 32))
    red = page.layer((0.90, 0.32, 0.38))
    drawing.draw_thin_polyline(page, red, np.array([[margin, -5], [margin, h + 5]]), width_px * 1.3, 0.8)
    return {"spacing_mm": round(spacing, 2), "squared": squared, "margin_mm": round(margin, 1),
            "darkness": round(darkness, 2)}


def soft_blob(page, coverage, centre_mm, sigma_mm, elongation, angle, amount):
    """A soft elliptical smear of graphite (a hand that rested on the drawing)."""
    px_mm = page.px_per_mm()
    c = page.px([centre_mm])[0]
    extent = 3 * sigma_mm * elongation * px_mm
    x0, y0 = int(max(c[0] - extent, 0)), int(max(c[1] - extent, 0))
    x1, y1 = int(min(c[0] + extent, page.width)), int(min(c[1] + extent, page.height))
    if x1 <= x0 or y1 <= y0:
        return
    yy, xx = np.mgrid[y0:y1, x0:x1].astype(np.float32)
    dx, dy = xx - c[0], yy - c[1]
    along = dx * math.cos(angle) + dy * math.sin(angle)
    across = -dx * math.sin(angle) + dy * math.cos(angle)
    s = sigma_mm * px_mm
    blob = amount * np.exp(-0.5 * ((along / (s * elongation)) ** 2 + (across / s) ** 2))
    drawing.add_coverage(coverage, x0, y0, blob.astype(np.float32))


def smudge(rng, page, coverage, near_mm, count):
    """Hand smudges near the drawing: faint, soft, larger than any stroke's width."""
    for _ in range(count):
        centre = np.asarray(near_mm) + rng.normal(0, 15, 2)
        soft_blob(page, coverage, centre, rng.uniform(2.5, 8), rng.uniform(1.5, 3.5), rng.uniform(0, math.pi),
                  rng.uniform(0.04, 0.12))


def erase(rng, page, paper_texture, centre_mm, size_mm):
    """An eraser's rubbed patch: the paper there a shade brighter and its grain flattened."""
    c = page.px([centre_mm])[0]
    r = size_mm * page.px_per_mm()
    x0, y0, x1, y1 = drawing.roi_of(np.array([c - 1.2 * r, c + 1.2 * r]), page.width, page.height)
    if x1 <= x0 or y1 <= y0:
        return
    mask = np.zeros((y1 - y0, x1 - x0), np.uint8)
    axes = (int(r), int(r * rng.uniform(0.4, 0.7)))
    cv2.ellipse(mask, (int(c[0]) - x0, int(c[1]) - y0), axes, rng.uniform(0, 180), 0, 360, 255, -1)
    soft = cv2.GaussianBlur(mask, (0, 0), max(r * 0.1, 1)).astype(np.float32) / 255
    roi = paper_texture[y0:y1, x0:x1]
    roi[:] = roi * (1 - soft) + (1 + (roi - 1) * 0.4 + 0.012) * soft


def specks(rng, page, coverage, count):
    """Dust and pencil crumbs: tiny dark marks far smaller than a dot."""
    w, h = page.paper_mm
    for _ in range(count):
        centre = rng.uniform([0, 0], [w, h])
        r = rng.uniform(0.08, 0.3)
        theta = np.linspace(0, 2 * math.pi, 10, endpoint=False)
        polygon = np.c_[centre[0] + r * np.cos(theta) * rng.uniform(0.6, 1.4), centre[1] + r * np.sin(theta)]
        drawing.fill_polygon(page, coverage, polygon, rng.uniform(0.4, 0.9))


def photo_light(rng, width, height):
    """A phone photo's light: a gradient, a vignette and a soft shadow (a hand or the phone) over a fifth to two
    fifths of the frame from one side. Returns the brightness field and its description."""
    yy, xx = np.mgrid[0:height, 0:width].astype(np.float32)
    u, v = xx / width - 0.5, yy / height - 0.5
    gradient, angle = rng.uniform(0.1, 0.4), rng.uniform(0, 2 * math.pi)
    light = 1 - gradient * (0.5 + u * math.cos(angle) + v * math.sin(angle))
    vignette = rng.uniform(0.1, 0.3)
    light *= 1 - vignette * (u * u + v * v) * 2
    side = str(rng.choice(["top", "bottom", "left", "right"]))
    fraction, darkness = rng.uniform(0.2, 0.4), rng.uniform(0.25, 0.5)
    depth = {"top": v + 0.5, "bottom": 0.5 - v, "left": u + 0.5, "right": 0.5 - u}[side]
    across = u if side in ("top", "bottom") else v
    edge = fraction + 0.03 * np.sin(2 * math.pi * rng.uniform(0.5, 1.5) * across + rng.uniform(0, 6.3))
    softness = rng.uniform(0.015, 0.05)
    shadow = 1 / (1 + np.exp((depth - edge) / softness))
    light *= 1 - darkness * shadow
    info = {"gradient": round(gradient, 3), "vignette": round(vignette, 3), "shadow_side": side,
            "shadow_fraction": round(fraction, 3), "shadow_darkness": round(darkness, 3)}
    return light.astype(np.float32), info


def photograph(rng, image):
    """Light, defocus, sensor noise; the image stays float RGB."""
    h, w = image.shape[:2]
    light, info = photo_light(rng, w, h)
    image *= light[:, :, None]
    sigma = rng.uniform(0.6, 1.3)
    image = cv2.GaussianBlur(image, (0, 0), sigma)
    grain = rng.normal(0, 0.008, ((h + 1) // 2, (w + 1) // 2, 1)).astype(np.float32)
    image += grain.repeat(2, 0).repeat(2, 1)[:h, :w]
    info["blur_sigma_px"] = round(sigma, 2)
    return image, info
