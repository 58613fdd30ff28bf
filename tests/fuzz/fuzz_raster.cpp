// libFuzzer target: rasterizer + SSAO + blur on fuzzed triangles, matrices and parameters, at most
// 40 x 40 pixels and 96 triangles so that one input runs in about a millisecond. Checks the
// documented invariants (harness.h): depth in [0, 1], prim_id and depth agree, unit normals,
// count_coverage agrees with the depth buffer, AO in [0, 1], bit-identity over thread counts and
// SIMD paths.
#include <cstdio>
#include <cstdlib>

#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string problem = ssao::fuzz::raster_one_input(data, size);
    if (!problem.empty()) {
        std::fprintf(stderr, "fuzz_raster: %s\n", problem.c_str());
        std::abort();
    }
    return 0;
}
