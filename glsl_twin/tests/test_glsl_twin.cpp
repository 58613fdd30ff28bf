// The shaders alone, on our own G-buffer and AO: bit for bit what compute_ao and blur_ao give, for
// both AO methods, because llvmpipe's division and square root are IEEE, every float in the
// shaders is precise and the horizon shader's transcendentals are ports of det_math_lanes.h.
// Plus the harness's own behaviour: renderer check, errors, odd sizes.
#include <catch2/catch.hpp>

#include <cstring>

#include "ssao/glsl_twin/compare.h"
#include "twin_fixture.h"

using namespace ssao;
using namespace ssao::glsl;
using namespace ssao::glsl::test;

namespace {

struct Case {
    const char* name;
    SsaoParams params;
};

SsaoParams with(int samples, float radius, bool hemisphere, int falloff, int noise, float bias) {
    SsaoParams p;
    p.sampling.samples = samples;
    p.occlusion.radius = radius;
    p.sampling.hemisphere = hemisphere;
    p.occlusion.falloff_power = falloff;
    p.sampling.noise_size = noise;
    p.occlusion.bias = bias;
    p.blur.mode = BlurMode::none;
    return p;
}

// The horizon method; radius and bias as fractions of the scene's default radius.
SsaoParams horizon(int slices, int steps, int spacing, int falloff, float radius_scale, float bias,
                   BlurMode blur, int blur_size = 0) {
    SsaoParams p;
    p.method = AoMethod::horizon;
    p.horizon.slices = slices;
    p.horizon.steps = steps;
    p.horizon.spacing_power = spacing;
    p.occlusion.falloff_power = falloff;
    p.occlusion.radius = radius_scale; // times default_radius(mesh), by the test
    p.occlusion.bias = bias;
    p.blur.mode = blur;
    p.blur.size = blur_size;
    return p;
}

const char* const kSharedMeshes[] = {"sponza", "bun_zipper", "CornellBox-Original", "ogre",
                                     "teapot"};

} // namespace

TEST_CASE("glsl: the context is llvmpipe, headless", "[glsl]") {
    const GlContext& c = context();
    INFO("GL_RENDERER " << c.renderer() << ", GL_VERSION " << c.version());
    CHECK(c.is_llvmpipe());
    CHECK(c.renderer().rfind("llvmpipe", 0) == 0);
    CHECK(c.max_size() >= 4096);
}

TEST_CASE("glsl: SSAO shader on our G-buffer is bit-identical to compute_ao", "[glsl]") {
    const Scene teapot = load_scene(shared_view("teapot"));
    const Scene cornell = load_scene(shared_view("CornellBox-Original"));
    const float rt = default_radius(teapot.mesh), rc = default_radius(cornell.mesh);
    // Every branch of the shader: hemisphere and sphere kernels, each falloff, noise tiles that do
    // and do not divide the image, a radius so large that samples go behind the eye and off screen.
    const Case cases[] = {
        {"default", with(16, rt, true, 1, 4, 0.02f)},
        {"one sample, binary", with(1, rt, true, 0, 1, 0.0f)},
        {"sphere kernel, falloff 3", with(32, rt, false, 3, 5, 0.1f)},
        {"64 samples, noise 7, falloff 8", with(64, 2.0f * rt, true, 8, 7, 0.5f)},
        {"huge radius (behind the eye)", with(16, 8.0f, true, 1, 4, 0.02f)},
        {"huge radius, sphere", with(24, 8.0f, false, 2, 3, 0.02f)},
    };
    for (const Scene* s : {&teapot, &cornell}) {
        const Camera cam = sized(s->camera, 333, 201); // odd sizes: no power-of-two luck
        const OurGBuffer ours = our_gbuffer(s->mesh, cam);
        for (const Case& c : cases) {
            SsaoParams p = c.params;
            if (s == &cornell && p.occlusion.radius == rt)
                p.occlusion.radius = rc * (p.occlusion.radius / rt);
            const FloatPlane cpu = compute_ao(ours.g, ours.proj, p, SimdPath::scalar, 1);
            const FloatPlane gl = renderer().compute_ao(ours.g, ours.proj, p);
            const DiffStats d = diff_stats(cpu, gl);
            INFO(s->name << ", " << c.name << ": " << d.nonzero << " px differ, max " << d.max);
            CHECK(d.nonzero == 0);
        }
    }
}

