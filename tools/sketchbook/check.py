#!/usr/bin/python3
"""Run `keysketch scan` on every page of a folder (sketchbook's, or any with truth JSON in its format), with the
template its figures were drawn on (`-t human`, `-t stick` for the dotless; `--template` for one of your own), and
compare what it writes with the truth, as ExpectSharedPageReadsToTruth in tests/cli/scan_cli_test.cc does: every
joint found within 5 px of a true dot and 1.5 px on average (both at 300 dpi, scaled with the page's dpi; a
dotless figure's within two line widths and one on average), and the bones the same, joints named by their
nearest dot.

Each figure that should read is `right`, `refused` (with the reader's reason) or `WRONG` (written but not its
truth: the worst outcome). A page that must be refused is `refused` when nothing is written for it, `WRONG`
otherwise. Figures are matched to the truth by where
they are (box overlap), not by their order, since the reader skips the figures it refuses."""

import argparse
import glob
import json
import os
import re
import subprocess
import sys
import tempfile
from collections import defaultdict

import numpy as np

MAX_JOINT_PX_300DPI = 5.0
MAX_MEAN_PX_300DPI = 1.5
BOX_RE = re.compile(r"\(x (-?[\d.]+)\s*[–-]\s*(-?[\d.]+), y (-?[\d.]+)\s*[–-]\s*(-?[\d.]+) px\)")


def box_of(points, pad):
    p = np.asarray(points, float)
    return np.r_[p.min(0) - pad, p.max(0) + pad]


def overlap(a, b):
    """Intersection over the smaller box: a figure's box found from fewer joints still matches its truth."""
    w = min(a[2], b[2]) - max(a[0], b[0])
    h = min(a[3], b[3]) - max(a[1], b[1])
    if w <= 0 or h <= 0:
        return 0.0
    smaller = min((a[2] - a[0]) * (a[3] - a[1]), (b[2] - b[0]) * (b[3] - b[1]))
    return w * h / max(smaller, 1e-9)


def compare(found, truth, dpi):
    """None when the figure found is the truth, else what differs."""
    names, distances = [], []
    true_names = list(truth["joints"])
    true_xy = np.array([truth["joints"][n] for n in true_names])
    for p in found["joints"]:
        d = np.linalg.norm(true_xy - np.asarray(p), axis=1)
        k = int(np.argmin(d))
        names.append(true_names[k])
        distances.append(float(d[k]))
    scale = dpi / 300.0
    max_px, max_mean_px = MAX_JOINT_PX_300DPI * scale, MAX_MEAN_PX_300DPI * scale
    if truth.get("dotless"):
        # Without dots a line's end says where the joint is only to within how far the pen ran past it (sketchbook
        # draws 0.2-1.5 line widths), and a bend to within the line's width.
        width = 2 * truth["line_half_width_px"]
        max_px, max_mean_px = max(max_px, 2 * width), max(max_mean_px, width)
    problems = []
    if len(found["joints"]) != len(true_names):
        problems.append(f"{len(found['joints'])} joints, truth has {len(true_names)}")
    if distances and max(distances) >= max_px:
        worst = int(np.argmax(distances))
        problems.append(f"a joint {distances[worst]:.1f} px from any dot (nearest {names[worst]})")
    if distances and np.mean(distances) >= max_mean_px:
        problems.append(f"joints {np.mean(distances):.2f} px from the dots on average")
    bones = {frozenset((names[a], names[b])) for a, b in found["bones"]}
    true_bones = {frozenset(b) for b in truth["bones"]}
    if bones != true_bones:
        extra = sorted("-".join(sorted(b)) for b in bones - true_bones)
        missing = sorted("-".join(sorted(b)) for b in true_bones - bones)
        problems.append(f"bones differ (extra {extra}, missing {missing})")
    return "; ".join(problems) or None, float(np.mean(distances)) if distances else 0.0


def refusals(stderr):
    """The reader's refusals: (box or None, reason) for each line it printed about a figure it did not read."""
    out = []
    for line in stderr.splitlines():
        m = BOX_RE.search(line)
        if m:
            out.append((np.array([float(v) for v in m.group(1, 3, 2, 4)]), line[m.end():].lstrip(": ").strip()))
        elif line.strip():
            out.append((None, line.strip().split(": ", 2)[-1]))  # after "keysketch: PAGE: "
    return out


