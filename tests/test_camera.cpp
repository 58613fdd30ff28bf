// Camera: tan/sin/cos without libm, and view/projection matrices against glm bit for bit.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

#include <unistd.h>

#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>
#include <glm/trigonometric.hpp>

#include "ssao/core/det_math.h"
#include "ssao/scenes/camera.h"
#include "ssao/scenes/scene.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;

int32_t bits(float f) {
    int32_t b;
    std::memcpy(&b, &f, 4);
    return b;
}

// Distance in ulps between two finite floats of the same sign.
int ulps(float a, float b) {
    return static_cast<int>(std::abs(static_cast<int64_t>(bits(a)) - bits(b)));
}

// The correctly rounded float tan: long double (64-bit significand on x86) leaves a double
// rounding only within 2^-64 of a float midpoint.
float tan_reference(float x) {
    return static_cast<float>(std::tan(static_cast<long double>(x)));
}

bool same_bits(const glm::mat4& a, const glm::mat4& b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

// glm::radians(deg) / 2, the argument glm::perspective hands to std::tan.
float half_fov(float deg) {
    return deg * 0.01745329251994329576923690768489f / 2.0f;
}

// The five shared .view cameras, read by load_scene with their mesh swapped for a builtin (so the
// big meshes are not loaded here).
std::vector<ssao::Camera> shared_view_cameras() {
    std::vector<ssao::Camera> cameras;
    const fs::path dir = ssao::test::output_dir() / "camera_views";
    fs::create_directories(dir);
    for (const char* name : {"sponza", "bun_zipper", "CornellBox-Original", "ogre", "teapot"}) {
        std::ifstream in(ssao::test::shared_mesh(std::string(name) + ".view"));
        REQUIRE(in);
        std::string line, text;
        while (std::getline(in, line))
            text += line.rfind("mesh", 0) == 0 ? "mesh = builtin:box\n" : line + "\n";
        // Two test cases call this, and ctest runs them as parallel processes: each writes its
        // own file and renames it into place, so neither reads a file the other is writing.
        const fs::path copy = dir / (std::string(name) + ".view");
        const fs::path mine = dir / (std::string(name) + ".view." + std::to_string(getpid()));
        std::ofstream(mine) << text;
        fs::rename(mine, copy);
        cameras.push_back(ssao::load_scene(copy).camera);
    }
    return cameras;
}

// xorshift64*: reproducible test inputs without std distributions.
struct Rng {
    uint64_t s = 0x9E3779B97F4A7C15ull;
    double next() { // [0, 1)
        s ^= s >> 12, s ^= s << 25, s ^= s >> 27;
        return static_cast<double>((s * 0x2545F4914F6CDD1Dull) >> 11) * 0x1p-53;
    }
    float in(float lo, float hi) { return lo + static_cast<float>(next()) * (hi - lo); }
};

} // namespace

TEST_CASE("tan_deterministic is correctly rounded for every tenth-degree field of view",
          "[camera][tan]") {
    int libm_differs = 0, libm_max_ulps = 0;
    for (int k = 1; k <= 1799; ++k) {
        const float x = half_fov(static_cast<float>(k) / 10.0f); // integer fovs are k % 10 == 0
        const float ours = ssao::tan_deterministic(x);
        INFO("fovy " << k / 10.0 << " degrees, x = " << x);
        REQUIRE(bits(ours) == bits(tan_reference(x)));
        const float libm = std::tan(x);
        if (bits(ours) != bits(libm)) ++libm_differs;
        libm_max_ulps = std::max(libm_max_ulps, ulps(ours, libm));
    }
    // glibc 2.36's tanf is not correctly rounded: it is 1 ulp off for 76 of these 1799 angles
    // (checked against mpmath at 200 bits). Never more than 1 ulp on any platform we accept.
    WARN("std::tan(float) differs from the correctly rounded tan for " << libm_differs
                                                                       << " of 1799 fovs");
    CHECK(libm_max_ulps <= 1);
}

TEST_CASE("tan_deterministic over a million floats in (0, 1.57)", "[camera][tan]") {
    int max_vs_reference = 0, max_vs_libm = 0;
    long libm_differs = 0, n = 0;
    const auto check = [&](float x) {
        const float ours = ssao::tan_deterministic(x);
        max_vs_reference = std::max(max_vs_reference, ulps(ours, tan_reference(x)));
        const int d = ulps(ours, std::tan(x));
        max_vs_libm = std::max(max_vs_libm, d);
        libm_differs += d != 0;
        ++n;
    };
    // Every 229th float bit pattern from the smallest subnormal to 1.57 (about 4.7 million values
    // spread over all exponents), and a million evenly spaced values.
    for (int32_t b = 1; b < bits(1.57f); b += 229) {
        float x;
        std::memcpy(&x, &b, 4);
        check(x);
    }
    for (int i = 0; i < 1000000; ++i) check(1.57f * (static_cast<float>(i) + 0.5f) / 1000000.0f);
    INFO(n << " values; std::tan differs in " << libm_differs);
    CHECK(max_vs_reference == 0); // measured: 0 (also over all 1.07e9 floats in (0, pi/2))
    CHECK(max_vs_libm <= 1);      // measured on glibc 2.36: 1 ulp, in about 0.1% of the values
}