TEST_CASE("glsl: horizon shaders on our G-buffer are bit-identical to compute_ao and blur_ao",
          "[glsl]") {
    // Every branch of horizon.frag and the surface pass: one and many slices and steps, both
    // spacings, binary, linear, quadratic and steep falloffs, no bias and a large one, a seed
    // with high bits (folded into 32), a radius so large that most steps leave the screen; each
    // followed by the blur (the horizon method's default footprint is 3, whatever noise_size); a
    // finite thickness.
    struct HCase {
        const char* name;
        SsaoParams params;
    };
    HCase cases[] = {
        {"default 2x8 quadratic, falloff 1", horizon(2, 8, 2, 1, 1.0f, 0.02f, BlurMode::box)},
        {"1x1 linear, binary, no bias", horizon(1, 1, 1, 0, 1.0f, 0.0f, BlurMode::box)},
        {"4x12 linear, falloff 2, depth blur", horizon(4, 12, 1, 2, 1.0f, 0.02f, BlurMode::depth)},
        {"7x5, falloff 8, bias 0.5, 64-bit seed",
         horizon(7, 5, 2, 8, 1.5f, 0.5f, BlurMode::box, 5)},
        {"64 slices x 3 steps, binary", horizon(64, 3, 2, 0, 1.0f, 0.02f, BlurMode::none)},
        {"1 slice x 64 steps, falloff 2", horizon(1, 64, 1, 2, 1.0f, 0.02f, BlurMode::depth, 3)},
        {"huge radius (steps off screen)", horizon(3, 6, 2, 2, 40.0f, 0.02f, BlurMode::box)},
        {"2x12, thickness R / 4", horizon(2, 12, 2, 1, 1.0f, 0.02f, BlurMode::box, 3)},
        {"3x16, plane blur, coarse from 16 px (the accurate preset)",
         horizon(3, 16, 2, 1, 1.0f, 0.02f, BlurMode::plane)},
        {"2x8, coarse from 1 px (every level), huge radius",
         horizon(2, 8, 2, 1, 40.0f, 0.02f, BlurMode::plane, 5)},
        {"4x6 linear, coarse from 3 px, thickness",
         horizon(4, 6, 1, 2, 2.0f, 0.02f, BlurMode::box)},
    };
    cases[7].params.horizon.thickness = 0.25f;
    cases[8].params.horizon.lod_pixels = 16.0f;
    cases[9].params.horizon.lod_pixels = 1.0f;
    cases[10].params.horizon.lod_pixels = 3.0f;
    cases[10].params.horizon.thickness = 0.25f;
    cases[3].params.horizon.seed = 0x123456789abcdef0ull;
    cases[3].params.sampling.noise_size = 7; // not the footprint: size 5 is given
    cases[0].params.sampling.noise_size = 7; // blur size 0: the horizon footprint 3, not 7
    for (const char* stem : kSharedMeshes) {
        const Scene s = load_scene(shared_view(stem));
        const Camera cam = sized(s.camera, 333, 201); // odd sizes: no power-of-two luck
        const OurGBuffer ours = our_gbuffer(s.mesh, cam);
        for (const HCase& c : cases) {
            SsaoParams p = c.params;
            p.occlusion.radius = default_radius(s.mesh) * c.params.occlusion.radius;
            const FloatPlane cpu_raw = compute_ao(ours.g, ours.proj, p, SimdPath::scalar, 1);
            const FloatPlane cpu = blur_ao(cpu_raw, ours.g, ours.proj, p, SimdPath::scalar, 1);
            const FloatPlane gl_raw = renderer().compute_ao(ours.g, ours.proj, p);
            const FloatPlane gl = renderer().blur_ao(gl_raw, ours.g, ours.proj, p);
            const DiffStats d_raw = diff_stats(cpu_raw, gl_raw), d = diff_stats(cpu, gl);
            INFO(stem << ", " << c.name << ": raw " << d_raw.nonzero << " px differ (max "
                      << d_raw.max << "), blurred " << d.nonzero << " px differ (max " << d.max
                      << ")");
            CHECK(d_raw.nonzero == 0);
            CHECK(d.nonzero == 0);
            // From 1 and 3 px the coarse fetches change the answer on every mesh (from 16 px at
            // this size, some meshes' radius stays below 16 px: the pyramid is then not read).
            if (p.horizon.lod_pixels > 0.0f && p.horizon.lod_pixels < 4.0f) {
                SsaoParams full = p;
                full.horizon.lod_pixels = 0.0f;
                CHECK(diff_stats(cpu_raw, compute_ao(ours.g, ours.proj, full, SimdPath::scalar, 1))
                          .nonzero > 0);
            }
        }
    }
}

