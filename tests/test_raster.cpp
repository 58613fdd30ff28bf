// The rasterizer: coverage rules, clipping, depth and normal accuracy, thread determinism.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>

#include "ssao/core/error.h"
#include "ssao/raster/rasterizer.h"
#include "ssao/scenes/camera.h"
#include "ssao/scenes/scene.h"
#include "test_support.h"

using namespace ssao;

namespace {

// Identity view and projection: clip = (x, y, z, 1), so window x = (x + 1) * W / 2 exactly.
RasterParams viewport(int w, int h, int threads = 1) {
    RasterParams p;
    p.width = w;
    p.height = h;
    p.threads = threads;
    return p;
}

// A vertex at window position (wx, wy) of a W x H viewport under identity matrices.
glm::vec3 at_window(double wx, double wy, int w, int h, float z = 0.0f) {
    return {float(wx / (0.5 * w) - 1.0), float(wy / (0.5 * h) - 1.0), z};
}

// A regular grid of n x n quads (2 triangles each) over window rectangle [x0, x1] x [y0, y1],
// rotated by `angle` (radians, test input only) about the rectangle's centre.
Mesh window_grid(int n, double x0, double y0, double x1, double y1, double angle, int w, int h) {
    Mesh m;
    const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    const double c = std::cos(angle), s = std::sin(angle);
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const double px = x0 + (x1 - x0) * i / n - cx, py = y0 + (y1 - y0) * j / n - cy;
            m.positions.push_back(at_window(cx + c * px - s * py, cy + s * px + c * py, w, h));
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const uint32_t a = uint32_t(j * (n + 1) + i), b = a + 1, d = a + uint32_t(n + 1),
                           e = d + 1;
            // Alternate the diagonal so both orientations of shared edges occur.
            if ((i + j) % 2)
                m.indices.insert(m.indices.end(), {a, b, e, a, e, d});
            else
                m.indices.insert(m.indices.end(), {a, b, d, b, e, d});
        }
    return m;
}

// Pixels whose centre lies strictly inside the rotated rectangle, at least `margin` pixels from
// its boundary (so that the expectation does not depend on the fill rule).
bool inside_rotated(double px, double py, double x0, double y0, double x1, double y1, double angle,
                    double margin) {
    const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    const double c = std::cos(-angle), s = std::sin(-angle);
    const double dx = px - cx, dy = py - cy;
    const double ux = c * dx - s * dy, uy = s * dx + c * dy;
    return std::fabs(ux) < 0.5 * (x1 - x0) - margin && std::fabs(uy) < 0.5 * (y1 - y0) - margin;
}

size_t count_value(const Plane<uint32_t>& p, uint32_t v) {
    size_t n = 0;
    for (int y = 0; y < p.height(); ++y)
        for (int x = 0; x < p.width(); ++x) n += p.at(x, y) == v;
    return n;
}

} // namespace

TEST_CASE("raster: a finely triangulated grid covers every inside pixel exactly once", "[raster]") {
    const int W = 97, H = 83; // not multiples of the tile size
    const glm::mat4 I(1.0f);
    for (double angle : {0.0, 0.1, 0.5, 0.7853981633974483, 1.3, 2.9})
        for (double offset : {0.0, 0.125, 0.5, 0.37109375}) {
            const double x0 = 10 + offset, y0 = 8 + offset, x1 = 85 + offset, y1 = 74 - offset;
            const Mesh m = window_grid(23, x0, y0, x1, y1, angle, W, H);
            const Plane<uint32_t> cover = count_coverage(m, I, I, viewport(W, H));
            size_t inside = 0, bad = 0;
            for (int y = 0; y < H; ++y)
                for (int x = 0; x < W; ++x) {
                    const uint32_t c = cover.at(x, y);
                    if (c > 1) ++bad; // double coverage anywhere is a bug
                    if (inside_rotated(x + 0.5, y + 0.5, x0, y0, x1, y1, angle, 1.0)) {
                        ++inside;
                        if (c != 1) ++bad;
                    }
                }
            INFO("angle " << angle << " offset " << offset);
            CHECK(inside > 2000);
            CHECK(bad == 0);
        }
}

