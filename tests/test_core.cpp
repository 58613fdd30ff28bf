// ssao::core: the deterministic math (maximum errors against long double, the same bits in every
// SIMD lane), the PRNG streams, the SIMD path names, the task hand-out.
#include <catch2/catch.hpp>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <thread>
#include <vector>

#include "ssao/core/det_math.h"
#include "ssao/core/error.h"
#include "ssao/core/parallel.h"
#include "ssao/core/random.h"
#include "ssao/core/simd_path.h"
#include "ssao/core/tiles.h"

// det_math_lanes_*.cpp: one per SIMD path of the target architecture (tests/CMakeLists.txt).
using DetMathBatch = void (*)(const float*, const float*, int, float*, float*, float*, float*);
struct DetMathPath {
    ssao::SimdPath path;
    DetMathBatch fn;
};
#if defined(__x86_64__)
void det_math_batch_sse41(const float*, const float*, int, float*, float*, float*, float*);
void det_math_batch_avx2(const float*, const float*, int, float*, float*, float*, float*);
void det_math_batch_avx512(const float*, const float*, int, float*, float*, float*, float*);
const DetMathPath kDetMathPaths[] = {{ssao::SimdPath::sse41, det_math_batch_sse41},
                                     {ssao::SimdPath::avx2, det_math_batch_avx2},
                                     {ssao::SimdPath::avx512, det_math_batch_avx512}};
#elif defined(__aarch64__)
void det_math_batch_neon(const float*, const float*, int, float*, float*, float*, float*);
const DetMathPath kDetMathPaths[] = {{ssao::SimdPath::neon, det_math_batch_neon}};
#endif

namespace {

uint32_t bits(float f) {
    uint32_t u;
    std::memcpy(&u, &f, sizeof u);
    return u;
}

constexpr long double kPiL = 3.141592653589793238462643383279502884L;

// Arguments: a uniform grid plus the edges, so both the polynomial's and the branches' errors show.
std::vector<float> grid(float lo, float hi, int n) {
    std::vector<float> v;
    for (int i = 0; i <= n; ++i) v.push_back(lo + (hi - lo) * float(i) / float(n));
    return v;
}

} // namespace

// The bounds below are the measured maxima over these grids rounded up to one significant digit;
// they are what det_math.h promises. A change of polynomial or order of operations that loses
// accuracy fails here.
TEST_CASE("acos_deterministic: maximum error 5e-7 rad on [-1, 1] (measured 4.1e-7), exact at 1",
          "[core]") {
    long double max_err = 0;
    for (float x : grid(-1.0f, 1.0f, 2000000)) {
        const long double e =
            std::fabs((long double)ssao::acos_deterministic(x) - std::acos((long double)x));
        max_err = std::max(max_err, e);
    }
    INFO("max |acos error| = " << double(max_err));
    CHECK(max_err < 5e-7L);
    CHECK(ssao::acos_deterministic(1.0f) == 0.0f);
    CHECK(std::fabs(ssao::acos_deterministic(-1.0f) - float(kPiL)) <= 3e-7f);
    CHECK(ssao::acos_deterministic(1.5f) == 0.0f); // clamped
    CHECK(ssao::acos_deterministic(-7.0f) == ssao::acos_deterministic(-1.0f));
}

TEST_CASE("atan2_deterministic: maximum error 4e-7 rad over all quadrants (measured 3.1e-7)",
          "[core]") {
    long double max_err = 0;
    const std::vector<float> a = grid(-3.0f, 3.0f, 1500);
    for (float y : a)
        for (float x : a) {
            if (x == 0.0f && y == 0.0f) continue;
            const long double e = std::fabs((long double)ssao::atan2_deterministic(y, x) -
                                            std::atan2((long double)y, (long double)x));
            max_err = std::max(max_err, e);
        }
    INFO("max |atan2 error| = " << double(max_err));
    CHECK(max_err < 4e-7L);
    CHECK(ssao::atan2_deterministic(0.0f, 0.0f) == 0.0f);
    CHECK(ssao::atan2_deterministic(0.0f, 1.0f) == 0.0f);
    CHECK(std::fabs(ssao::atan2_deterministic(1.0f, 0.0f) - float(kPiL / 2)) <= 2e-7f);
    CHECK(std::fabs(ssao::atan2_deterministic(0.0f, -1.0f) - float(kPiL)) <= 3e-7f);
}