TEST_CASE("glsl: blur shaders on our AO are bit-identical to blur_ao", "[glsl]") {
    const Scene s = load_scene(shared_view("CornellBox-Original"));
    const Camera cam = sized(s.camera, 317, 179);
    const OurGBuffer ours = our_gbuffer(s.mesh, cam);
    SsaoParams p;
    p.occlusion.radius = default_radius(s.mesh);
    const FloatPlane raw = compute_ao(ours.g, ours.proj, p, SimdPath::automatic, 2);
    struct Blur {
        BlurMode mode;
        int size, noise;
        float tolerance;
    };
    // Odd and even footprints (even ones take one more tap on the negative side), one that is
    // wider than the image's border region, the default (size 0 = noise size), and tolerances that
    // mix almost nothing and almost everything.
    const Blur blurs[] = {{BlurMode::box, 0, 4, 0.05f},    {BlurMode::box, 1, 4, 0.05f},
                          {BlurMode::box, 2, 4, 0.05f},    {BlurMode::box, 5, 4, 0.05f},
                          {BlurMode::box, 64, 4, 0.05f},   {BlurMode::depth, 0, 4, 0.05f},
                          {BlurMode::depth, 3, 4, 1e-4f},  {BlurMode::depth, 8, 4, 0.5f},
                          {BlurMode::depth, 0, 7, 100.0f}, {BlurMode::none, 0, 4, 0.05f},
                          {BlurMode::plane, 0, 4, 0.003f}, {BlurMode::plane, 1, 4, 0.003f},
                          {BlurMode::plane, 6, 4, 1e-5f},  {BlurMode::plane, 3, 4, 10.0f},
                          {BlurMode::plane, 64, 4, 0.003f}};
    for (const Blur& b : blurs) {
        p.blur.mode = b.mode;
        p.blur.size = b.size;
        p.sampling.noise_size = b.noise;
        p.blur.depth_tolerance = b.tolerance;
        p.blur.plane_tolerance = b.tolerance;
        const FloatPlane cpu = blur_ao(raw, ours.g, ours.proj, p, SimdPath::scalar, 1);
        const FloatPlane gl = renderer().blur_ao(raw, ours.g, ours.proj, p);
        const DiffStats d = diff_stats(cpu, gl);
        INFO(to_string(b.mode) << " size " << b.size << " noise " << b.noise << " tolerance "
                               << b.tolerance << ": " << d.nonzero << " px differ, max " << d.max);
        CHECK(d.nonzero == 0);
    }
    // The horizon method's raw AO; blur size 0 is its footprint 4, whatever noise_size says.
    p.method = AoMethod::horizon;
    p.sampling.noise_size = 7;
    p.blur.size = 0;
    const FloatPlane hraw = compute_ao(ours.g, ours.proj, p, SimdPath::automatic, 2);
    p.blur.plane_tolerance = 0.003f;
    for (const BlurMode mode : {BlurMode::box, BlurMode::depth, BlurMode::plane}) {
        p.blur.mode = mode;
        const FloatPlane cpu = blur_ao(hraw, ours.g, ours.proj, p, SimdPath::scalar, 1);
        const FloatPlane gl = renderer().blur_ao(hraw, ours.g, ours.proj, p);
        INFO("horizon, " << to_string(mode) << ", size 0");
        CHECK(diff_stats(cpu, gl).nonzero == 0);
    }
}

