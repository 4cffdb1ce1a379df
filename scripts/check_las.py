#!/usr/bin/python3
"""Independent check of labels.las against labels.ply, read straight from the
LAS 1.4 specification (not through the project's reader): header fields,
point format 6 records with the two int32 Extra Bytes, positions, class
codes, room and element per point. Exit 1 on any mismatch.

    scripts/check_las.py OUTDIR
"""
import struct
import sys

import numpy as np

from ply_to_xyz import read_ply

CODES = {0: 1, 1: 64, 2: 65, 3: 66, 4: 67, 5: 68}  # scalar_class -> LAS Classification

def main(outdir):
    b = open(f"{outdir}/labels.las", "rb").read()
    fails = []
    check = lambda ok, what: ok or fails.append(what)
    check(b[:4] == b"LASF" and (b[24], b[25]) == (1, 4), "LAS 1.4 signature")
    header, offset = struct.unpack_from("<H", b, 94)[0], struct.unpack_from("<I", b, 96)[0]
    vlrs, fmt, rlen = struct.unpack_from("<I", b, 100)[0], b[104], struct.unpack_from("<H", b, 105)[0]
    scale, shift = struct.unpack_from("<3d", b, 131), struct.unpack_from("<3d", b, 155)
    n = struct.unpack_from("<Q", b, 247)[0]
    check(header == 375 and fmt == 6 and rlen == 38, f"header {header}, format {fmt}, record {rlen}")
    names, p = [], header
    for _ in range(vlrs):
        rid, length = struct.unpack_from("<HH", b, p + 18)
        if b[p + 2:p + 18].rstrip(b"\0") == b"LASF_Spec" and rid == 4:
            for e in range(length // 192):
                q = p + 54 + e * 192
                names.append((b[q + 2], b[q + 4:q + 36].rstrip(b"\0").decode()))
        p += 54 + length
    check(names == [(6, "room"), (6, "element")], f"extra bytes {names}")
    dt = np.dtype([("X", "<i4"), ("Y", "<i4"), ("Z", "<i4"), ("i", "<u2"), ("r", "u1"),
                   ("f", "u1"), ("c", "u1"), ("u", "u1"), ("a", "<i2"), ("s", "<u2"),
                   ("t", "<f8"), ("room", "<i4"), ("element", "<i4")])
    a = np.frombuffer(b[offset:offset + n * rlen], dtype=dt, count=n)
    ply = read_ply(f"{outdir}/labels.ply")
    check(len(ply) == n, f"{n} LAS points, {len(ply)} PLY points")
    if not fails:
        err = max(np.abs(a[k] * scale[i] + shift[i] - ply[c]).max()
                  for i, (k, c) in enumerate((("X", "x"), ("Y", "y"), ("Z", "z"))))
        check(err <= 2 * max(scale), f"positions off by {err}")
        check((np.vectorize(CODES.get)(ply["scalar_class"]) == a["c"]).all(), "class codes")
        check((ply["scalar_room"] == a["room"]).all(), "rooms")
        check((ply["scalar_element"] == a["element"]).all(), "elements")
    print(f"check_las: {outdir}: {n} points, " + ("ok" if not fails else "FAILED: " + "; ".join(fails)))
    return 1 if fails else 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1]))