TEST_CASE("sincos_deterministic: maximum error 1e-7 on |x| <= 64 pi (measured 8.5e-8)", "[core]") {
    long double max_err = 0;
    for (float x : grid(-201.0f, 201.0f, 2000000)) {
        float s, c;
        ssao::sincos_deterministic(x, s, c);
        max_err = std::max(max_err, std::fabs((long double)s - std::sin((long double)x)));
        max_err = std::max(max_err, std::fabs((long double)c - std::cos((long double)x)));
    }
    INFO("max |sin, cos error| = " << double(max_err));
    CHECK(max_err < 1e-7L);
    float s, c;
    ssao::sincos_deterministic(0.0f, s, c);
    CHECK(s == 0.0f);
    CHECK(c == 1.0f);
}

TEST_CASE("det_math lanes: every SIMD path gives the scalar bits", "[core][simd]") {
    std::vector<float> x, y;
    ssao::SplitMix64 rng(7);
    for (int i = 0; i < 4096; ++i) {
        x.push_back(float(rng.range(-1.2, 1.2)));
        y.push_back(float(rng.range(-2.0, 2.0)));
    }
    for (float e : {-1.0f, 1.0f, 0.0f, -0.0f, 0.5f, -0.5f, 1e-30f, 0.70710677f})
        x.push_back(e), y.push_back(-e);
    while (x.size() % 16) x.push_back(0.25f), y.push_back(0.75f);
    const int n = int(x.size());
    int checked = 0;
    for (const DetMathPath& p : kDetMathPaths) {
        if (!ssao::simd_path_supported(p.path)) continue;
        ++checked;
        std::vector<float> ac(n), at(n), sn(n), cs(n);
        p.fn(x.data(), y.data(), n, ac.data(), at.data(), sn.data(), cs.data());
        for (int i = 0; i < n; ++i) {
            INFO(ssao::to_string(p.path) << " x = " << x[i] << " y = " << y[i]);
            float s, c;
            ssao::sincos_deterministic(x[i], s, c);
            REQUIRE(bits(ac[i]) == bits(ssao::acos_deterministic(x[i])));
            REQUIRE(bits(at[i]) == bits(ssao::atan2_deterministic(y[i], x[i])));
            REQUIRE(bits(sn[i]) == bits(s));
            REQUIRE(bits(cs[i]) == bits(c));
        }
    }
    // Every x86-64 machine this project supports has SSE4.1, every aarch64 one NEON.
    CHECK(checked >= 1);
}

TEST_CASE("PRNG streams are pinned", "[core]") {
    ssao::Pcg32 pcg(42, 54); // the PCG paper's demo seeding: its first outputs
    const uint32_t expected[] = {0xa15c02b7u, 0x7b47f409u, 0xba1d3330u, 0x83d2f293u};
    for (uint32_t e : expected) CHECK(pcg.next() == e);
    ssao::SplitMix64 sm(0);
    CHECK(sm.next() == 0xe220a8397b1dcdafull); // SplitMix64's published first output from 0
    CHECK(ssao::mix64(0) == 0);
}

TEST_CASE("SIMD paths have one spelling", "[core]") {
    for (ssao::SimdPath p :
         {ssao::SimdPath::automatic, ssao::SimdPath::scalar, ssao::SimdPath::sse41,
          ssao::SimdPath::avx2, ssao::SimdPath::avx512, ssao::SimdPath::neon})
        CHECK(ssao::parse_simd_path(ssao::to_string(p)) == p);
    CHECK(std::string(ssao::to_string(ssao::SimdPath::sse41)) == "sse4.1");
    CHECK_THROWS_AS(ssao::parse_simd_path("sse"), ssao::Error);
    CHECK(ssao::resolve_simd_path(ssao::SimdPath::automatic) != ssao::SimdPath::automatic);
    CHECK(ssao::simd_path_supported(ssao::SimdPath::scalar));
}

