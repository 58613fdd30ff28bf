// The SSAO estimator and its blurs: the shader's behaviour on analytic scenes, pinned constants,
// and bit-identity of every SIMD path and thread count.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include "ssao/ao/pipeline.h"
#include "ssao/ao/sampling.h"
#include "ssao/scenes/scene.h"
#include "test_support.h"

using namespace ssao;

namespace {

struct Rendered {
    Camera cam;
    GBuffer g;
    Projection proj;
};

Rendered render(const Mesh& mesh, const Camera& cam, int threads = 1) {
    RasterParams rp;
    rp.width = cam.width;
    rp.height = cam.height;
    rp.threads = threads;
    const glm::mat4 P = projection_matrix(cam);
    return {cam, rasterize(mesh, view_matrix(cam), P, rp), make_projection(P)};
}

Mesh quad(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d) {
    Mesh m;
    m.positions = {a, b, c, d};
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

std::vector<SimdPath> supported_paths() {
    std::vector<SimdPath> paths;
    for (SimdPath k :
         {SimdPath::scalar, SimdPath::sse41, SimdPath::avx2, SimdPath::avx512, SimdPath::neon})
        if (simd_path_supported(k)) paths.push_back(k);
    return paths;
}

SsaoParams params_with(float radius, int samples = 16) {
    SsaoParams p;
    p.occlusion.radius = radius;
    p.sampling.samples = samples;
    p.blur.mode = BlurMode::none;
    return p;
}

} // namespace

TEST_CASE("ssao: kernel and noise values are pinned", "[ssao]") {
    // These exact bits are part of every golden image: a change here must be deliberate.
    const std::vector<glm::vec3> k = make_sample_kernel(16, true, 1);
    REQUIRE(k.size() == 16);
    CHECK(k[0].x == 0x1.e355e6p-6f);
    CHECK(k[0].y == 0x1.3006dap-5f);
    CHECK(k[0].z == 0x1.59f3b4p-5f);
    CHECK(k[15].x == 0x1.d637a8p-2f);
    CHECK(k[15].y == 0x1.132a0ap-1f);
    CHECK(k[15].z == 0x1.0a6656p-7f);
    const std::vector<glm::vec3> n = make_noise_texture(4, true, 1);
    REQUIRE(n.size() == 16);
    CHECK(n[0].x == -0x1.e77eaap-1f);
    CHECK(n[0].y == -0x1.3900ep-2f);
    CHECK(n[0].z == 0.0f);
    CHECK(n[15].x == -0x1.ac3752p-1f);
    CHECK(n[15].y == -0x1.18ab38p-1f);
    // Shape: hemisphere kernel above the plane, inside the unit ball, growing with the index.
    for (size_t i = 0; i < k.size(); ++i) {
        CHECK(k[i].z >= 0.0f);
        CHECK(glm::dot(k[i], k[i]) <= 1.0f);
    }
    for (const glm::vec3& v : n) CHECK(std::fabs(glm::dot(v, v) - 1.0f) < 1e-6f);
    Pcg32 rng(42, 54); // the PCG32 reference stream (O'Neill's pcg32-demo, seed 42, sequence 54)
    CHECK(rng.next() == 0xa15c02b7u);
    CHECK(rng.next() == 0x7b47f409u);
    CHECK(rng.next() == 0xba1d3330u);
}

TEST_CASE("ssao: a plane facing the camera is unoccluded", "[ssao]") {
    Camera cam;
    cam.eye = {0, 0, 2};
    cam.target = {0, 0, 0};
    cam.width = 96;
    cam.height = 64;
    const Rendered r = render(quad({-10, -10, 0}, {10, -10, 0}, {10, 10, 0}, {-10, 10, 0}), cam);
    for (SimdPath k : supported_paths()) {
        const FloatPlane ao = compute_ao(r.g, r.proj, params_with(0.3f), k, 2);
        for (int y = 0; y < cam.height; ++y)
            for (int x = 0; x < cam.width; ++x) REQUIRE(ao.at(x, y) == 1.0f);
    }
}

TEST_CASE("ssao: planes at grazing angles do not occlude themselves", "[ssao]") {
    // A plane through the target, tilted away from the viewer by `angle` degrees (0 = facing).
    std::printf("ssao grazing plane (radius 0.3, 16 samples, bias 0.02 R):\n");
    for (int angle : {0, 30, 60, 75, 80, 85}) {
        const double a = angle * 3.14159265358979323846 / 180.0; // test input only
        const float c = float(std::cos(a)), s = float(std::sin(a));
        // Plane spanned by x and (0, c, -s)... tilted about the x axis.
        const glm::vec3 u(20, 0, 0), v(0, 20 * c, -20 * s);
        Camera cam;
        cam.eye = {0, 0, 3};
        cam.target = {0, 0, 0};
        cam.width = 128;
        cam.height = 96;
        const Rendered r = render(quad(-u - v, u - v, u + v, -u + v), cam);
        const FloatPlane ao = compute_ao(r.g, r.proj, params_with(0.3f), SimdPath::automatic, 2);
        double sum = 0, lo = 1;
        size_t n = 0;
        for (int y = 0; y < cam.height; ++y)
            for (int x = 0; x < cam.width; ++x)
                if (r.g.depth.at(x, y) < 1.0f) {
                    sum += ao.at(x, y);
                    lo = std::min(lo, double(ao.at(x, y)));
                    ++n;
                }
        std::printf("  %2d deg: %zu px, mean AO %.4f, min AO %.4f\n", angle, n, sum / n, lo);
        INFO("angle " << angle);
        REQUIRE(n > 1000);
        // Measured: exactly 1 for every pixel up to 85 degrees. The occluder is reconstructed at
        // its own texel centre, so on a plane it lies on the plane, and the tangent-plane test
        // rejects it; before that change 85 degrees gave mean 0.955, min 0.61.
        CHECK(sum / n == 1.0);
        CHECK(lo == 1.0);
    }
}

TEST_CASE("ssao: an inside corner darkens toward the crease and not beyond the radius", "[ssao]") {
    // Floor y = 0 and wall z = 0 meeting at a crease along x, seen from the front and above.
    Mesh m = quad({-5, 0, 0}, {5, 0, 0}, {5, 0, 5}, {-5, 0, 5});
    append_mesh(m, quad({-5, 0, 0}, {-5, 5, 0}, {5, 5, 0}, {5, 0, 0}));
    Camera cam;
    cam.eye = {0, 2.5f, 4};
    cam.target = {0, 0.5f, 0};
    cam.width = 160;
    cam.height = 120;
    const float R = 0.5f;
    const Rendered r = render(m, cam);
    const FloatPlane ao = compute_ao(r.g, r.proj, params_with(R, 32), SimdPath::automatic, 2);
    // Distance of each pixel's surface point from the other plane = its distance from the crease.
    std::vector<double> bin_sum(6, 0), bin_n(6, 0);
    size_t beyond = 0, beyond_dark = 0;
    const glm::mat4 Vinv = glm::inverse(view_matrix(cam));
    for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x) {
            const float d = r.g.depth.at(x, y);
            if (d >= 1.0f) continue;
            const float ndc_x = (x + 0.5f) / cam.width * 2 - 1,
                        ndc_y = (y + 0.5f) / cam.height * 2 - 1;
            const float inv_w = 1.0f / ((d * 2 - 1) * r.proj.inv_p32 + r.proj.p22_over_p32);
            const glm::vec4 eye(ndc_x * r.proj.inv_p00 * inv_w, ndc_y * r.proj.inv_p11 * inv_w,
                                -inv_w, 1);
            const glm::vec3 w = glm::vec3(Vinv * eye);
            const double dist = std::max(w.y, w.z); // floor point: z; wall point: y
            if (dist > R * 1.05) {
                ++beyond;
                beyond_dark += ao.at(x, y) != 1.0f;
            } else {
                const int b = std::min(5, int(dist / R * 5));
                bin_sum[b] += ao.at(x, y);
                bin_n[b] += 1;
            }
        }
    CHECK(beyond > 5000);
    CHECK(beyond_dark == 0);
    std::printf("ssao corner (R = 0.5): mean AO by distance from the crease in R/5 bins:");
    for (int b = 0; b < 5; ++b) std::printf(" %.3f", bin_sum[b] / bin_n[b]);
    std::printf("\n");
    // Measured 0.868 0.976 0.995 1.000 1.000: darkest at the crease, never darker further out.
    for (int b = 0; b < 4; ++b) {
        REQUIRE(bin_n[b] > 20);
        CHECK(bin_sum[b] / bin_n[b] <= bin_sum[b + 1] / bin_n[b + 1]);
    }
    CHECK(bin_sum[0] / bin_n[0] < bin_sum[2] / bin_n[2]);
    CHECK(bin_sum[0] / bin_n[0] < 0.9);
}

