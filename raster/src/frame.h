// One frame's state between the rasterizer's stages, and the set-up's entry points: the vertex
// stage and triangle set-up (setup.cpp), binning (binning.h) and the frame orchestration
// (rasterizer.cpp). Used by those translation units only, all built with the same flags; the tile
// kernels see nothing of it but the plain records of raster_internal.h.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <type_traits>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include <glm/glm.hpp>

#include "raster_internal.h"
#include "ssao/raster/rasterizer.h"

namespace ssao::raster_detail {

// Tiles are bands of full rows: a wide triangle is then walked once per row, not once per row and
// tile column, and a band's depth and record rows (1920 x 16 x 8 bytes = 240 KiB) stay in L2 from
// the clear through the resolve. 68 bands at 1080p are plenty for dynamic hand-out to a few
// threads.
constexpr int kTileRows = 16;
static_assert(kTileRows <= kMaxRows, "a tile's rows must fit the row-span arrays");
constexpr int kTileColumns = 2048;
constexpr double kGuardPixels = 16384.0;
constexpr int kMaxViewport = 65536;
// Work items of the frame's parallel region: vertices and triangles per chunk.
constexpr int kTriangleChunk = 2048;
constexpr int kVertexChunk = 8192;

// The viewport and tiling of a frame.
struct Setup {
    int width, height;
    double half_w, half_h;
    double guard_x, guard_y; // guard band in NDC units
    bool cull_backfaces;
    int tiles_x, ntiles;
};

// Edge function of edge a->b at fixed-point point (px, py): twice the signed area of (a, b, p),
// positive when p lies to the left of a->b (inside a counter-clockwise triangle).
inline int64_t edge_function(int64_t ax, int64_t ay, int64_t bx, int64_t by, int64_t px,
                             int64_t py) {
    return (bx - ax) * (py - ay) - (by - ay) * (px - ax);
}

// A vertex in window coordinates: position (double), 1/w, and the position snapped to 1/256 pixel.
struct Projected {
    double xw, yw, wz, inv_w;
    int32_t sx, sy;
};

// Vertex outcodes: bits 0-5 outside one frustum plane, then the reasons a triangle cannot take the
// fast path.
constexpr uint32_t kOutsideMask = 0x3fu;
constexpr uint32_t kNeedsClip = 1u << 6; // behind the near plane or beyond the guard band
constexpr uint32_t kNotFinite = 1u << 7;
constexpr uint32_t kBadW = 1u << 8; // w <= 0 although inside the clip volume (project fails)

struct VertexOut {
    Projected p; // valid when code has none of kNeedsClip, kNotFinite, kBadW
    uint32_t code;
};

// Memory for the set-up records (Slots), which the tiles read by triangle, scattered over
// megabytes: from 2 MiB on it is 2 MiB aligned and asked for transparent huge pages (Linux), as
// the G-buffer's planes are (core/src/plane.cpp), so that those reads do not each need a page walk
// of their own (about 1.5 % of a sponza frame at 1920x1080). `bytes` is rounded up to what was
// allocated. Throws std::bad_alloc; free with std::free.
inline void* scratch_alloc(size_t& bytes) {
    constexpr size_t kHuge = size_t(2) << 20;
    const size_t align = bytes >= kHuge ? kHuge : alignof(std::max_align_t);
    bytes = (bytes + align - 1) / align * align;
    void* p = std::aligned_alloc(align, bytes == 0 ? align : bytes);
    if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (align == kHuge) madvise(p, bytes, MADV_HUGEPAGE); // a hint: failure changes nothing
#endif
    return p;
}

// The vertex stage's output, by vertex.
struct VertexData {
    std::vector<glm::dvec4> clip;
    std::vector<glm::vec3> eye_pos, eye_nrm; // eye_pos only for meshes without normals
    std::vector<VertexOut> out;
};

struct TriangleCounts {
    size_t dropped = 0, culled = 0, clipped = 0;
};

// One chunk of input triangles after set-up: its tiles' entries (see ChunkBins) and the pieces of
// its clipped triangles, which do not fit the one-slot-per-input-triangle arrays.
// Cache-line aligned: chunks are set up by different threads, and neighbours sharing a line (a
// vector's size, a counter) would bounce it between cores on every triangle.
struct alignas(64) ChunkOut {
    std::vector<uint32_t> start, entries;
    std::vector<uint64_t> pairs; // (tile << 32) | entry, in submission order
    std::vector<ScanTri> overflow;
    std::vector<NormalPlane> overflow_normals;
    TriangleCounts counts;
    size_t emitted = 0;          // set-up triangles in the per-input-triangle slots
    size_t bad_index = SIZE_MAX; // first position in mesh.indices that is out of range
};

// An array of trivially copyable records that keeps its memory from frame to frame and never
// initializes it (only binned slots are ever written and read); scratch_alloc's memory.
template <class T> struct Slots {
    static_assert(std::is_trivially_copyable_v<T>, "records are used without construction");
    struct Free {
        void operator()(T* p) const { std::free(p); }
    };
    std::unique_ptr<T, Free> data;
    size_t capacity = 0;
    T* reserve(size_t n) {
        if (n > capacity) {
            data.reset(); // first: a frame that grows never needs the old records
            size_t bytes = n * sizeof(T);
            data.reset(static_cast<T*>(scratch_alloc(bytes)));
            capacity = bytes / sizeof(T);
        }
        return data.get();
    }
};

// One frame's state before scan conversion (not the pipeline's ssao::Frame). Kept in a small pool
// between calls (see FrameLease in rasterizer.cpp): a frame's ~10 MB of set-up records freshly
// allocated would be freshly mapped by the kernel, and those page faults cost as much as the
// set-up itself.
struct RasterFrame {
    Setup s;
    uint32_t ntri = 0;
    Slots<ScanTri> tri_slots;        // by input triangle
    Slots<NormalPlane> normal_slots; // by input triangle
    ScanTri* tris = nullptr;
    NormalPlane* normals = nullptr;
    std::vector<ChunkOut> chunks; // only the first nchunks are in use
    int nchunks = 0;
    std::vector<ChunkBins> bins;               // one per chunk in use
    std::vector<NormalPlane> overflow_normals; // by record - ntri
    VertexData vd;
};

// What the tasks of one frame share (see rasterize): the inputs and the chunking.
struct FrameInputs {
    const Mesh* mesh = nullptr;
    glm::mat3 normal_matrix{1.0f};
    glm::dmat4 view_d{1.0}, projection_d{1.0};
    size_t nv = 0, ntri = 0;
    int vertex_chunks = 0, triangle_chunks = 0;
    bool flat = false;
};

// setup.cpp. Throws ssao::Error for parameters or meshes the rasterizer cannot take.
void check_inputs(const Mesh& mesh, const RasterParams& params);
[[noreturn]] void throw_bad_index(const Mesh& mesh, size_t i);
// Vertex stage, chunk c: transform, outcodes, and the window position of every vertex that needs
// no clipping (each vertex is shared by about six triangles).
void vertex_chunk(const FrameInputs& in, RasterFrame& f, int c);
// Triangle set-up and binning, chunk c (needs every vertex chunk): clipping, snapping and attribute
// planes into the frame's slots and f.chunks[c], each triangle binned as it is set up. When
// `sort_ns` is not null, the nanoseconds of the bins' sort are added to it (RasterProfile).
void setup_chunk(const FrameInputs& in, RasterFrame& f, int c, int64_t* sort_ns = nullptr);

} // namespace ssao::raster_detail
