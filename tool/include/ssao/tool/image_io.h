// Writing buffers as images through OpenImageIO: top row first, atomically.
#pragma once

#include <filesystem>
#include <string>

#include "ssao/core/plane.h"

namespace ssao::io {

// 32-bit float OpenEXR with lossless ZIP compression; 1 or 3 channels (planes in channel order).
void write_exr(const std::filesystem::path& path, const FloatPlane* const* channels, int count);
// 8-bit grey PNG of values clamped to [0, 1], rounded to nearest.
void write_png_grey(const std::filesystem::path& path, const FloatPlane& plane);

// Reads a 1- or 3-channel float EXR (top row first in the file) into planes with row 0 at the
// bottom. Throws ssao::Error naming the file.
int read_exr(const std::filesystem::path& path, FloatPlane* channels, int max_channels);

} // namespace ssao::io
