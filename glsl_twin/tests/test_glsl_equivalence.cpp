// The whole frame, each side with its own G-buffer, on every shared mesh: bounds set from the
// measurements in docs/glsl-twin.md (llvmpipe of Mesa 22.3.6, LLVM 15), with headroom for other
// llvmpipe builds (see TwinBounds for each figure and its margin).
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "ssao/glsl_twin/measure.h"
#include "twin_fixture.h"

using namespace ssao;
using namespace ssao::glsl;
using namespace ssao::glsl::test;

namespace {

// Each bound is about 4x the worst case measured over the five meshes at 1280x720 and the two
// 640x360 variants below (the comment names it). The margin is for other llvmpipe builds: which
// vertices snap one 1/256 pixel differently depends on whether LLVM fuses llvmpipe's viewport
// transform into an FMA (that alone moves the count by ~15%), and its float plane set-up on the
// instruction order. No bound on the largest normal or raw-AO difference of a single pixel beyond
// a loose one: those come from ill-conditioned pixels (vertex normals that cancel, a sample whose
// depth comparison one ulp decides), see docs/glsl-twin.md.
struct TwinBounds {
    double mismatch_fraction = 1.5e-4; // 3.8e-5, sponza (35 px of 921,600)
    size_t interior_mismatches = 8;    // 0 everywhere: a few allowed for z-fighting elsewhere
    double depth_max = 4e-6;           // 8.9e-7 (15 ulp), ogre: llvmpipe's float depth plane
    double depth_mean = 2e-7;          // 5.4e-8, CornellBox
    double normal_max = 0.08;          // 0.019, sponza: two exactly opposite vertex normals
    double normal_p999 = 5e-4;         // 1.1e-4, sponza
    double normal_mean = 1.5e-5;       // 3.4e-6, teapot without normals
    double ao_raw_p999 = 1.5e-3;       // 3.1e-4, sponza
    double ao_raw_mean = 1.5e-4;       // 3.8e-5, sponza
    double ao_max = 0.08;              // 0.021, sponza (blurred)
    double ao_p999 = 1.5e-2;           // 3.7e-3, sponza (blurred)
    double ao_mean = 1.5e-4;           // 3.5e-5, sponza (blurred)
};

// The horizon method reads only depth: its normal is made from the differences of neighbouring
// inverse distances, so the ulps by which llvmpipe's depth differs move every pixel's AO a
// little (more than half the pixels differ, against a few per cent for the seed), and a slope
// choice or a horizon that one ulp flips moves it more. Its AO figures, about 4x the worst
// measured (sponza: 1280x720 at the defaults, 640x360 binary with the depth-aware blur); the
// G-buffer's are the seed's.
TwinBounds horizon_bounds() {
    TwinBounds b;
    b.ao_raw_p999 = 0.04; // 9.5e-3, sponza 1280x720
    b.ao_raw_mean = 9e-4; // 2.2e-4, sponza 1280x720
    b.ao_max = 0.13;      // 0.034, sponza 640x360 binary, depth-aware blur
    b.ao_p999 = 0.016;    // 3.9e-3, sponza 1280x720
    b.ao_mean = 4e-4;     // 9.6e-5, sponza 1280x720
    return b;
}

void check_within(const std::string& name, const TwinMeasurement& m, const TwinBounds& b) {
    const Equivalence& e = m.full;
    INFO(name << " " << m.width << "x" << m.height << ": mismatch " << e.coverage.mismatched
              << " px (" << e.coverage.edge << " edge, " << e.coverage.interior
              << " interior), depth max " << e.depth.max << " mean " << e.depth.mean
              << ", normal p99.9 " << e.normal.p999 << " mean " << e.normal.mean
              << ", raw AO p99.9 " << e.ao_raw.p999 << " mean " << e.ao_raw.mean << ", AO max "
              << e.ao.max << " p99.9 " << e.ao.p999 << " mean " << e.ao.mean);
    CHECK(e.coverage.fraction() <= b.mismatch_fraction);
    CHECK(e.coverage.interior <= b.interior_mismatches);
    CHECK(e.depth.max <= b.depth_max);
    CHECK(e.depth.mean <= b.depth_mean);
    CHECK(e.normal.max <= b.normal_max);
    CHECK(e.normal.p999 <= b.normal_p999);
    CHECK(e.normal.mean <= b.normal_mean);
    CHECK(e.ao_raw.p999 <= b.ao_raw_p999);
    CHECK(e.ao_raw.mean <= b.ao_raw_mean);
    CHECK(e.ao.max <= b.ao_max);
    CHECK(e.ao.p999 <= b.ao_p999);
    CHECK(e.ao.mean <= b.ao_mean);
    // Given the same G-buffer, the shaders give our bits exactly.
    CHECK(m.ssao_on_our_gbuffer.nonzero == 0);
    CHECK(m.blur_on_our_ao.nonzero == 0);
}

} // namespace

