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

// Where one frame's time went, for benchmarks: rasterize fills it when RasterParams::profile
// points to one, at the cost of a monotonic clock read around each task (about 400 reads for
// sponza at 1920x1080) and two CPU clock reads per thread; the buffers' bits are the same either
// way. A frame runs four stages one after the other, each spread over the threads: their wall
// times add up to the call's. Inside a stage the tasks run in parallel, so the work of each phase
// is the sum over the threads of the monotonic time its tasks took (a thread-time sum; on one
// thread it is the phase's wall time). A thread's CPU clock is not read per task: on a VM it can
// cost microseconds a read, which would distort the short phases. threads_cpu_ms against
// threads_wall_ms tells how much of the thread-time sums was spent preempted.
struct RasterProfile {
    // Wall time, ms. prepare: checks and sizing before the threads start; vertex: until the last
    // vertex chunk is done (includes waking the pool's threads); setup: until the last triangle
    // chunk is set up and binned; merge: the chunks' bins merged, the G-buffer sized; tiles:
    // until the last tile is resolved and the threads have joined.
    double prepare_wall_ms = 0, vertex_wall_ms = 0, setup_wall_ms = 0, merge_wall_ms = 0,
           tiles_wall_ms = 0;
    // Thread-time sums, ms. vertex: transform, outcodes, window positions. setup: clipping,
    // snapping, depth and normal planes, and placing each triangle in the tiles it touches (one
    // loop: the placement runs while the triangle is in registers). bin_sort: each chunk's
    // counting sort of its placed triangles by tile. merge: as the wall time. clear: a tile's
    // depth and record rows to their clear values. scan: edge functions and spans, the depth test,
    // depth and record writes. resolve: records to normals and input triangle indices, the normal
    // writes. wait: threads spinning for an earlier stage to finish.
    double vertex_ms = 0, setup_ms = 0, bin_sort_ms = 0, merge_ms = 0, clear_ms = 0, scan_ms = 0,
           resolve_ms = 0, wait_ms = 0;
    // Sums over the threads of the time each spent in the frame's tasks, by the monotonic clock
    // and by the thread's CPU clock.
    double threads_wall_ms = 0, threads_cpu_ms = 0;
    size_t bin_entries = 0; // (tile, triangle) pairs the tiles visit
    // Set-up records written for the tiles to read back: per vertex (clip position, window
    // position, eye normal or position), per set-up triangle (scan and normal planes), per bin
    // entry. Not counted: the G-buffer and the mesh.
    size_t scratch_bytes = 0;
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
    // When set, rasterize overwrites *profile with the frame's time split (count_coverage
    // ignores it).
    RasterProfile* profile = nullptr;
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
