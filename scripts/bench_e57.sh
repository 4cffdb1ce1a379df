#!/usr/bin/env bash
# Benchmarks reading E57 and PTX: writes simulated multi-station scans with
# the test-only writers (build/tests/formats/formats_scan_file_bench) and
# prints points, scans, read time, M points/s and peak RSS per file.
#
#   scripts/bench_e57.sh [STEP_DEG] [SCANS...]    (default 0.1 deg; 3 and 10 scans)
#
# Files go to ${BENCH_DIR:-/tmp/scan2bim-bench-e57} (0.1 deg, 10 scans: ~50M
# points, ~0.9 GB); the table is also written to $BENCH_DIR/bench_e57.md.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"
TOOL=${SCAN_FILE_BENCH:-build/tests/formats/formats_scan_file_bench}
DIR=${BENCH_DIR:-/tmp/scan2bim-bench-e57}
STEP=${1:-0.1}
shift || true
COUNTS=("$@")
[ ${#COUNTS[@]} -gt 0 ] || COUNTS=(3 10)
[ -x "$TOOL" ] || { echo "bench_e57.sh: $TOOL not built (scripts/build.sh)" >&2; exit 1; }
mkdir -p "$DIR"
OUT=$DIR/bench_e57.md
{
    echo "| file | points | scans | read s | M points/s | peak RSS MB |"
    echo "|---|---:|---:|---:|---:|---:|"
} > "$OUT"
run() {
    local f=$1
    "$TOOL" read "$f" | awk -F'\t' '{printf "| %s | %d | %d | %.2f | %.2f | %d |\n", $1, $2, $3, $4, $5, $6}' >> "$OUT"
}
for n in "${COUNTS[@]}"; do
    f=$DIR/scan_${STEP}deg_${n}.e57
    [ -s "$f" ] || "$TOOL" write "$f" "$STEP" "$n" > /dev/null
    run "$f"
done
f=$DIR/scan_${STEP}deg.ptx
[ -s "$f" ] || "$TOOL" write "$f" "$STEP" > /dev/null
run "$f"
cat "$OUT"