TEST_CASE("ssao: no halo on a distant wall behind a sphere, plane borders are not darker",
          "[ssao]") {
    Mesh sphere = builtin_mesh("sphere"); // radius 0.5 at the origin
    Mesh m = quad({-20, -20, -10}, {20, -20, -10}, {20, 20, -10}, {-20, 20, -10});
    append_mesh(m, sphere);
    Camera cam;
    cam.eye = {0, 0, 4};
    cam.target = {0, 0, 0};
    cam.width = 128;
    cam.height = 96;
    const float R = 0.5f;
    const Rendered r = render(m, cam);
    const FloatPlane ao = compute_ao(r.g, r.proj, params_with(R, 32), SimdPath::automatic, 2);
    size_t wall = 0, dark_wall = 0;
    for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x)
            if (r.g.prim_id.at(x, y) < 2) { // the wall's two triangles (first in the mesh)
                ++wall;
                dark_wall += ao.at(x, y) != 1.0f;
            }
    // The wall is 10 units behind the sphere, far beyond R: none of it may darken.
    CHECK(wall > 5000);
    CHECK(dark_wall == 0);

    // A tilted uniform plane filling the screen: the outermost pixel ring is not darker than the
    // interior (off-screen samples count as unoccluded).
    const Rendered t =
        render(quad({-20, -1, -20}, {20, -1, -20}, {20, -1, 20}, {-20, -1, 20}), cam);
    const FloatPlane tao = compute_ao(t.g, t.proj, params_with(R, 32), SimdPath::automatic, 2);
    double border = 0, interior = 0;
    size_t nb = 0, ni = 0;
    for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x) {
            if (t.g.depth.at(x, y) >= 1.0f) continue;
            const bool edge = x < 2 || y < 2 || x >= cam.width - 2;
            (edge ? border : interior) += tao.at(x, y);
            ++(edge ? nb : ni);
        }
    REQUIRE(nb > 100);
    CHECK(border / nb >= interior / ni - 1e-3);
}