TEST_CASE("glsl: whole frame within measured bounds on every shared mesh, 1280x720", "[glsl]") {
    for (const char* stem : {"sponza", "bun_zipper", "CornellBox-Original", "ogre", "teapot"}) {
        const Scene s = load_scene(shared_view(stem));
        SsaoParams p;
        p.occlusion.radius = default_radius(s.mesh);
        const Camera cam = sized(s.camera, 1280, 720);
        check_within(stem, measure_twin(renderer(), s.mesh, cam, p, 2), TwinBounds{});
    }
}

TEST_CASE("glsl: horizon method, whole frame within measured bounds on every shared mesh, "
          "1280x720",
          "[glsl]") {
    for (const char* stem : {"sponza", "bun_zipper", "CornellBox-Original", "ogre", "teapot"}) {
        const Scene s = load_scene(shared_view(stem));
        SsaoParams p;
        p.method = AoMethod::horizon;
        p.occlusion.radius = default_radius(s.mesh);
        const Camera cam = sized(s.camera, 1280, 720);
        check_within(std::string(stem) + ", horizon", measure_twin(renderer(), s.mesh, cam, p, 2),
                     horizon_bounds());
    }
}

TEST_CASE("glsl: horizon method, binary falloff and depth-aware blur, whole frame within bounds",
          "[glsl]") {
    for (const char* stem : {"sponza", "teapot"}) {
        const Scene s = load_scene(shared_view(stem));
        SsaoParams p;
        p.method = AoMethod::horizon;
        p.occlusion.radius = default_radius(s.mesh);
        p.occlusion.falloff_power = 0;
        p.horizon.slices = 4;
        p.horizon.steps = 12;
        p.horizon.spacing_power = 1;
        p.blur.mode = BlurMode::depth;
        check_within(std::string(stem) + ", horizon binary",
                     measure_twin(renderer(), s.mesh, sized(s.camera, 640, 360), p, 2),
                     horizon_bounds());
    }
}

TEST_CASE("glsl: depth-aware blur, sphere kernel, whole frame within bounds", "[glsl]") {
    const Scene s = load_scene(shared_view("teapot"));
    SsaoParams p;
    p.occlusion.radius = default_radius(s.mesh);
    p.sampling.hemisphere = false;
    p.blur.mode = BlurMode::depth;
    p.sampling.samples = 24;
    check_within("teapot, depth blur, sphere",
                 measure_twin(renderer(), s.mesh, sized(s.camera, 640, 360), p, 2), TwinBounds{});
}

