#!/usr/bin/env bash
# Builds the suite with AddressSanitizer + UBSan into build-asan/ and runs it.
# Any finding aborts the test that hit it. Usage: scripts/test_sanitize.sh [ctest args]
# BUILD_DIR (default build-asan) and JOBS override; SANITIZE_MODULES="formats
# stages ..." builds and runs only those test modules. The tests named in
# scripts/sanitize-skip.txt (the heaviest scenes) are left out unless
# SANITIZE_SKIP is set (to another file, or empty for none).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build-asan}
JOBS=${JOBS:-$(nproc)}
start=$(date +%s)
# -O2 (SANITIZE_OPT overrides): at -O1, the usual sanitizer level, the scene
# tests ran 8-18x slower than Release (stages Frame tests, 2 cores), and
# detect_frame.cc and point_ops.cc alone at -O2 cut two of them by 17% and 37%.
SANITIZE_OPT=${SANITIZE_OPT:--O2}
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSCAN2BIM_SANITIZE=ON \
  -DCMAKE_CXX_FLAGS_RELEASE="$SANITIZE_OPT -g1 -DNDEBUG" >/dev/null
targets=() excluded=() label_filter=()
if [ -n "${SANITIZE_MODULES:-}" ]; then
  modules=$(echo "$SANITIZE_MODULES" | tr ' ,' '||')
  mapfile -t targets < <(ninja -C "$BUILD_DIR" -t targets all |
    grep -oE "^($modules)_[a-z0-9_]+_test:" | tr -d ':' | sort -u)
  # The CLI tests (sim, pipeline, batch) run the scan2bim binary.
  [[ "$modules" =~ sim|pipeline|batch ]] && targets+=(scan2bim)
  # Tests labelled runs_binary (tests/CMakeLists.txt) need it too.
  [[ "$modules" =~ sim|pipeline|batch ]] || label_filter=(-LE runs_binary)
  # Test binaries left unbuilt register a *_NOT_BUILT placeholder test.
  excluded+=(".*_NOT_BUILT")
  echo "sanitizer suite: modules $SANITIZE_MODULES (${#targets[@]} targets)"
fi
cmake --build "$BUILD_DIR" -j "$JOBS" ${targets[@]:+--target "${targets[@]}"}
built=$(date +%s)
skip_file=${SANITIZE_SKIP-scripts/sanitize-skip.txt}
if [ -n "$skip_file" ]; then
  mapfile -t skipped < <(sed 's/#.*//' "$skip_file" | awk 'NF {print $1}')
  echo "sanitizer suite: leaving out ${#skipped[@]} heavy tests ($skip_file)"
  excluded+=("${skipped[@]//./\\.}")
fi
ctest_filter=()
[ ${#excluded[@]} -gt 0 ] && ctest_filter=(-E "^($(IFS='|'; echo "${excluded[*]}"))\$")
# Leaks are findings too; halt_on_error keeps UBSan reports fatal as well.
# The suppressions cover third-party code only (each with its reason).
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1:suppressions=$PWD/scripts/sanitize-asan-suppressions.txt}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1:suppressions=$PWD/scripts/sanitize-ubsan-suppressions.txt}
status=0
log="$BUILD_DIR/ctest_sanitize.log"
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS" ${ctest_filter[@]:+"${ctest_filter[@]}"} \
  ${label_filter[@]:+"${label_filter[@]}"} "$@" \
  2>&1 | tee "$log" || status=$?
summary=$(grep -E "tests passed|tests failed" "$log" | tail -1 || true)
end=$(date +%s)
echo "sanitizer suite: $([ $status -eq 0 ] && echo passed || echo FAILED) (${summary:-no tests})," \
  "build $((built - start)) s, tests $((end - built)) s"
exit $status
