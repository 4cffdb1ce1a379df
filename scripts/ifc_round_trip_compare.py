#!/usr/bin/env python3
"""Compares the conversions of scripts/ifc_round_trip.sh for one scene.

  ifc_round_trip_compare.py SOURCE_SCENE STOREY A_DIR B_DIR TOL_M > compare.json
  ifc_round_trip_compare.py --table ROWS TOL_M   (ROWS: "name<TAB>storey<TAB>compare.json" lines)

A_DIR: convert of the scan of the source IFC scene (storey STOREY); B_DIR:
convert of the scan of the scene imported from A_DIR/model.ifc. Both dirs hold
report.json and check.json (scripts/check_ifc.mjs). Prints JSON: the
round trip (B against A: counts, and per wall / door / window / room the
largest dimension difference, within TOL_M or not) and A against the source
IFC scene (rooms, doors, windows, wall thickness and height).
Coordinates are compared in the input (IFC) frame.
"""
import json
import sys

import numpy as np


def load(path):
    with open(path) as f:
        return json.load(f)


class Frame:
    def __init__(self, report):
        f = report["frame"]
        self.r = np.array(f["rotation_to_working"])
        self.t = np.array(f.get("translation_to_working_m", [0, 0, 0]))
        self.s = f.get("scale_to_m", 1.0)

    def to_input(self, p):
        return self.r.T @ ((np.asarray(p, float) - self.t) / self.s)

    def poly(self, pts, z):
        return [self.to_input([x, y, z])[:2] for x, y in pts]


def inside(poly, p):
    x, y, c = p[0], p[1], False
    for k in range(len(poly)):
        (x0, y0), (x1, y1) = poly[k], poly[k - 1]
        if (y0 > y) != (y1 > y) and x < x0 + (y - y0) * (x1 - x0) / (y1 - y0):
            c = not c
    return c


def interior_point(poly):
    """A point inside the polygon: its centroid, else the inside grid point nearest to it."""
    a = np.array(poly, float)
    c = a.mean(axis=0)
    if inside(poly, c):
        return c
    lo, hi = a.min(axis=0), a.max(axis=0)
    best = None
    for x in np.linspace(lo[0], hi[0], 41):
        for y in np.linspace(lo[1], hi[1], 41):
            if inside(poly, (x, y)) and (best is None or np.linalg.norm((x, y) - c) < np.linalg.norm(best - c)):
                best = np.array((x, y))
    return best if best is not None else c


