#!/usr/bin/env bash
# Installs the dependencies, builds everything and runs the whole test suite.
# SCAN2BIM_SANITIZE_SUITE=1 adds the ASan + UBSan suite (scripts/test_sanitize.sh)
# after it; it is opt-in because its cold build is long on a 2-core machine.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
BUILD_DIR=${BUILD_DIR:-build}
start=$(date +%s)
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "${JOBS:-$(nproc)}"
echo "test suite: passed, $(($(date +%s) - start)) s"
if [ "${SCAN2BIM_SANITIZE_SUITE:-0}" = 1 ]; then
  scripts/test_sanitize.sh
fi
