#!/usr/bin/env bash
# The aarch64 stage (README, "Determinism"): cross-builds the golden suite, the `ssao` tool and the
# core tests for aarch64 with Debian 12's cross compiler, runs them under qemu-user emulation and
# requires the x86-64 goldens, tests/golden/expected.txt unchanged, bit for bit:
#   1. no fused multiply-add instruction in the project's arm64 code (GCC contracts a * b + c into
#      one on AArch64 unless -ffp-contract=off, even written as NEON vmulq + vaddq);
#   2. the [simd] test of tests/test_core.cpp: the deterministic math on the NEON Lanes against
#      the scalar functions, lane by lane, bit for bit;
#   3. every golden case, all seven buffers, in every cell of threads {1, 2, 3, 8} x {scalar, neon}
#      (ssao_golden --matrix);
#   4. the failure reports (tests/golden/reports_faults_test.cmake, as the x86-64 ctest runs it):
#      a flipped bit in one AO value is named at its pixel, a flipped bit in one expected hash and
#      a stale pinned parameter fail;
#   5. `ssao bench --quick` says VALID (every frame of the standard workload at its expected hash).
# When the goldens fail and an x86-64 build of ssao_golden exists (build/, or $SSAO_X86_GOLDEN),
# the failing cases are rerun against its exact buffers (--dump, --expected-dir), which names the
# first differing pixel of every buffer.
#
# What it installs: the cross compiler and qemu-user-static (amd64 packages; it refuses an install
# that would remove any package), and the arm64 packages of the dependencies, which are downloaded
# by apt into a private cache (its own package lists, arm64 as the only architecture, an empty
# package status) and unpacked into $SSAO_ARM64_BUILD/sysroot, never installed: arm64 -dev packages
# installed next to the amd64 ones would make apt remove those (they are not all Multi-Arch: same).
#
# Environment: SSAO_ARM64_BUILD (build folder, default build-arm64), SSAO_ARM64_CACHE (apt cache,
# default /var/cache/ssao-arm64 as root, else ~/.cache/ssao-arm64), SSAO_ARM64_JOBS (build jobs).
set -euo pipefail
cd "$(dirname "$0")/.."
stage_start=$SECONDS
build=$(realpath -m "${SSAO_ARM64_BUILD:-build-arm64}")
sysroot=$build/sysroot
if [ "$(id -u)" -eq 0 ]; then
  SUDO=""
  cache=${SSAO_ARM64_CACHE:-/var/cache/ssao-arm64}
else
  SUDO=sudo
  cache=${SSAO_ARM64_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/ssao-arm64}
fi
jobs=${SSAO_ARM64_JOBS:-$(nproc)}
step() { echo "--- arm64: $* ($((SECONDS - stage_start)) s)"; }

# --- host packages: the cross compiler and the emulator ------------------------------------------
host_packages=(g++-aarch64-linux-gnu)
command -v qemu-aarch64-static >/dev/null || command -v qemu-aarch64 >/dev/null ||
  host_packages+=(qemu-user-static)
missing=()
for p in "${host_packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  step "installing ${missing[*]}"
  $SUDO apt-get update -qq
  plan=$(apt-get -s install --no-install-recommends "${missing[@]}")
  if grep -q '^Remv' <<<"$plan"; then
    echo "arm64: installing ${missing[*]} would remove packages; refusing:" >&2
    grep '^Remv' <<<"$plan" >&2
    exit 1
  fi
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
qemu=$(command -v qemu-aarch64-static || command -v qemu-aarch64)

# --- arm64 dependencies: downloaded into a private apt cache, unpacked into the sysroot ----------
# What the golden suite, the tool and the Catch2 suite link (no Embree, no EGL: the reference and
# the GLSL twin are not built for aarch64).
arm64_packages=(libopenimageio-dev libopenmesh-dev libtbb-dev libglm-dev libcli11-dev
                nlohmann-json3-dev catch2)
# The private apt state needs no root: it writes only into $cache.
mkdir -p "$cache/lists/partial" "$cache/archives/partial"
[ -e "$cache/status" ] || touch "$cache/status"
apt_arm64=(-o APT::Architecture=arm64 -o APT::Architectures::=arm64
           -o Dir::State::status="$cache/status" -o Dir::State::Lists="$cache/lists"
           -o Dir::Cache="$cache" -o Dir::Cache::archives="$cache/archives"
           -o Debug::NoLocking=1)
# The package lists: fetched when this script has not fetched them in the last day (a stale list
# names files the mirror no longer has). apt dates the files as the mirror does, hence the stamp.
if [ -z "$(find "$cache/lists.stamp" -mmin -1440 2>/dev/null)" ]; then
  step "apt update (arm64 lists in $cache)"
  apt-get "${apt_arm64[@]}" update -qq
  touch "$cache/lists.stamp"
fi
plan=$(apt-get "${apt_arm64[@]}" -s install --no-install-recommends "${arm64_packages[@]}")
# One line per package of the closure, "name version architecture", from apt's lines
# "Inst NAME (VERSION ARCHIVES [ARCH])", some with a trailing "[]".
closure=$(sed -n 's/^Inst \([^ ]*\) (\([^ ]*\) [^[]*\[\([a-z0-9]*\)\]).*$/\1 \2 \3/p' <<<"$plan" | sort)
if [ -z "$closure" ] || [ "$(wc -l <<<"$closure")" -ne "$(grep -c '^Inst ' <<<"$plan")" ]; then
  echo "arm64: could not read apt's plan for the arm64 packages:" >&2
  echo "$plan" >&2
  exit 1
