#!/usr/bin/env bash
# The determinism matrix beyond the default build. The default g++ Release build (-O3) runs the
# full matrix in its ctest suite (golden.matrix: threads 1, 2, 3, 8 x SIMD paths scalar, sse4.1, avx2,
# avx512 where the CPU has it, every golden case). This script repeats it in three more builds:
# g++ -O2, g++ -O3 -march=native and clang++ -O2. Each builds only ssao_golden and the libraries
# it links (no tests, benchmarks or GLSL twin), then must reproduce tests/golden/expected.txt in
# every cell and give the same bytes in 100 renders in one process.
#   SSAO_MATRIX_SET=reduced  runs only the reduced case set (for slow machines; default: full)
#   SSAO_MATRIX_ROOT=DIR     where the builds go (default: build-matrix)
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
set_name=${SSAO_MATRIX_SET:-full}
root=${SSAO_MATRIX_ROOT:-build-matrix}

# name | compiler | CMAKE_CXX_FLAGS_RELEASE (replacing CMake's -O3 -DNDEBUG)
builds=(
  "gcc-O2|g++|-O2 -DNDEBUG"
  "gcc-O3-native|g++|-O3 -DNDEBUG -march=native"
  "clang-O2|clang++|-O2 -DNDEBUG"
)
summary=()
failed=0
for b in "${builds[@]}"; do
  IFS='|' read -r name cxx flags <<<"$b"
  dir=$root/$name
  start=$SECONDS
  echo "--- $name: $($cxx --version | head -1), CMAKE_CXX_FLAGS_RELEASE='$flags'"
  mkdir -p "$dir"
  # Build logs are shown only when a step fails (warnings included: the flags have -Wall -Wextra).
  # A failing build does not stop the others: every build's result is in the summary.
  if ! { cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$cxx" \
           -DCMAKE_CXX_FLAGS_RELEASE="$flags" -DSSAO_BUILD_BENCH=OFF -DSSAO_GLSL=OFF &&
         cmake --build "$dir" -j"$jobs" --target ssao_golden; } >"$dir/build.log" 2>&1; then
    cat "$dir/build.log"
    summary+=("$name: FAILED TO BUILD (log above, $dir/build.log)")
    failed=1
    continue
  fi
  built=$SECONDS
  if "$dir"/tests/golden/ssao_golden --matrix --set "$set_name" &&
     "$dir"/tests/golden/ssao_golden --repeat 100 --threads 3 --cases builtin_stairs; then
    summary+=("$name: build $((built - start)) s, matrix + repeat $((SECONDS - built)) s, all equal")
  else
    summary+=("$name: build $((built - start)) s, DIFFERS from tests/golden/expected.txt (above)")
    failed=1
  fi
done
echo
echo "determinism matrix ($set_name case set):"
printf '  %s\n' "${summary[@]}"
exit $failed