TEST_CASE("ssao: blurs keep a constant image constant, the depth blur respects depth steps",
          "[ssao]") {
    Camera cam;
    cam.eye = {0, 0, 3};
    cam.target = {0, 0, 0};
    cam.width = 75;
    cam.height = 41;
    // Left half near (z = 0), right half far (z = -5): a depth step down the middle.
    Mesh m = quad({-10, -10, 0}, {0, -10, 0}, {0, 10, 0}, {-10, 10, 0});
    append_mesh(m, quad({0, -20, -5}, {20, -20, -5}, {20, 20, -5}, {0, 20, -5}));
    const Rendered r = render(m, cam);
    FloatPlane flat(cam.width, cam.height, 0.625f), step(cam.width, cam.height, 0.0f);
    for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x)
            step.at(x, y) = r.g.prim_id.at(x, y) < 2 ? 0.25f : 0.75f;
    for (SimdPath k : supported_paths())
        for (BlurMode b : {BlurMode::box, BlurMode::depth, BlurMode::plane}) {
            SsaoParams p = params_with(0.3f);
            p.blur.mode = b;
            const FloatPlane out = blur_ao(flat, r.g, r.proj, p, k, 3);
            const FloatPlane stepped = blur_ao(step, r.g, r.proj, p, k, 3);
            size_t changed = 0, mixed = 0;
            for (int y = 0; y < cam.height; ++y)
                for (int x = 0; x < cam.width; ++x) {
                    changed += out.at(x, y) != 0.625f;
                    mixed += stepped.at(x, y) != step.at(x, y);
                }
            INFO(to_string(k) << " " << to_string(b));
            CHECK(changed == 0);
            if (b != BlurMode::box)
                CHECK(mixed == 0);
            else
                CHECK(mixed > 0); // the plain box does mix: the test can tell them apart
        }
}

