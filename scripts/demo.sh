#!/usr/bin/env bash
# README command (1): set up, build, and render the bundled default scene (no files needed from
# outside the repository). Writes out/default.* and prints the timings of each pass.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-debian.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
mkdir -p out
build/tool/ssao render scenes/data/default.scene --out out/default --repeat 5
