// The in-memory API: mesh + camera -> depth, normals, AO. No file system access.
#pragma once

#include "ssao/ao/ssao.h"
#include "ssao/scenes/camera.h"

namespace ssao {

struct Frame {
    GBuffer gbuffer;
    FloatPlane ao_raw, ao;
    SimdPath path = SimdPath::scalar; // the path that ran
    double raster_ms = 0, ssao_ms = 0, blur_ms = 0;
};

struct FrameHashes {
    uint64_t depth = 0, normal = 0, prim_id = 0, ao_raw = 0, ao = 0;
    bool operator==(const FrameHashes& o) const;
    bool operator!=(const FrameHashes& o) const { return !(*this == o); }
};

// `path` picks the SSAO kernels and the rasterizer's tile kernel of the same ISA (RasterParams::
// path), so one frame runs one instruction set.
Frame render_frame(const Mesh& mesh, const Camera& camera, const SsaoParams& params,
                   SimdPath path = SimdPath::automatic, int threads = 1);
// The same into an existing frame, reusing its buffers (and the workspace) when the size matches:
// for repeated renders and benchmarks.
void render_frame(const Mesh& mesh, const Camera& camera, const SsaoParams& params, SimdPath path,
                  int threads, Frame& frame, SsaoWorkspace& workspace);
FrameHashes hash_frame(const Frame& frame);

// The default radius for a scene: a fixed fraction of its bounding-box diagonal.
float default_radius(const Mesh& mesh);

} // namespace ssao