TEST_CASE("ssao: the plane-aware blur mixes along a plane and not across a crease", "[ssao]") {
    // A floor (y = 0) meeting a back wall (z = -2) in a crease: same depth on both sides of it,
    // so only the planes tell the two surfaces apart. Within a pixel of the crease the two planes
    // predict nearly the same depth, so there (and only there) the blur may mix them.
    Camera cam;
    cam.eye = {0, 1.5f, 3};
    cam.target = {0, 0.5f, -2};
    cam.width = 67;
    cam.height = 45;
    Mesh m = quad({-20, 0, 20}, {20, 0, 20}, {20, 0, -2}, {-20, 0, -2});
    append_mesh(m, quad({-20, 0, -2}, {20, 0, -2}, {20, 20, -2}, {-20, 20, -2}));
    const Rendered r = render(m, cam);
    const auto surface = [&](int x, int y) { return r.g.prim_id.at(x, y) < 2 ? 0 : 1; };
    // Chebyshev distance from (x, y) to the nearest pixel of the other surface, up to 4.
    const auto crease_distance = [&](int x, int y) {
        for (int d = 1; d <= 4; ++d)
            for (int dy = -d; dy <= d; ++dy)
                for (int dx = -d; dx <= d; ++dx) {
                    const int tx = x + dx, ty = y + dy;
                    if (tx >= 0 && ty >= 0 && tx < cam.width && ty < cam.height &&
                        surface(tx, ty) != surface(x, y))
                        return d;
                }
        return 5;
    };
    FloatPlane by_surface(cam.width, cam.height, 1.0f), noisy(cam.width, cam.height, 1.0f);
    size_t floor_pixels = 0, wall_pixels = 0;
    for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x) {
            by_surface.at(x, y) = surface(x, y) == 0 ? 0.25f : 0.75f;
            // Noise on the floor only: the blur must average it there.
            noisy.at(x, y) = surface(x, y) == 0 ? ((x + y) % 2 ? 0.2f : 0.3f) : 0.75f;
            (surface(x, y) == 0 ? floor_pixels : wall_pixels)++;
        }
    REQUIRE(floor_pixels > 500);
    REQUIRE(wall_pixels > 500);
    for (SimdPath k : supported_paths()) {
        SsaoParams p = params_with(0.3f);
        p.blur.mode = BlurMode::plane;
        p.blur.size = 7;
        const FloatPlane kept = blur_ao(by_surface, r.g, r.proj, p, k, 2);
        p.blur.size = 3;
        const FloatPlane smoothed = blur_ao(noisy, r.g, r.proj, p, k, 2);
        p.blur.mode = BlurMode::depth;
        p.blur.size = 7;
        const FloatPlane depth_blurred = blur_ao(by_surface, r.g, r.proj, p, k, 2);
        size_t far_mixed = 0, depth_far_mixed = 0, interior = 0, flat = 0;
        for (int y = 1; y + 1 < cam.height; ++y)
            for (int x = 1; x + 1 < cam.width; ++x) {
                const int d = crease_distance(x, y);
                far_mixed += d >= 2 && kept.at(x, y) != by_surface.at(x, y);
                depth_far_mixed += d >= 2 && depth_blurred.at(x, y) != by_surface.at(x, y);
                if (surface(x, y) != 0 || d < 2) continue;
                ++interior; // the mean of 4 and 5 of 0.2 and 0.3
                flat += std::fabs(smoothed.at(x, y) - 0.25f) <= 0.0056f;
            }
        INFO(to_string(k));
        CHECK(far_mixed == 0);
        CHECK(depth_far_mixed > 0); // the depth-aware blur does cross: the test tells them apart
        REQUIRE(interior > 300);
        CHECK(flat == interior);
    }
}