TEST_CASE("raster: a fan of slivers around a centre has no cracks and no double hits", "[raster]") {
    const int W = 64, H = 64;
    const glm::mat4 I(1.0f);
    for (double offset : {0.0, 0.25, 0.5, 0.1171875}) {
        for (int spokes : {7, 64, 501}) {
            Mesh m;
            const double cx = 32 + offset, cy = 31 + offset, r = 29.0;
            m.positions.push_back(at_window(cx, cy, W, H));
            for (int k = 0; k < spokes; ++k) {
                const double a = 2 * 3.14159265358979323846 * k / spokes;
                m.positions.push_back(at_window(cx + r * std::cos(a), cy + r * std::sin(a), W, H));
            }
            for (int k = 0; k < spokes; ++k)
                m.indices.insert(m.indices.end(),
                                 {0u, uint32_t(1 + k), uint32_t(1 + (k + 1) % spokes)});
            const Plane<uint32_t> cover = count_coverage(m, I, I, viewport(W, H));
            size_t bad = 0, inside = 0;
            const double inner = r * std::cos(3.14159265358979323846 / spokes) - 1.0;
            for (int y = 0; y < H; ++y)
                for (int x = 0; x < W; ++x) {
                    const double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
                    if (cover.at(x, y) > 1) ++bad;
                    if (dx * dx + dy * dy < inner * inner) {
                        ++inside;
                        if (cover.at(x, y) != 1) ++bad;
                    }
                }
            INFO("spokes " << spokes << " offset " << offset);
            CHECK(inside > 100);
            CHECK(bad == 0);
        }
    }
}

TEST_CASE("raster: top-left rule on edges through pixel centres", "[raster]") {
    // A square whose edges pass exactly through pixel centres, split along its diagonal (which also
    // passes through centres). With y up: the left and top edges are inclusive, right and bottom
    // not.
    const int W = 16, H = 16;
    const glm::mat4 I(1.0f);
    Mesh m;
    m.positions = {at_window(2.5, 3.5, W, H), at_window(9.5, 3.5, W, H), at_window(9.5, 10.5, W, H),
                   at_window(2.5, 10.5, W, H)};
    m.indices = {0, 1, 2, 0, 2, 3};
    for (int winding = 0; winding < 2; ++winding) {
        if (winding) m.indices = {0, 2, 1, 0, 3, 2}; // clockwise: same coverage
        const Plane<uint32_t> cover = count_coverage(m, I, I, viewport(W, H));
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                // Centres x + 0.5 in [2.5, 9.5): left edge in, right edge out;
                // y + 0.5 in (3.5, 10.5]: top edge in, bottom edge out.
                const bool expect = x >= 2 && x < 9 && y > 3 && y <= 10;
                INFO("pixel " << x << "," << y << " winding " << winding);
                REQUIRE(cover.at(x, y) == (expect ? 1u : 0u));
            }
    }
}

TEST_CASE("raster: degenerate and non-finite triangles are dropped and counted", "[raster]") {
    const int W = 32, H = 32;
    const glm::mat4 I(1.0f);
    Mesh m;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    m.positions = {at_window(4, 4, W, H),   at_window(28, 4, W, H), at_window(16, 28, W, H),
                   glm::vec3(nan, 0, 0),    glm::vec3(0, inf, 0),   at_window(4, 4, W, H),
                   at_window(16, 16, W, H), at_window(28, 28, W, H)};
    m.indices = {0, 1, 2,  // fine
                 0, 3, 1,  // NaN vertex
                 4, 1, 2,  // Inf vertex
                 0, 5, 1,  // repeated vertex: zero area
                 0, 6, 7}; // collinear: zero area
    RasterStats st;
    const GBuffer g = rasterize(m, I, I, viewport(W, H), &st);
    CHECK(st.triangles_in == 5);
    CHECK(st.triangles_dropped == 4);
    CHECK(st.triangles_rasterized == 1);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            REQUIRE(std::isfinite(g.depth.at(x, y)));
            REQUIRE(std::isfinite(g.nx.at(x, y)));
            REQUIRE((g.prim_id.at(x, y) == 0 || g.prim_id.at(x, y) == kNoPrimitive));
        }
    Mesh bad = m;
    bad.indices.push_back(99);
    bad.indices.push_back(0);
    bad.indices.push_back(1);
    CHECK_THROWS_WITH(rasterize(bad, I, I, viewport(W, H)), Catch::Contains("triangle 5"));
    CHECK_THROWS_AS(rasterize(m, I, I, viewport(0, H)), Error);
    CHECK_THROWS_AS(rasterize(m, I, I, viewport(W, 70000)), Error);
}

