// The dispatch of the AO and blur kernels: the PathFunctions table of the path that
// resolve_simd_path(path) picks on this CPU (throws ssao::Error for a path it cannot run). One
// definition per architecture, and only the target's is compiled (ssao/CMakeLists.txt):
// dispatch_x86_64.cpp (scalar, sse4.1, avx2, avx512), dispatch_aarch64.cpp (scalar, neon).
#pragma once

#include "path_abi.h"
#include "ssao/core/simd_path.h"

namespace ssao::detail {
const PathFunctions& path_functions(SimdPath path);
} // namespace ssao::detail
