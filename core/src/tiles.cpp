#include "ssao/core/tiles.h"

#include <algorithm>
#include <cstdint>

namespace ssao {

namespace {

// The bits of x and y interleaved, x in the even ones.
uint64_t morton_key(uint32_t x, uint32_t y) {
    uint64_t k = 0;
    for (int b = 0; b < 32; ++b)
        k |= (uint64_t((x >> b) & 1u) << (2 * b)) | (uint64_t((y >> b) & 1u) << (2 * b + 1));
    return k;
}

} // namespace

std::vector<TileRect> morton_tiles(int width, int height, int tile_width, int tile_height) {
    std::vector<TileRect> tiles;
    if (width <= 0 || height <= 0 || tile_width <= 0 || tile_height <= 0) return tiles;
    const int nx = (width - 1) / tile_width + 1, ny = (height - 1) / tile_height + 1;
    std::vector<std::pair<uint64_t, TileRect>> keyed;
    keyed.reserve(size_t(nx) * size_t(ny));
    for (int ty = 0; ty < ny; ++ty)
        for (int tx = 0; tx < nx; ++tx) {
            const int x0 = tx * tile_width, y0 = ty * tile_height;
            keyed.push_back(
                {morton_key(uint32_t(tx), uint32_t(ty)),
                 {x0, y0, std::min(width, x0 + tile_width), std::min(height, y0 + tile_height)}});
        }
    std::sort(keyed.begin(), keyed.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    tiles.reserve(keyed.size());
    for (const auto& k : keyed) tiles.push_back(k.second);
    return tiles;
}

} // namespace ssao