namespace {

// Expected GL window depth of the plane n.p = d (eye space) seen through pixel (x, y), in double
// from the float projection matrix actually used; NaN when the pixel ray misses the plane between
// the near and far planes.
double plane_depth(const Camera& cam, const glm::mat4& P, const glm::dvec3& n_eye, double d_eye,
                   int x, int y) {
    const double ndc_x = (x + 0.5) / cam.width * 2 - 1, ndc_y = (y + 0.5) / cam.height * 2 - 1;
    const glm::dvec3 dir(ndc_x / double(P[0][0]), ndc_y / double(P[1][1]), -1.0); // eye z = -1
    const double denom = glm::dot(n_eye, dir);
    if (denom == 0) return NAN;
    const double s = d_eye / denom; // point = s * dir, eye z = -s
    if (!(s >= cam.near && s <= cam.far)) return NAN;
    const double zc = double(P[2][2]) * -s + double(P[3][2]);
    return 0.5 * (zc / s) + 0.5;
}

} // namespace

TEST_CASE("raster: depth of a tilted plane crossing the near plane matches the analytic depth",
          "[raster]") {
    // A large floor crossing the near plane and reaching behind the eye, seen at a slant.
    Camera cam;
    cam.eye = {0.0f, 1.0f, 0.0f};
    cam.target = {0.0f, 0.2f, -3.0f};
    cam.fovy_deg = 60.0f;
    cam.near = 0.1f;
    cam.far = 50.0f;
    cam.width = 160;
    cam.height = 120;
    Mesh floor;
    floor.positions = {{-100, 0, -100}, {-100, 0, 100}, {100, 0, 100}, {100, 0, -100}}; // faces +y
    floor.indices = {0, 1, 2, 0, 2, 3};
    const glm::mat4 V = view_matrix(cam), P = projection_matrix(cam);
    RasterParams rp = viewport(cam.width, cam.height);
    RasterStats st;
    const GBuffer g = rasterize(floor, V, P, rp, &st);
    CHECK(st.triangles_clipped == 2);
    // The plane y = 0 in eye space: n_eye = mat3(V) * (0,1,0), d = n_eye . eye-space point.
    const glm::dmat4 Vd(V);
    const glm::dvec3 n_eye = glm::dvec3(Vd * glm::dvec4(0, 1, 0, 0));
    const double d_eye = glm::dot(n_eye, glm::dvec3(Vd * glm::dvec4(0, 0, 0, 1)));
    double max_err = 0;
    glm::ivec2 worst(0);
    size_t covered = 0, mismatched = 0;
    auto expect_covered = [&](int x, int y) {
        const double e = plane_depth(cam, P, n_eye, d_eye, x, y);
        return !std::isnan(e) && e < 1.0;
    };
    for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x) {
            const bool want = expect_covered(x, y), got = g.depth.at(x, y) < 1.0f;
            if (want != got) {
                // Only the pixel row where the plane meets the far plane may go either way.
                const bool boundary = (y > 0 && expect_covered(x, y - 1) != want) ||
                                      (y + 1 < cam.height && expect_covered(x, y + 1) != want);
                mismatched += !boundary;
            }
            if (!want || !got) continue;
            ++covered;
            const double err =
                std::fabs(double(g.depth.at(x, y)) - plane_depth(cam, P, n_eye, d_eye, x, y));
            if (err > max_err) {
                max_err = err;
                worst = {x, y};
            }
            // Normals: the floor's eye-space normal everywhere (mesh without normals: face normal).
            const double dn = std::fabs(g.nx.at(x, y) - n_eye.x) +
                              std::fabs(g.ny.at(x, y) - n_eye.y) +
                              std::fabs(g.nz.at(x, y) - n_eye.z);
            CHECK(dn < 1e-5);
        }
    INFO("max window-depth error " << max_err);
    std::printf(
        "raster tilted plane: %zu pixels, max |depth - analytic| = %.3g at (%d, %d), depth %.9g\n",
        covered, max_err, worst.x, worst.y, g.depth.at(worst.x, worst.y));
    CHECK(covered > size_t(cam.width * cam.height / 3));
    CHECK(mismatched == 0);
    // Measured 2.97e-8: half an ulp of float32 in [0.5, 1). Depth is a double-precision plane
    // through the unsnapped vertices, rounded once, so the bound is one ulp there (2^-24).
    CHECK(max_err <= 0x1p-24);
}

