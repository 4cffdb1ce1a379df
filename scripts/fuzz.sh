#!/usr/bin/env bash
# Builds the libFuzzer harnesses (clang, ASan + UBSan) into build-fuzz/ and runs
# each reader's fuzzer for SECONDS (default 60), seeded with small valid files
# the project writes. Crashing inputs are kept in build-fuzz/crashes/<fuzzer>/.
# Usage: scripts/fuzz.sh [SECONDS]; FUZZ_DIR, CLANGXX and JOBS override.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-60}
FUZZ_DIR=${FUZZ_DIR:-build-fuzz}
CLANGXX=${CLANGXX:-$(command -v clang++-14 || command -v clang++)}
JOBS=${JOBS:-$(nproc)}
FUZZERS=(ply pcd xyz las tiff png pgm)
# A cache from another compiler or without the option: CMake would drop the -D's.
if ! grep -qs "SCAN2BIM_FUZZ:BOOL=ON" "$FUZZ_DIR/CMakeCache.txt" ||
   ! grep -qs "CMAKE_CXX_COMPILER:[A-Z]*=$CLANGXX\$" "$FUZZ_DIR/CMakeCache.txt"; then
  rm -rf "$FUZZ_DIR/CMakeCache.txt" "$FUZZ_DIR/CMakeFiles"
fi
cmake -S . -B "$FUZZ_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER="$CLANGXX" -DSCAN2BIM_FUZZ=ON -DSCAN2BIM_BUILD_TESTS=OFF >/dev/null
cmake --build "$FUZZ_DIR" -j "$JOBS" --target fuzz_make_seeds "${FUZZERS[@]/#/fuzz_}"
seeds="$FUZZ_DIR/seeds"
rm -rf "$seeds" && "$FUZZ_DIR/tests/fuzz/fuzz_make_seeds" "$seeds"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
failed=0
for f in "${FUZZERS[@]}"; do
  corpus="$FUZZ_DIR/corpus/$f" crashes="$FUZZ_DIR/crashes/$f"
  mkdir -p "$corpus" "$crashes"
  log="$FUZZ_DIR/fuzz_$f.log"
  status=0
  # -rss_limit_mb: a reader must not allocate for what a header merely promises.
  "$FUZZ_DIR/tests/fuzz/fuzz_$f" "$corpus" "$seeds/$f" -max_total_time="$SECONDS_EACH" \
    -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 -artifact_prefix="$crashes/" \
    >"$log" 2>&1 || status=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)
  [ -z "$execs" ] && execs=$(grep -oE '#[0-9]+' "$log" | tail -1 | tr -d '#' || true)
  if [ $status -eq 0 ]; then
    echo "fuzz $f: ${execs:-?} executions in ${SECONDS_EACH} s, no crash"
  else
    echo "fuzz $f: FAILED after ${execs:-?} executions (see $log, inputs in $crashes)"
    failed=1
  fi
done
exit $failed
