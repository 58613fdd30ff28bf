// The G-buffer pass: depth, eye-space normals and primitive IDs, as OpenGL would leave them.
#pragma once

#include <cstdint>

#include <glm/mat4x4.hpp>

#include "ssao/core/plane.h"
#include "ssao/core/simd_path.h"
#include "ssao/scenes/mesh.h"

namespace ssao {

constexpr uint32_t kNoPrimitive = 0xffffffffu;

struct GBuffer {
    FloatPlane depth;        // window depth in [0, 1] (glDepthRange(0, 1)), cleared to 1.0
    FloatPlane nx, ny, nz;   // eye-space unit normals; (0, 0, 0) where depth is 1.0
    Plane<uint32_t> prim_id; // index of the visible input triangle, or kNoPrimitive

    int width() const { return depth.width(); }
    int height() const { return depth.height(); }
};

struct RasterParams {
    int width = 0, height = 0;
    int threads = 1; // 1 = serial, no pool
    bool cull_backfaces = false;
    // The tile kernel's instruction set. automatic: the widest this CPU has; scalar runs the
    // baseline kernel, as the rasterizer has no scalar kernel (sse41 on x86-64, which also has
    // avx2 and avx512; neon on aarch64, its only one). All give the same bits. A path this CPU
    // lacks throws ssao::Error (resolve_simd_path).
    SimdPath path = SimdPath::automatic;
};

struct RasterStats {
    size_t triangles_in = 0;
    size_t triangles_dropped = 0;    // degenerate, zero area or non-finite
    size_t triangles_culled = 0;     // back faces (when culling) and fully outside the frustum
    size_t triangles_clipped = 0;    // crossed the near plane or the guard band
    size_t triangles_rasterized = 0; // after clipping
    double setup_ms = 0, raster_ms = 0, resolve_ms = 0; // raster_ms includes the resolve (fused per
                                                        // tile); resolve_ms stays 0
    // The tile kernel that ran: sse41, avx2, avx512 or neon (resolve_raster_path of
    // RasterParams::path).
    SimdPath path = SimdPath::automatic;
};

// The tile kernel that `requested` runs here: the widest for automatic, the baseline (sse41 on
// x86-64, neon on aarch64) for scalar, else `requested` itself. Throws ssao::Error when this CPU
// lacks it.
SimdPath resolve_raster_path(SimdPath requested);

// Renders `mesh` (world space) with view and projection matrices (glm conventions). Depth test
// LESS, top-left fill rule, pixel centres at (x + 0.5, y + 0.5), vertex
// positions snapped to 1/256 pixel. Bit-identical for every thread count.
// Throws ssao::Error for sizes outside [1, 65536] or an index out of range.
GBuffer rasterize(const Mesh& mesh, const glm::mat4& view, const glm::mat4& projection,
                  const RasterParams& params, RasterStats* stats = nullptr);

// The same into an existing G-buffer, reusing its memory when the size matches (for repeated
// frames). Every pixel of every plane is rewritten.
void rasterize(const Mesh& mesh, const glm::mat4& view, const glm::mat4& projection,
               const RasterParams& params, GBuffer& out, RasterStats* stats = nullptr);

// Test hook: how many triangles cover each pixel centre, ignoring depth (the same set-up, clipping
// and fill rule as rasterize). A closed mesh must give exactly 1 inside its silhouette. Always
// counts with the baseline kernel (params.path is checked, not used).
Plane<uint32_t> count_coverage(const Mesh& mesh, const glm::mat4& view, const glm::mat4& projection,
                               const RasterParams& params, RasterStats* stats = nullptr);

} // namespace ssao
