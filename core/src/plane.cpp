#include "ssao/core/plane.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>

#include <sys/mman.h>

namespace ssao {

namespace {
constexpr size_t kRowAlignFloats = 16; // 64 bytes
constexpr size_t kBaseAlign = 64;
constexpr size_t kHugePage = size_t(2) << 20;

struct Fnv1a64 {
    uint64_t h = 0xcbf29ce484222325ull;
    void add(uint32_t word) {
        for (int i = 0; i < 4; ++i) { // little-endian byte order, whatever the host
            h ^= (word >> (8 * i)) & 0xffu;
            h *= 0x100000001b3ull;
        }
    }
};

uint32_t float_bits(float f) {
    uint32_t u;
    std::memcpy(&u, &f, sizeof u);
    return u;
}
} // namespace

template <class T> void Plane<T>::Free::operator()(T* p) const {
    std::free(p);
}

template <class T> Plane<T>::Plane(int width, int height, T fill_value) {
    if (width < 0 || height < 0) throw std::bad_array_new_length();
    width_ = width;
    height_ = height;
    size_t per_row_align = kRowAlignFloats * sizeof(float) / sizeof(T);
    stride_ = (size_t(width) + per_row_align - 1) / per_row_align * per_row_align;
    // One extra aligned row of slack lets a SIMD kernel read a full vector past the last pixel.
    size_t bytes = (stride_ * size_t(height) + per_row_align) * sizeof(T);
    // Large planes go on 2 MiB boundaries and ask for transparent huge pages: SSAO samples land a
    // few hundred rows away from their pixel, and with 4 KiB pages nearly every gathered lane
    // would also miss the TLB.
    const size_t align = bytes >= kHugePage ? kHugePage : kBaseAlign;
    bytes = (bytes + align - 1) / align * align;
    T* p = static_cast<T*>(std::aligned_alloc(align, bytes));
    if (!p) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
    if (align == kHugePage) ::madvise(p, bytes, MADV_HUGEPAGE); // a hint; failure is harmless
#endif
    data_.reset(p);
    fill(fill_value);
    for (size_t i = stride_ * size_t(height); i < bytes / sizeof(T); ++i)
        p[i] = fill_value; // slack
}

template <class T> void Plane<T>::fill(T value) {
    for (int y = 0; y < height_; ++y) {
        T* r = row(y);
        for (size_t x = 0; x < stride_; ++x) r[x] = value;
    }
}

template class Plane<float>;
template class Plane<uint32_t>;

uint64_t hash_planes(const FloatPlane* const* channels, int channel_count) {
    Fnv1a64 fnv;
    if (channel_count <= 0) return fnv.h;
    const int w = channels[0]->width(), h = channels[0]->height();
    for (int y = h - 1; y >= 0; --y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < channel_count; ++c) fnv.add(float_bits(channels[c]->at(x, y)));
    return fnv.h;
}

uint64_t hash_plane(const Plane<uint32_t>& p) {
    Fnv1a64 fnv;
    for (int y = p.height() - 1; y >= 0; --y)
        for (int x = 0; x < p.width(); ++x) fnv.add(p.at(x, y));
    return fnv.h;
}

std::string hash_hex(uint64_t h) {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

} // namespace ssao
