#!/usr/bin/env bash
# Installs the dependencies, builds everything and runs the whole test suite.
# Opt-in after it (both long on a 2-core machine; .ci/run turns them on):
#   SCAN2BIM_SANITIZE_SUITE=1   the ASan + UBSan suite (scripts/test_sanitize.sh)
#   SCAN2BIM_FUZZ_SECONDS=N     every libFuzzer harness for N s (scripts/fuzz.sh)
# Each prints its result and time; the exit status is non-zero if any failed.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
BUILD_DIR=${BUILD_DIR:-build}
start=$(date +%s)
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "${JOBS:-$(nproc)}"
echo "test suite: passed, $(($(date +%s) - start)) s"
status=0
if [ "${SCAN2BIM_SANITIZE_SUITE:-0}" = 1 ]; then
  BUILD_DIR=build-asan scripts/test_sanitize.sh || status=1
fi
if [ "${SCAN2BIM_FUZZ_SECONDS:-0}" != 0 ]; then
  fuzz_start=$(date +%s) fuzz_status=0
  scripts/fuzz.sh "$SCAN2BIM_FUZZ_SECONDS" || fuzz_status=1
  echo "fuzzers: $([ $fuzz_status -eq 0 ] && echo passed || echo FAILED)," \
    "$(($(date +%s) - fuzz_start)) s including their build"
  [ $fuzz_status -eq 0 ] || status=1
fi
echo "all checks: $([ $status -eq 0 ] && echo passed || echo FAILED), $(($(date +%s) - start)) s after the build"
exit $status
