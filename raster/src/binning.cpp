// Binning: each set-up chunk places its emitted triangles in the tiles they touch, in submission
// order (a stable counting sort by tile), so a tile visits its triangles chunk by chunk in input
// order; then one merge gathers the chunks' bins, clipped pieces and statistics for the tiles.
#include <algorithm>

#include "frame.h"
#include "ssao/core/error.h"

namespace ssao::raster_detail {

namespace {

// Whether any pixel centre of tile [tx0, tx1] x [ty0, ty1] can be inside all three edges: each
// edge function is affine, so its largest value over the tile's centres is at a corner.
inline bool touches_tile(const ScanTri& t, int tx0, int ty0, int tx1, int ty1) {
    for (int i = 0; i < 3; ++i) {
        const int a = (i + 1) % 3, b = (i + 2) % 3;
        const int64_t dx = int64_t(t.x[b]) - t.x[a], dy = int64_t(t.y[b]) - t.y[a];
        // E grows with y when dx > 0 and with x when dy < 0.
        const int64_t px = int64_t(dy < 0 ? tx1 : tx0) * kSubpixel + kSubpixel / 2;
        const int64_t py = int64_t(dx > 0 ? ty1 : ty0) * kSubpixel + kSubpixel / 2;
        if (edge_function(t.x[a], t.y[a], t.x[b], t.y[b], px, py) - int64_t((t.bias >> i) & 1u) < 0)
            return false;
    }
    return true;
}

} // namespace

void bin_chunk(const Setup& s, const RasterFrame& f, ChunkOut& out) {
    const uint32_t ntri = f.ntri;
    std::vector<uint32_t>& start = out.start;
    start.assign(size_t(s.ntiles) + 2, 0); // counts at [tile + 2], then offsets at [tile + 1]
    std::vector<uint64_t>& pairs = out.pairs;
    pairs.clear();
    pairs.reserve(out.emitted_entries.size() + out.emitted_entries.size() / 2);
    for (const uint32_t entry : out.emitted_entries) {
        const ScanTri& t = entry < ntri ? f.tris[entry] : out.overflow[entry - ntri];
        const int tx_lo = t.bx0 / kTileColumns, tx_hi = t.bx1 / kTileColumns;
        const int ty_lo = t.by0 / kTileRows, ty_hi = t.by1 / kTileRows;
        const bool single = tx_lo == tx_hi && ty_lo == ty_hi;
        // A triangle is binned to the tiles its bounding box overlaps, except those its edges
        // exclude: a long diagonal sliver would otherwise walk every row of every tile under it.
        for (int ty = ty_lo; ty <= ty_hi; ++ty)
            for (int tx = tx_lo; tx <= tx_hi; ++tx)
                if (single || touches_tile(t, tx * kTileColumns, ty * kTileRows,
                                           std::min(s.width, (tx + 1) * kTileColumns) - 1,
                                           std::min(s.height, (ty + 1) * kTileRows) - 1)) {
                    const uint32_t tile = uint32_t(ty * s.tiles_x + tx);
                    ++start[tile + 2];
                    pairs.push_back((uint64_t(tile) << 32) | entry);
                }
    }
    // Counting sort by tile, stable: entries of a tile stay in submission order.
    for (int t = 0; t < s.ntiles; ++t) start[t + 2] += start[t + 1];
    out.entries.resize(pairs.size());
    for (uint64_t p : pairs) out.entries[start[(p >> 32) + 1]++] = uint32_t(p);
    start.pop_back(); // now start[tile] .. start[tile + 1]
}

void merge_chunks(const FrameInputs& in, RasterFrame& f, RasterStats& st) {
    const int nchunks = f.nchunks;
    size_t overflow = 0;
    for (int c = 0; c < nchunks; ++c) {
        if (f.chunks[c].bad_index != SIZE_MAX) throw_bad_index(*in.mesh, f.chunks[c].bad_index);
        overflow += f.chunks[c].overflow.size();
    }
    if (in.ntri + overflow >= size_t(kNoRecord))
        throw Error("rasterize: more than 2^32 - 1 triangles after clipping");
    f.bins.resize(size_t(nchunks));
    f.overflow_normals.clear();
    f.overflow_normals.reserve(overflow);
    for (int c = 0; c < nchunks; ++c) {
        ChunkOut& co = f.chunks[c];
        f.bins[c] = {co.start.data(), co.entries.data(), co.overflow.data(),
                     uint32_t(f.overflow_normals.size())};
        f.overflow_normals.insert(f.overflow_normals.end(), co.overflow_normals.begin(),
                                  co.overflow_normals.end());
        st.triangles_dropped += co.counts.dropped;
        st.triangles_culled += co.counts.culled;
        st.triangles_clipped += co.counts.clipped;
        st.triangles_rasterized += co.emitted + co.overflow.size();
    }
}

} // namespace ssao::raster_detail