uint32_t float_bits(float f) {
    uint32_t u;
    std::memcpy(&u, &f, sizeof u);
    return u;
}

TEST_CASE("ssao: the banded box blur gives the bits of the plain two-pass definition", "[ssao]") {
    // The blur runs both passes band by band with halo rows; this checks it against the definition
    // (clamp to edge, taps summed left to right, divided by the tap count) on heights that leave a
    // partial band, are smaller than a band, or smaller than the footprint.
    for (auto [w, h] : {std::pair{37, 101}, std::pair{19, 5}, std::pair{70, 2}}) {
        Camera cam;
        cam.eye = {0, 0, 3};
        cam.target = {0, 0, 0};
        cam.width = w;
        cam.height = h;
        const Rendered r =
            render(quad({-10, -10, 0}, {10, -10, 0}, {10, 10, 0}, {-10, 10, 0}), cam);
        FloatPlane ao(w, h);
        uint32_t state = 12345u;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                state = state * 1664525u + 1013904223u;
                ao.at(x, y) = float(state >> 8) * (1.0f / 16777216.0f);
            }
        for (int size : {1, 2, 4, 5, 9, 40}) {
            const int lo = -(size / 2), hi = lo + size - 1;
            const auto clamp = [](int v, int n) { return v < 0 ? 0 : v >= n ? n - 1 : v; };
            FloatPlane tmp(w, h), expected(w, h);
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    float sum = 0.0f;
                    for (int o = lo; o <= hi; ++o) sum = sum + ao.at(clamp(x + o, w), y);
                    tmp.at(x, y) = sum / float(size);
                }
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    float sum = 0.0f;
                    for (int o = lo; o <= hi; ++o) sum = sum + tmp.at(x, clamp(y + o, h));
                    expected.at(x, y) = sum / float(size);
                }
            SsaoParams p = params_with(0.3f);
            p.blur.mode = BlurMode::box;
            p.blur.size = size;
            for (SimdPath k : supported_paths())
                for (int threads : {1, 3}) {
                    const FloatPlane out = blur_ao(ao, r.g, r.proj, p, k, threads);
                    size_t differ = 0;
                    for (int y = 0; y < h; ++y)
                        for (int x = 0; x < w; ++x)
                            differ += float_bits(out.at(x, y)) != float_bits(expected.at(x, y));
                    INFO(w << "x" << h << " size " << size << " " << to_string(k) << " " << threads
                           << " threads");
                    CHECK(differ == 0);
                }
        }
    }
}