TEST_CASE("glsl: tiny and odd image sizes render and match", "[glsl]") {
    const Scene s = load_scene(shared_view("teapot"));
    SsaoParams p;
    p.occlusion.radius = default_radius(s.mesh);
    renderer().set_mesh(s.mesh);
    for (const auto& wh : {std::make_pair(1, 1), std::make_pair(1, 9), std::make_pair(7, 3),
                           std::make_pair(65, 33)}) {
        const Camera cam = sized(s.camera, wh.first, wh.second);
        const GlFrame f = renderer().render(cam, p);
        REQUIRE(f.gbuffer.width() == wh.first);
        REQUIRE(f.ao.height() == wh.second);
        const OurGBuffer ours = our_gbuffer(s.mesh, cam);
        for (const AoMethod method : {AoMethod::seed, AoMethod::horizon}) {
            SsaoParams q = p;
            q.method = method;
            const GlFrame frame = renderer().render(cam, q); // the whole frame runs too
            REQUIRE(frame.ao_raw.width() == wh.first);
            const FloatPlane cpu = compute_ao(ours.g, ours.proj, q, SimdPath::automatic, 1);
            INFO(to_string(method) << " " << wh.first << "x" << wh.second);
            CHECK(diff_stats(cpu, renderer().compute_ao(ours.g, ours.proj, q)).nonzero == 0);
        }
    }
}

TEST_CASE("glsl: bad input is a clear error", "[glsl]") {
    GlRenderer& r = renderer();
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.indices = {0, 1};
    CHECK_THROWS_WITH(r.set_mesh(m), Catch::Contains("not a multiple of 3"));
    m.indices = {0, 1, 3};
    CHECK_THROWS_WITH(r.set_mesh(m), Catch::Contains("uses vertex 3 of 3"));
    m.indices = {0, 1, 2};
    m.normals = {{0, 0, 1}};
    CHECK_THROWS_WITH(r.set_mesh(m), Catch::Contains("1 normals for 3 positions"));
    m.normals.clear();
    REQUIRE_NOTHROW(r.set_mesh(m));

    Camera cam;
    SsaoParams p;
    GlRenderer fresh(context());
    CHECK_THROWS_WITH(fresh.render(cam, p), Catch::Contains("before set_mesh"));
    cam.width = context().max_size() + 1;
    CHECK_THROWS_WITH(r.render(cam, p), Catch::Contains("this GL's limit"));
    cam.width = 64;
    cam.fovy_deg = 0.0f;
    CHECK_THROWS_AS(r.render(cam, p), Error);
    cam.fovy_deg = 60.0f;
    p.sampling.samples = 0;
    CHECK_THROWS_WITH(r.render(cam, p), Catch::Contains("samples"));
    p.sampling.samples = 16;
    p.method = AoMethod::horizon; // the horizon method's own parameters are validated too
    p.horizon.slices = 0;
    CHECK_THROWS_WITH(r.render(cam, p), Catch::Contains("horizon_slices"));
    p.horizon.slices = 2;
    p.horizon.resolution = 2; // valid, but the twin has no shader for 2x2 blocks
    CHECK_THROWS_WITH(r.render(cam, p), Catch::Contains("horizon_resolution 2 has no shader"));
    p.horizon.resolution = 1;
    p.method = AoMethod::seed;

    GBuffer g;
    g.depth = FloatPlane(8, 8, 1.0f);
    g.nx = FloatPlane(8, 8, 0.0f);
    g.ny = FloatPlane(8, 8, 0.0f);
    g.nz = FloatPlane(4, 8, 0.0f);
    const Projection proj = make_projection(projection_matrix(cam));
    CHECK_THROWS_WITH(r.compute_ao(g, proj, p), Catch::Contains("normal planes"));
    g.nz = FloatPlane(8, 8, 0.0f);
    CHECK_THROWS_WITH(r.blur_ao(FloatPlane(7, 8), g, proj, p), Catch::Contains("sizes differ"));
    // Still usable after every refusal.
    CHECK(r.compute_ao(g, proj, p).at(3, 3) == 1.0f); // background: AO 1
}
