#!/usr/bin/python3
"""Draws a scan2bim model as a top view over the faint points, for checking by eye.

usage: scripts/render_model.py OUTDIR out.png [--size PX] [--storey N] [--all-points]

Reads OUTDIR/report.json and OUTDIR/labels.ply. In the working frame (metres, z up):
walls as filled footprints of their thickness (dark: both faces seen, grey: default
thickness behind the one seen face, a tick on the seen face), floor slabs outlined in
blue, ceilings dashed orange, rooms filled faintly with name and area, doors red and
windows cyan across their host wall, wall ends that meet no other wall circled in red
with the gap to the nearest wall. The view spans the model (and the points with
--all-points). Needs Debian's python3-numpy and python3-pil.
"""
import argparse
import json
import math
import os
import sys

import numpy as np
from PIL import Image, ImageDraw

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from render_labels import read_ply  # noqa: E402

POINT_COLOURS = {0: (170, 170, 170), 1: (150, 170, 235), 2: (240, 195, 140), 3: (130, 200, 130),
                 4: (235, 140, 140), 5: (120, 210, 225)}
ROOM_FILLS = [(255, 248, 215), (230, 250, 230), (235, 235, 255), (255, 235, 245), (230, 250, 250)]
JOIN_TOLERANCE_M = 0.05  # a wall end this close to another wall's axis counts as joined


def seg_dist(p, a, b):
    ab = b - a
    t = 0.0 if ab.dot(ab) == 0 else max(0.0, min(1.0, (p - a).dot(ab) / ab.dot(ab)))
    return float(np.linalg.norm(p - (a + t * ab)))