TEST_CASE("ssao: parameters are validated with clear errors", "[ssao]") {
    SsaoParams p;
    p.sampling.samples = 0;
    CHECK_THROWS_WITH(validate(p), Catch::Contains("samples"));
    p = SsaoParams();
    p.sampling.samples = 5000;
    CHECK_THROWS_WITH(validate(p), Catch::Contains("1..4096"));
    p = SsaoParams();
    p.occlusion.radius = std::numeric_limits<float>::quiet_NaN();
    CHECK_THROWS_WITH(validate(p), Catch::Contains("radius"));
    p = SsaoParams();
    p.occlusion.radius = -1;
    CHECK_THROWS_AS(validate(p), Error);
    p = SsaoParams();
    p.sampling.noise_size = 0;
    CHECK_THROWS_WITH(validate(p), Catch::Contains("noise_size"));
    p = SsaoParams();
    p.occlusion.falloff_power = 9;
    CHECK_THROWS_WITH(validate(p), Catch::Contains("falloff_power"));
    CHECK_THROWS_WITH(parse_blur_mode("gauss"), Catch::Contains("gauss"));
    CHECK_THROWS_WITH(parse_simd_path("altivec"), Catch::Contains("altivec"));
    CHECK(parse_simd_path("neon") == SimdPath::neon);
    CHECK(parse_simd_path("avx2") == SimdPath::avx2);
    CHECK_NOTHROW(validate(SsaoParams()));
}

TEST_CASE("ssao: every SIMD path and thread count gives the scalar bits on every shared mesh",
          "[ssao][shared]") {
    const std::vector<SimdPath> paths = supported_paths();
    std::printf("ssao paths compared:");
    for (SimdPath k : paths) std::printf(" %s", to_string(k));
    std::printf("\n");
    for (const char* view : {"sponza.view", "bun_zipper.view", "CornellBox-Original.view",
                             "ogre.view", "teapot.view"}) {
        Scene s = load_scene(test::shared_mesh(view));
        for (int size = 0; size < 2; ++size) {
            // Full size, and an odd size that is not a multiple of 4, 8 or 16.
            if (size == 1) s.camera.width = 333, s.camera.height = 187;
            const Rendered r = render(s.mesh, s.camera, 2);
            for (bool hemisphere : {true, false}) {
                SsaoParams p = params_with(default_radius(s.mesh), 12);
                p.sampling.hemisphere = hemisphere;
                p.occlusion.falloff_power = hemisphere ? 1 : 2;
                const FloatPlane ref = compute_ao(r.g, r.proj, p, SimdPath::scalar, 1);
                SsaoParams pb = p;
                pb.blur.mode = BlurMode::depth;
                const FloatPlane ref_depth = blur_ao(ref, r.g, r.proj, pb, SimdPath::scalar, 1);
                pb.blur.mode = BlurMode::box;
                const FloatPlane ref_box = blur_ao(ref, r.g, r.proj, pb, SimdPath::scalar, 1);
                pb.blur.mode = BlurMode::plane;
                pb.blur.size = hemisphere ? 3 : 5;
                const FloatPlane ref_plane = blur_ao(ref, r.g, r.proj, pb, SimdPath::scalar, 1);
                pb.blur.size = p.blur.size;
                const uint64_t h = hash_plane(ref), hd = hash_plane(ref_depth),
                               hb = hash_plane(ref_box), hp = hash_plane(ref_plane);
                for (SimdPath k : paths)
                    for (int threads : {1, 2, 3, 8}) {
                        if (k == SimdPath::scalar && threads == 1) continue;
                        if (size == 0 && threads != 2 && k != SimdPath::sse41)
                            continue; // keep it quick
                        INFO(view << " " << s.camera.width << "x" << s.camera.height << " "
                                  << to_string(k) << " threads " << threads << " hemisphere "
                                  << hemisphere);
                        const FloatPlane ao = compute_ao(r.g, r.proj, p, k, threads);
                        CHECK(hash_plane(ao) == h);
                        pb.blur.mode = BlurMode::depth;
                        CHECK(hash_plane(blur_ao(ao, r.g, r.proj, pb, k, threads)) == hd);
                        pb.blur.mode = BlurMode::box;
                        CHECK(hash_plane(blur_ao(ao, r.g, r.proj, pb, k, threads)) == hb);
                        pb.blur.mode = BlurMode::plane;
                        pb.blur.size = hemisphere ? 3 : 5;
                        CHECK(hash_plane(blur_ao(ao, r.g, r.proj, pb, k, threads)) == hp);
                        pb.blur.size = p.blur.size;
                    }
            }
        }
    }
}
