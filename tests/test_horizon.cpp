// The horizon method: every SIMD path gives the scalar reference's bits; planes do not occlude
// themselves; a crease is occluded as the ray-traced reference says, and not beyond the radius.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>

#include "ssao/ao/pipeline.h"
#include "ssao/scenes/scene.h"
#if __has_include("ssao/reference/reference.h")
#include "ssao/reference/reference.h"
#define SSAO_HAVE_REFERENCE 1
#endif
#include "test_support.h"

using namespace ssao;

namespace {

struct Rendered {
    GBuffer g;
    Projection proj;
};

Rendered render(const Mesh& mesh, const Camera& cam, int threads = 2) {
    RasterParams rp;
    rp.width = cam.width;
    rp.height = cam.height;
    rp.threads = threads;
    const glm::mat4 P = projection_matrix(cam);
    return {rasterize(mesh, view_matrix(cam), P, rp), make_projection(P)};
}

Mesh quads(std::initializer_list<std::array<glm::vec3, 4>> faces) {
    Mesh m;
    for (const auto& f : faces) {
        const uint32_t b = uint32_t(m.positions.size());
        // One by one: GCC 12 for aarch64 warns (-Wstringop-overflow, a false positive) about the
        // inlined range insert.
        for (const glm::vec3& p : f) m.positions.push_back(p);
        m.indices.insert(m.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
    }
    return m;
}

SsaoParams horizon_params(float radius, int slices, int steps) {
    SsaoParams p;
    p.method = AoMethod::horizon;
    p.occlusion.radius = radius;
    p.horizon.slices = slices;
    p.horizon.steps = steps;
    p.blur.mode = BlurMode::none;
    return p;
}

std::vector<SimdPath> supported_paths() {
    std::vector<SimdPath> paths;
    for (SimdPath k :
         {SimdPath::scalar, SimdPath::sse41, SimdPath::avx2, SimdPath::avx512, SimdPath::neon})
        if (simd_path_supported(k)) paths.push_back(k);
    return paths;
}

} // namespace

TEST_CASE("horizon: every SIMD path and thread count gives the scalar bits on every shared mesh",
          "[horizon][shared]") {
    const std::vector<SimdPath> paths = supported_paths();
    for (const char* view : {"sponza.view", "bun_zipper.view", "CornellBox-Original.view",
                             "ogre.view", "teapot.view"}) {
        Scene s = load_scene(test::shared_mesh(view));
        for (const auto& [w, h] : {std::pair<int, int>{480, 270}, {333, 187}}) {
            s.camera.width = w, s.camera.height = h;
            const Rendered r = render(s.mesh, s.camera);
            struct Variant {
                int slices, steps, power, falloff;
                float bias, thickness, lod;
                int resolution = 1;
            };
            for (const Variant v :
                 {Variant{2, 8, 2, 1, 0.02f, 0.0f, 0.0f}, Variant{3, 5, 1, 0, 0.0f, 0.0f, 0.0f},
                  Variant{1, 4, 2, 2, 0.1f, 0.0f, 0.0f}, Variant{2, 6, 2, 1, 0.02f, 0.25f, 0.0f},
                  Variant{2, 9, 2, 1, 0.02f, 0.0f, 2.0f}, Variant{1, 7, 1, 1, 0.02f, 0.25f, 5.5f},
                  Variant{2, 8, 2, 1, 0.02f, 0.0f, 0.0f, 2},
                  Variant{1, 7, 1, 1, 0.02f, 0.25f, 5.5f, 2}}) {
                SsaoParams p = horizon_params(default_radius(s.mesh), v.slices, v.steps);
                p.horizon.spacing_power = v.power;
                p.horizon.thickness = v.thickness;
                p.horizon.lod_pixels = v.lod;
                p.horizon.resolution = v.resolution;
                p.occlusion.falloff_power = v.falloff;
                p.occlusion.bias = v.bias;
                const uint64_t ref = hash_plane(compute_ao(r.g, r.proj, p, SimdPath::scalar, 1));
                for (SimdPath k : paths)
                    for (int threads : {1, 3}) {
                        if (k == SimdPath::scalar && threads == 1) continue;
                        INFO(view << " " << w << "x" << h << " " << to_string(k) << " threads "
                                  << threads << " slices " << v.slices << " steps " << v.steps
                                  << " thickness " << v.thickness << " lod " << v.lod
                                  << " resolution " << v.resolution);
                        CHECK(hash_plane(compute_ao(r.g, r.proj, p, k, threads)) == ref);
                    }
            }
        }
    }
}

TEST_CASE("horizon: planes up to 85 degrees from the view do not occlude themselves", "[horizon]") {
    for (int angle : {0, 30, 60, 75, 85}) {
        const double a = angle * 3.14159265358979323846 / 180.0; // test input only
        const float c = float(std::cos(a)), s = float(std::sin(a));
        const glm::vec3 u(20, 0, 0), v(0, 20 * c, -20 * s);
        Camera cam;
        cam.eye = {0, 0, 3};
        cam.target = {0, 0, 0};
        cam.width = 128;
        cam.height = 96;
        const Rendered r = render(quads({{-u - v, u - v, u + v, -u + v}}), cam);
        // On 2x2 blocks the grid's NDC and pixels per unit are half the image's: a mismatch
        // would tilt the reconstructed plane and occlude it.
        for (int resolution : {1, 2})
            for (SimdPath k : supported_paths()) {
                SsaoParams p = horizon_params(0.3f, 4, 8);
                p.horizon.resolution = resolution;
                const FloatPlane ao = compute_ao(r.g, r.proj, p, k, 2);
                size_t n = 0;
                for (int y = 0; y < cam.height; ++y)
                    for (int x = 0; x < cam.width; ++x)
                        if (r.g.depth.at(x, y) < 1.0f) {
                            INFO("angle " << angle << " path " << to_string(k) << " resolution "
                                          << resolution << " pixel " << x << "," << y);
                            REQUIRE(ao.at(x, y) == 1.0f);
                            ++n;
                        }
                CHECK(n > 1000);
            }
    }
}

#ifdef SSAO_HAVE_REFERENCE
TEST_CASE("horizon: a crease matches the ray-traced reference and ends at the radius",
          "[horizon][reference]") {
    // Floor y = 0 and wall z = 0 meeting along x, seen from the front and above.
    const Mesh m =
        quads({{glm::vec3(-5, 0, 0), glm::vec3(5, 0, 0), glm::vec3(5, 0, 5), glm::vec3(-5, 0, 5)},
               {glm::vec3(-5, 0, 0), glm::vec3(-5, 5, 0), glm::vec3(5, 5, 0), glm::vec3(5, 0, 0)}});
    Camera cam;
    cam.eye = {0, 2.5f, 4};
    cam.target = {0, 0.5f, 0};
    cam.width = 160;
    cam.height = 120;
    const Rendered r = render(m, cam);
    const float radius = 0.5f;
    reference::RayAoParams rp;
    rp.rays = 256;
    rp.radius = radius;
    rp.falloff_power = 1;
    const reference::RayTracer tracer(m, 2);
    const FloatPlane rt = tracer.ambient_occlusion(cam, r.g, rp, 2);
    const glm::dmat4 inv =
        glm::inverse(glm::dmat4(projection_matrix(cam)) * glm::dmat4(view_matrix(cam)));
    for (int resolution : {1, 2}) {
        SsaoParams p = horizon_params(radius, 16, 16);
        p.horizon.resolution = resolution;
        const FloatPlane ao = compute_ao(r.g, r.proj, p, SimdPath::automatic, 2);
        const reference::ErrorStats e = reference::compare_foreground(ao, rt, r.g);
        std::printf("horizon crease 16x16 on %dx%d pixels vs ray traced: RMSE %.4f, bias %+.4f\n",
                    resolution, resolution, e.rmse, e.bias);
        CHECK(e.rmse < 0.03);
        CHECK(std::fabs(e.bias) < 0.01);
        // A point farther than R from the crease sees no occluder within R: exactly unoccluded.
        // The margin is the plane fetch's reach: a texel's plane is extrapolated up to half a
        // texel (0.02 here, 4 % of R) past the crease; on 2x2 blocks a pixel also takes the AO
        // of grid pixels up to 1.5 pixels away, each with its own reach (together 16 % of R).
        const double margin = resolution == 1 ? 1.1 : 1.2;
        int far = 0;
        for (int y = 0; y < cam.height; ++y)
            for (int x = 0; x < cam.width; ++x) {
                const double d = r.g.depth.at(x, y);
                if (!(d < 1.0)) continue;
                const glm::dvec4 ndc((x + 0.5) / cam.width * 2 - 1, (y + 0.5) / cam.height * 2 - 1,
                                     d * 2 - 1, 1.0);
                const glm::dvec4 w = inv * ndc;
                const double to_crease = std::max(w.y / w.w, w.z / w.w); // floor: z, wall: y
                if (to_crease > margin * radius) {
                    INFO("pixel " << x << "," << y << " " << to_crease << " from the crease");
                    CHECK(ao.at(x, y) == 1.0f);
                    ++far;
                }
            }
        CHECK(far > 1000);
    }
}
#endif
