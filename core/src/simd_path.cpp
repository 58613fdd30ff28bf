#include "ssao/core/simd_path.h"

#include "ssao/core/error.h"

namespace ssao {

namespace {
CpuFeatures probe() {
    CpuFeatures f;
#if defined(__x86_64__) || defined(__i386__)
    __builtin_cpu_init();
    f.sse41 = __builtin_cpu_supports("sse4.1");
    f.avx2 = __builtin_cpu_supports("avx2");
    f.avx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
               __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq");
#endif
    return f;
}

constexpr SimdPath kAllPaths[] = {SimdPath::automatic, SimdPath::scalar, SimdPath::sse41,
                                  SimdPath::avx2, SimdPath::avx512};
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
    }
    return "?";
}

SimdPath parse_simd_path(const std::string& text) {
    for (SimdPath p : kAllPaths)
        if (text == to_string(p)) return p;
    throw Error("unknown SIMD path '" + text + "' (expected auto, scalar, sse4.1, avx2 or avx512)");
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
    }
    return false;
}

SimdPath resolve_simd_path(SimdPath requested) {
    if (requested == SimdPath::automatic) {
        for (SimdPath p : {SimdPath::avx512, SimdPath::avx2, SimdPath::sse41})
            if (simd_path_supported(p)) return p;
        return SimdPath::scalar;
    }
    if (!simd_path_supported(requested))
        throw Error(std::string("SIMD path '") + to_string(requested) +
                    "' is not supported by this CPU");
    return requested;
}

} // namespace ssao
