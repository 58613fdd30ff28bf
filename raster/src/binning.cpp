// Binning, per chunk: the stable counting sort of the triangles placed by bin_triangle
// (binning.h), then the merge of all chunks' bins for the tiles.
#include "binning.h"
#include "ssao/core/error.h"

namespace ssao::raster_detail {

void begin_bins(const Setup& s, size_t triangles, ChunkOut& out) {
    out.start.assign(size_t(s.ntiles) + 2, 0); // counts at [tile + 2], then offsets at [tile + 1]
    out.pairs.clear();
    out.pairs.reserve(triangles + triangles / 2);
}

void finish_bins(const Setup& s, ChunkOut& out) {
    // Counting sort by tile, stable: entries of a tile stay in submission order.
    std::vector<uint32_t>& st = out.start;
    for (int t = 0; t < s.ntiles; ++t) st[t + 2] += st[t + 1];
    out.entries.resize(out.pairs.size());
    for (uint64_t p : out.pairs) out.entries[st[(p >> 32) + 1]++] = uint32_t(p);
    st.pop_back(); // now st[tile] .. st[tile + 1]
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
