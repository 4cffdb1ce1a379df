#!/usr/bin/env bash
# Installs the built tree into a temporary prefix, builds samples/cpp_api
# against it with find_package(scan2bim) and runs it on a simulated scan of
# samples/room.json; its element counts must equal those of the installed
# `scan2bim convert` on the same scan. Also checks that no private dependency
# (CGAL, OpenMesh, tinygltf) reaches the example's compile line.
# Usage: scripts/test_install.sh (after scripts/build.sh; BUILD_DIR overrides).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
work=$(mktemp -d "${TMPDIR:-/tmp}/scan2bim-install.XXXXXX")
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
start=$(date +%s)

cmake --install "$BUILD_DIR" --prefix "$prefix" >"$work/install.log"
test -f "$prefix/lib/cmake/scan2bim/scan2bimConfig.cmake"
test -f "$prefix/include/scan2bim/version.h"

cmake -S samples/cpp_api -B "$work/sample" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >"$work/configure.log"
if grep -Eiq 'cgal|openmesh|tinygltf' "$work/sample/compile_commands.json"; then
  echo "test_install: a private dependency is on the example's compile line:" >&2
  cat "$work/sample/compile_commands.json" >&2
  exit 1
fi
cmake --build "$work/sample" >"$work/build.log" || { cat "$work/build.log" >&2; exit 1; }

scan2bim=$prefix/bin/scan2bim
"$scan2bim" simulate samples/room.json -o "$work/room.ply" --tls-step-deg 0.5 -q
"$work/sample/convert_cloud" "$work/room.ply" "$work/api" | tee "$work/api.txt"
"$scan2bim" convert "$work/room.ply" -o "$work/cli" --formats json -q
for f in model.obj model.glb labels.ply report.json; do
  test -s "$work/api/$f" || { echo "test_install: $f not written" >&2; exit 1; }
done
python3 - "$work/api/report.json" "$work/cli/report.json" <<'PY'
import json, sys
api, cli = (json.load(open(p))["element_counts"] for p in sys.argv[1:3])
if api != cli or api.get("wall", 0) < 4 or api.get("floor", 0) < 1:
    sys.exit(f"test_install: element counts differ or are implausible: {api} vs {cli}")
PY
echo "test_install: passed, $(($(date +%s) - start)) s"
