// The tile kernel, written once against `Lanes` (raster_lanes.h) and included by one translation
// unit per ISA (band_sse41.cpp, band_avx2.cpp, band_avx512.cpp), each of which defines its ISA
// macro first. Everything here has internal linkage (anonymous namespace) and uses only builtins
// and intrinsics, never inline functions of other headers, so code compiled with wider -m flags
// cannot be merged by the linker into the baseline path.
#include "band_resolve.inl"
#include "band_scan.inl"
#include "raster_internal.h"

namespace ssao::raster_detail {
namespace {

// One tile: clear, scan conversion in submission order, resolve. Tiles and rows start on multiples
// of 16 pixels, so aligned blocks never leave a tile's rows (or the row padding of the last tile
// column).
constexpr uint32_t kPrefetch = 6; // triangles

inline void run_band(const BandJob& j) {
    const size_t stride = j.stride;
    const int xe =
        j.tx1 == j.width - 1 ? int(stride) : j.tx1 + 1; // the last column owns the padding
    int64_t t_phase = j.phase_ns ? profile_clock_ns() : 0;
    auto phase_done = [&](int phase) {
        if (!j.phase_ns) return;
        const int64_t t = profile_clock_ns();
        j.phase_ns[phase] += t - t_phase;
        t_phase = t;
    };
    for (int y = j.ty0; y <= j.ty1; ++y) {
        float* d = j.depth + size_t(y) * stride;
        uint32_t* p = j.prim + size_t(y) * stride;
        for (int x = j.tx0; x < xe; ++x) d[x] = 1.0f;
        for (int x = j.tx0; x < xe; ++x) p[x] = kNoRecord;
    }
    phase_done(0);
    // Scan conversion. Until the resolve, prim_id holds the record of the visible set-up triangle
    // (a visibility buffer), so overdraw costs no normal interpolation.
    for (int c = 0; c < j.nchunks; ++c) {
        const ChunkBins& cb = j.chunks[c];
        const uint32_t kb = cb.start[j.tile], ke = cb.start[j.tile + 1];
        for (uint32_t k = kb; k < ke; ++k) {
            // The set-up records are spread over arrays indexed by input triangle: fetch a few
            // triangles ahead, and each triangle's normal plane for the resolve.
            if (k + kPrefetch < ke && cb.entries[k + kPrefetch] < j.ntri) {
                const char* ahead =
                    reinterpret_cast<const char*>(&j.tris[cb.entries[k + kPrefetch]]);
                __builtin_prefetch(ahead);
                __builtin_prefetch(ahead + sizeof(ScanTri) - 1);
            }
            const uint32_t entry = cb.entries[k];
            const ScanTri& t = entry < j.ntri ? j.tris[entry] : cb.overflow[entry - j.ntri];
            const uint32_t record = entry < j.ntri ? entry : entry + cb.overflow_base;
            const char* plane = reinterpret_cast<const char*>(&plane_of(j, record));
            __builtin_prefetch(plane);
            __builtin_prefetch(plane + sizeof(NormalPlane) - 1);
            const TriLanes c(t, record);
            const int x0 = imax(t.bx0, j.tx0), x1 = imin(t.bx1, j.tx1);
            const int y0 = imax(t.by0, j.ty0), y1 = imin(t.by1, j.ty1);
            int wx;
            SmallEdges se;
            if (x0 <= x1 && y0 <= y1 && small_setup(t, x0, x1, y0, wx, se)) {
                small_pair(t, c, se, wx, x0, x1, y0, y1, j.depth, j.prim, stride);
                continue;
            }
            raster_pair(t, j.tx0, j.ty0, j.tx1, j.ty1,
                        [&](int y0, int nrows, int x0, const int32_t* lo, const int32_t* hi,
                            const double* z_row) {
                            for (int k = 0; k < nrows; ++k) {
                                if (lo[k] > hi[k]) continue;
                                const size_t row = size_t(y0 + k) * stride;
                                depth_span(c, z_row[k], x0 + lo[k], x0 + hi[k], j.depth + row,
                                           j.prim + row);
                            }
                        });
        }
    }
    phase_done(1);
    // Resolve: eye normals once per visible pixel, and record -> input triangle.
    for (int y = j.ty0; y <= j.ty1; ++y) resolve_row(j, y, j.tx0, xe);
    phase_done(2);
}

// The coverage count of one tile (count_coverage): how many of its triangles cover each pixel
// centre in front of the far plane, with the same spans as run_band and no depth test.
inline void count_band(const BandJob& j, uint32_t* count, size_t stride) {
    for (int c = 0; c < j.nchunks; ++c) {
        const ChunkBins& cb = j.chunks[c];
        for (uint32_t k = cb.start[j.tile]; k < cb.start[j.tile + 1]; ++k) {
            const uint32_t entry = cb.entries[k];
            const ScanTri& t = entry < j.ntri ? j.tris[entry] : cb.overflow[entry - j.ntri];
            raster_pair(t, j.tx0, j.ty0, j.tx1, j.ty1,
                        [&](int y0, int nrows, int x0, const int32_t* lo, const int32_t* hi,
                            const double* z_row) {
                            for (int k = 0; k < nrows; ++k) {
                                uint32_t* row = count + size_t(y0 + k) * stride;
                                for (int x = x0 + lo[k]; x <= x0 + hi[k]; ++x)
                                    row[x] += window_depth(t, z_row[k], x) < 1.0f;
                            }
                        });
        }
    }
}

} // namespace
} // namespace ssao::raster_detail