def scan(keysketch, image, scan_args, work, template):
    for f in glob.glob(os.path.join(work, "fig*.json")):
        os.remove(f)
    cmd = [keysketch, "scan", "-t", template, *scan_args.split(), image, "-o", os.path.join(work, "fig.json")]
    run = subprocess.run(cmd, capture_output=True, text=True)
    written = []
    single = os.path.join(work, "fig.json")
    files = [single] if os.path.exists(single) else sorted(
        glob.glob(os.path.join(work, "fig-*.json")), key=lambda f: int(re.search(r"-(\d+)\.json$", f).group(1)))
    for f in files:
        with open(f) as fh:
            written.append(json.load(fh))
    return run.returncode, written, refusals(run.stderr)


def judge_page(truth, code, written, refused):
    """Outcomes of one page: a list of (what, outcome, detail, mean error px)."""
    figures = truth["figures"]
    pads = [f.get("dot_radius_px", 8) * 2 for f in figures]
    true_boxes = [box_of(list(f["joints"].values()), pad) for f, pad in zip(figures, pads)]
    outcomes = []
    claimed = set()
    for k, found in enumerate(written):
        box = box_of(found["joints"], pads[0] if pads else 8)
        scores = [overlap(box, t) if i not in claimed else 0 for i, t in enumerate(true_boxes)]
        best = int(np.argmax(scores)) if scores else -1
        if best < 0 or scores[best] < 0.3:
            outcomes.append((f"written figure {k + 1}", "WRONG", "matches no figure of the truth", None))
            continue
        claimed.add(best)
        problem, error = compare(found, figures[best], truth["dpi"])
        must_refuse = truth.get("expect_failure") and not figures[best].get("dotless")
        if must_refuse:
            problem = "a page that must be refused (" + truth.get("refuse_reason", "") + ") was read"
        label = f"figure {best + 1}"
        outcomes.append((label, "WRONG" if problem else "right", problem or "", error))
    if truth.get("expect_failure"):
        if not written:
            reason = "; ".join(r for _, r in refused) or f"exit {code}"
            outcomes.append(("page", "refused", reason, None))
        return outcomes
    for i in range(len(figures)):
        if i in claimed:
            continue
        reason = next((r for b, r in refused if b is not None and overlap(b, true_boxes[i]) > 0.3), None)
        if reason is None:
            reason = "; ".join(r for _, r in refused) or f"nothing written (exit {code})"
        outcomes.append((f"figure {i + 1}", "refused", reason, None))
    return outcomes


def bands(truth, what):
    """The page's resolution and the figure's dot size, for telling which pages the reader finds hard."""
    ratio = truth["figures"][int(what.split()[1]) - 1].get("dot_to_line", 3.0)
    dpi = "phone photo (~150-300 dpi)" if truth.get("dpi_is_approximate") else f"{truth['dpi']:.0f} dpi scan"
    return dpi, "dots under 3x the lines" if ratio < 3 else "dots 3x the lines or more"


def kind_of(truth):
    return "refuse" if truth.get("expect_failure") and not truth.get("dotless") else "figures"


def summarize(rows):
    """Per style: figure (or refusal page) counts by outcome and the mean joint error of the right ones."""
    table = defaultdict(lambda: {"count": 0, "right": 0, "refused": 0, "wrong": 0, "errors": []})
    for style, outcome, error in rows:
        for key in (style, "all"):
            t = table[key]
            t["count"] += 1
            t[outcome.lower()] += 1
            if outcome == "right" and error is not None:
                t["errors"].append(error)
    return {k: {"count": v["count"], "right": v["right"], "refused": v["refused"], "wrong": v["wrong"],
                "mean_error_px": round(float(np.mean(v["errors"])), 3) if v["errors"] else None}
            for k, v in table.items()}


def print_table(title, summary, unit, column="style"):
    print(f"\n{title}")
    print(f"| {column} | {unit} | right | refused | wrong | mean error (px) |")
    print("|---|---|---|---|---|---|")
    for style in sorted(summary, key=lambda s: (s == "all", s)):
        t = summary[style]
        n = max(t["count"], 1)
        err = "" if t["mean_error_px"] is None else f"{t['mean_error_px']:.2f}"
        name = "**all**" if style == "all" else style
        print(f"| {name} | {t['count']} | {t['right']} ({100 * t['right'] / n:.1f}%) | "
              f"{t['refused']} ({100 * t['refused'] / n:.1f}%) | {t['wrong']} | {err} |")