def dashed(draw, a, b, fill, width=2, dash=8):
    a, b = np.array(a, float), np.array(b, float)
    n = max(1, int(np.linalg.norm(b - a) / dash))
    for k in range(0, n, 2):
        p, q = a + (b - a) * k / n, a + (b - a) * min(n, k + 1) / n
        draw.line([tuple(p), tuple(q)], fill=fill, width=width)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("outdir")
    ap.add_argument("png")
    ap.add_argument("--size", type=int, default=1000, help="image width and height (pixels)")
    ap.add_argument("--storey", type=int, help="only elements of this storey")
    ap.add_argument("--all-points", action="store_true", help="extend the view over every point")
    a = ap.parse_args()
    with open(os.path.join(a.outdir, "report.json")) as f:
        report = json.load(f)
    elements = report["elements"]
    if a.storey is not None:
        elements = [e for e in elements if e.get("storey", 0) == a.storey]
    by = {}
    for e in elements:
        by.setdefault(e["class"], []).append(e)
    walls, rooms = by.get("wall", []), by.get("room", [])
    slabs = by.get("floor", []) + by.get("ceiling", [])
    openings = by.get("door", []) + by.get("window", [])

    # Points in the working frame: p = scale * R * p_file (the frame has no translation).
    pts = np.zeros((0, 3))
    cls = np.zeros(0, int)
    ply = os.path.join(a.outdir, "labels.ply")
    if os.path.exists(ply):
        d = read_ply(ply)
        fr = report["frame"]
        rot = np.array(fr["rotation_to_working"], float)
        xyz = np.stack([d["x"], d["y"], d["z"]], 1).astype(float)
        pts = fr.get("scale_to_m", 1.0) * (xyz @ rot.T)
        name = next((n for n in ("scalar_class", "class") if n in d.dtype.names), None)
        cls = np.asarray(d[name]) if name else np.zeros(len(d), int)
        if walls:
            lo_z = min(w["bottom_z"] for w in walls) - 0.3
            hi_z = max(w["top_z"] for w in walls) + 0.3
            keep = (pts[:, 2] >= lo_z) & (pts[:, 2] <= hi_z)
            pts, cls = pts[keep], cls[keep]

    # Wall footprints: axis +- thickness / 2.
    foot = []
    for w in walls:
        s, e = np.array(w["axis_xy"][0], float), np.array(w["axis_xy"][1], float)
        u = (e - s) / max(1e-9, np.linalg.norm(e - s))
        n = np.array([-u[1], u[0]])
        h = 0.5 * w["thickness"]
        foot.append((s, e, u, n, [s + h * n, e + h * n, e - h * n, s - h * n]))
    xy = [p for f in foot for p in f[4]]
    xy += [np.array(p, float) for s in slabs + rooms for p in s["polygon"]]
    if a.all_points or not xy:
        xy += list(pts[:, :2])
    if not xy:
        print("render_model: nothing to draw", file=sys.stderr)
        return 1
    xy = np.array(xy)
    lo, hi = xy.min(0) - 0.5, xy.max(0) + 0.5
    size = a.size
    scale = (size - 40) / max(hi - lo)
    to_px = lambda p: (20 + (p[0] - lo[0]) * scale, size - 20 - (p[1] - lo[1]) * scale)

    img = Image.new("RGB", (size, size), (255, 255, 255))
    draw = ImageDraw.Draw(img, "RGBA")
    for k, r in enumerate(rooms):
        poly = [to_px(p) for p in r["polygon"]]
        if len(poly) >= 3:
            draw.polygon(poly, fill=ROOM_FILLS[k % len(ROOM_FILLS)] + (255,))
    arr = np.array(img)
    if len(pts):
        px = np.array([20 + (pts[:, 0] - lo[0]) * scale, size - 20 - (pts[:, 1] - lo[1]) * scale]).T
        px = px.astype(int)
        ok = (px[:, 0] >= 0) & (px[:, 0] < size) & (px[:, 1] >= 0) & (px[:, 1] < size)
        for c in (2, 0, 1, 4, 5, 3):  # walls over floor over clutter over ceiling
            m = ok & (cls == c)
            arr[px[m, 1], px[m, 0]] = POINT_COLOURS[c]
    img = Image.fromarray(arr)
    draw = ImageDraw.Draw(img, "RGBA")
    for r in rooms:
        poly = [to_px(p) for p in r["polygon"]]
        if len(poly) >= 3:
            draw.polygon(poly, outline=(150, 120, 0, 255))
    for s in slabs:
        poly = [to_px(p) for p in s["polygon"]]
        if len(poly) < 3:
            continue
        ring = poly + [poly[0]]
        for p, q in zip(ring, ring[1:]):
            if s["class"] == "floor":
                draw.line([p, q], fill=(30, 70, 220, 255), width=3)
            else:
                dashed(draw, p, q, (240, 140, 20, 255))
    for w, (s, e, u, n, poly) in zip(walls, foot):
        fill = (60, 60, 60, 255) if w.get("thickness_measured") else (140, 140, 140, 255)
        draw.polygon([to_px(p) for p in poly], fill=fill, outline=(0, 0, 0, 255))
        # Tick on the seen face (wall normal = towards the face plane's side).
        nf = np.array(report_normal_xy(report, w), float)
        mid = 0.5 * (s + e)
        face = mid + 0.5 * w["thickness"] * nf
        draw.line([to_px(face), to_px(face + 0.25 * nf)], fill=(0, 120, 0, 255), width=2)
    for o in openings:
        host = next((w for w in walls if w["id"] == o.get("host")), None)
        c = o.get("center_working")
        if host is None or c is None:
            continue
        s, e = np.array(host["axis_xy"][0], float), np.array(host["axis_xy"][1], float)
        u = (e - s) / max(1e-9, np.linalg.norm(e - s))
        c = np.array(c[:2], float)
        colour = (220, 30, 30, 255) if o["class"] == "door" else (0, 190, 220, 255)
        draw.line([to_px(c - 0.5 * o["width"] * u), to_px(c + 0.5 * o["width"] * u)], fill=colour,
                  width=max(4, int(host["thickness"] * scale)))
    # Wall ends that meet no other wall.
    gaps = []
    for i, (s, e, u, n, poly) in enumerate(foot):
        for p in (s, e):
            others = [seg_dist(p, f[0], f[1]) for j, f in enumerate(foot) if j != i]
            g = min(others) if others else float("inf")
            if g > JOIN_TOLERANCE_M:
                gaps.append(g)
                x, y = to_px(p)
                draw.ellipse([x - 7, y - 7, x + 7, y + 7], outline=(230, 0, 0, 255), width=2)
                if math.isfinite(g):
                    draw.text((x + 8, y - 6), "%.2f m" % g, fill=(200, 0, 0, 255))
    for k, r in enumerate(rooms):
        if len(r["polygon"]) >= 3:
            c = np.mean(np.array(r["polygon"], float), 0)
            draw.text(to_px(c), "%s %.1f m2" % (r["id"], r.get("area", 0)), fill=(90, 60, 0, 255))

    floor_area = sum(s["area"] for s in slabs if s["class"] == "floor")
    ceil_area = sum(s["area"] for s in slabs if s["class"] == "ceiling")
    lines = ["%s  %.1f m across" % (os.path.basename(os.path.normpath(a.outdir)), max(hi - lo)),
             "walls %d (%d measured), open wall ends %d, floor slabs %.1f m2, ceilings %.1f m2" %
             (len(walls), sum(1 for w in walls if w.get("thickness_measured")), len(gaps),
              floor_area, ceil_area),
             "doors %d, windows %d, rooms %d (%.1f m2)" %
             (len(by.get("door", [])), len(by.get("window", [])), len(rooms),
              sum(r.get("area", 0) for r in rooms))]
    for k, t in enumerate(lines):
        draw.text((10, 4 + 12 * k), t, fill=(0, 0, 0, 255))
    # Scale bar: 1 m.
    bar = [(size - 30 - scale, size - 12), (size - 30, size - 12)]
    draw.line(bar, fill=(0, 0, 0, 255), width=3)
    draw.text((size - 30 - scale, size - 26), "1 m", fill=(0, 0, 0, 255))
    img.save(a.png)
    return 0


def report_normal_xy(report, wall):
    """The wall's normal in the working frame (the report gives it in the input frame)."""
    rot = np.array(report["frame"]["rotation_to_working"], float)
    n = rot @ np.array(wall["normal"], float)
    return n[:2] / max(1e-9, np.linalg.norm(n[:2]))


if __name__ == "__main__":
    sys.exit(main())
