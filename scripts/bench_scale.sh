#!/usr/bin/env bash
# Scaling benchmark of `scan2bim convert` on a simulated TLS scan of one IFC
# storey (default Office_A storey 1, 8 stations) at several sizes, each
# converted with sensor origins (PLY) and as bare "x y z" text. Per size and
# variant: wall time, points/s, peak RSS, bytes per input point, CPU use, the
# load average when it started, and every stage's seconds; the last column
# compares the time growth with the point growth from the previous size.
#
#   scripts/bench_scale.sh [--ifc NAME] [--storey N] [SIZES...]   (default 1M 2M 4M)
#
# SIZES are approximate point counts (500k, 1M, 4M, 16M): the TLS angular
# step is chosen from them (points grow with 1/step^2). Data and results go
# to ${BENCH_DIR:-/tmp/scan2bim-bench-scale}; the table is also written to
# $BENCH_DIR/bench_scale.md. IFC_DIR and SCAN2BIM as in scripts/bench_ifc.sh.
set -uo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"

BIN=${SCAN2BIM:-build/src/app/scan2bim}
DIR=${BENCH_DIR:-/tmp/scan2bim-bench-scale}
PY=/usr/bin/python3
if [ -n "${IFC_DIR:-}" ]; then :
elif [ -n "${SCAN2BIM_DATA:-}" ]; then IFC_DIR=$SCAN2BIM_DATA/../ifc
else IFC_DIR=$ROOT/../shared/data/ifc; fi
NAME=Office_A_20110811 STOREY=1 STATIONS=8
# Points of this storey at 0.5 deg and 8 stations, to pick the step per size.
REF_STEP=0.5 REF_POINTS=1963008
SIZES=()
while [ $# -gt 0 ]; do
    case $1 in
        --ifc) NAME=$2; shift ;;
        --storey) STOREY=$2; shift ;;
        -h|--help) sed -n '2,14s/^# \{0,1\}//p' "$0"; exit 0 ;;
        -*) echo "bench_scale.sh: unknown option $1" >&2; exit 2 ;;
        *) SIZES+=("$1") ;;
    esac
    shift
done
[ ${#SIZES[@]} -gt 0 ] || SIZES=(1M 2M 4M)

die() { echo "bench_scale.sh: $*" >&2; exit 1; }
[ -x "$BIN" ] || die "scan2bim binary not found: $BIN (build it with scripts/build.sh or set SCAN2BIM)"
BIN=$(cd "$(dirname "$BIN")" && pwd)/$(basename "$BIN")
[ -x "$PY" ] || die "$PY (Debian python3 with numpy) is required"
[ -x /usr/bin/time ] || die "/usr/bin/time is missing (apt-get install time)"
ifc=$IFC_DIR/$NAME.ifc
[ -f "$ifc" ] || die "no $ifc (set IFC_DIR)"
mkdir -p "$DIR"
json=$DIR/$NAME.scene.json
if [ ! -s "$json" ] || [ "$ifc" -nt "$json" ]; then
    command -v node > /dev/null || die "node is required (scripts/install-deps.sh)"
    echo "== $NAME: exporting the IFC model ..."
    node scripts/ifc_to_scene.mjs "$ifc" -o "$json" 2> "$DIR/$NAME.export.log" \
        || die "export failed (see $DIR/$NAME.export.log)"
fi

# PLY -> "x y z" text (the same points in the same order, no origins).
ply_to_xyz() { "$PY" scripts/ply_to_xyz.py "$1" "$2"; }

to_count() { $PY -c 'import sys; s=sys.argv[1].lower(); m={"k":1e3,"m":1e6}.get(s[-1:],1); print(int(float(s.rstrip("km"))*m))' "$1"; }

RAW=$DIR/rows.tsv
: > "$RAW"
for size in "${SIZES[@]}"; do
    n=$(to_count "$size") || die "bad size '$size'"
    step=$($PY -c "import math; print(f'{$REF_STEP*math.sqrt($REF_POINTS/$n):.4f}')")
    d=$DIR/$size
    mkdir -p "$d"
    echo "== $size: simulating $NAME storey $STOREY (--tls-step-deg $step, $STATIONS stations) ..."
    "$BIN" simulate "$json" -o "$d/tls.ply" --storey "$STOREY" --seed 1 --tls-step-deg "$step" \
        --max-stations "$STATIONS" -q || { echo "   simulate failed"; continue; }
    ply_to_xyz "$d/tls.ply" "$d/tls.xyz"
    for variant in ply xyz; do
        out=$d/out_$variant
        rm -rf "$out"
        load=$(cut -d' ' -f1 /proc/loadavg)
        echo "== $size / $variant: converting (load $load) ..."
        if /usr/bin/time -v -o "$out.time" "$BIN" convert "$d/tls.$variant" -o "$out" -q > "$out.log" 2>&1; then
            printf '%s\t%s\t%s\t%s\t%s\n' "$size" "$variant" "$load" "$out/report.json" "$out.time" >> "$RAW"
        else
            echo "   convert failed (see $out.log)"
        fi
    done
done

$PY - "$RAW" "$DIR/bench_scale.md" <<'PYEOF'
import json, sys
raw, md = sys.argv[1:]
stages = ["read", "frame", "origins", "preprocess", "planes", "classify", "openings", "rooms", "model", "label", "write"]
cols = ["size", "input", "load", "points", "wall s", "points/s", "peak RSS MB", "bytes/point", "CPU s", "cores used"] \
    + [s + " s" for s in stages] + ["time / points growth"]
rows, prev = [], {}
for line in open(raw):
    size, variant, load, rep, tf = line.rstrip("\n").split("\t")
    r = json.load(open(rep))
    tv = dict(l.strip().rsplit(": ", 1) for l in open(tf) if ": " in l)
    h, m, s = (["0", "0"] + tv["Elapsed (wall clock) time (h:mm:ss or m:ss)"].split(":"))[-3:]
    wall = int(h) * 3600 + int(m) * 60 + float(s)
    rss = int(tv["Maximum resident set size (kbytes)"]) * 1024
    cpu = float(tv["User time (seconds)"]) + float(tv["System time (seconds)"])
    pts = r["input"]["points"]
    t = r.get("timings_s", {})
    growth = "-"
    if variant in prev:
        p0, w0 = prev[variant]
        growth = f"{(wall / w0) / (pts / p0):.2f}"
    prev[variant] = (pts, wall)
    label = "PLY + origins" if variant == "ply" else "x y z"
    rows.append([size, label, load, f"{pts:,}", f"{wall:.2f}", f"{pts / wall:,.0f}", f"{rss / 2**20:.0f}",
                 f"{rss / pts:.0f}", f"{cpu:.1f}", f"{cpu / wall:.2f}"]
                + [f"{t[k]:.2f}" if k in t else "-" for k in stages] + [growth])
with open(md, "w") as out:
    out.write("| " + " | ".join(cols) + " |\n|---|---|" + "---:|" * (len(cols) - 2) + "\n")
    for row in rows: out.write("| " + " | ".join(row) + " |\n")
print(open(md).read())
PYEOF
echo "(load: 1-minute load average when the convert started, on $(nproc) cores; bytes/point: peak RSS / input points;"
echo " cores used: CPU time / wall time; time / points growth: (time ratio) / (points ratio) to the previous size, 1.00 = linear;"
echo " stage columns from report.json timings_s; table in $DIR/bench_scale.md)"
