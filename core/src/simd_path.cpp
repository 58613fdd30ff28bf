#include "ssao/core/simd_path.h"

#include "ssao/core/error.h"

#if defined(__aarch64__)
#include <asm/hwcap.h>
#include <sys/auxv.h>
#endif

namespace ssao {

namespace {
// One probe per architecture, and the order in which `automatic` tries its paths (widest first).
#if defined(__x86_64__)
CpuFeatures probe() {
    CpuFeatures f;
    __builtin_cpu_init();
    f.sse41 = __builtin_cpu_supports("sse4.1");
    f.avx2 = __builtin_cpu_supports("avx2");
    f.avx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
               __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq");
    return f;
}
constexpr SimdPath kAutomaticOrder[] = {SimdPath::avx512, SimdPath::avx2, SimdPath::sse41};
#elif defined(__aarch64__)
CpuFeatures probe() {
    CpuFeatures f;
    f.neon = (getauxval(AT_HWCAP) & HWCAP_ASIMD) != 0;
    return f;
}
constexpr SimdPath kAutomaticOrder[] = {SimdPath::neon};
#else
#error "ssao builds for x86-64 and aarch64 only"
#endif

// The architecture a SIMD path belongs to, nullptr for automatic and scalar.
const char* architecture_of(SimdPath path) {
    switch (path) {
    case SimdPath::sse41:
    case SimdPath::avx2:
    case SimdPath::avx512:
        return "x86-64";
    case SimdPath::neon:
        return "aarch64";
    default:
        return nullptr;
    }
}
#if defined(__x86_64__)
constexpr const char* kThisArchitecture = "x86-64";
#else
constexpr const char* kThisArchitecture = "aarch64";
#endif

constexpr SimdPath kAllPaths[] = {SimdPath::automatic, SimdPath::scalar, SimdPath::sse41,
                                  SimdPath::avx2,      SimdPath::avx512, SimdPath::neon};
} // namespace

const char* to_string(SimdPath path) {
    switch (path) {
    case SimdPath::automatic:
        return "auto";
    case SimdPath::scalar:
        return "scalar";
    case SimdPath::sse41:
        return "sse4.1";
    case SimdPath::avx2:
        return "avx2";
    case SimdPath::avx512:
        return "avx512";
    case SimdPath::neon:
        return "neon";
    }
    return "?";
}

SimdPath parse_simd_path(const std::string& text) {
    for (SimdPath p : kAllPaths)
        if (text == to_string(p)) return p;
    throw Error("unknown SIMD path '" + text +
                "' (expected auto, scalar, sse4.1, avx2, avx512 or neon)");
}

const CpuFeatures& cpu_features() {
    static const CpuFeatures features = probe(); // thread-safe one-time initialization
    return features;
}

bool simd_path_supported(SimdPath path) {
    const CpuFeatures& f = cpu_features();
    switch (path) {
    case SimdPath::automatic:
    case SimdPath::scalar:
        return true;
    case SimdPath::sse41:
        return f.sse41;
    case SimdPath::avx2:
        return f.avx2;
    case SimdPath::avx512:
        return f.avx512;
    case SimdPath::neon:
        return f.neon;
    }
    return false;
}

SimdPath resolve_simd_path(SimdPath requested) {
    if (requested == SimdPath::automatic) {
        for (SimdPath p : kAutomaticOrder)
            if (simd_path_supported(p)) return p;
        return SimdPath::scalar;
    }
    if (!simd_path_supported(requested)) {
        const char* arch = architecture_of(requested);
        const std::string why =
            arch && std::string(arch) != kThisArchitecture
                ? std::string(" (an ") + arch + " path; this is an " + kThisArchitecture + " build)"
                : "";
        throw Error(std::string("SIMD path '") + to_string(requested) +
                    "' is not supported by this CPU" + why);
    }
    return requested;
}

} // namespace ssao
