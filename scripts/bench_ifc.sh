#!/usr/bin/env bash
# Benchmarks `scan2bim convert` on simulated scans of the IFC buildings in
# ../shared/data/ifc (exported by scripts/ifc_to_scene.mjs): per building and
# storey with rooms, a TLS scan (PLY with sensor origins), the same points as
# bare "x y z" text, and Kinect room sweeps as "x y z" text; each converted
# under /usr/bin/time -v and scored by `scan2bim evaluate`.
#
#   scripts/bench_ifc.sh [--quick] [--door-state open|closed|mixed] [NAME...]
#                                  (NAME: IFC file stem, default all)
#   scripts/bench_ifc.sh --rescore  (evaluate the outputs of the last run in
#                                  BENCH_DIR again, e.g. after an evaluator change)
#
# Full: TLS 0.5 deg, at most 8 stations per scene; Kinect stride 4, 4 stations.
# --quick: TLS 1 deg, 3 stations; Kinect stride 8, 2 stations (a few minutes).
# --door-state: scan every door in that state (default: as the IFC model has
# them, i.e. open); closed doors are scored like open ones (found or not).
# Data and results go to ${BENCH_DIR:-/tmp/scan2bim-bench-ifc}; the table is
# also written to $BENCH_DIR/bench_ifc.md. IFC_DIR overrides the models'
# directory (default $SCAN2BIM_DATA/../ifc, else ../shared/data/ifc);
# SCAN2BIM overrides the binary (default build/src/app/scan2bim).
set -uo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"

BIN=${SCAN2BIM:-build/src/app/scan2bim}
DIR=${BENCH_DIR:-/tmp/scan2bim-bench-ifc}
PY=/usr/bin/python3
if [ -n "${IFC_DIR:-}" ]; then :
elif [ -n "${SCAN2BIM_DATA:-}" ]; then IFC_DIR=$SCAN2BIM_DATA/../ifc
else IFC_DIR=$ROOT/../shared/data/ifc; fi
QUICK=0
RESCORE=0
DOOR_STATE=
NAMES=()
while [ $# -gt 0 ]; do
    arg=$1; shift
    case $arg in
        --quick) QUICK=1 ;;
        --rescore) RESCORE=1 ;;
        --door-state) DOOR_STATE=${1:-}; shift
            case $DOOR_STATE in open|closed|mixed) ;; *) echo "bench_ifc.sh: --door-state open|closed|mixed" >&2; exit 2 ;; esac ;;
        -h|--help) sed -n '2,21s/^# \{0,1\}//p' "$0"; exit 0 ;;
        -*) echo "bench_ifc.sh: unknown option $arg" >&2; exit 2 ;;
        *) NAMES+=("$arg") ;;
    esac
done
if [ $QUICK = 1 ]; then TLS_STEP=1.0 TLS_MAX=3 KIN_STRIDE=8 KIN_MAX=2
else TLS_STEP=0.5 TLS_MAX=8 KIN_STRIDE=4 KIN_MAX=4; fi

