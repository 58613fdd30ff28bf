// The instruction-set paths of the SIMD kernels, and the one CPUID probe that every module asks.
#pragma once

#include <string>

namespace ssao {

// Every path gives the scalar reference's bits; they differ in speed only. sse41, avx2 and avx512
// exist in x86-64 builds only, neon in aarch64 builds only: elsewhere they are "not supported".
enum class SimdPath { automatic, scalar, sse41, avx2, avx512, neon };

// "auto", "scalar", "sse4.1", "avx2", "avx512", "neon": the one spelling used by every tool and
// report, on every architecture.
const char* to_string(SimdPath path);
SimdPath parse_simd_path(const std::string& text); // throws ssao::Error naming the accepted names

// What this CPU can run, probed once per process: CPUID on x86-64, the auxiliary vector on
// aarch64. avx512 means F, VL, BW and DQ together (what the rasterizer's tile kernel uses; the AO
// kernels need F only, but one answer keeps `auto` the same path for both). neon is Advanced SIMD
// (ASIMD), which every AArch64 Linux system has.
struct CpuFeatures {
    bool sse41 = false, avx2 = false, avx512 = false;
    bool neon = false;
};
const CpuFeatures& cpu_features();

bool simd_path_supported(SimdPath path);
// The path `automatic` picks here (the widest supported: avx512, avx2, sse4.1 on x86-64, neon on
// aarch64, else scalar), or `requested` itself; throws
// ssao::Error when the CPU cannot run it.
SimdPath resolve_simd_path(SimdPath requested);

} // namespace ssao