def check_folder(keysketch, folder, verbose, template=None):
    """Scan every page with a truth in folder. Returns the outcomes, one dict each, printing the WRONG ones (all
    with verbose) as they come."""
    outcomes = []
    with tempfile.TemporaryDirectory() as work:
        for path in sorted(glob.glob(os.path.join(folder, "*.json"))):
            with open(path) as f:
                truth = json.load(f)
            if "figures" not in truth or "image" not in truth:
                continue
            image = os.path.join(os.path.dirname(path), truth["image"])
            drawn_on = truth["figures"][0].get("template", "human") if truth["figures"] else "human"
            code, written, refused = scan(keysketch, image, truth.get("scan_args", ""), work, template or drawn_on)
            for what, outcome, detail, error in judge_page(truth, code, written, refused):
                dotted = kind_of(truth) == "figures" and not truth.get("dotless") and what.startswith("figure")
                dpi_band, ratio_band = bands(truth, what) if dotted else (None, None)
                outcomes.append({"page": truth["image"], "style": truth["style"], "kind": kind_of(truth),
                                 "what": what, "outcome": outcome, "detail": detail, "mean_error_px": error,
                                 "dotted": dotted, "dpi": dpi_band, "dots": ratio_band})
                if outcome == "WRONG" or verbose:
                    print(f"{truth['image']} {what}: {outcome}{': ' + detail if detail else ''}", flush=True)
    return outcomes


def rows_by(outcomes, key, keep):
    return [(o[key], o["outcome"], o["mean_error_px"]) for o in outcomes if keep(o)]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("keysketch", help="the keysketch program")
    parser.add_argument("pages", help="folder of page images, each with its truth JSON beside it")
    parser.add_argument("--json", metavar="FILE", help="write a machine-readable summary and every outcome")
    parser.add_argument("--min-right", type=float, metavar="FRACTION",
                        help="fail when fewer than this fraction of the dotted figures that should read are right")
    parser.add_argument("--max-wrong", type=int, metavar="N",
                        help="fail when more than N figures or refusal pages are WRONG")
    parser.add_argument("--template", metavar="NAME",
                        help="scan every page with this template (auto: the one the figures fit) instead of the "
                             "one each page's figures were drawn on (human, stick for the dotless)")
    parser.add_argument("--verbose", action="store_true", help="print every figure's outcome, not only the bad")
    args = parser.parse_args(argv)

    outcomes = check_folder(args.keysketch, args.pages, args.verbose, args.template)
    figures = summarize(rows_by(outcomes, "style", lambda o: o["kind"] == "figures"))
    refusal_pages = summarize(rows_by(outcomes, "style", lambda o: o["kind"] == "refuse"))
    dotted = summarize(rows_by(outcomes, "style", lambda o: o["dotted"])).get("all", {"count": 0, "right": 0})
    print_table("Figures that should read:",
                figures, "figures")
    print_table("The dotted figures by dot size (docs/scanning.md asks for dots 3x the lines; sketchbook draws "
                "2.5-4x):", summarize(rows_by(outcomes, "dots", lambda o: o["dotted"])), "figures", "dots")
    print_table("The dotted figures by resolution:", summarize(rows_by(outcomes, "dpi", lambda o: o["dotted"])),
                "figures", "page")
    print_table("Pages that must be refused:", refusal_pages, "pages")
    right_fraction = dotted["right"] / max(dotted["count"], 1)
    wrong = sum(1 for o in outcomes if o["outcome"] == "WRONG")
    print(f"\ndotted figures right: {dotted['right']} of {dotted['count']} ({100 * right_fraction:.1f}%); "
          f"WRONG outcomes: {wrong}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"figures": figures, "refusal_pages": refusal_pages, "dotted_right_fraction": right_fraction,
                       "wrong": wrong, "outcomes": outcomes}, f, indent=1)
    failed = []
    if args.min_right is not None and right_fraction < args.min_right:
        failed.append(f"right {right_fraction:.3f} < --min-right {args.min_right}")
    if args.max_wrong is not None and wrong > args.max_wrong:
        failed.append(f"{wrong} WRONG > --max-wrong {args.max_wrong}")
    if failed:
        print("check: FAILED: " + "; ".join(failed))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
