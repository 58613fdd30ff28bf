// The references that judge the SSAO: ray-traced AO against closed forms, its surface points,
// determinism and cache; the error statistics; and the default preset's error against both
// references on a small scene (bounds from bench/results/README.md, "tests").
#include <catch2/catch.hpp>
#include <cstdio>

// The reference library is optional (it needs Embree); without it this file has no tests.
#if __has_include("ssao/reference/reference.h")

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/mat4x4.hpp>

#include "ssao/ao/pipeline.h"
#include "ssao/reference/reference.h"
#include "ssao/scenes/scene.h"
#include "test_support.h"

using namespace ssao;
using namespace ssao::reference;

namespace {

// Bounds of the default preset's error at CornellBox 160x90 (the last test). Measured at commit
// ddfc3da: grain RMSE 0.00794, P99 0.0431; accuracy RMSE 0.0734, P99 0.3605. The output is
// deterministic, so the ~25% headroom is not for noise: it lets an intended change elsewhere
// (a fill-rule tie-break, another kernel sequence) move a few edge pixels, while an error that
// grows by a quarter (a blur that stops mixing, a wrong falloff or radius) fails.
constexpr double kTestGrainRmse = 0.0100, kTestGrainP99 = 0.054;
constexpr double kTestAccuracyRmse = 0.092, kTestAccuracyP99 = 0.45;

GBuffer raster(const Mesh& mesh, const Camera& cam, int threads = 1) {
    RasterParams rp;
    rp.width = cam.width;
    rp.height = cam.height;
    rp.threads = threads;
    return rasterize(mesh, view_matrix(cam), projection_matrix(cam), rp);
}

// A floor y = 0 and a ceiling y = 1, both +-20 wide, seen from between them looking straight
// down. The floor is wound clockwise from above, so its raw geometric normal points away from
// the camera: the reference must turn it.
struct TwoPlanes {
    Mesh mesh;
    Camera cam;
    TwoPlanes() {
        const float s = 20.0f;
        mesh.positions = {{-s, 0, -s}, {-s, 0, s}, {s, 0, s}, {s, 0, -s},
                          {-s, 1, -s}, {s, 1, -s}, {s, 1, s}, {-s, 1, s}};
        mesh.indices = {0, 2, 1, 0, 3, 2, 4, 6, 5, 4, 7, 6};
        cam.eye = {0.0f, 0.5f, 0.0f};
        cam.target = {0.0f, 0.0f, 0.0f};
        cam.up = {0.0f, 0.0f, -1.0f};
        cam.fovy_deg = 30.0f;
        cam.near = 0.01f;
        cam.far = 10.0f;
        cam.width = 24;
        cam.height = 16;
    }
};

double foreground_mean(const FloatPlane& ao, const GBuffer& g, double* max_dev = nullptr,
                       double expected = 0) {
    double sum = 0, n = 0;
    if (max_dev) *max_dev = 0;
    for (int y = 0; y < g.height(); ++y)
        for (int x = 0; x < g.width(); ++x)
            if (g.prim_id.at(x, y) != kNoPrimitive) {
                sum += ao.at(x, y), n += 1;
                if (max_dev) *max_dev = std::max(*max_dev, std::fabs(ao.at(x, y) - expected));
            }
    return n > 0 ? sum / n : -1;
}

Scene small_cornell() {
    Scene s = load_scene(test::shared_mesh("CornellBox-Original.view"));
    s.camera.width = 160;
    s.camera.height = 90;
    return s;
}

} // namespace