fi
if [ "$(cat "$sysroot/.packages" 2>/dev/null)" != "$closure" ]; then
  step "downloading $(wc -l <<<"$closure") arm64 packages into $cache/archives"
  apt-get "${apt_arm64[@]}" install -y -qq --download-only --no-install-recommends \
    "${arm64_packages[@]}" >/dev/null
  step "unpacking them into $sysroot"
  rm -rf "$sysroot"
  mkdir -p "$sysroot"
  while read -r name version arch; do
    deb="$cache/archives/${name}_${version//:/%3a}_${arch}.deb"
    [ -f "$deb" ] || { echo "arm64: $deb was not downloaded" >&2; exit 1; }
    dpkg-deb -x "$deb" "$sysroot"
  done <<<"$closure"
  # Libraries outside the multiarch folder (update-alternatives' lapack and blas, the few that
  # Debian installs in /usr/lib): a relative link in usr/lib/aarch64-linux-gnu, where the linker
  # (-rpath-link) and the emulated dynamic loader look, as the packages' scripts would arrange.
  multiarch=usr/lib/aarch64-linux-gnu
  (cd "$sysroot" &&
   { find usr/lib -path "$multiarch" -prune -o -name 'lib*.so.*' -print
     find "$multiarch" -mindepth 2 -name 'lib*.so.*'; } |
   while read -r lib; do
     link="$multiarch/$(basename "$lib")"
     [ -e "$link" ] || [ -L "$link" ] || ln -s "$(realpath -s --relative-to="$multiarch" "$lib")" "$link"
   done)
  echo "$closure" >"$sysroot/.packages"
fi
run_arm64() { "$qemu" -L "$sysroot" "$@"; }

# --- the cross build ------------------------------------------------------------------------------
step "configure and build (aarch64-linux-gnu-g++, Release)"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_TOOLCHAIN_FILE="$PWD/cmake/toolchain-aarch64-linux-gnu.cmake" \
      -DSSAO_ARM64_SYSROOT="$sysroot" -DSSAO_GLSL=OFF -DSSAO_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j"$jobs" --target ssao_golden ssao_cli ssao_core_tests
golden=$build/tests/golden/ssao_golden

# 1. No fused multiply-add in our code: every product is rounded before it is added.
step "no fused multiply-add instructions in the project's arm64 code"
fused=0
for lib in "$build"/core/libssao_core.a "$build"/scenes/libssao_scenes.a \
           "$build"/raster/libssao_raster.a "$build"/ssao/libssao_ssao.a; do
  n=$(aarch64-linux-gnu-objdump -d "$lib" | grep -cE $'\t(fmadd|fmsub|fnmadd|fnmsub|fmla|fmls)\t' || true)
  echo "  $(basename "$lib"): $n"
  fused=$((fused + n))
done
[ "$fused" -eq 0 ] || { echo "arm64: $fused fused multiply-add instructions" >&2; exit 1; }

# 2. The lane-by-lane test of the NEON Lanes' deterministic math against the scalar functions.
step "the [simd] test (tests/test_core.cpp) under emulation"
run_arm64 "$build/tests/ssao_core_tests" "[simd]"

# 5 (started first). The benchmark's own check, every frame of its workload at the expected hashes,
# beside the golden suite: half its frames run on one thread, and its times under emulation
# measure nothing.
step "ssao bench --quick, in the background"
run_arm64 "$build/tool/ssao" bench --quick >"$build/bench-quick.log" 2>&1 &
bench_pid=$!
trap 'kill "$bench_pid" 2>/dev/null || true' EXIT

# 3. The golden suite: every case, every buffer, scalar and NEON at 1, 2, 3 and 8 threads.
step "golden suite, every case in every cell (ssao_golden --matrix)"
matrix_start=$SECONDS
set +e
run_arm64 "$golden" --matrix --output-dir "$build/golden-output" | tee "$build/golden-matrix.log"
matrix_rc=${PIPESTATUS[0]}
set -e
echo "golden matrix: $((SECONDS - matrix_start)) s"
if [ "$matrix_rc" -ne 0 ]; then
  failed=$(sed -n 's/^FAIL \([^ :]*\) (.*/\1/p' "$build/golden-matrix.log" | paste -sd, -)
  x86_golden=${SSAO_X86_GOLDEN:-build/tests/golden/ssao_golden}
  if [ -n "$failed" ] && [ -x "$x86_golden" ]; then
    echo "arm64: the goldens differ in $failed; against the exact buffers of $x86_golden:"
    "$x86_golden" --dump "$build/x86-dump" --cases "$failed" >/dev/null
    run_arm64 "$golden" --cases "$failed" --threads 1 --simd scalar \
      --expected-dir "$build/x86-dump" --output-dir "$build/golden-output" || true
  fi
  echo "arm64: the golden suite FAILED on aarch64" >&2
  exit 1
fi

# 4. The suite fails, and says where, on aarch64 too.
step "failure reports (tests/golden/reports_faults_test.cmake)"
cmake -DGOLDEN="$qemu;-L;$sysroot;$golden" -DWORK="$build/reports_faults" \
      -P tests/golden/reports_faults_test.cmake

step "waiting for ssao bench --quick"
bench_rc=0
wait "$bench_pid" || bench_rc=$?
trap - EXIT
cat "$build/bench-quick.log"
if [ "$bench_rc" -ne 0 ] || ! grep -q '^VALID' "$build/bench-quick.log"; then
  echo "arm64: ssao bench --quick is not VALID (exit $bench_rc)" >&2
  exit 1
fi

# Wall time depends on what else the machine runs; the CPU time of the stage's processes does not.
times >"$build/stage-times.txt" # in this shell: a subshell's `times` would not count the children
echo "arm64 stage passed: $((SECONDS - stage_start)) s wall; CPU (user, system) of its processes:" \
     "$(tail -n 1 "$build/stage-times.txt"); load average $(cut -d ' ' -f 1-3 /proc/loadavg)"
