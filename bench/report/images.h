// Small PNGs for the report: downscaled grey AO panels and an absolute-difference heat map, laid
// side by side in one strip. Written through OpenImageIO, top row first.
#pragma once

#include <filesystem>
#include <vector>

#include "ssao/core/plane.h"

namespace ssao::report {

struct Rgb8 {
    unsigned char r, g, b;
};

// An RGB image, row 0 at the top (file order).
struct Picture {
    int width = 0, height = 0;
    std::vector<Rgb8> pixels;
    Rgb8& at(int x, int y) { return pixels[size_t(y) * size_t(width) + size_t(x)]; }
};

// Box-filtered by `factor` (the remainder columns and rows dropped), row 0 at the top. grey: AO
// in [0, 1] as grey; heat: |a - b| on a black-red-yellow-white ramp saturating at `heat_max`.
Picture grey_panel(const FloatPlane& ao, int factor);
Picture heat_panel(const FloatPlane& a, const FloatPlane& b, int factor, float heat_max);

// Panels left to right, separated by `gap` white columns; all must have the same height.
Picture hstack(const std::vector<Picture>& panels, int gap);

void write_png(const std::filesystem::path& path, const Picture& picture); // throws ssao::Error

} // namespace ssao::report