TEST_CASE("raster: triangles behind the eye draw nothing, a camera inside a box sees only walls",
          "[raster]") {
    Camera cam;
    cam.eye = {0.0f, 0.0f, 0.0f};
    cam.target = {0.0f, 0.0f, -1.0f};
    cam.near = 0.05f;
    cam.far = 10.0f;
    cam.width = 64;
    cam.height = 48;
    const glm::mat4 V = view_matrix(cam), P = projection_matrix(cam);
    Mesh behind;
    behind.positions = {{-1, -1, 2}, {1, -1, 2}, {0, 1, 2}};
    behind.indices = {0, 1, 2};
    RasterStats st;
    GBuffer g = rasterize(behind, V, P, viewport(cam.width, cam.height), &st);
    CHECK(count_value(g.prim_id, kNoPrimitive) == size_t(cam.width * cam.height));
    CHECK(st.triangles_culled == 1);

    Mesh box = builtin_mesh("box"); // unit cube centred on the origin, around the eye
    for (glm::vec3& p : box.positions) p = p * 4.0f;
    for (int view = 0; view < 3; ++view) {
        cam.target = view == 0   ? glm::vec3(0, 0, -1)
                     : view == 1 ? glm::vec3(1, 0.3f, 0.2f)
                                 : glm::vec3(0.2f, -1, 0.1f);
        cam.up = view == 2 ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
        g = rasterize(box, view_matrix(cam), projection_matrix(cam),
                      viewport(cam.width, cam.height), &st);
        INFO("view " << view);
        CHECK(count_value(g.prim_id, kNoPrimitive) == 0);
    }
}

TEST_CASE("raster: normals of a sphere match the analytic normals", "[raster]") {
    Mesh sphere = builtin_mesh("sphere"); // icosphere of radius 0.5 with smooth normals
    for (glm::vec3& p : sphere.positions) p = p * 2.0f;
    Camera cam;
    cam.eye = {0.0f, 0.0f, 3.0f};
    cam.target = {0.0f, 0.0f, 0.0f};
    cam.fovy_deg = 45.0f;
    cam.near = 0.5f;
    cam.far = 10.0f;
    cam.width = 128;
    cam.height = 128;
    const glm::mat4 V = view_matrix(cam), P = projection_matrix(cam);
    const GBuffer g = rasterize(sphere, V, P, viewport(cam.width, cam.height));
    const double t = std::tan(cam.fovy_deg * 3.14159265358979323846 / 360.0);
    double max_angle = 0;
    size_t n = 0;
    for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x) {
            if (g.depth.at(x, y) >= 1.0f) continue;
            // Ray-sphere intersection in eye space (sphere centre at (0, 0, -3), radius 1).
            const glm::dvec3 dir = glm::normalize(glm::dvec3(
                ((x + 0.5) / cam.width * 2 - 1) * t, ((y + 0.5) / cam.height * 2 - 1) * t, -1));
            const glm::dvec3 c(0, 0, -3);
            const double b = glm::dot(dir, c), disc = b * b - (glm::dot(c, c) - 1);
            if (disc < 0.05) continue; // silhouette pixels: the tessellation decides
            const glm::dvec3 hit = dir * (b - std::sqrt(disc));
            const glm::dvec3 expect = glm::normalize(hit - c);
            const glm::dvec3 got(g.nx.at(x, y), g.ny.at(x, y), g.nz.at(x, y));
            REQUIRE(std::fabs(glm::length(got) - 1.0) < 1e-6);
            max_angle = std::max(max_angle, std::acos(std::min(1.0, glm::dot(got, expect))));
            ++n;
        }
    const double deg = max_angle * 180.0 / 3.14159265358979323846;
    std::printf("raster sphere normals: %zu pixels, max angle error %.3f deg\n", n, deg);
    CHECK(n > 5000);
    CHECK(deg < 1.5); // measured 1.12: the tessellation of the level-3 icosphere, not interpolation
}

