#!/usr/bin/env bash
# README command (2): the whole test suite. Installs what it needs, then runs each stage; any
# failure stops it with a non-zero exit. Stages: the formatting check, the Release build and its
# ctest suite (with the Python module's pytest suite), the installed package with the C++ and
# Python example projects, the determinism matrix, the sanitizers, and the aarch64 build under
# emulation against the same goldens.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-debian.sh
jobs=$(nproc)
stage() { echo; echo "=== $* ==="; }

stage "formatting: every tracked C++ source as .clang-format gives it (clang-format 14)"
# The tracked files in a git checkout; in an unpacked source tree, every source outside build trees.
sources() {
  if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    git ls-files -z '*.cpp' '*.h' '*.inl'
  else
    find . -path './build*' -prune -o \( -name '*.cpp' -o -name '*.h' -o -name '*.inl' \) -print0
  fi
}
sources | xargs -0 clang-format --dry-run --Werror
echo "clang-format: $(sources | tr -cd '\0' | wc -c) files clean"

stage "g++ Release build + full test suite"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs"

stage "installed package + example consumer (tests/consumer: find_package, in-memory API, goldens)"
# cmake --install to a scratch prefix, then tests/consumer configured against it alone.
rm -rf build/consumer build/consumer-prefix
cmake --install build --prefix build/consumer-prefix >/dev/null
cmake -S tests/consumer -B build/consumer -DCMAKE_PREFIX_PATH="$PWD/build/consumer-prefix" >/dev/null
cmake --build build/consumer -j"$jobs"
ctest --test-dir build/consumer --output-on-failure

stage "installed Python module + examples/python (a user's pytest with ssao.testing, the README script)"
# The module's own pytest suite ran above (ctest python.pytest, on the build tree); this runs the
# example project against the package installed to the scratch prefix, with the interpreter the
# module was built for (Debian's /usr/bin/python3, not whatever python3 is first on PATH).
cache_value() { sed -n "s/^$1:[A-Z]*=//p" build/CMakeCache.txt; }
py=$(cache_value Python3_EXECUTABLE)
site="$PWD/build/consumer-prefix/$(cache_value SSAO_PYTHON_INSTALL_DIR)"
[ -n "$py" ] && [ -f "$site/ssao/__init__.py" ] ||
  { echo "test: the Python module was not built or installed (see cmake's 'Python module' line)" >&2; exit 1; }
rm -rf build/python-example && mkdir -p build/python-example
PYTHONPATH="$site" PYTHONDONTWRITEBYTECODE=1 SSAO_TEST_OUTPUT_DIR="$PWD/build/python-example/output" \
  "$py" -m pytest -q -p no:cacheprovider examples/python
PYTHONPATH="$site" "$py" examples/python/render_ao.py ../shared/meshes/sponza.view \
  build/python-example/sponza.ao.png

stage "determinism matrix: g++ -O2, g++ -O3 -march=native, clang++ -O2 (scripts/determinism-matrix.sh)"
bash scripts/determinism-matrix.sh

stage "ASan + UBSan build (g++) + the Catch2 suite under it, [heavy] skipped (scripts/sanitize.sh)"
sanitize_start=$SECONDS
bash scripts/sanitize.sh
echo "sanitizer stage: $((SECONDS - sanitize_start)) s"

stage "aarch64: cross build, golden matrix (scalar, neon x threads 1 2 3 8), failure reports, ssao bench --quick under qemu-user (scripts/test-arm64.sh)"
arm64_start=$SECONDS
bash scripts/test-arm64.sh
echo "arm64 stage: $((SECONDS - arm64_start)) s"
