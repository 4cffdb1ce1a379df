#!/usr/bin/python3
"""PLY (binary little-endian vertices) -> "x y z" text: the same points in the
same order, without sensor origins or any other field, as merged exports from
scanner software are. Used by the benchmarks to make the no-origins variant.

    scripts/ply_to_xyz.py IN.ply OUT.xyz
"""
import sys

import numpy as np

TYPES = {"float": "<f4", "double": "<f8", "int": "<i4", "uint": "<u4", "uchar": "u1",
         "short": "<i2"}


def read_ply(path):
    """The vertices of a binary little-endian PLY as a numpy structured array."""
    f = open(path, "rb")
    head = b""
    while not head.endswith(b"end_header\n"):
        c = f.read(1)
        if not c:
            sys.exit(f"ply_to_xyz: {path}: no end_header")
        head += c
    props, n = [], 0
    for line in head.decode().splitlines():
        w = line.split()
        if w[:2] == ["element", "vertex"]:
            n = int(w[2])
        elif w[:1] == ["property"]:
            props.append((w[2], TYPES[w[1]]))
    return np.frombuffer(f.read(n * np.dtype(props).itemsize), dtype=np.dtype(props), count=n)


def main(src, dst):
    a = read_ply(src)
    np.savetxt(dst, np.c_[a["x"], a["y"], a["z"]], fmt="%.4f")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(*sys.argv[1:])