TEST_CASE("morton_tiles: cover every pixel once, in Morton order of the tiles", "[core]") {
    for (auto [w, h, tw, th] : {std::array<int, 4>{1920, 1080, 256, 32},
                                {1, 1, 256, 32},
                                {300, 7, 128, 2},
                                {64, 64, 8, 8},
                                {5, 3, 1, 1}}) {
        INFO(w << "x" << h << " in " << tw << "x" << th);
        const std::vector<ssao::TileRect> tiles = ssao::morton_tiles(w, h, tw, th);
        std::vector<int> covered(size_t(w) * size_t(h), 0);
        for (const ssao::TileRect& t : tiles) {
            REQUIRE(t.x0 < t.x1);
            REQUIRE(t.y0 < t.y1);
            REQUIRE(t.x0 % tw == 0);
            REQUIRE(t.y0 % th == 0);
            REQUIRE(t.x1 <= w);
            REQUIRE(t.y1 <= h);
            for (int y = t.y0; y < t.y1; ++y)
                for (int x = t.x0; x < t.x1; ++x) ++covered[size_t(y) * size_t(w) + size_t(x)];
        }
        for (int c : covered) REQUIRE(c == 1);
    }
    // The first tiles of a 4x4 grid trace the Z: (0,0) (1,0) (0,1) (1,1) (2,0) ...
    const std::vector<ssao::TileRect> z = ssao::morton_tiles(4, 4, 1, 1);
    const int expected[8][2] = {{0, 0}, {1, 0}, {0, 1}, {1, 1}, {2, 0}, {3, 0}, {2, 1}, {3, 1}};
    for (int i = 0; i < 8; ++i) {
        CHECK(z[size_t(i)].x0 == expected[i][0]);
        CHECK(z[size_t(i)].y0 == expected[i][1]);
    }
    CHECK(ssao::morton_tiles(0, 5, 4, 4).empty());
}

TEST_CASE("TaskList and parallel_chunks hand out every task exactly once", "[core]") {
    // Eight threads racing on two cores: both ends are taken from, and they must never overlap.
    for (int count : {0, 1, 2, 3, 64, 1001}) {
        INFO(count << " tasks");
        ssao::TaskList list(count);
        std::vector<std::atomic<int>> seen(size_t(count) + 1);
        std::atomic<int> rejected{0}, out_of_range{0};
        std::vector<std::thread> pool;
        for (int t = 0; t < 8; ++t)
            pool.emplace_back([&] {
                for (int k = list.take(); k >= 0; k = list.take()) {
                    if (k < count)
                        seen[size_t(k)].fetch_add(1);
                    else
                        out_of_range.fetch_add(1);
                }
                rejected.fetch_add(1);
            });
        for (std::thread& t : pool) t.join();
        for (int k = 0; k < count; ++k) CHECK(seen[size_t(k)].load() == 1);
        CHECK(rejected.load() == 8);
        CHECK(out_of_range.load() == 0);
        CHECK(list.take() == -1);
    }
    for (int threads : {1, 2, 8}) {
        INFO(threads << " threads");
        std::vector<std::atomic<int>> hit(1000);
        std::atomic<int> bad_chunks{0}; // Catch2 assertions are not for worker threads
        ssao::parallel_chunks(threads, 1000, 7, [&](int b, int e) {
            if (e - b > 7 || b % 7 != 0) bad_chunks.fetch_add(1);
            for (int i = b; i < e; ++i) hit[size_t(i)].fetch_add(1);
        });
        CHECK(bad_chunks.load() == 0);
        for (const std::atomic<int>& h : hit) CHECK(h.load() == 1);
    }
}
