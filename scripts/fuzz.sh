#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz) with clang, ASan and UBSan, then runs each for SECONDS
# (default 600) at low priority:
#   bash scripts/fuzz.sh [SECONDS] [loaders|raster ...]
# The working corpus grows in build-fuzz/corpus/TARGET (the seeds in tests/fuzz/corpus/TARGET and
# the saved regressions are read, never written). A crash, leak, timeout or broken invariant leaves
# its input in build-fuzz/artifacts/TARGET/ and makes this script fail: copy the input to
# tests/fuzz/regressions/TARGET/ so that the normal test suite replays it.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(loaders raster)
build=${SSAO_FUZZ_BUILD_DIR:-build-fuzz}
jobs=${SSAO_JOBS:-2}

mkdir -p "$build"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer" \
  -DSSAO_SANITIZE=ON -DSSAO_BUILD_FUZZERS=ON -DSSAO_BUILD_TESTS=OFF -DSSAO_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j"$jobs" --target $(printf 'fuzz_%s ' "${targets[@]}")

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# One fuzzer per target, all at once (SSAO_FUZZ_SERIAL=1: one after the other): on this 2-core
# machine the two targets fuzz side by side in the time of one.
run_target() {
  local t=$1 corpus="$build/corpus/$1" artifacts="$build/artifacts/$1" log="$build/fuzz_$1.log"
  mkdir -p "$corpus" "$artifacts"
  # -max_len bounds one input (and so one execution); the rasterizer target reads at most a few
  # KiB, mesh files of 64 KiB still parse in milliseconds.
  local max_len=65536
  [ "$t" = raster ] && max_len=4096
  # libFuzzer exits on a corpus folder that does not exist (git keeps no empty regressions/).
  local inputs=("$corpus") d
  for d in "tests/fuzz/corpus/$t" "tests/fuzz/regressions/$t"; do [ -d "$d" ] && inputs+=("$d"); done
  nice -n 15 "$build/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=20 \
    -rss_limit_mb=2048 -max_len="$max_len" -print_final_stats=1 \
    -artifact_prefix="$artifacts/" "${inputs[@]}" >"$log" 2>&1
}
declare -A pid
for t in "${targets[@]}"; do
  echo "=== fuzz_$t for ${seconds}s (corpus $build/corpus/$t, artifacts $build/artifacts/$t) ==="
  if [ "${SSAO_FUZZ_SERIAL:-0}" = 1 ]; then
    run_target "$t" && pid[$t]=ok || pid[$t]=failed
  else
    run_target "$t" &
    pid[$t]=$!
  fi
done
status=0
for t in "${targets[@]}"; do
  log="$build/fuzz_$t.log"
  result=${pid[$t]}
  if [ "$result" != ok ] && [ "$result" != failed ]; then
    wait "$result" && result=ok || result=failed
  fi
  if [ "$result" = ok ]; then
    echo "fuzz_$t: no crash"
  else
    echo "fuzz_$t: FAILED (see $log; the input is under $build/artifacts/$t/)"
    status=1
  fi
  # Executions, speed, coverage and corpus size, for the record.
  grep -E '^(stat::|Done|INFO: seed)|ERROR|SUMMARY|fuzz_' "$log" | tail -n 20 || true
  grep -E '#[0-9]+.*(DONE|pulse|REDUCE|NEW)' "$log" | tail -n 1 || true
done
exit $status