TEST_CASE("glsl: meshes without normals: the geometry stage's face normals", "[glsl]") {
    Scene s = load_scene(shared_view("teapot"));
    s.mesh.normals.clear(); // the rasterizer then writes face normals, the twin its flat variant
    SsaoParams p;
    p.occlusion.radius = default_radius(s.mesh);
    const TwinMeasurement m = measure_twin(renderer(), s.mesh, sized(s.camera, 640, 360), p, 2);
    check_within("teapot, flat", m, TwinBounds{});
    // A face normal is one value per triangle on both sides; the two differ only as far as the
    // eye positions they are made from do (ours from a double-precision vertex transform, the
    // geometry stage's from float): measured 9.2e-5 at worst, on the smallest triangles, whose
    // cross product of two short edges amplifies an ulp of position.
    CHECK(m.full.normal.max <= 5e-4);
}

TEST_CASE("glsl: fill rule on edges through pixel centres", "[glsl]") {
    // Triangles sharing an edge that runs exactly through a row (or column) of pixel centres of an
    // 8x8 image (fovy 90: P00 = P11 = 1, so the vertices land on the 1/256-pixel grid exactly).
    // GL leaves the tie to the implementation. Vertical edge: both give the centres to the
    // triangle on the right (left-edge rule). Horizontal edge: llvmpipe renders FBOs with
    // gallium's top-left rule in memory order, row 0 first, i.e. it gives the centres to the
    // triangle ABOVE the edge in GL's y-up window coordinates; ssao::rasterize applies top-left
    // in y-up coordinates, the triangle BELOW. The test pins llvmpipe's side and reports ours
    // (docs/glsl-twin.md, "Fill rule").
    Camera cam;
    cam.eye = {0, 0, 0};
    cam.target = {0, 0, -1};
    cam.fovy_deg = 90.0f;
    cam.near = 0.5f;
    cam.far = 10.0f;
    cam.width = cam.height = 8;
    const glm::mat4 proj = projection_matrix(cam);
    REQUIRE(proj[0][0] == 1.0f);
    REQUIRE(proj[1][1] == 1.0f);
    auto at = [](float xw, float yw) {
        return glm::vec3(xw / 4.0f - 1.0f, yw / 4.0f - 1.0f, -1.0f);
    };
    SsaoParams p;
    p.occlusion.radius = 0.1f;
    struct Probe {
        bool horizontal;
        Mesh mesh;
    };
    Probe probes[2];
    // Horizontal edge y = 4.5: triangle 0 below it, 1 above.
    probes[0].horizontal = true;
    probes[0].mesh.positions = {at(0.25f, 4.5f), at(7.75f, 4.5f), at(4.0f, 0.5f), at(4.0f, 7.5f)};
    // Vertical edge x = 4.5: triangle 0 left of it, 1 right.
    probes[1].horizontal = false;
    probes[1].mesh.positions = {at(4.5f, 0.25f), at(4.5f, 7.75f), at(0.5f, 4.0f), at(7.5f, 4.0f)};
    for (Probe& pr : probes) {
        pr.mesh.normals.assign(4, glm::vec3(0, 0, 1));
        pr.mesh.indices = {0, 2, 1, 0, 1, 3};
        renderer().set_mesh(pr.mesh);
        const GlFrame gl = renderer().render(cam, p);
        const OurGBuffer ours = our_gbuffer(pr.mesh, cam);
        int ours_other_side = 0, elsewhere = 0;
        for (int y = 0; y < 8; ++y)
            for (int x = 0; x < 8; ++x) {
                const bool on_edge = (pr.horizontal ? y : x) == 4;
                const uint32_t a = ours.g.prim_id.at(x, y), b = gl.gbuffer.prim_id.at(x, y);
                if (on_edge && b != kNoPrimitive) CHECK(b == 1u); // above / right of the edge
                if (on_edge && b != kNoPrimitive) ours_other_side += a != b;
                if (!on_edge || !pr.horizontal) elsewhere += a != b;
            }
        INFO((pr.horizontal ? "horizontal" : "vertical") << " edge");
        CHECK(elsewhere == 0);
        if (ours_other_side)
            WARN("ssao::rasterize gives " << ours_other_side
                                          << " pixel centres on a horizontal edge "
                                             "to the triangle below it, llvmpipe to the one above");
    }
}
