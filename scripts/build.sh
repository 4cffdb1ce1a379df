#!/usr/bin/env bash
# Configures and builds scan2bim (Release by default) into build/.
# Usage: scripts/build.sh [extra cmake -D options]; BUILD_DIR, BUILD_TYPE and
# SCAN2BIM_WERROR (ON/OFF) override.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
BUILD_TYPE=${BUILD_TYPE:-Release}
JOBS=${JOBS:-$(nproc)}
# SCAN2BIM_WERROR=ON (CI) turns compiler warnings into errors.
extra=()
[ -n "${SCAN2BIM_WERROR:-}" ] && extra+=(-DSCAN2BIM_WERROR="$SCAN2BIM_WERROR")
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE="$BUILD_TYPE" "${extra[@]}" "$@"
cmake --build "$BUILD_DIR" -j "$JOBS"
echo "build: $BUILD_DIR/src/app/scan2bim"