TEST_CASE("tan_deterministic: symmetry, edges and non-finite input", "[camera][tan]") {
    for (const float x : {1e-30f, 1e-7f, 0.3f, 0.7853982f, 1.2f, 1.5707962f}) {
        CHECK(bits(ssao::tan_deterministic(-x)) == bits(-ssao::tan_deterministic(x)));
        CHECK(bits(ssao::tan_deterministic(x)) == bits(tan_reference(x)));
    }
    CHECK(ssao::tan_deterministic(0.0f) == 0.0f);
    CHECK(ssao::tan_deterministic(1e-40f) == 1e-40f); // subnormal: tan x = x
    // The float nearest pi/2 lies just above it: a huge negative tangent.
    CHECK(bits(ssao::tan_deterministic(1.5707964f)) == bits(tan_reference(1.5707964f)));
    CHECK(ssao::tan_deterministic(1.5707964f) < -1e7f);
    CHECK(std::isnan(ssao::tan_deterministic(std::numeric_limits<float>::infinity())));
    CHECK(std::isnan(ssao::tan_deterministic(std::numeric_limits<float>::quiet_NaN())));
}

TEST_CASE("sin_deterministic and cos_deterministic", "[camera][trig]") {
    CHECK(ssao::sin_deterministic(0.0) == 0.0);
    CHECK(ssao::cos_deterministic(0.0) == 1.0);
    double worst = 0.0;
    Rng rng;
    for (int i = 0; i < 200000; ++i) {
        const double x = (rng.next() - 0.5) * 200.0; // [-100, 100]
        const double s = ssao::sin_deterministic(x), c = ssao::cos_deterministic(x);
        // Absolute error against libm, in units of 2^-53.
        worst = std::max(
            {worst, std::fabs(s - std::sin(x)) * 0x1p53, std::fabs(c - std::cos(x)) * 0x1p53});
    }
    CHECK(worst <= 4.0);
    // Huge arguments lose meaning but stay finite, bounded and deterministic.
    for (const double x : {1e7, -3e15, 1e300, -1.7e308}) {
        const double s = ssao::sin_deterministic(x), c = ssao::cos_deterministic(x);
        CHECK(std::isfinite(s));
        CHECK(std::fabs(s) <= 1.0);
        CHECK(std::fabs(c) <= 1.0);
        CHECK(s == ssao::sin_deterministic(x));
    }
    CHECK(std::isnan(ssao::sin_deterministic(std::numeric_limits<double>::infinity())));
}

TEST_CASE("view_matrix is glm::lookAt bit for bit", "[camera]") {
    for (const ssao::Camera& c : shared_view_cameras())
        CHECK(same_bits(ssao::view_matrix(c), glm::lookAt(c.eye, c.target, c.up)));
    Rng rng;
    int compared = 0;
    for (int i = 0; i < 20000; ++i) {
        ssao::Camera c;
        c.eye = {rng.in(-100, 100), rng.in(-100, 100), rng.in(-100, 100)};
        c.target = {rng.in(-100, 100), rng.in(-100, 100), rng.in(-100, 100)};
        c.up = {rng.in(-1, 1), rng.in(-1, 1), rng.in(-1, 1)};
        if (ssao::find_camera_problem(c)) continue;
        ++compared;
        INFO("camera " << i);
        REQUIRE(same_bits(ssao::view_matrix(c), glm::lookAt(c.eye, c.target, c.up)));
    }
    CHECK(compared > 19000);
}

namespace {

struct GlmComparison {
    bool libm_differs; // std::tan(fovy / 2) is not the correctly rounded value
    bool ok;
};

GlmComparison compare_with_glm_perspective(const ssao::Camera& c) {
    const glm::mat4 ours = ssao::projection_matrix(c);
    glm::mat4 g =
        glm::perspective(glm::radians(c.fovy_deg), float(c.width) / float(c.height), c.near, c.far);
    const float x = half_fov(c.fovy_deg);
    const bool differs = std::tan(x) != ssao::tan_deterministic(x);
    if (differs) {
        // Only the two entries made from the tangent may differ, by what one ulp of it causes
        // (1 / tan spans a larger binade: up to 2 ulps, and 3 after the aspect product).
        if (ulps(ours[1][1], g[1][1]) > 2 || ulps(ours[0][0], g[0][0]) > 3) return {true, false};
        g[0][0] = ours[0][0];
        g[1][1] = ours[1][1];
    }
    return {differs, same_bits(ours, g)};
}

} // namespace

