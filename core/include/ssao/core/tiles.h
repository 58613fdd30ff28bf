// Screen tiles in Morton (Z) order: consecutive tiles neighbour in both directions, so kernels
// whose reads reach around each pixel (SSAO samples, horizon steps) find the texels of the tile
// before still in the caches. The order changes where work goes, never a value.
#pragma once

#include <vector>

namespace ssao {

struct TileRect {
    int x0, y0, x1, y1; // pixels [x0, x1) x [y0, y1)
};

// The tiles of tile_width x tile_height (clipped at the right and top edges) that cover a
// width x height image, in Morton order of their tile coordinates. Both sizes must be >= 1.
std::vector<TileRect> morton_tiles(int width, int height, int tile_width, int tile_height);

} // namespace ssao
