"""Drawing on a page: geometry is laid out in millimetres on the paper and mapped to pixels through the page's
homography (scanner or camera), so every effect of rotation and perspective is in the points themselves and the
recorded dot centres are exact. Ink is coverage (0..1) per colour layer, composed over the paper at the end."""

import math

import cv2
import numpy as np

SHIFT = 6  # sub-pixel bits for OpenCV's polygon filling
ONE = 1 << SHIFT


def apply_homography(h, points):
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    q = np.c_[p, np.ones(len(p))] @ h.T
    return q[:, :2] / q[:, 2:3]


def polygon_centroid(points):
    """Area centroid of a simple polygon (the ink centre of a filled dot)."""
    x, y = points[:, 0], points[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    area = cross.sum() / 2
    return np.array([((x + xn) * cross).sum(), ((y + yn) * cross).sum()]) / (6 * area)


class Page:
    """A page image being drawn: its size, the homography from paper millimetres to pixels (pixel centres at
    integer coordinates), and its ink layers."""

    def __init__(self, size_px, image_from_paper, paper_mm):
        self.width, self.height = size_px
        self.h = image_from_paper
        self.paper_mm = paper_mm
        self.layers = []  # (coverage float32 HxW, rgb, grain or None) in drawing order

    def px(self, points_mm):
        return apply_homography(self.h, points_mm)

    def px_per_mm(self):
        """Local scale at the paper's centre (for sizes given in pixels)."""
        c = np.array(self.paper_mm) / 2
        a, b = self.px([c, c + [1, 0]])
        return float(np.linalg.norm(b - a))

    def layer(self, rgb, grain=None):
        """A new ink layer of colour rgb (0..1); grain, when given, is multiplied into its coverage (pencil on
        paper tooth)."""
        coverage = np.zeros((self.height, self.width), np.float32)
        self.layers.append((coverage, np.asarray(rgb, np.float32), grain))
        return coverage


def roi_of(points_px, width, height, pad=3):
    x0 = max(int(math.floor(points_px[:, 0].min())) - pad, 0)
    y0 = max(int(math.floor(points_px[:, 1].min())) - pad, 0)
    x1 = min(int(math.ceil(points_px[:, 0].max())) + pad, width)
    y1 = min(int(math.ceil(points_px[:, 1].max())) + pad, height)
    return x0, y0, x1, y1


def fixed(points_px, x0, y0):
    return np.round((points_px - [x0, y0]) * ONE).astype(np.int32)


def add_coverage(coverage, x0, y0, stroke):
    """Ink over ink: each pass covers part of what the paper still shows."""
    roi = coverage[y0:y0 + stroke.shape[0], x0:x0 + stroke.shape[1]]
    roi[:] = 1 - (1 - roi) * (1 - stroke)


def fill_polygon(page, coverage, polygon_mm, darkness, supersample=8):
    """A filled shape (a dot), anti-aliased by area: drawn at supersample times the resolution and averaged down,
    so the ink's centroid is the polygon's to a hundredth of a pixel (OpenCV's own anti-aliasing is off by 0.1)."""
    pts = page.px(polygon_mm)
    x0, y0, x1, y1 = roi_of(pts, page.width, page.height)
    if x1 <= x0 or y1 <= y0:
        return
    s = supersample
    fine = np.zeros(((y1 - y0) * s, (x1 - x0) * s), np.uint8)
    # pixel centres are at integers: pixel i covers [i - 0.5, i + 0.5), its sub-pixel k's centre (k + 0.5) / s - 0.5
    cv2.fillPoly(fine, [fixed((pts - [x0, y0] + 0.5) * s - 0.5, 0, 0)], 255, cv2.LINE_8, SHIFT)
    mask = cv2.resize(fine, (x1 - x0, y1 - y0), interpolation=cv2.INTER_AREA)
    add_coverage(coverage, x0, y0, mask.astype(np.float32) * (darkness / 255.0))


def stroke_outline(path_mm, half_width_mm):
    """Left and right edges of a stroke of varying width along a polyline."""
    d = np.gradient(path_mm, axis=0)
    d /= np.maximum(np.linalg.norm(d, axis=1, keepdims=True), 1e-9)
    normal = np.c_[-d[:, 1], d[:, 0]]
    hw = np.asarray(half_width_mm)[:, None]
    return path_mm + normal * hw, path_mm - normal * hw


def draw_stroke(page, coverage, path_mm, half_width_mm, darkness):
    """A stroke along path_mm (N x 2) whose half width and darkness vary along it (arrays of N). The outline is
    filled anti-aliased in one piece; the darkness is painted per segment under it, so segments leave no seams."""
    left, right = stroke_outline(path_mm, half_width_mm)
    outline = page.px(np.r_[left, right[::-1]])
    x0, y0, x1, y1 = roi_of(outline, page.width, page.height)
    if x1 <= x0 or y1 <= y0:
        return
    mask = np.zeros((y1 - y0, x1 - x0), np.uint8)
    cv2.fillPoly(mask, [fixed(outline, x0, y0)], 255, cv2.LINE_AA, SHIFT)
    wide_left, wide_right = stroke_outline(path_mm, np.asarray(half_width_mm) * 2 + 2 / page.px_per_mm())
    wl, wr = page.px(wide_left), page.px(wide_right)
    tone = np.zeros_like(mask)
    for i in range(len(path_mm) - 1):
        value = int(round(255 * (darkness[i] + darkness[i + 1]) / 2))
        if value > 0:
            quad = np.array([wl[i], wl[i + 1], wr[i + 1], wr[i]])
            cv2.fillConvexPoly(tone, fixed(quad, x0, y0), value, cv2.LINE_8, SHIFT)
    add_coverage(coverage, x0, y0, mask.astype(np.float32) * tone.astype(np.float32) / 65025.0)


def draw_thin_polyline(page, coverage, path_mm, width_px, darkness):
    """A line of constant width in pixels (handwriting, printed ruling, construction marks)."""
    pts = page.px(path_mm)
    x0, y0, x1, y1 = roi_of(pts, page.width, page.height, pad=int(width_px) + 3)
    if x1 <= x0 or y1 <= y0:
        return
    mask = np.zeros((y1 - y0, x1 - x0), np.uint8)
    cv2.polylines(mask, [fixed(pts, x0, y0)], False, 255, max(1, int(round(width_px))), cv2.LINE_AA, SHIFT)
    add_coverage(coverage, x0, y0, mask.astype(np.float32) * (darkness / 255.0))


def noise_field(rng, height, width, cell_px):
    """Smooth noise of zero mean and unit spread, of features about cell_px wide (made small and enlarged, so it
    costs little on a big page)."""
    small = rng.standard_normal((max(2, int(height / cell_px) + 2), max(2, int(width / cell_px) + 2)))
    field = cv2.resize(small.astype(np.float32), (width, height), interpolation=cv2.INTER_CUBIC)
    return field / max(float(field.std()), 1e-6)


def compose(page, paper_rgb, paper_texture):
    """The page's pixels (float32 RGB 0..1): the paper's colour times its texture, each ink layer over it."""
    image = np.empty((page.height, page.width, 3), np.float32)
    image[:] = paper_rgb
    image *= paper_texture[:, :, None]
    for coverage, rgb, grain in page.layers:
        # Only the rows and columns the layer inks: elsewhere it would multiply by exactly 1.
        rows, cols = np.flatnonzero(coverage.any(axis=1)), np.flatnonzero(coverage.any(axis=0))
        if rows.size == 0:
            continue
        box = (slice(rows[0], rows[-1] + 1), slice(cols[0], cols[-1] + 1))
        c = coverage[box]
        if grain is not None:
            c = np.clip(c * grain[box], 0, 1)
        image[box] *= 1 - c[:, :, None] * (1 - rgb)
    return image


def to_bgr8(image):
    return cv2.cvtColor(np.clip(image * 255 + 0.5, 0, 255).astype(np.uint8), cv2.COLOR_RGB2BGR)