// Floor point, ceiling at height H, R = 2H, a = H/R = 1/2. A cosine-weighted direction at angle
// theta hits the ceiling at d = H / cos(theta), within R iff cos(theta) > a; cos^2(theta) is
// uniform under the cosine density, so
//   binary:  1 - AO = P(cos > a) = 1 - a^2                      -> AO = 0.25
//   p = 1:   1 - AO = int_a^1 (1 - a/c) 2c dc = (1 - a)^2        -> AO = 0.75
//   p = 2:   1 - AO = 1 - 4a + 3a^2 - 2a^2 ln a                 -> AO = 0.903426...
// (A uniform hemisphere would give AO = a = 0.5 for binary: the test tells them apart.)
TEST_CASE("reference: ray-traced AO between two planes matches the closed form", "[reference]") {
    const TwoPlanes t;
    const GBuffer g = raster(t.mesh, t.cam);
    const RayTracer tracer(t.mesh);
    RayAoParams p;
    p.rays = 1024;
    p.radius = 2.0f;
    const double a = 0.5;
    const struct {
        int power;
        double ao;
    } cases[] = {{0, a * a},
                 {1, 1.0 - (1.0 - a) * (1.0 - a)},
                 {2, 1.0 - (1.0 - 4.0 * a + 3.0 * a * a - 2.0 * a * a * std::log(a))}};
    for (const auto& c : cases) {
        p.falloff_power = c.power;
        RayAoStats st;
        const FloatPlane ao = tracer.ambient_occlusion(t.cam, g, p, 1, &st, true);
        double max_dev = 0;
        const double mean = foreground_mean(ao, g, &max_dev, c.ao);
        INFO("falloff power " << c.power << ": mean AO " << mean << ", expected " << c.ao);
        CHECK(st.pixels == uint64_t(g.width()) * uint64_t(g.height()));
        CHECK(st.self_hits == 0);
        // 384 pixels x 1024 stratified rays: the mean is exact to ~1e-4; one pixel to ~1e-2.
        CHECK(std::fabs(mean - c.ao) < 2e-3);
        CHECK(max_dev < 0.03);
    }
    // Beyond the ceiling's reach nothing occludes.
    p.radius = 0.999f;
    p.falloff_power = 0;
    CHECK(foreground_mean(tracer.ambient_occlusion(t.cam, g, p, 1), g) == 1.0);
}

TEST_CASE("reference: surface points are on the pixel-centre rays and match the depth buffer",
          "[reference]") {
    const Scene s = small_cornell();
    const GBuffer g = raster(s.mesh, s.camera);
    const glm::dmat4 pv =
        glm::dmat4(projection_matrix(s.camera)) * glm::dmat4(view_matrix(s.camera));
    int foreground = 0, background_with_prim = 0, fallbacks = 0, facing_away = 0;
    double max_px = 0, max_depth = 0;
    for (int y = 0; y < g.height(); ++y)
        for (int x = 0; x < g.width(); ++x) {
            SurfacePoint sp;
            if (!surface_point(s.mesh, s.camera, g, x, y, sp)) {
                background_with_prim += g.prim_id.at(x, y) != kNoPrimitive;
                continue;
            }
            ++foreground;
            fallbacks += sp.fallback;
            const glm::dvec4 c = pv * glm::dvec4(sp.p[0], sp.p[1], sp.p[2], 1.0);
            const double wx = (c.x / c.w * 0.5 + 0.5) * g.width();
            const double wy = (c.y / c.w * 0.5 + 0.5) * g.height();
            max_px = std::max({max_px, std::fabs(wx - (x + 0.5)), std::fabs(wy - (y + 0.5))});
            max_depth = std::max(max_depth, std::fabs(sp.window_depth - double(g.depth.at(x, y))));
            // The normal is a unit vector facing the camera.
            const glm::vec3 e = s.camera.eye;
            const double to_eye =
                (e.x - sp.p[0]) * sp.n[0] + (e.y - sp.p[1]) * sp.n[1] + (e.z - sp.p[2]) * sp.n[2];
            facing_away += !(to_eye > 0.0);
        }
    CHECK(foreground > 5000); // the box covers about half of the 16:9 frame
    CHECK(background_with_prim == 0);
    CHECK(fallbacks == 0);
    CHECK(facing_away == 0);
    CHECK(max_px < 1e-6);    // the pixel centre, not a corner: a half-pixel shift would be 0.5
    CHECK(max_depth < 1e-5); // the rasterizer's float depth of the same point
}