TEST_CASE("raster: a flat-shaded OBJ cube gives its faces' normals on every pixel", "[raster]") {
    // tests/data/flat_cube.obj: 8 positions, 6 face normals; quad f is triangles 2f and 2f + 1.
    const Mesh cube = load_mesh(std::string(SSAO_SOURCE_DIR) + "/tests/data/flat_cube.obj");
    const glm::dvec3 face[6] = {{0, 0, -1}, {0, 0, 1}, {0, -1, 0},
                                {0, 1, 0},  {1, 0, 0}, {-1, 0, 0}};
    Camera cam;
    cam.eye = {2.5f, 1.8f, 3.2f};
    cam.target = {0.0f, 0.1f, 0.0f};
    cam.fovy_deg = 50.0f;
    cam.near = 0.5f;
    cam.far = 20.0f;
    cam.width = 160;
    cam.height = 120;
    const glm::mat4 V = view_matrix(cam), P = projection_matrix(cam);
    const glm::dmat3 R = glm::dmat3(glm::dmat4(V)); // the view's rotation
    size_t pixels = 0, exact = 0;
    int faces_seen = 0;
    double max_error = 0;
    for (const bool cull : {false, true}) {
        RasterParams rp = viewport(cam.width, cam.height);
        rp.cull_backfaces = cull;
        const GBuffer g = rasterize(cube, V, P, rp);
        for (int y = 0; y < cam.height; ++y)
            for (int x = 0; x < cam.width; ++x) {
                const uint32_t t = g.prim_id.at(x, y);
                if (t == kNoPrimitive) continue;
                REQUIRE(t < 12);
                faces_seen |= 1 << (t / 2);
                // The view's rotation is orthonormal only to float precision.
                const glm::dvec3 want = glm::normalize(R * face[t / 2]);
                const glm::dvec3 got(g.nx.at(x, y), g.ny.at(x, y), g.nz.at(x, y));
                double e = 0;
                for (int c = 0; c < 3; ++c) e = std::max(e, std::fabs(got[c] - want[c]));
                max_error = std::max(max_error, e);
                exact += got == glm::dvec3(glm::vec3(want));
                ++pixels;
            }
    }
    std::printf("raster flat cube: %zu pixels, max normal component error %.3g, %zu exact\n",
                pixels, max_error, exact);
    CHECK(faces_seen == ((1 << 1) | (1 << 3) | (1 << 4))); // +z, +y, +x: towards the eye
    CHECK(pixels > 2 * 4000);
    CHECK(max_error <= 1e-6);
}

TEST_CASE("raster: buffers are bit-identical for 1, 2, 3, 4 and 8 threads", "[raster][shared]") {
    for (const char* view : {"sponza.view", "teapot.view"}) {
        const Scene s = load_scene(test::shared_mesh(view));
        const glm::mat4 V = view_matrix(s.camera), P = projection_matrix(s.camera);
        uint64_t ref[3] = {};
        for (int threads : {1, 2, 3, 4, 8}) {
            const GBuffer g =
                rasterize(s.mesh, V, P, viewport(s.camera.width, s.camera.height, threads));
            const FloatPlane* n[3] = {&g.nx, &g.ny, &g.nz};
            const uint64_t h[3] = {hash_plane(g.depth), hash_planes(n, 3), hash_plane(g.prim_id)};
            if (threads == 1) std::copy(h, h + 3, ref);
            INFO(view << " threads " << threads);
            CHECK(h[0] == ref[0]);
            CHECK(h[1] == ref[1]);
            CHECK(h[2] == ref[2]);
        }
    }
}

TEST_CASE("raster: a requested profile changes no bit of the buffers", "[raster][shared]") {
    for (const char* view : {"sponza.view", "teapot.view"}) {
        const Scene s = load_scene(test::shared_mesh(view));
        const glm::mat4 V = view_matrix(s.camera), P = projection_matrix(s.camera);
        for (int threads : {1, 2, 3}) {
            INFO(view << " threads " << threads);
            RasterParams rp = viewport(s.camera.width, s.camera.height, threads);
            RasterStats plain_stats, profiled_stats;
            const GBuffer plain = rasterize(s.mesh, V, P, rp, &plain_stats);
            RasterProfile prof;
            prof.bin_entries = 12345; // overwritten
            rp.profile = &prof;
            GBuffer profiled;
            rasterize(s.mesh, V, P, rp, profiled, &profiled_stats);
            const FloatPlane* a[3] = {&plain.nx, &plain.ny, &plain.nz};
            const FloatPlane* b[3] = {&profiled.nx, &profiled.ny, &profiled.nz};
            CHECK(hash_plane(plain.depth) == hash_plane(profiled.depth));
            CHECK(hash_planes(a, 3) == hash_planes(b, 3));
            CHECK(hash_plane(plain.prim_id) == hash_plane(profiled.prim_id));
            CHECK(plain_stats.triangles_rasterized == profiled_stats.triangles_rasterized);
            // What a profile holds, not how long anything took.
            CHECK(prof.bin_entries != 12345);
            CHECK(prof.bin_entries >= profiled_stats.triangles_rasterized);
            CHECK(prof.scratch_bytes > prof.bin_entries);
            for (double ms : {prof.prepare_wall_ms, prof.vertex_wall_ms, prof.setup_wall_ms,
                              prof.merge_wall_ms, prof.tiles_wall_ms, prof.vertex_ms, prof.setup_ms,
                              prof.bin_sort_ms, prof.merge_ms, prof.clear_ms, prof.scan_ms,
                              prof.resolve_ms, prof.wait_ms, prof.threads_cpu_ms})
                CHECK(ms >= 0.0);
            CHECK(prof.threads_wall_ms > 0.0);
            if (threads == 1) CHECK(prof.wait_ms == 0.0); // nothing to wait for on one thread
        }
    }
}

