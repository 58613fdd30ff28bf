// Binning: each set-up chunk places its triangles in the tiles they touch as it sets them up, in
// submission order, then sorts them by tile (stable), so a tile visits its triangles chunk by
// chunk in input order. Placing a triangle is inline here because it runs inside the set-up loop
// while the triangle is still in registers: a second pass over the chunk's triangles costs about
// 13 instructions per triangle more. The sort and the merge of the chunks: binning.cpp.
#pragma once

#include <algorithm>

#include "frame.h"

namespace ssao::raster_detail {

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

// Places set-up triangle `t` (`entry`, see ChunkBins) in the tiles it touches, after begin_bins.
inline void bin_triangle(const Setup& s, const ScanTri& t, uint32_t entry, ChunkOut& out) {
    const int tx_lo = t.bx0 / kTileColumns, tx_hi = t.bx1 / kTileColumns;
    const int ty_lo = t.by0 / kTileRows, ty_hi = t.by1 / kTileRows;
    const bool single = tx_lo == tx_hi && ty_lo == ty_hi;
    // A triangle is binned to the tiles its bounding box overlaps, except those its edges exclude:
    // a long diagonal sliver would otherwise walk every row of every tile under it.
    for (int ty = ty_lo; ty <= ty_hi; ++ty)
        for (int tx = tx_lo; tx <= tx_hi; ++tx)
            if (single || touches_tile(t, tx * kTileColumns, ty * kTileRows,
                                       std::min(s.width, (tx + 1) * kTileColumns) - 1,
                                       std::min(s.height, (ty + 1) * kTileRows) - 1)) {
                const uint32_t tile = uint32_t(ty * s.tiles_x + tx);
                ++out.start[tile + 2];
                out.pairs.push_back((uint64_t(tile) << 32) | entry);
            }
}

// binning.cpp. Empties a chunk's bins for a chunk of `triangles` input triangles.
void begin_bins(const Setup& s, size_t triangles, ChunkOut& out);
// The chunk's placed triangles sorted by tile into out.start and out.entries (ChunkBins).
void finish_bins(const Setup& s, ChunkOut& out);
// After every triangle chunk: errors found by the chunks (throws), the pieces of clipped
// triangles, the statistics.
void merge_chunks(const FrameInputs& in, RasterFrame& f, RasterStats& st);

} // namespace ssao::raster_detail
