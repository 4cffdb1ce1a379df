#!/usr/bin/env bash
# Builds the libFuzzer harnesses (clang, ASan + UBSan) into build-fuzz/ and runs
# each reader's fuzzer for SECONDS (default 60), seeded with small valid files
# the project writes. Crashing inputs are kept in build-fuzz/crashes/<fuzzer>/.
# Usage: scripts/fuzz.sh [SECONDS] [FUZZER...]; FUZZ_DIR, CLANGXX and JOBS override;
# FUZZ_PARALLEL=N runs N fuzzers at a time (default 1; each is single-threaded).
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-60}
shift || true
FUZZ_DIR=${FUZZ_DIR:-build-fuzz}
CLANGXX=${CLANGXX:-$(command -v clang++-14 || command -v clang++)}
JOBS=${JOBS:-$(nproc)}
FUZZERS=(ply pcd xyz las e57 ptx tiff png pgm config_json config_yaml scene)
[ $# -gt 0 ] && FUZZERS=("$@")
# A cache from another compiler or without the option: CMake would drop the -D's.
cached=$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$FUZZ_DIR/CMakeCache.txt" 2>/dev/null || true)
if ! grep -qs "SCAN2BIM_FUZZ:BOOL=ON" "$FUZZ_DIR/CMakeCache.txt" ||
   [ "$(readlink -f "${cached:-/}")" != "$(readlink -f "$CLANGXX")" ]; then
  rm -rf "$FUZZ_DIR/CMakeCache.txt" "$FUZZ_DIR/CMakeFiles"
elif [ -n "$cached" ]; then
  CLANGXX=$cached  # the same compiler under another name: keep the build
fi
start=$(date +%s)
# The config fuzzers link the stage options from the normal build (BUILD_DIR,
# default build/): its libscan2bim_stages.a, built first (a no-op after scripts/build.sh).
seed_tools=(fuzz_make_seeds)
if [[ " ${FUZZERS[*]} " =~ \ (config_json|config_yaml|scene)\  ]]; then
  seed_tools+=(fuzz_make_config_seeds)
  [ -f "${BUILD_DIR:-build}/build.ninja" ] || cmake -S . -B "${BUILD_DIR:-build}" -G Ninja >/dev/null
  cmake --build "${BUILD_DIR:-build}" -j "$JOBS" --target scan2bim_stages
fi
# -O1 -g1: the usual sanitizer level, and faster to compile than -O2 -g.
cmake -S . -B "$FUZZ_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DSCAN2BIM_FUZZ_STAGES_LIB="$PWD/${BUILD_DIR:-build}/src/stages/libscan2bim_stages.a" \
  -DCMAKE_CXX_COMPILER="$CLANGXX" -DSCAN2BIM_FUZZ=ON -DSCAN2BIM_BUILD_TESTS=OFF >/dev/null
cmake --build "$FUZZ_DIR" -j "$JOBS" --target "${seed_tools[@]}" "${FUZZERS[@]/#/fuzz_}"
echo "fuzz build: $(($(date +%s) - start)) s"
seeds="$FUZZ_DIR/seeds"
rm -rf "$seeds" && "$FUZZ_DIR/tests/fuzz/fuzz_make_seeds" "$seeds"
[ ${#seed_tools[@]} -eq 2 ] && "$FUZZ_DIR/tests/fuzz/fuzz_make_config_seeds" "$seeds" samples
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# One fuzzer; its result line goes to $FUZZ_DIR/fuzz_<name>.result.
run_one() {
  local f=$1 corpus="$FUZZ_DIR/corpus/$1" crashes="$FUZZ_DIR/crashes/$1"
  mkdir -p "$corpus" "$crashes"
  local log="$FUZZ_DIR/fuzz_$f.log" status=0 execs
  # -rss_limit_mb: a reader must not allocate for what a header merely promises;
  # -timeout: an input that takes 20 s is a hang.
  local seed="$seeds/${f/config_/config/}"  # config_json -> config/json
  "$FUZZ_DIR/tests/fuzz/fuzz_$f" "$corpus" "$seed" -max_total_time="$SECONDS_EACH" \
    -rss_limit_mb=2048 -timeout=20 -max_len=65536 -print_final_stats=1 -artifact_prefix="$crashes/" \
    >"$log" 2>&1 || status=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)
  [ -z "$execs" ] && execs=$(grep -oE '#[0-9]+' "$log" | tail -1 | tr -d '#' || true)
  if [ $status -eq 0 ]; then
    echo "fuzz $f: ${execs:-?} executions in ${SECONDS_EACH} s, no crash"
  else
    echo "fuzz $f: FAILED after ${execs:-?} executions (see $log, inputs in $crashes)"
  fi >"$FUZZ_DIR/fuzz_$f.result"
  return $status
}
parallel=${FUZZ_PARALLEL:-1}
failed=0 running=0
for f in "${FUZZERS[@]}"; do
  if [ "$running" -ge "$parallel" ]; then
    wait -n || failed=1
    running=$((running - 1))
  fi
  run_one "$f" &
  running=$((running + 1))
done
while [ "$running" -gt 0 ]; do
  wait -n || failed=1
  running=$((running - 1))
done
# The result lines in the harnesses' order, whatever order they ended in.
for f in "${FUZZERS[@]}"; do cat "$FUZZ_DIR/fuzz_$f.result" 2>/dev/null || echo "fuzz $f: no result"; done
exit $failed
