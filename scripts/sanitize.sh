#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer: builds the test suite and the `ssao` tool with
# SSAO_SANITIZE=ON (g++; -fsanitize=address,undefined, UB is fatal) in build-asan, then runs the
# whole Catch2 suite through ctest under them. Tests tagged [heavy] are skipped here (see
# tests/test_hard_cases.cpp: the 8K frame); everything else runs. The tool is instrumented too,
# so the tests that run it (tests/test_bad_input.cpp) check it as well. The Python module is built
# with the same flags and its pytest suite runs with the sanitizers' runtime preloaded.
#   bash scripts/sanitize.sh            (called by scripts/test.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${SSAO_ASAN_BUILD_DIR:-build-asan}
jobs=${SSAO_JOBS:-$(nproc)}

# -O1 -g1: the optimisation level the sanitizers' documentation recommends, and line tables only
# (a report still names file and line); together they halve the compile time of -O2 -g, which was
# most of this stage.
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DSSAO_SANITIZE=ON -DSSAO_BUILD_TESTS=ON -DSSAO_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j"$jobs" --target ssao_tests ssao_cli
python_built=false
if grep -q '^SSAO_PYTHON_EXECUTABLE:' "$build/CMakeCache.txt"; then
  cmake --build "$build" -j"$jobs" --target ssao_python
  python_built=true
fi

# No suppressions: every report is ours to fix. abort_on_error makes a report fail the test.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:check_initialization_order=1:strict_init_order=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

# ctest has no Catch2 tags: the [heavy] test names become an exclusion pattern.
# (Catch2 2.x exits with the number of tests listed, hence the `|| true`.)
heavy=$({ "$build/tests/ssao_tests" --list-test-names-only "[heavy]" || true; } | sed -e '/^$/d' \
  -e 's/[][\\.^$*+?(){}|]/\\&/g' -e 's/^/^/' -e 's/$/$/' | paste -sd'|' -)
echo "sanitizer run skips [heavy]: ${heavy:-(none)}"
# The golden suite's ctests (golden.*, tool.*; tests/golden/) are the determinism matrix's, not
# this stage's: the Catch2 suite alone runs here.
ctest --test-dir "$build/tests" --output-on-failure -j"$jobs" -E "^(golden|tool)\.${heavy:+|$heavy}"

# The Python module's pytest suite (python/tests) on the instrumented module and tool. The
# interpreter is not instrumented, so the ASan runtime is preloaded, with libstdc++ (ASan finds
# __cxa_throw only in a library loaded before it); what Python itself leaves allocated at exit is
# not ours, hence no leak check in this run only.
if $python_built; then
  py=$(sed -n 's/^SSAO_PYTHON_EXECUTABLE:[A-Z]*=//p' "$build/CMakeCache.txt")
  LD_PRELOAD="$(g++ -print-file-name=libasan.so) $(g++ -print-file-name=libstdc++.so)" \
    ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 PYTHONPATH="$build/python" \
    PYTHONDONTWRITEBYTECODE=1 SSAO_CLI="$build/tool/ssao" \
    SSAO_TEST_OUTPUT_DIR="$build/tests/output/python" \
    "$py" -m pytest -q -p no:cacheprovider python/tests
else
  echo "sanitizer run: the Python module is not configured (pybind11 or NumPy missing)" >&2
  exit 1
fi
