// The aarch64 build's dispatch (dispatch.h): the scalar references and the NEON twins.
#include "dispatch.h"

namespace ssao::detail {
const PathFunctions& path_functions(SimdPath path) {
    switch (resolve_simd_path(path)) {
    case SimdPath::neon:
        return kNeonFunctions;
    default:
        return kScalarFunctions;
    }
}
} // namespace ssao::detail