TEST_CASE("reference: ray-traced AO is deterministic for every thread count", "[reference]") {
    const Scene s = small_cornell();
    const GBuffer g = raster(s.mesh, s.camera);
    const RayTracer t1(s.mesh, 1), t2(s.mesh, 2); // BVHs built with 1 and 2 workers
    for (int power : {0, 1}) {
        RayAoParams p;
        p.rays = 64;
        p.radius = default_radius(s.mesh);
        p.falloff_power = power;
        RayAoStats st;
        const uint64_t h = hash_plane(t1.ambient_occlusion(s.camera, g, p, 1, &st));
        CHECK(hash_plane(t1.ambient_occlusion(s.camera, g, p, 1)) == h);
        CHECK(hash_plane(t1.ambient_occlusion(s.camera, g, p, 2)) == h);
        CHECK(hash_plane(t2.ambient_occlusion(s.camera, g, p, 2)) == h);
        // rtcIntersect1 everywhere (self-hit counting) decides the same hits as rtcOccluded1.
        CHECK(hash_plane(t2.ambient_occlusion(s.camera, g, p, 2, nullptr, true)) == h);
        CHECK(st.hits > 0);
        // Another scramble is another estimate.
        p.scramble = 1;
        CHECK(hash_plane(t1.ambient_occlusion(s.camera, g, p, 2)) != h);
    }
}

TEST_CASE("reference: the cache returns the traced bits and its key sees every input",
          "[reference]") {
    const Scene s = small_cornell();
    const GBuffer g = raster(s.mesh, s.camera);
    const RayTracer tracer(s.mesh, 2);
    const std::filesystem::path dir = test::output_dir() / "reference-cache";
    std::filesystem::remove_all(dir);
    RayAoParams p;
    p.rays = 16;
    p.radius = default_radius(s.mesh);
    bool cached = true;
    const FloatPlane a = cached_ambient_occlusion(tracer, s.camera, g, p, 2, dir, &cached);
    CHECK_FALSE(cached);
    const FloatPlane b = cached_ambient_occlusion(tracer, s.camera, g, p, 2, dir, &cached);
    CHECK(cached);
    CHECK(hash_plane(a) == hash_plane(b));
    CHECK(std::filesystem::exists(dir / (cache_key(tracer, s.camera, g, p) + ".exr")));

    const std::string key = cache_key(tracer, s.camera, g, p);
    RayAoParams q = p;
    q.rays = 32;
    CHECK(cache_key(tracer, s.camera, g, q) != key);
    q = p;
    q.radius = std::nextafter(p.radius, 1e9f);
    CHECK(cache_key(tracer, s.camera, g, q) != key);
    q = p;
    q.falloff_power = 2;
    CHECK(cache_key(tracer, s.camera, g, q) != key);
    q = p;
    q.scramble = 7;
    CHECK(cache_key(tracer, s.camera, g, q) != key);
    q = p;
    q.offset_ulps = 17;
    CHECK(cache_key(tracer, s.camera, g, q) != key);
    Camera c = s.camera;
    c.fovy_deg = 41.0f;
    CHECK(cache_key(tracer, c, raster(s.mesh, c), p) != key);
    // The G-buffer enters through prim_id (and depth or normals only where they are used).
    GBuffer g2 = raster(s.mesh, s.camera);
    g2.depth.at(80, 45) = std::nextafter(g2.depth.at(80, 45), 0.0f);
    CHECK(cache_key(tracer, s.camera, g2, p) == key); // no surface point uses the depth here
    g2.prim_id.at(80, 45) = g2.prim_id.at(80, 45) ^ 1u;
    CHECK(cache_key(tracer, s.camera, g2, p) != key);
    Mesh m = s.mesh;
    m.positions[0].x += 0.25f;
    const RayTracer moved(m, 1);
    CHECK(cache_key(moved, s.camera, g, p) != key);
}

