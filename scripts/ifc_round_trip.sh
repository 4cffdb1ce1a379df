#!/usr/bin/env bash
# IFC round trip on the IFC buildings of ../shared/data/ifc, per storey with
# rooms: source IFC -> scene (scripts/ifc_to_scene.mjs) -> simulated TLS scan
# -> convert (A: model.ifc) -> scene imported from A's model.ifc -> simulated
# scan -> convert (B). Both model.ifc files are read by scripts/check_ifc.mjs
# (web-ifc); scripts/ifc_round_trip_compare.py compares B with A (same counts,
# dimensions within TOL_M: walls, doors, windows, rooms) and A with the source
# scene. Prints one row per scene; JSON per scene under $DIR.
#
#   scripts/ifc_round_trip.sh [NAME...]    (NAME: IFC file stem, default all)
#
# TLS_STEP (default 0.5 deg), MAX_STATIONS (8, for the source scan; B has
# one station per room of A), TOL_M (0.02); data and
# results in ${RT_DIR:-/tmp/scan2bim-ifc-round-trip}; IFC_DIR, SCAN2BIM as in
# scripts/bench_ifc.sh.
set -uo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"
BIN=${SCAN2BIM:-build/src/app/scan2bim}
DIR=${RT_DIR:-/tmp/scan2bim-ifc-round-trip}
IFC_DIR=${IFC_DIR:-${SCAN2BIM_DATA:+$SCAN2BIM_DATA/../ifc}}
IFC_DIR=${IFC_DIR:-$ROOT/../shared/data/ifc}
TLS_STEP=${TLS_STEP:-0.5} MAX_STATIONS=${MAX_STATIONS:-8} TOL_M=${TOL_M:-0.02}
PY=/usr/bin/python3
die() { echo "ifc_round_trip.sh: $*" >&2; exit 1; }
[ -x "$BIN" ] || die "scan2bim binary not found: $BIN"
command -v node > /dev/null || die "node is required"
[ -d tools/node/node_modules/web-ifc ] || die "web-ifc is not installed in tools/node (scripts/install-deps.sh)"
[ -d "$IFC_DIR" ] || die "no IFC directory $IFC_DIR"
NAMES=("$@")
if [ ${#NAMES[@]} -eq 0 ]; then for f in "$IFC_DIR"/*.ifc; do NAMES+=("$(basename "$f" .ifc)"); done; fi
mkdir -p "$DIR"

# scan_convert SCENE OUT MAX_STATIONS [--storey N]: TLS scan of the scene (at
# most MAX_STATIONS stations, 0: all), converted into OUT (model.ifc,
# report.json, check.json).
scan_convert() {
    local scene=$1 out=$2 max=$3; shift 3
    rm -rf "$out"; mkdir -p "$out"
    "$BIN" simulate "$scene" -o "$out.ply" --seed 1 -q --tls-step-deg "$TLS_STEP" \
        --max-stations "$max" "$@" > "$out.sim.log" 2>&1 || { echo "   simulate failed ($out.sim.log)"; return 1; }
    "$BIN" convert "$out.ply" -o "$out" -q --formats ifc,json > "$out.log" 2>&1 || { echo "   convert failed ($out.log)"; return 1; }
    node scripts/check_ifc.mjs "$out/model.ifc" > "$out/check.json" 2> "$out/check.log"
    echo "   $(basename "$out"): web-ifc check exit $? ($out/check.json)"
}

ROWS=$DIR/rows.tsv
: > "$ROWS"
for name in "${NAMES[@]}"; do
    ifc=$IFC_DIR/$name.ifc
    src=$DIR/$name.scene.json
    if [ ! -s "$src" ] || [ "$ifc" -nt "$src" ]; then
        node scripts/ifc_to_scene.mjs "$ifc" -o "$src" 2> "$DIR/$name.export.log" || { echo "== $name: export failed"; continue; }
    fi
    mapfile -t storeys < <($PY -c "import json,sys; print('\n'.join(map(str, sorted({r['storey'] for r in json.load(open(sys.argv[1]))['rooms'] if r['storey'] >= 0}))))" "$src")
    for s in "${storeys[@]}"; do
        d=$DIR/$name/s$s
        mkdir -p "$d"
        echo "== $name storey $s"
        scan_convert "$src" "$d/a" "$MAX_STATIONS" --storey "$s" || continue
        node scripts/ifc_to_scene.mjs "$d/a/model.ifc" -o "$d/a.scene.json" 2> "$d/a.import.log" || { echo "   import of A failed"; continue; }
        # B: one station in every room of A (each exported IfcSpace).
        scan_convert "$d/a.scene.json" "$d/b" 0 || continue
        $PY scripts/ifc_round_trip_compare.py "$src" "$s" "$d/a" "$d/b" "$TOL_M" > "$d/compare.json" || { echo "   compare failed"; continue; }
        printf '%s\t%s\t%s\n' "$name" "$s" "$d/compare.json" >> "$ROWS"
    done
done

$PY scripts/ifc_round_trip_compare.py --table "$ROWS" "$TOL_M"
