#!/usr/bin/env bash
# split -> convert every part (2 at a time: GNU parallel when installed, else
# xargs -P) -> merge, against one convert of the whole cloud; prints wall time
# and peak RSS of every step and the element counts of both models.
# Usage: scripts/bench_split.sh INPUT OUTDIR [split options, e.g. --by tile --tile-m 30]
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-build/src/app/scan2bim}
[ $# -ge 2 ] || { echo "usage: $0 INPUT OUTDIR [split options]" >&2; exit 2; }
in=$1 out=$2; shift 2
mkdir -p "$out"
t() { local name=$1; shift; /usr/bin/time -v -o "$out/$name.time" "$@"; }
row() { printf '%-10s %8s s %8s MB\n' "$1" "$(grep Elapsed "$out/$1.time" | awk '{print $NF}')" \
    "$(($(grep 'Maximum resident' "$out/$1.time" | awk '{print $NF}') / 1024))"; }
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
# A whole convert already in OUTDIR (another split of the same input) is reused.
[ -s "$out/whole/report.json" ] || t whole "$BIN" convert "$in" -o "$out/whole" -q
t split "$BIN" split "$in" -o "$out/parts" -q "$@"
flags=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['convert_flags'])" "$out/parts/parts.json")
start=$(date +%s.%N)
job="$BIN convert $out/parts/{}.ply -o $out/out_{} $flags -q"
names=$(python3 -c "import json,sys; print(' '.join(p['name'] for p in json.load(open(sys.argv[1]))['parts']))" "$out/parts/parts.json")
if command -v parallel > /dev/null; then
    parallel -j 2 "/usr/bin/time -v -o $out/{}.time $job" ::: $names
else
    printf '%s\n' $names | xargs -P 2 -I{} sh -c "/usr/bin/time -v -o $out/{}.time $job"
fi
parts_s=$(echo "$(date +%s.%N) - $start" | bc)
dirs=$(for n in $names; do printf '%s ' "$out/out_$n"; done)
t merge "$BIN" merge $dirs -o "$out/merged" -q
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
for s in whole split $names merge; do row "$s"; done
echo "parts converted in ${parts_s} s (2 at a time)"
python3 - "$out/parts/parts.json" "$out/split.time" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
tv = dict(l.strip().rsplit(": ", 1) for l in open(sys.argv[2]) if ": " in l)
h, mi, s = (["0", "0"] + tv["Elapsed (wall clock) time (h:mm:ss or m:ss)"].split(":"))[-3:]
wall = int(h) * 3600 + int(mi) * 60 + float(s)
rss = int(tv["Maximum resident set size (kbytes)"]) * 1024
n = m["input"]["points"]
print(f"split: {n:,} points, {wall:.2f} s, {n / wall:,.0f} points/s, peak RSS {rss / 2**20:.0f} MB, "
      f"{rss / n:.1f} bytes/point")
PY
python3 - "$out/whole/report.json" "$out/merged/report.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
for c in ("wall", "door", "window", "floor", "ceiling", "room"):
    print(f"{c:8s} whole {a['element_counts'].get(c, 0):4d} merged {b['element_counts'].get(c, 0):4d}")
print("merge:", {k: v for k, v in b["merge"].items() if k != "part_dirs"})
PY