die() { echo "bench_ifc.sh: $*" >&2; exit 1; }
[ -x "$BIN" ] || die "scan2bim binary not found: $BIN (build it with scripts/build.sh or set SCAN2BIM)"
BIN=$(cd "$(dirname "$BIN")" && pwd)/$(basename "$BIN")
[ -x "$PY" ] || die "$PY (Debian python3 with numpy) is required"
[ -x /usr/bin/time ] || die "/usr/bin/time is missing (apt-get install time)"
command -v node > /dev/null || die "node is required (scripts/install-deps.sh)"
[ -d tools/node/node_modules/web-ifc ] || die "web-ifc is not installed in tools/node (scripts/install-deps.sh)"
[ -d "$IFC_DIR" ] || die "no IFC directory $IFC_DIR (set IFC_DIR)"
if [ ${#NAMES[@]} -eq 0 ]; then
    for f in "$IFC_DIR"/*.ifc; do NAMES+=("$(basename "$f" .ifc)"); done
fi
mkdir -p "$DIR"
RAW=$DIR/rows.tsv
if [ $RESCORE = 1 ]; then
    [ -s "$RAW" ] || die "--rescore: no $RAW of an earlier run"
    NAMES=()  # no new scans: score the outputs listed in rows.tsv
    while IFS=$'\t' read -r scene variant ev tf; do
        [ "$ev" = FAILED ] && continue
        out=$(dirname "$ev") src=tls
        case $out in *kinect_out) src=kinect ;; esac
        "$BIN" evaluate "$out" --truth "$(dirname "$out")/$src.ply" -q > "$out.eval.log" 2>&1 \
            || echo "   evaluate failed (see $out.eval.log)"
    done < "$RAW"
else
    : > "$RAW"
fi

# Storeys of a scene holding rooms, one "index<TAB>name" per line.
storeys_with_rooms() {
    $PY - "$1" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
used = sorted({r["storey"] for r in s["rooms"] if r["storey"] >= 0})
for i in used:
    print(f"{i}\t{s['storeys'][i]['name'] or 'storey ' + str(i)}")
EOF
}

# PLY -> "x y z" text (the same points in the same order, no origins).
ply_to_xyz() { "$PY" scripts/ply_to_xyz.py "$1" "$2"; }

# One row: convert INPUT, evaluate against TRUTH_PLY, append the raw values to $RAW.
run_variant() {
    local scene=$1 variant=$2 input=$3 truth=$4 out=$5
    rm -rf "$out"
    echo "== $scene / $variant: converting $(basename "$input") ..."
    if ! /usr/bin/time -v -o "$out.time" "$BIN" convert "$input" -o "$out" -q > "$out.log" 2>&1; then
        echo "   convert failed (see $out.log)"
        printf '%s\t%s\tFAILED\t%s\n' "$scene" "$variant" "$out.time" >> "$RAW"
        return
    fi
    "$BIN" evaluate "$out" --truth "$truth" -q > "$out.eval.log" 2>&1 || echo "   evaluate failed (see $out.eval.log)"
    printf '%s\t%s\t%s\t%s\n' "$scene" "$variant" "$out/evaluation.json" "$out.time" >> "$RAW"
}

for name in "${NAMES[@]}"; do
    ifc=$IFC_DIR/$name.ifc
    [ -f "$ifc" ] || die "no $ifc"
    json=$DIR/$name.scene.json
    if [ ! -s "$json" ] || [ "$ifc" -nt "$json" ] || [ scripts/ifc_to_scene.mjs -nt "$json" ]; then
        echo "== $name: exporting the IFC model ..."
        node scripts/ifc_to_scene.mjs "$ifc" -o "$json" 2> "$DIR/$name.export.log" \
            || { echo "   export failed (see $DIR/$name.export.log)"; continue; }
    fi
    mapfile -t storeys < <(storeys_with_rooms "$json")
    for line in "${storeys[@]}"; do
        idx=${line%%$'\t'*} sname=${line#*$'\t'}
        scene=$name
        [ ${#storeys[@]} -gt 1 ] && scene="$name/$sname"
        d=$DIR/$name/s$idx
        mkdir -p "$d"
        sel=(--storey "$idx" --seed 1 -q)
        [ -n "$DOOR_STATE" ] && sel+=(--door-state "$DOOR_STATE")
        echo "== $scene: simulating TLS ($TLS_STEP deg, <= $TLS_MAX stations) and Kinect (stride $KIN_STRIDE, <= $KIN_MAX) ..."
        "$BIN" simulate "$json" -o "$d/tls.ply" "${sel[@]}" --tls-step-deg "$TLS_STEP" --max-stations "$TLS_MAX" \
            || { echo "   simulate failed"; continue; }
        "$BIN" simulate "$json" -o "$d/kinect.ply" "${sel[@]}" --sensor kinect \
            --kinect-pixel-stride "$KIN_STRIDE" --max-stations "$KIN_MAX" || { echo "   simulate failed"; continue; }
        ply_to_xyz "$d/tls.ply" "$d/tls.xyz"
        ply_to_xyz "$d/kinect.ply" "$d/kinect.xyz"
        run_variant "$scene" "TLS" "$d/tls.ply" "$d/tls.ply" "$d/tls_out"
        run_variant "$scene" "TLS xyz" "$d/tls.xyz" "$d/tls.ply" "$d/tls_xyz_out"
        run_variant "$scene" "Kinect xyz" "$d/kinect.xyz" "$d/kinect.ply" "$d/kinect_out"
    done
done

$PY - "$RAW" "$DIR/bench_ifc.md" <<'EOF'
import json, sys
raw, md = sys.argv[1:]
def wall_s(tf):
    tv = dict(l.strip().rsplit(": ", 1) for l in open(tf) if ": " in l)
    h, m, s = (["0", "0"] + tv["Elapsed (wall clock) time (h:mm:ss or m:ss)"].split(":"))[-3:]
    return int(h) * 3600 + int(m) * 60 + float(s), int(tv["Maximum resident set size (kbytes)"]) / 1024
def get(d, *path):
    for p in path:
        if not isinstance(d, dict) or d.get(p) is None: return None
        d = d[p]
    return d
cols = ["points", "IoU floor", "IoU ceiling", "IoU wall", "doors P", "doors R", "doors R obs",
        "windows P", "windows R", "windows R obs",
        "room pts right", "rooms found", "room area err", "room area err obs", "wall compl.", "wall compl. obs", "wall corr.",
        "convert s", "peak RSS MB"]
rows, values = [], []
for line in open(raw):
    scene, variant, ev, tf = line.rstrip("\n").split("\t")
    if ev == "FAILED":
        rows.append([scene, variant, "convert failed"] + [""] * (len(cols) - 1)); continue
    e = json.load(open(ev)) if ev and __import__("os").path.exists(ev) else {}
    t, rss = wall_s(tf)
    v = {"points": get(e, "points", "count"),
         "IoU floor": get(e, "points", "per_class", "floor", "iou"),
         "IoU ceiling": get(e, "points", "per_class", "ceiling", "iou"),
         "IoU wall": get(e, "points", "per_class", "wall", "iou"),
         "doors P": get(e, "openings", "door", "precision"), "doors R": get(e, "openings", "door", "recall"),
         "doors R obs": get(e, "openings", "door", "recall_observed"),
         "windows P": get(e, "openings", "window", "precision"), "windows R": get(e, "openings", "window", "recall"),
         "windows R obs": get(e, "openings", "window", "recall_observed"),
         "room pts right": get(e, "rooms", "correct_share"),
         "room area err": get(e, "rooms", "median_abs_area_rel_error"),
         "room area err obs": get(e, "rooms", "median_abs_area_rel_error_observed"),
         "wall compl.": get(e, "walls", "completeness"), "wall corr.": get(e, "walls", "correctness"),
         "wall compl. obs": get(e, "walls", "completeness_observed"),
         "convert s": t, "peak RSS MB": rss}
    found, total = get(e, "rooms", "found_count"), get(e, "rooms", "truth_count")
    v["rooms found"] = found / total if found is not None and total else None
    values.append(v)
    def cell(c):
        x = v[c]
        if c == "rooms found": return f"{found}/{total}" if total else "-"
        if x is None: return "-"
        if c == "points": return f"{x:,}"
        if c == "convert s": return f"{x:.1f}"
        if c == "peak RSS MB": return f"{x:.0f}"
        return f"{x:.2f}"
    d, w = get(e, "openings", "door"), get(e, "openings", "window")
    rows.append([scene, variant] + [cell(c) for c in cols])
    rows[-1][2 + cols.index("doors P")] += f" ({d['tp']}/{d['truth_count']})" if d else ""
    rows[-1][2 + cols.index("windows P")] += f" ({w['tp']}/{w['truth_count']})" if w else ""
    for c, o in (("doors R obs", d), ("windows R obs", w)):
        if o and o.get("observed_count") is not None:
            rows[-1][2 + cols.index(c)] += f" ({o['tp_observed']}/{o['observed_count']})"
mean = ["mean", f"{len(values)} runs"]
for c in cols:
    xs = [v[c] for v in values if v[c] is not None]
    fmt = {"convert s": "{:.1f}", "peak RSS MB": "{:.0f}"}.get(c, "{:.2f}")
    mean.append("-" if not xs or c == "points" else fmt.format(sum(xs) / len(xs)))
with open(md, "w") as out:
    out.write("| scene | variant | " + " | ".join(cols) + " |\n")
    out.write("|---|---|" + "---:|" * len(cols) + "\n")
    for r in rows + [mean]: out.write("| " + " | ".join(r) + " |\n")
print(open(md).read())
EOF
echo "(doors / windows P: precision, with matched / truth count; R obs: recall over the openings the scan"
echo " observed (both jambs, or a jamb with the head and sill, seen on the host wall at >= 100 truth points per m2, see eval/observed.h),"
echo " with matched / observed count; rooms found: truth rooms with >= 50% of their"
echo " points in one predicted room / truth rooms seen; mean rooms found = mean share; room area err: median"
echo " |area - truth| / truth over the rooms found, obs: against the observed part (truth floor/ceiling"
echo " points' cells, closed over 0.8 m gaps); wall compl. obs: completeness over the truth wall pieces"
echo " with >= 25 truth points per m2; table in $DIR/bench_ifc.md)"
