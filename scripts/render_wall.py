#!/usr/bin/python3
"""Renders one wall of a convert result as seen from the room: a PNG for checking
doors and windows against the scan by eye.

usage: scripts/render_wall.py RESULT_DIR WALL_ID out.png [--px-per-m 150]

Drawn in the wall's plane (u along the wall, z up), from labels.ply and
report.json: wall points (green), other points within 3 cm of the face (black),
where the rays of points behind the wall crossed it (pink: the sensor saw
through there; needs the sensor origins kept in report.json) and the doors
(red) and windows (blue) found on that wall. Grid lines every 0.5 m. Needs
Debian's python3-numpy and python3-pil.
"""
import argparse
import json
import os
import sys

import numpy as np
from PIL import Image, ImageDraw

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from render_labels import read_ply  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("result")
    ap.add_argument("wall")
    ap.add_argument("out")
    ap.add_argument("--px-per-m", type=float, default=150)
    a = ap.parse_args()
    report = json.load(open(os.path.join(a.result, "report.json")))
    walls = {e["id"]: e for e in report["elements"] if e["class"] == "wall"}
    if a.wall not in walls:
        sys.exit("render_wall.py: no wall %s in %s (walls: %s)" %
                 (a.wall, a.result, ", ".join(sorted(walls))))
    rot = np.array(report["frame"]["rotation_to_working"])
    scale = report["frame"]["scale_to_m"]
    work = lambda p: (np.asarray(p, float) @ rot.T) * scale  # input frame -> working (m, z up)
    v = read_ply(os.path.join(a.result, "labels.ply"))
    pts = work(np.stack([v["x"], v["y"], v["z"]], 1))
    cls = v["scalar_class" if "scalar_class" in v.dtype.names else "class"]
    w = walls[a.wall]
    p0, p1 = work(w["start"])[:2], work(w["end"])[:2]
    length = np.linalg.norm(p1 - p0)
    t = (p1 - p0) / length
    n = np.array([-t[1], t[0]])
    origins = [work(o) for o in report["input"].get("sensor_origins", [])]
    kept = report["input"].get("sensor_origins_kept", [True] * len(origins))
    origins = [o for o, k in zip(origins, kept) if k]
    # Face the room: the normal points to the (first) sensor, else as given.
    if origins and (origins[0][:2] - p0) @ n < 0:
        n = -n
    # start/end are the wall's axis: its room face lies half a thickness towards the room.
    p0 = p0 + n * 0.5 * w.get("thickness", 0.0) * scale
    u = (pts[:, :2] - p0) @ t
    d = (pts[:, :2] - p0) @ n
    z = pts[:, 2]
    z0, z1 = w["bottom_z"] * scale, w["top_z"] * scale
    s = a.px_per_m
    width, height = int((length + 1.0) * s), int((z1 - z0 + 0.4) * s)
    img = Image.new("RGB", (width, height), (255, 255, 255))
    px = img.load()

    def put(uu, zz, colour):
        x, y = int((uu + 0.5) * s), int((z1 + 0.2 - zz) * s)
        for dx, dy in ((0, 0), (1, 0), (0, 1), (1, 1)):  # 2x2 dots
            if 0 <= x + dx < width and 0 <= y + dy < height:
                px[x + dx, y + dy] = colour

    for o in origins:  # one origin per station: rays of points behind the wall
        do = (o[:2] - p0) @ n
        if do <= 0:
            continue
        behind = d < -0.05
        k = do / (do - d[behind])
        x = o + (pts[behind] - o) * k[:, None]
        for uu, zz in zip((x[:, :2] - p0) @ t, x[:, 2]):
            put(uu, zz, (250, 160, 160))
    band = np.abs(d) < 0.03
    for uu, zz, c in zip(u[band], z[band], cls[band]):
        put(uu, zz, (20, 140, 40) if c == 3 else (0, 0, 0))
    draw = ImageDraw.Draw(img)
    for m in np.arange(0, length + 0.5, 0.5):
        draw.line([((m + 0.5) * s, 0), ((m + 0.5) * s, height)], fill=(215, 215, 215))
    for zz in np.arange(np.ceil(z0 * 2) / 2, z1 + 0.2, 0.5):
        draw.line([(0, (z1 + 0.2 - zz) * s), (width, (z1 + 0.2 - zz) * s)], fill=(215, 215, 215))
    for e in report["elements"]:
        if e["class"] not in ("door", "window") or e.get("host") != a.wall:
            continue
        c = work(e["center"])
        cu, cz, hw, hh = (c[:2] - p0) @ t, c[2], e["width"] / 2, e["height"] / 2
        draw.rectangle([((cu - hw + 0.5) * s, (z1 + 0.2 - cz - hh) * s),
                        ((cu + hw + 0.5) * s, (z1 + 0.2 - cz + hh) * s)],
                       outline=(220, 0, 0) if e["class"] == "door" else (0, 0, 255), width=2)
        draw.text(((cu - hw + 0.5) * s + 3, (z1 + 0.2 - cz - hh) * s + 3),
                  "%s %.2fx%.2f" % (e["id"], e["width"], e["height"]), fill=(0, 0, 0))
    img.save(a.out)
    print("%s: %s, %.2f m long, %d points on the face" % (a.out, a.wall, length, int(band.sum())))


if __name__ == "__main__":
    main()
