// The project's pseudo-random numbers: integer-only generators and hashes, so that every stream is
// the same on every platform (no std::*_distribution, whose output is the library's).
#pragma once

#include <cstdint>

namespace ssao {

// PCG32 (O'Neill 2014, XSH-RR output): the seed method's sample kernel and noise texture.
struct Pcg32 {
    uint64_t state = 0, inc = 1;
    explicit Pcg32(uint64_t seed, uint64_t stream = 0);
    uint32_t next();
    // Uniform in [0, 1) with 24 random bits: exact in float.
    float next_unit();
};

// The 64-bit finalizer of SplitMix64 (Steele, Lea, Flood 2014): a bijection with full avalanche,
// the project's integer hash.
constexpr uint64_t mix64(uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

// SplitMix64 as a stream: a Weyl sequence through mix64. For tests and generated scenes.
struct SplitMix64 {
    uint64_t state;
    explicit SplitMix64(uint64_t seed) : state(seed) {}
    uint64_t next() { return mix64(state += 0x9e3779b97f4a7c15ull); }
    double unit() { return double(next() >> 11) * 0x1p-53; } // [0, 1), 53 random bits
    double range(double a, double b) { return a + (b - a) * unit(); }
};

} // namespace ssao
