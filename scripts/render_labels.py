#!/usr/bin/python3
"""Renders a labels.ply (from scan2bim convert) as PNG views coloured by class.

usage: scripts/render_labels.py OUTDIR/labels.ply out.png [--axis z] [--slab lo hi]
Top view (looking down the up axis) and two side views, for checking results
by eye. Needs Debian's python3-numpy and python3-pil.
"""
import argparse
import struct
import sys

import numpy as np
from PIL import Image, ImageDraw

COLOURS = {0: (150, 150, 150), 1: (40, 80, 220), 2: (240, 150, 30), 3: (40, 180, 60),
           4: (200, 40, 40), 5: (0, 200, 220)}
TYPES = {"char": "i1", "uchar": "u1", "short": "<i2", "ushort": "<u2", "int": "<i4",
         "uint": "<u4", "float": "<f4", "double": "<f8", "int8": "i1", "uint8": "u1",
         "int16": "<i2", "uint16": "<u2", "int32": "<i4", "uint32": "<u4",
         "float32": "<f4", "float64": "<f8"}


def read_ply(path):
    with open(path, "rb") as f:
        header = []
        while True:
            line = f.readline().decode("ascii").strip()
            header.append(line)
            if line == "end_header":
                break
        n, props = 0, []
        for line in header:
            w = line.split()
            if w[:2] == ["element", "vertex"]:
                n = int(w[2])
            elif w and w[0] == "property" and n:
                props.append((w[2], TYPES[w[1]]))
        data = np.frombuffer(f.read(), dtype=np.dtype(props), count=n)
    return data


def view(xy, cls, size=700):
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    scale = (size - 20) / max(hi - lo)
    img = Image.new("RGB", (size, size), (255, 255, 255))
    px = ((xy - lo) * scale + 10).astype(int)
    arr = np.array(img)
    order = np.argsort(cls == 0)[::-1]  # structure drawn over clutter
    for c in (0, 1, 2, 3, 4, 5):
        m = cls[order] == c
        p = px[order][m]
        arr[size - 1 - p[:, 1], p[:, 0]] = COLOURS[c]
    img = Image.fromarray(arr)
    ImageDraw.Draw(img).text((10, 5), "%.1f m across" % max(hi - lo), fill=(0, 0, 0))
    return img


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("ply")
    ap.add_argument("png")
    ap.add_argument("--axis", default="z", help="up axis of the file: x, y or z (prefix - allowed)")
    ap.add_argument("--slab", nargs=2, type=float, help="only points with up coordinate in [lo, hi]")
    a = ap.parse_args()
    d = read_ply(a.ply)
    pts = np.stack([d["x"], d["y"], d["z"]], axis=1).astype(float)
    # labels.ply names it scalar_class (CloudCompare's convention); older results: class.
    name = next((n for n in ("scalar_class", "class") if n in d.dtype.names), None)
    cls = d[name] if name else np.zeros(len(d), int)
    up = "xyz".index(a.axis[-1])
    if a.axis.startswith("-"):
        pts[:, up] *= -1
    h = [i for i in range(3) if i != up]
    if a.slab:
        m = (pts[:, up] >= a.slab[0]) & (pts[:, up] <= a.slab[1])
        pts, cls = pts[m], cls[m]
    views = [view(pts[:, h], cls), view(pts[:, [h[0], up]], cls), view(pts[:, [h[1], up]], cls)]
    out = Image.new("RGB", (sum(v.width for v in views), views[0].height), (255, 255, 255))
    x = 0
    for v in views:
        out.paste(v, (x, 0))
        x += v.width
    out.save(a.png)


if __name__ == "__main__":
    sys.exit(main())