TEST_CASE("projection_matrix is glm::perspective with tan_deterministic", "[camera]") {
    for (const ssao::Camera& c : shared_view_cameras()) {
        INFO("fovy " << c.fovy_deg);
        const GlmComparison r = compare_with_glm_perspective(c);
        CHECK(r.ok);
        // On glibc 2.36, tanf(radians(60) / 2) is 1 ulp off (mpmath agrees with ours), so
        // sponza's projection differs from glm::perspective in [0][0] and [1][1] by 2 ulps;
        // the fovy 40 cameras are bit-equal.
        if (r.libm_differs)
            WARN("fovy " << c.fovy_deg << ": glm::perspective uses an incorrectly rounded tan");
        if (c.fovy_deg == 40.0f) CHECK_FALSE(r.libm_differs);
    }
    ssao::Camera c;
    int libm_differs = 0;
    for (int k = 1; k <= 1799; ++k) {
        c.fovy_deg = static_cast<float>(k) / 10.0f;
        c.width = 1280 + k;
        c.height = 720;
        c.near = 0.01f * static_cast<float>(k);
        c.far = c.near * 1000.0f;
        INFO("fovy " << c.fovy_deg);
        const GlmComparison r = compare_with_glm_perspective(c);
        REQUIRE(r.ok);
        libm_differs += r.libm_differs;
    }
    CHECK(libm_differs < 1799 / 10);
    c.fovy_deg = 60.0f;
    CHECK(ssao::projection_matrix(c)[1][1] == 1.0f / ssao::tan_deterministic(half_fov(60.0f)));
}

TEST_CASE("validate_camera names the bad field", "[camera]") {
    const auto problem = [](auto change) {
        ssao::Camera c;
        change(c);
        return ssao::find_camera_problem(c).field;
    };
    const float nan = std::numeric_limits<float>::quiet_NaN(),
                inf = std::numeric_limits<float>::infinity();
    CHECK(problem([](ssao::Camera&) {}).empty());
    CHECK(problem([&](ssao::Camera& c) { c.eye.y = nan; }) == "eye");
    CHECK(problem([&](ssao::Camera& c) { c.target.z = inf; }) == "target");
    CHECK(problem([&](ssao::Camera& c) { c.up.x = nan; }) == "up");
    CHECK(problem([](ssao::Camera& c) { c.fovy_deg = 0.0f; }) == "fovy_deg");
    CHECK(problem([](ssao::Camera& c) { c.fovy_deg = 180.0f; }) == "fovy_deg");
    CHECK(problem([&](ssao::Camera& c) { c.fovy_deg = nan; }) == "fovy_deg");
    CHECK(problem([](ssao::Camera& c) { c.fovy_deg = 0.01f; }).empty());
    CHECK(problem([](ssao::Camera& c) { c.fovy_deg = 179.99f; }).empty());
    CHECK(problem([](ssao::Camera& c) { c.near = 0.0f; }) == "near");
    CHECK(problem([](ssao::Camera& c) { c.near = -1.0f; }) == "near");
    CHECK(problem([](ssao::Camera& c) { c.far = c.near; }) == "far");
    CHECK(problem([&](ssao::Camera& c) { c.far = inf; }) == "far");
    CHECK(problem([](ssao::Camera& c) { c.far = 3e38f, c.near = 2e38f; }) == "far"); // overflows
    CHECK(problem([](ssao::Camera& c) { c.width = 0; }) == "width");
    CHECK(problem([](ssao::Camera& c) { c.height = -720; }) == "height");
    CHECK(problem([](ssao::Camera& c) { c.width = 65537; }) == "width");
    CHECK(problem([](ssao::Camera& c) { c.width = 20000, c.height = 20000; }) == "height");
    CHECK(problem([](ssao::Camera& c) { c.width = 16384, c.height = 16384; }).empty());
    CHECK(problem([](ssao::Camera& c) { c.target = c.eye; }) == "target");
    CHECK(problem([](ssao::Camera& c) { c.up = glm::vec3(0.0f); }) == "up");
    CHECK(problem([](ssao::Camera& c) { c.up = glm::vec3(0, 0, -2); }) ==
          "up"); // along eye -> target
    CHECK_THROWS_AS(ssao::validate_camera([] {
                        ssao::Camera c;
                        c.near = 0;
                        return c;
                    }()),
                    ssao::Error);
    CHECK_THROWS_WITH(ssao::validate_camera([] {
                          ssao::Camera c;
                          c.far = 0.05f;
                          return c;
                      }()),
                      Catch::Contains("far") && Catch::Contains("0.05"));
    CHECK_NOTHROW(ssao::validate_camera(ssao::Camera{}));
}
