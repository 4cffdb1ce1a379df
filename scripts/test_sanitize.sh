#!/usr/bin/env bash
# Builds the whole suite with AddressSanitizer + UBSan into build-asan/ and runs it.
# Any finding aborts the test that hit it. Usage: scripts/test_sanitize.sh [ctest args]
# BUILD_DIR (default build-asan) and JOBS override.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build-asan}
JOBS=${JOBS:-$(nproc)}
start=$(date +%s)
# -O1: the usual sanitizer level; the CGAL units compile far faster than at -O3.
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSCAN2BIM_SANITIZE=ON \
  -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g1 -DNDEBUG" >/dev/null
cmake --build "$BUILD_DIR" -j "$JOBS"
built=$(date +%s)
# Leaks are findings too; halt_on_error keeps UBSan reports fatal as well.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS" "$@" || status=$?
end=$(date +%s)
echo "sanitizer suite: $([ $status -eq 0 ] && echo passed || echo FAILED)," \
  "build $((built - start)) s, tests $((end - built)) s"
exit $status
