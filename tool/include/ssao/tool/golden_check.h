// Bit-exact comparison of images for golden tests: where two buffers first differ and by how
// much. Header-only and free of file I/O, so that it serves the in-memory API (render_frame) as
// well as the tool's `render --check` and the golden suite (tests/golden/).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>

#include "ssao/core/plane.h"

namespace ssao::golden {

// The outcome of comparing an actual image with an expected one, value by value, by bit pattern
// (so -0.0 differs from 0.0, and NaNs differ by payload), which is exactly what the project hash
// sees. Coordinates are IMAGE coordinates: x to the right, y = 0 the TOP row, as in the EXR/PNG
// files and the hash order, not the bottom-up row index of Plane.
struct ImageDiff {
    bool same_shape = true; // same width, height and channel count
    int width = 0, height = 0, channels = 0;
    size_t values = 0;    // values compared
    size_t differing = 0; // values whose bits differ
    // The first differing value in hash order (top row first, left to right, channels in order).
    int first_x = -1, first_y = -1, first_channel = -1;
    double first_actual = 0, first_expected = 0;
    // The largest |actual - expected| among differing values: +inf where exactly one of the two
    // is NaN or they are infinities of opposite sign; 0 when only zero signs or NaN payloads
    // differ. Ties keep the first in hash order.
    double max_difference = 0;
    int max_x = -1, max_y = -1, max_channel = -1;

    bool equal() const { return same_shape && differing == 0; }
};

namespace detail {

inline uint64_t bits_of(float v) {
    uint32_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
}
inline uint64_t bits_of(uint32_t v) {
    return v;
}

inline double difference(double a, double e) {
    const bool na = std::isnan(a), ne = std::isnan(e);
    if (na || ne) return na && ne ? 0.0 : std::numeric_limits<double>::infinity();
    if (a == e) return 0.0; // equal infinities, or zeros of opposite sign
    return std::fabs(a - e);
}

} // namespace detail

// Compares `channels` planes of `actual` with those of `expected` (same order, e.g. nx, ny, nz).
template <class T>
ImageDiff compare_images(const Plane<T>* const* actual, const Plane<T>* const* expected,
                         int channels) {
    ImageDiff d;
    d.channels = channels;
    d.width = actual[0]->width();
    d.height = actual[0]->height();
    for (int c = 0; c < channels; ++c)
        if (actual[c]->width() != d.width || actual[c]->height() != d.height ||
            expected[c]->width() != d.width || expected[c]->height() != d.height)
            d.same_shape = false;
    if (!d.same_shape) return d;
    for (int y = 0; y < d.height; ++y) {
        const int row = d.height - 1 - y; // image row y is the plane's row from the bottom
        for (int x = 0; x < d.width; ++x)
            for (int c = 0; c < channels; ++c) {
                ++d.values;
                const T a = actual[c]->at(x, row), e = expected[c]->at(x, row);
                if (detail::bits_of(a) == detail::bits_of(e)) continue;
                const double diff = detail::difference(double(a), double(e));
                if (d.differing++ == 0) {
                    d.first_x = x, d.first_y = y, d.first_channel = c;
                    d.first_actual = double(a), d.first_expected = double(e);
                    d.max_difference = diff;
                    d.max_x = x, d.max_y = y, d.max_channel = c;
                } else if (diff > d.max_difference) {
                    d.max_difference = diff;
                    d.max_x = x, d.max_y = y, d.max_channel = c;
                }
            }
    }
    return d;
}

template <class T> ImageDiff compare_images(const Plane<T>& actual, const Plane<T>& expected) {
    const Plane<T>* a[1] = {&actual};
    const Plane<T>* e[1] = {&expected};
    return compare_images(a, e, 1);
}

// One line for a failure message: "identical", or the shape mismatch, or the count of
// differing values, the first differing pixel and the largest difference.
inline std::string describe(const ImageDiff& d) {
    char buf[512];
    if (!d.same_shape) return "the images differ in size";
    if (d.equal()) {
        std::snprintf(buf, sizeof buf, "identical (%zu values)", d.values);
        return buf;
    }
    const char* const names[3] = {"x", "y", "z"};
    auto channel = [&](int c) {
        return d.channels == 1 ? std::string() : std::string(" channel ") + names[c % 3];
    };
    std::snprintf(buf, sizeof buf,
                  "%zu of %zu values differ; first differing pixel (%d, %d)%s: actual %.9g, "
                  "expected %.9g; largest difference %.9g at (%d, %d)%s",
                  d.differing, d.values, d.first_x, d.first_y, channel(d.first_channel).c_str(),
                  d.first_actual, d.first_expected, d.max_difference, d.max_x, d.max_y,
                  channel(d.max_channel).c_str());
    return buf;
}

} // namespace ssao::golden
