#!/usr/bin/env bash
# Installs the dependencies, builds, then scans the bundled sample apartment
# with the simulator, converts the scan and scores the result.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
BIN=${BUILD_DIR:-build}/src/app/scan2bim
SCENE=${1:-samples/apartment.json}
OUT=${OUT:-out/$(basename "$SCENE" .json)}
mkdir -p "$OUT"
"$BIN" simulate "$SCENE" -o "$OUT/scan.ply"
"$BIN" convert "$OUT/scan.ply" -o "$OUT/result"
"$BIN" evaluate "$OUT/result" --truth "$OUT/scan.ply"
echo
echo "sample scan:   $OUT/scan.ply (ground truth: $OUT/scan.truth.json)"
echo "conversion:    $OUT/result/ (model.obj + .mtl, model.glb, model.gltf, model.om, model.ifc, labels.ply, labels.las, floorplan_0.svg, report.html, report.json)"
echo "evaluation:    $OUT/result/evaluation.json"
