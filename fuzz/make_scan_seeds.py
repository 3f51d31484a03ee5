#!/usr/bin/python3
"""Writes the scan fuzzers' seeds: small stick figures (thick dots at the joints, thin lines between), as the
pixel fuzzer's raw input (width-8, height-8, then BGR rows) and as a PNG for the image fuzzer, and a large page
as the pixel fuzzer's strokes (255, then width, height, joints and six bytes a stroke; scan_pixels_fuzzer.cc),
with the wide-ink page that once crashed the joint search as its regression. The JPEG seed is that PNG written
again by OpenCV (cv::imwrite, quality 80)."""
import struct
import sys
import zlib


def figure(width, height, joints, bones):
    page = [[255] * width for _ in range(height)]
    for (x0, y0), (x1, y1) in ((joints[a], joints[b]) for a, b in bones):
        steps = max(abs(x1 - x0), abs(y1 - y0))
        for i in range(steps + 1):
            page[round(y0 + (y1 - y0) * i / steps)][round(x0 + (x1 - x0) * i / steps)] = 0
    for cx, cy in joints:
        for y in range(cy - 4, cy + 5):
            for x in range(cx - 4, cx + 5):
                if (x - cx) ** 2 + (y - cy) ** 2 <= 16:
                    page[y][x] = 0
    return page


def raw(page):
    h, w = len(page), len(page[0])
    return bytes([w - 8, h - 8]) + bytes(v for row in page for v in row for _ in range(3))


def png(page):
    h, w = len(page), len(page[0])
    chunk = lambda kind, data: struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    rows = b"".join(b"\0" + bytes(row) for row in page)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b""))


def large(width, height, joints, strokes):
    """strokes: (x0, y0, x1, y1) as fractions 0..255 of the page, line width, dot radius past the line or None."""
    head = bytes([255]) + ((width - 1000) % 7001).to_bytes(2, "big") + bytes([(height - 64) // 4, (joints - 2) % 14])
    body = b"".join(bytes([x0, y0, x1, y1, w - 1, 0 if dot is None else 8 * dot + 1])
                    for x0, y0, x1, y1, w, dot in strokes)
    return head + body


out = sys.argv[1]
# 65 px wide: the pixel fuzzer asks for 2 + (65 - 8) % 14 = 3 joints; 67 px: 5 joints.
chain = figure(65, 65, [(12, 32), (32, 18), (52, 42)], [(0, 1), (1, 2)])
star = figure(67, 67, [(33, 33), (14, 14), (52, 14), (14, 52), (52, 52)], [(0, 1), (0, 2), (0, 3), (0, 4)])
open(f"{out}/scan_pixels/chain-3.raw", "wb").write(raw(chain))
open(f"{out}/scan_pixels/star-5.raw", "wb").write(raw(star))
open(f"{out}/scan_image/star-5.png", "wb").write(png(star))
# A star of five dots 2000 px across on a 3000 x 1000 page.
star_strokes = [(128, 128, x, y, 6, 12) for x, y in ((40, 30), (216, 30), (40, 226), (216, 226))]
open(f"{out}/scan_pixels/star-5-large.raw", "wb").write(large(3000, 1000, 5, star_strokes))
# 14 dots (radius 14) along a line 12 px wide and about 5200 px long on a 6000 x 800 page: the distance transform
# gave padding past column 4096 a distance, and the joint search read and wrote outside the image.
xs = [round((400 + 400 * k) * 255 / 5999) for k in range(14)]
wide = [(xs[k], 128, xs[k + 1], 128, 12, 2) for k in range(13)]
open(f"{out}/../regressions/scan_pixels/wide-ink-6000x800.raw", "wb").write(large(6000, 800, 14, wide))
