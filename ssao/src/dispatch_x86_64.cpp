// The x86-64 build's dispatch (dispatch.h): the scalar references and the SSE4.1, AVX2 and AVX-512
// twins.
#include "dispatch.h"

namespace ssao::detail {
const PathFunctions& path_functions(SimdPath path) {
    switch (resolve_simd_path(path)) {
    case SimdPath::sse41:
        return kSse41Functions;
    case SimdPath::avx2:
        return kAvx2Functions;
    case SimdPath::avx512:
        return kAvx512Functions;
    default:
        return kScalarFunctions;
    }
}
} // namespace ssao::detail
