#!/usr/bin/python3
"""The truth is exact: every dot's recorded centre is the centroid of the ink it leaves on the page, through a
scanner's rotation and a phone's perspective. Draws dots alone (no bones to pull the centroid) and measures."""

import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import drawing  # noqa: E402
import papers  # noqa: E402
import pens  # noqa: E402

TOLERANCE_PX = 0.05


def worst_dot_error(page, rng, pen):
    coverage = page.layer((0, 0, 0))
    hand = pens.Hand(rng, pen, 150)
    joints = {k: np.array([40.0 + 30 * (k % 5), 40.0 + 50 * (k // 5)]) for k in range(15)}
    centres = pens.draw_dots(rng, page, coverage, hand, joints)
    r = int(2 * hand.dot_radius * page.px_per_mm()) + 4
    worst = 0.0
    for c in centres.values():
        x0, y0 = int(c[0]) - r, int(c[1]) - r
        ink = coverage[y0:y0 + 2 * r, x0:x0 + 2 * r]
        yy, xx = np.mgrid[y0:y0 + 2 * r, x0:x0 + 2 * r]
        measured = np.array([(ink * xx).sum(), (ink * yy).sum()]) / ink.sum()
        worst = max(worst, float(np.linalg.norm(measured - c)))
    return worst


def main():
    rng = np.random.default_rng(7)
    paper = (210.0, 297.0)
    worst = 0.0
    for dpi in (150, 200, 300):
        size, h, _ = papers.scan_geometry(rng, paper, dpi, 1.5)
        worst = max(worst, worst_dot_error(drawing.Page(size, h, paper), rng, "ballpoint"))
    for _ in range(3):
        h, _, _ = papers.photo_geometry(rng, paper, (1728, 2304), 0.8)
        worst = max(worst, worst_dot_error(drawing.Page((1728, 2304), h, paper), rng, "felt"))
    print(f"truth_check: the ink centroid of 90 dots is at most {worst:.4f} px from the recorded centre")
    return 0 if worst < TOLERANCE_PX else 1


if __name__ == "__main__":
    sys.exit(main())
