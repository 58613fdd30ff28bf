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

# clang disables AVX-512F when -mno-fma follows -mavx512f (its AVX-512F implies FMA; GCC keeps
# both), so ssao/CMakeLists.txt's "-mavx512f;-mno-fma" for ssao_avx512.cpp fails to compile with
# clang. Until that is fixed there, a compiler launcher drops -mno-fma from exactly those command
# lines; -ffp-contract=off still forbids contracting a*b+c into an FMA.
mkdir -p "$build"
launcher="$PWD/$build/clang-avx512-launcher.sh"
cat >"$launcher" <<'LAUNCHER'
#!/usr/bin/env bash
args=("$@")
case " $* " in
  *" -mavx512f "*) args=(); for a in "$@"; do [ "$a" = -mno-fma ] || args+=("$a"); done ;;
esac
exec "${args[@]}"
LAUNCHER
chmod +x "$launcher"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_COMPILER_LAUNCHER="$launcher" \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer" \
  -DSSAO_SANITIZE=ON -DSSAO_BUILD_FUZZERS=ON -DSSAO_BUILD_TESTS=OFF -DSSAO_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j"$jobs" --target $(printf 'fuzz_%s ' "${targets[@]}")

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t"
  artifacts="$build/artifacts/$t"
  mkdir -p "$corpus" "$artifacts"
  echo "=== fuzz_$t for ${seconds}s (corpus $corpus, artifacts $artifacts) ==="
  # -max_len bounds one input (and so one execution); the rasterizer target reads at most a few
  # KiB, mesh files of 64 KiB still parse in milliseconds.
  max_len=65536
  [ "$t" = raster ] && max_len=4096
  log="$build/fuzz_$t.log"
  if nice -n 15 "$build/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=20 \
      -rss_limit_mb=2048 -max_len="$max_len" -print_final_stats=1 \
      -artifact_prefix="$artifacts/" "$corpus" "tests/fuzz/corpus/$t" "tests/fuzz/regressions/$t" \
      >"$log" 2>&1; then
    echo "fuzz_$t: no crash"
  else
    echo "fuzz_$t: FAILED (see $log; the input is under $artifacts/)"
    status=1
  fi
  grep -E '^(stat::|Done|INFO: seed)|ERROR|SUMMARY|fuzz_' "$log" | tail -n 20 || true
done
exit $status