TEST_CASE("raster: every supported tile kernel path gives the same buffers, others throw",
          "[raster][shared]") {
#if defined(__aarch64__)
    const SimdPath kBaseline = SimdPath::neon;
#else
    const SimdPath kBaseline = SimdPath::sse41;
#endif
    for (const char* view : {"sponza.view", "ogre.view"}) {
        const Scene s = load_scene(test::shared_mesh(view));
        const glm::mat4 V = view_matrix(s.camera), P = projection_matrix(s.camera);
        uint64_t ref[3] = {};
        int ran = 0;
        for (SimdPath path : {SimdPath::scalar, SimdPath::sse41, SimdPath::avx2, SimdPath::avx512,
                              SimdPath::neon, SimdPath::automatic})
            for (int threads : {1, 3}) {
                INFO(view << ", path " << to_string(path) << ", threads " << threads);
                RasterParams rp = viewport(s.camera.width, s.camera.height, threads);
                rp.path = path;
                if (!simd_path_supported(path)) {
                    GBuffer g;
                    CHECK_THROWS_WITH(rasterize(s.mesh, V, P, rp, g),
                                      Catch::Contains("not supported by this CPU"));
                    CHECK(g.width() == 0); // nothing was written
                    CHECK_THROWS_AS(count_coverage(s.mesh, V, P, rp), Error);
                    continue;
                }
                RasterStats st;
                const GBuffer g = rasterize(s.mesh, V, P, rp, &st);
                // The kernel that ran: scalar has none of its own and runs the baseline.
                const SimdPath expected =
                    path == SimdPath::scalar ? kBaseline : resolve_simd_path(path);
                CHECK(st.path == expected);
                CHECK(resolve_raster_path(path) == expected);
                const FloatPlane* n[3] = {&g.nx, &g.ny, &g.nz};
                const uint64_t h[3] = {hash_plane(g.depth), hash_planes(n, 3),
                                       hash_plane(g.prim_id)};
                if (ran++ == 0) std::copy(h, h + 3, ref);
                CHECK(h[0] == ref[0]);
                CHECK(h[1] == ref[1]);
                CHECK(h[2] == ref[2]);
            }
        CHECK(ran >= 6); // scalar, the baseline and automatic at least, two thread counts each
    }
}

TEST_CASE("raster: every shared mesh renders with sane buffers", "[raster][shared]") {
    for (const char* view : {"sponza.view", "bun_zipper.view", "CornellBox-Original.view",
                             "ogre.view", "teapot.view"}) {
        const Scene s = load_scene(test::shared_mesh(view));
        RasterStats st;
        const GBuffer g = rasterize(s.mesh, view_matrix(s.camera), projection_matrix(s.camera),
                                    viewport(s.camera.width, s.camera.height, 2), &st);
        size_t fg = 0, bad = 0;
        for (int y = 0; y < g.height(); ++y)
            for (int x = 0; x < g.width(); ++x) {
                const float d = g.depth.at(x, y);
                if (!(d >= 0.0f && d <= 1.0f)) ++bad;
                if (d < 1.0f) {
                    ++fg;
                    const float len2 = g.nx.at(x, y) * g.nx.at(x, y) +
                                       g.ny.at(x, y) * g.ny.at(x, y) +
                                       g.nz.at(x, y) * g.nz.at(x, y);
                    if (!(std::fabs(len2 - 1.0f) < 1e-5f)) ++bad;
                    if (g.prim_id.at(x, y) >= s.mesh.triangle_count()) ++bad;
                } else if (g.prim_id.at(x, y) != kNoPrimitive) {
                    ++bad;
                }
            }
        INFO(view << ": " << fg << " foreground pixels");
        CHECK(bad == 0);
        CHECK(fg > size_t(g.width() * g.height() / 20));
        // Triangles that snap to zero area at this size are dropped (ogre has a few slivers).
        CHECK(st.triangles_dropped * 1000 < s.mesh.triangle_count());
    }
}