TEST_CASE("reference: foreground error statistics", "[reference]") {
    GBuffer g;
    g.depth = FloatPlane(10, 20, 0.5f);
    g.prim_id = Plane<uint32_t>(10, 20, 0u);
    for (int x = 0; x < 10; ++x) g.prim_id.at(x, 19) = kNoPrimitive; // one background row
    FloatPlane est(10, 20, 1.0f), ref(10, 20, 1.0f);
    // 190 foreground pixels: errors 0.01 * i for i = 0..189, the estimate too dark.
    int i = 0;
    for (int y = 0; y < 19; ++y)
        for (int x = 0; x < 10; ++x, ++i) est.at(x, y) = 1.0f - 0.01f * float(i);
    for (int x = 0; x < 10; ++x) est.at(x, 19) = 0.0f; // background: ignored
    const ErrorStats e = compare_foreground(est, ref, g);
    CHECK(e.pixels == 190);
    CHECK(e.mae == Approx(0.945).epsilon(1e-5));
    CHECK(e.bias == Approx(-0.945).epsilon(1e-5));
    double sq = 0;
    for (int k = 0; k < 190; ++k) sq += 1e-4 * k * k;
    CHECK(e.rmse == Approx(std::sqrt(sq / 190)).epsilon(1e-5));
    CHECK(e.p99 == Approx(0.01 * 188).epsilon(1e-5)); // nearest rank ceil(0.99 * 190) = 189
    CHECK(e.max == Approx(1.89).epsilon(1e-5));
}

// The default preset (bench/results/README.md): SsaoParams as it is (8 samples, box blur) with
// R = default_radius, 3% of the bounding-box diagonal. Bounds: the measured error at 160x90 plus
// headroom (see kTestGrainRmse), so a real regression fails and an intended small change passes.
TEST_CASE("reference: the default preset stays close to both references", "[reference]") {
    const Scene s = small_cornell();
    const GBuffer g = raster(s.mesh, s.camera);
    const Projection proj = make_projection(projection_matrix(s.camera));
    SsaoParams preset;
    REQUIRE(preset.sampling.samples == 8);
    REQUIRE(preset.blur.mode == BlurMode::box);
    preset.occlusion.radius = default_radius(s.mesh);
    const FloatPlane raw = compute_ao(g, proj, preset, SimdPath::automatic, 2);
    const FloatPlane ours = blur_ao(raw, g, proj, preset, SimdPath::automatic, 2);

    SsaoParams conv_params = preset;
    conv_params.sampling.seed = 101; // independent of the tested kernel
    const FloatPlane conv = converged_ssao(g, proj, conv_params, 2, 4096);
    RayAoParams rp;
    rp.rays = 256;
    rp.radius = preset.occlusion.radius;
    rp.falloff_power = preset.occlusion.falloff_power;
    const FloatPlane rt = RayTracer(s.mesh, 2).ambient_occlusion(s.camera, g, rp, 2);

    const ErrorStats grain = compare_foreground(ours, conv, g);
    const ErrorStats accuracy = compare_foreground(ours, rt, g);
    std::printf("default preset at CornellBox 160x90: grain RMSE %.5f P99 %.5f, accuracy RMSE %.5f "
                "P99 %.5f\n",
                grain.rmse, grain.p99, accuracy.rmse, accuracy.p99);
    INFO("grain RMSE " << grain.rmse << " P99 " << grain.p99 << "; accuracy RMSE " << accuracy.rmse
                       << " P99 " << accuracy.p99);
    CHECK(grain.rmse < kTestGrainRmse);
    CHECK(grain.p99 < kTestGrainP99);
    CHECK(accuracy.rmse < kTestAccuracyRmse);
    CHECK(accuracy.p99 < kTestAccuracyP99);
}

#endif // __has_include("ssao/reference/reference.h")
