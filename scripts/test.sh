#!/usr/bin/env bash
# README command (2): the whole test suite. Installs what it needs, then runs each stage; any
# failure stops it with a non-zero exit. Stages: the Release build and its ctest suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-debian.sh
jobs=$(nproc)
stage() { echo; echo "=== $* ==="; }

stage "g++ Release build + full test suite"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs"