def inside_many(poly, pts):
    """Point-in-polygon of an (n, 2) array (even-odd rule)."""
    a = np.array(poly, float)
    x, y = pts[:, 0:1], pts[:, 1:2]
    x0, y0 = a[:, 0][None, :], a[:, 1][None, :]
    x1, y1 = np.roll(a[:, 0], 1)[None, :], np.roll(a[:, 1], 1)[None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        cross = ((y0 > y) != (y1 > y)) & (x < x0 + (y - y0) * (x1 - x0) / (y1 - y0))
    return cross.sum(axis=1) % 2 == 1


def grid(poly, step=0.1):
    """Sample points inside the polygon, on a step-m grid (at most ~40k)."""
    a = np.array(poly, float)
    lo, hi = a.min(axis=0), a.max(axis=0)
    step = max(step, float(np.sqrt(np.prod(hi - lo) / 40000.0)))
    xs, ys = np.arange(lo[0] + step / 2, hi[0], step), np.arange(lo[1] + step / 2, hi[1], step)
    pts = np.array(np.meshgrid(xs, ys)).reshape(2, -1).T
    return pts[inside_many(poly, pts)] if len(pts) else pts


def best_overlap(poly, candidates):
    """The candidate room sharing most of poly's area: (room, share of poly, IoU)."""
    pts = grid(poly)
    best, share = None, 0.0
    for c in candidates:
        f = float(inside_many(c["poly"], pts).mean()) if len(pts) else 0.0
        if f > share:
            best, share = c, f
    if best is None:
        return None, 0.0, 0.0
    a1, a2 = abs(area(poly)), abs(area(best["poly"]))
    inter = share * a1
    return best, share, inter / max(a1 + a2 - inter, 1e-9)


def area(poly):
    a = np.array(poly, float)
    return 0.5 * float(np.dot(a[:, 0], np.roll(a[:, 1], -1)) - np.dot(a[:, 1], np.roll(a[:, 0], -1)))


def bbox(poly):
    a = np.array(poly, float)
    return a.max(axis=0) - a.min(axis=0)


def elements(report, cls):
    return [e for e in report["elements"] if e["class"] == cls]


def rooms_of(report):
    fr = Frame(report)
    out = []
    for e in elements(report, "room"):
        poly = fr.poly(e["polygon"], e["floor_z"])
        out.append({"id": e["id"], "poly": poly, "area": e["area"], "height": e["height"],
                    "at": interior_point(poly)})
    return out


def walls_of(report):
    fr = Frame(report)
    out = []
    for e in elements(report, "wall"):
        a, b = (fr.to_input([x, y, e["bottom_z"]])[:2] for x, y in e["axis_xy"])
        out.append({"id": e["id"], "mid": 0.5 * (a + b), "length": e["length"],
                    "thickness": e["thickness"], "height": e["height"],
                    "measured": e.get("thickness_measured", False)})
    return out


def openings_of(report, cls):
    return [{"id": e["id"], "at": np.array(e["center"], float), "width": e["width"],
             "height": e["height"]} for e in elements(report, cls)]


def nearest(items, p, key="at"):
    if not items:
        return None, float("inf")
    d = [np.linalg.norm(np.asarray(x[key])[:len(p)] - p[:len(np.asarray(x[key]))]) for x in items]
    k = int(np.argmin(d))
    return items[k], d[k]


def summary(devs, tol):
    """Per-item worst deviation list (None: not found) -> how many, how many
    found and within tol, the largest deviation of those found."""
    found = [d for d in devs if d is not None]
    return {"n": len(devs), "found": len(found), "within": int(sum(d <= tol for d in found)),
            "max_dev_m": round(max(found), 4) if found else None}


def round_trip(a, b, tol):
    """B against A: counts; per element the largest difference of its dimensions
    (walls: length, thickness, height; doors, windows: width, height; rooms:
    footprint box and height) and the offset of its position."""
    counts = {c: [a["element_counts"].get(c, 0), b["element_counts"].get(c, 0)]
              for c in ("wall", "door", "window", "room", "floor", "ceiling")}
    wa, wb = walls_of(a), walls_of(b)
    mids = np.array([w["mid"] for w in wa]) if wa else np.zeros((0, 2))
    lo, hi = (mids.min(axis=0) - 0.5, mids.max(axis=0) + 0.5) if wa else (0, 0)
    # The IFC scenes' simulator puts an outside world around the building:
    # only walls within the original's extent count.
    wb = [w for w in wb if np.all(w["mid"] >= lo) and np.all(w["mid"] <= hi)]
    counts["wall"][1] = len(wb)
    out = {"counts": counts, "walls": [], "doors": [], "windows": [], "rooms": []}
    for w in wa:
        m, d = nearest(wb, w["mid"], "mid")
        dev = None if m is None else max(abs(m[f] - w[f]) for f in ("length", "thickness", "height"))
        out["walls"].append({"id": w["id"], "match": m and m["id"], "dev_m": dev, "offset_m": d})
    for cls in ("door", "window"):
        ob = openings_of(b, cls)
        for o in openings_of(a, cls):
            m, d = nearest(ob, o["at"])
            dev = None if m is None or d > 0.5 else max(abs(m["width"] - o["width"]), abs(m["height"] - o["height"]))
            out[cls + "s"].append({"id": o["id"], "match": m and m["id"], "dev_m": dev, "offset_m": d})
    rb = rooms_of(b)
    for r in rooms_of(a):
        m, share, iou = best_overlap(r["poly"], rb)
        entry = {"id": r["id"], "area": round(r["area"], 3), "match": m and m["id"], "dev_m": None,
                 "share": round(share, 3), "iou": round(iou, 3)}
        if m:
            dims = np.abs(bbox(m["poly"]) - bbox(r["poly"]))
            entry.update(match_area=round(m["area"], 3), dev_m=float(max(dims.max(), abs(m["height"] - r["height"]))))
            entry["shared_with"] = [x["id"] for x in rooms_of(a) if x["id"] != r["id"] and inside(m["poly"], x["at"])]
        out["rooms"].append(entry)
    out["summary"] = {k: summary([x["dev_m"] for x in out[k]], tol) for k in ("walls", "doors", "windows", "rooms")}
    out["summary"]["rooms"]["mean_iou"] = round(float(np.mean([x["iou"] for x in out["rooms"]])), 3) if out["rooms"] else None
    for k in ("walls", "doors", "windows"):
        offsets = [x["offset_m"] for x in out[k] if x["dev_m"] is not None]
        out["summary"][k]["max_offset_m"] = round(max(offsets), 4) if offsets else None
    return out


def scene_walls(scene, storey):
    """Per source wall product: its triangles' axis-aligned box (x, y, z)."""
    v = np.array(scene["vertices"], float).reshape(-1, 3)
    t = np.array(scene["triangles"], int).reshape(-1, 3)
    prod = np.array(scene["triangle_product"], int)
    boxes = []
    for k, p in enumerate(scene["products"]):
        if p.get("role") != "wall" or p.get("storey") != storey:
            continue
        pts = v[t[prod == k].ravel()]
        if len(pts):
            boxes.append((p["name"], pts.min(axis=0), pts.max(axis=0)))
    return boxes


def near_polygon(poly, p, d):
    """p inside poly or within d of its edges."""
    if inside(poly, p):
        return True
    for k in range(len(poly)):
        a, b = np.array(poly[k - 1], float), np.array(poly[k], float)
        t = np.clip(np.dot(p - a, b - a) / max(np.dot(b - a, b - a), 1e-12), 0, 1)
        if np.linalg.norm(a + t * (b - a) - p) <= d:
            return True
    return False


def against_source(scene, storey, a, tol, scanned):
    """A against the source IFC scene's scanned rooms (indices in `scanned`) and
    the doors and windows on their outline (within 0.5 m), and the walls."""
    src_rooms = [r for k, r in enumerate(scene["rooms"]) if r["storey"] == storey and k in scanned]
    ra = rooms_of(a)
    rooms = []
    for r in src_rooms:
        m, share, iou = best_overlap(r["polygon"], ra)
        m = m if share >= 0.5 else None  # the room found: most of its floor in one room
        entry = {"name": r.get("long_name") or r["name"], "area": round(r["area"], 3), "match": m and m["id"],
                 "share": round(share, 3), "iou": round(iou, 3)}
        if m:
            dims = np.abs(bbox(m["poly"]) - bbox(r["polygon"]))
            h = r["ceiling_z"] - r["floor_z"]
            entry.update(match_area=round(m["area"], 3), dev_m=float(max(dims.max(), abs(m["height"] - h))))
        rooms.append(entry)
    merged = {}
    for e in rooms:
        if e["match"]:
            merged.setdefault(e["match"], []).append(e["name"])
    out = {"rooms": rooms, "merged": {k: v for k, v in merged.items() if len(v) > 1}}
    for cls in ("door", "window"):
        oa = openings_of(a, cls)
        lst = []
        for o in scene[cls + "s"]:
            c = np.array(o["center"][:2], float)
            if o["storey"] != storey or not any(near_polygon(r["polygon"], c, 0.5) for r in src_rooms):
                continue
            m, d = nearest(oa, np.array(o["center"], float))
            entry = {"width": round(o["overall_width"], 3), "height": round(o["overall_height"], 3),
                     "match": None, "dev_m": None}
            if m and d <= 0.5:
                entry.update(match=m["id"], dev_m=float(max(abs(m["width"] - o["overall_width"]),
                                                            abs(m["height"] - o["overall_height"]))))
            lst.append(entry)
        out[cls + "s"] = lst
    boxes = scene_walls(scene, storey)
    walls = []
    for w in walls_of(a):
        hits = [(n, lo, hi) for n, lo, hi in boxes
                if np.all(w["mid"] >= lo[:2] - 0.05) and np.all(w["mid"] <= hi[:2] + 0.05)]
        if not hits:
            walls.append({"id": w["id"], "match": None})
            continue
        n, lo, hi = min(hits, key=lambda h: np.prod(h[2][:2] - h[1][:2]))
        size = hi - lo
        thick = float(min(size[0], size[1]))  # axis-aligned walls only
        walls.append({"id": w["id"], "match": n, "thickness": round(w["thickness"], 3),
                      "source_thickness": round(thick, 3), "height": round(w["height"], 3),
                      "source_height": round(float(size[2]), 3),
                      "measured": w["measured"], "dev_thickness_m": abs(w["thickness"] - thick)})
    out["walls"] = walls
    out["summary"] = {
        "rooms": summary([e.get("dev_m") for e in rooms], tol) | {
            "mean_iou": round(float(np.mean([e["iou"] for e in rooms])), 3) if rooms else None},
        "doors": summary([e["dev_m"] for e in out["doors"]], tol),
        "windows": summary([e["dev_m"] for e in out["windows"]], tol),
        # Only measured thicknesses (both faces seen); the others are the default.
        "wall_thickness": summary([e.get("dev_thickness_m") for e in walls if e.get("measured")], tol),
        "floor_area": [round(sum(e["area"] for e in elements(a, "floor")), 3),
                       round(sum(r["area"] for r in src_rooms), 3)],
    }
    return out


def table(rows, tol):
    """The markdown table of the rows file (name, storey, compare.json per line)."""
    def frac(s): return f"{s['within']}/{s['found']}/{s['n']}" + (f" ({s['max_dev_m']:.3f})" if s['max_dev_m'] is not None else "")
    print(f"within {tol * 100:.0f} cm / found / all (largest deviation of the found, m); counts A -> B: walls/doors/windows/rooms")
    print("| scene | web-ifc errors A/B | web-ifc volumes within 1% of report A, B | boundaries A/B | counts A -> B | walls | doors | windows | rooms (IoU) | src rooms (IoU) | src doors | src windows | measured wall thickness | floor m2 A / src rooms |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for line in open(rows):
        name, s, path = line.rstrip("\n").split("\t")
        c = json.load(open(path))
        rt, vs = c["round_trip"], c["vs_source"]
        cnt = rt["counts"]
        counts = "/".join(str(cnt[k][0]) for k in ("wall", "door", "window", "room")) + " -> " + \
                 "/".join(str(cnt[k][1]) for k in ("wall", "door", "window", "room"))
        sm, vm = rt["summary"], vs["summary"]
        wi = c["web_ifc"]
        def vols(r):
            return f"{sum(v['within_1pct'] for k, v in r.items() if k.startswith('IFC'))}/" \
                   f"{sum(v['n'] for k, v in r.items() if k.startswith('IFC'))}"
        vr = c.get("vs_report", {})
        vcell = f"{vols(vr['a'])}, {vols(vr['b'])}" if vr else "-"
        print(f"| {name} s{s} | {wi['a']['errors']}/{wi['b']['errors']} | {vcell} | "
              f"{wi['a']['counts'].get('IFCRELSPACEBOUNDARY', 0)}/{wi['b']['counts'].get('IFCRELSPACEBOUNDARY', 0)} | {counts} | "
              f"{frac(sm['walls'])} | {frac(sm['doors'])} | {frac(sm['windows'])} | {frac(sm['rooms'])} ({sm['rooms']['mean_iou']}) | "
              f"{frac(vm['rooms'])} ({vm['rooms']['mean_iou']}) | "
              f"{frac(vm['doors'])} | {frac(vm['windows'])} | "
              f"{frac(vm['wall_thickness'])} | {vm['floor_area'][0]:.1f} / {vm['floor_area'][1]:.1f} |")


def against_report(report, check):
    """web-ifc's reading of model.ifc against report.json: triangulated volume
    per wall / slab / space within 1 %, door and window overall sizes (m)."""
    by_id = {e["id"]: e for e in report["elements"]}
    vol = {"IFCWALL": [], "IFCSLAB": [], "IFCSPACE": []}
    size_dev = []
    for el in check["elements"]:
        e = by_id.get(el["name"])
        if e is None:
            continue
        t = el["type"]
        if t == "IFCWALL":
            want = (e["length"] * e["height"] - e["opening_area"]) * e["thickness"]
        elif t == "IFCSLAB":
            want = e["area"] * e["thickness"]
        elif t == "IFCSPACE":
            want = e["volume"]
        else:
            if t in ("IFCDOOR", "IFCWINDOW"):
                size_dev.append(max(abs(el["overall_width"] - e["width"]), abs(el["overall_height"] - e["height"])))
            continue
        if want > 0:
            vol[t].append(abs(el["volume"] - want) / want)
    out = {t: {"n": len(v), "within_1pct": sum(x <= 0.01 for x in v), "max_rel": round(max(v), 5) if v else None}
           for t, v in vol.items()}
    out["opening_size_max_dev_m"] = round(max(size_dev), 6) if size_dev else None
    return out


def main():
    if sys.argv[1] == "--table":
        return table(sys.argv[2], float(sys.argv[3]))
    scene_path, storey, a_dir, b_dir, tol = sys.argv[1:6]
    storey, tol = int(storey), float(tol)
    scene = load(scene_path)
    a, b = load(a_dir + "/report.json"), load(b_dir + "/report.json")
    checks = {k: load(d + "/check.json") for k, d in (("a", a_dir), ("b", b_dir))}
    out = {"tolerance_m": tol,
           "web_ifc": {k: {"errors": len(c["errors"]), "counts": c["counts"]} for k, c in checks.items()},
           "round_trip": round_trip(a, b, tol),
           "vs_report": {"a": against_report(a, checks["a"]), "b": against_report(b, checks["b"])}}
    # The scanned source rooms: those of the storey holding one of A's stations
    # (simulate's truth beside A).
    stations = [st["position"][:2] for st in load(a_dir + ".truth.json")["stations"]]
    scanned = {k for k, r in enumerate(scene["rooms"])
               if r["storey"] == storey and any(inside(r["polygon"], p) for p in stations)}
    out["vs_source"] = against_source(scene, storey, a, tol, scanned)
    json.dump(out, sys.stdout, indent=1, default=float)
    print()


if __name__ == "__main__":
    main()