TEST_CASE("raster: a clipped triangle whose new vertices leave the guard band is dropped",
          "[raster]") {
    // Found by differential fuzzing: view and projection entries up to 2^54 make the clipped
    // vertices' window positions meaningless (catastrophic cancellation), far outside the guard
    // band. Snapping such a vertex overflowed the fixed-point arithmetic (undefined behaviour:
    // an out-of-range float-to-int conversion and int64 overflow in the edge functions); it is
    // dropped instead.
    glm::mat4 V(0.0f), P(0.0f);
    const float v[4][4] = {{-0x1.215p-16f, 0x1.7248p+17f, -0x1.8678p+20f, -0x1.498p+19f},
                           {0x1.04e94cp-116f, 0x1.6c9p-9f, 0x1.560416p+54f, -0x1.616p-4f},
                           {0x1.d22p-9f, 0x1.aa94p+3f, 0x1.999p+6f, -0x1.06e4p-2f},
                           {0x1.c1ep+7f, 0x1.609cp+12f, -0x1.2a34p+14f, 0x1.b3ap+18f}};
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) V[c][r] = v[c][r];
    P[0][0] = 0x1.f1a8p+29f;
    P[1][1] = 0x1.601p+2f;
    P[2][2] = -0x1.4904p+28f;
    P[2][3] = -1.0f;
    P[3][2] = 0x1.3f6p-11f;
    Mesh m;
    m.positions = {{-0x1.7ec4p+27f, -0x1.1fecp+31f, 0x1.bb4cp+4f},
                   {0x1.01cp-17f, -0x1.0034p+22f, -0x1.45bp+19f},
                   {-0x1.69d4p-13f, 0x1.1b7p-16f, -0x1.1c6p+3f}};
    m.normals.assign(3, glm::vec3(0.0f, 0.0f, 1.0f)); // (a face normal would overflow to inf)
    m.indices = {0, 1, 2};
    for (int threads : {1, 2}) {
        RasterParams rp = viewport(226, 16, threads);
        rp.cull_backfaces = true;
        RasterStats st;
        const GBuffer g = rasterize(m, V, P, rp, &st);
        INFO("threads " << threads);
        CHECK(st.triangles_clipped == 1);
        CHECK(st.triangles_rasterized == 0);
        CHECK(st.triangles_dropped == 3); // the fan's three pieces
        CHECK(count_value(g.prim_id, kNoPrimitive) == size_t(226 * 16));
        const Plane<uint32_t> cover = count_coverage(m, V, P, rp);
        CHECK(count_value(cover, 0) == size_t(226 * 16));
    }
}

TEST_CASE("raster: the first bad index is reported whatever the thread count", "[raster]") {
    // Set-up runs in chunks of triangles on several threads; an index out of range found in any of
    // them must surface as the same error as a serial scan would give: the first one.
    const int W = 64, H = 48;
    const glm::mat4 I(1.0f);
    Mesh m;
    for (int i = 0; i < 3 * 5000; ++i)
        m.positions.push_back(at_window(4 + (i % 50), 4 + (i / 50) % 40, W, H));
    for (uint32_t t = 0; t < 5000; ++t)
        m.indices.insert(m.indices.end(), {3 * t, 3 * t + 1, 3 * t + 2});
    m.indices[3 * 4500 + 1] = 99999; // later chunk
    m.indices[3 * 2100 + 2] = 77777; // earlier chunk: this one is reported
    for (int threads : {1, 2, 3, 8}) {
        INFO("threads " << threads);
        GBuffer g;
        CHECK_THROWS_WITH(rasterize(m, I, I, viewport(W, H, threads), g),
                          Catch::Contains("triangle 2100 uses vertex 77777 of 15000"));
        CHECK(g.width() == 0); // nothing was written
        CHECK_THROWS_WITH(count_coverage(m, I, I, viewport(W, H, threads)),
                          Catch::Contains("triangle 2100"));
    }
}
