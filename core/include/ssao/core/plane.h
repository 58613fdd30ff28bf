// Planar float images with aligned rows (structure of arrays), shared by scalar and SIMD kernels.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

namespace ssao {

// Rows are padded to a multiple of 16 floats (64 bytes) and the base is 64-byte aligned, so every
// row starts on a cache line and a SIMD kernel may load (not use) up to 15 floats past the width.
// Row 0 is the BOTTOM row, as in OpenGL; files and hashes are written top row first.
template <class T> class Plane {
  public:
    Plane() = default;
    Plane(int width, int height, T fill = T{});

    int width() const { return width_; }
    int height() const { return height_; }
    size_t stride() const { return stride_; } // elements per row
    // Keeps the allocation when the size is unchanged (contents are then left as they were):
    // reusing buffers frame to frame avoids page faults, which cost more than the pass itself.
    void resize(int width, int height) {
        if (width != width_ || height != height_) *this = Plane(width, height);
    }
    T* row(int y) { return data_.get() + size_t(y) * stride_; }
    const T* row(int y) const { return data_.get() + size_t(y) * stride_; }
    T& at(int x, int y) { return row(y)[x]; }
    const T& at(int x, int y) const { return row(y)[x]; }
    T* data() { return data_.get(); }
    const T* data() const { return data_.get(); }
    void fill(T value);
    size_t bytes() const { return stride_ * size_t(height_) * sizeof(T); }

  private:
    struct Free {
        void operator()(T* p) const;
    };
    int width_ = 0, height_ = 0;
    size_t stride_ = 0;
    std::unique_ptr<T[], Free> data_;
};

extern template class Plane<float>;
extern template class Plane<uint32_t>;

using FloatPlane = Plane<float>;

// The project's one hash: 64-bit FNV-1a over the little-endian bytes of the values, top row first,
// left to right, and for multi-channel images the channels of one pixel in the order given (normal:
// x, y, z). No row padding is hashed. Values are hashed by bit pattern (so -0.0 != 0.0).
uint64_t hash_planes(const FloatPlane* const* channels, int channel_count);
inline uint64_t hash_plane(const FloatPlane& p) {
    const FloatPlane* c[1] = {&p};
    return hash_planes(c, 1);
}
uint64_t hash_plane(const Plane<uint32_t>& p);
std::string hash_hex(uint64_t h); // 16 lowercase hex digits

} // namespace ssao
