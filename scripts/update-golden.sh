#!/usr/bin/env bash
# The one deliberate way to change golden expectations; running the tests never does it.
#   1. tests/golden/expected.txt and tests/golden/png/: ssao_golden --update renders every case
#      on the scalar path with 1 thread, refuses to write anything when the fastest path
#      disagrees, and rewrites both; then the whole determinism matrix must pass against them.
#   2. tests/consumer/golden/: the example consumer's goldens, through its ssao_golden_update
#      target against a freshly installed package.
#   3. examples/python/golden/: the Python example project's goldens, through its
#      record_goldens.py --overwrite with the built module.
# The result is a diff to review (the hashes, and the previews where they changed) and commit.
# Build folder: $SSAO_GOLDEN_BUILD (default: build, the README's).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${SSAO_GOLDEN_BUILD:-build}
jobs=$(nproc)

cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"$jobs" --target ssao_golden ssao_cli
"$build"/tests/golden/ssao_golden --update
"$build"/tests/golden/ssao_golden --matrix ||
  { echo "update-golden: the matrix disagrees with the new expectations; do not commit" >&2; exit 1; }

# The consumer's goldens come from the installed tool, as its tests use it (scripts/test.sh).
cmake --build "$build" -j"$jobs"
prefix=$(cd "$build" && pwd)/consumer-prefix
rm -rf "$build"/consumer "$prefix"
cmake --install "$build" --prefix "$prefix" >/dev/null
cmake -S tests/consumer -B "$build"/consumer -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$build"/consumer --target ssao_golden_update

py=$(sed -n 's/^Python3_EXECUTABLE:[A-Z]*=//p' "$build"/CMakeCache.txt)
PYTHONPATH="$build"/python PYTHONDONTWRITEBYTECODE=1 "$py" examples/python/record_goldens.py --overwrite

echo
git --no-pager diff --stat -- tests/golden tests/consumer/golden examples/python/golden
git --no-pager diff -- tests/golden/expected.txt
echo "Review this diff and the changed previews in tests/golden/png/, then commit tests/golden/,"
echo "tests/consumer/golden/ and examples/python/golden/ (git add -f for new .exr files: .gitignore"
echo "ignores *.exr there)."
