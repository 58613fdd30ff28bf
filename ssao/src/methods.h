// What compute_ao hands an AO method once the parameters are validated and the view-space pre-pass
// has run: each method turns this into its job and runs its row function from the path's table.
#pragma once

#include "path_abi.h"
#include "ssao/ao/ssao.h"

namespace ssao::detail {

struct MethodInputs {
    const GBuffer& gbuffer;
    const Projection& projection;
    const ViewSpace& view;
    const SsaoParams& params;
    const PathFunctions& path;
    int threads;
};

// seed_method.cpp, horizon_method.cpp
void run_seed_method(const MethodInputs& in, FloatPlane& out, SsaoWorkspace& workspace);
void run_horizon_method(const MethodInputs& in, FloatPlane& out, SsaoWorkspace& workspace);

} // namespace ssao::detail
