// Hard cases for the SSAO estimator: grazing angles, depth discontinuities, screen edges,
// background, thin occluders, and samples whose projection has w near 0.
#pragma once

#include "common.h"

namespace ssao::hard {

struct Render {
    Camera cam;
    glm::mat4 V, P;
    GBuffer g;
    Projection proj;
};

inline Render render_scene(const Mesh& m, const Camera& cam) {
    Render r{cam, view_matrix(cam), projection_matrix(cam), {}, {}};
    r.g = rasterize(m, r.V, r.P, raster_params(cam.width, cam.height));
    r.proj = make_projection(r.P);
    return r;
}

inline SsaoParams ao_params(float radius, int samples = 16, BlurMode blur = BlurMode::none) {
    SsaoParams p;
    p.occlusion.radius = radius;
    p.sampling.samples = samples;
    p.blur.mode = blur;
    return p;
}

inline std::vector<SimdPath> supported_paths() {
    std::vector<SimdPath> paths;
    for (SimdPath k :
         {SimdPath::scalar, SimdPath::sse41, SimdPath::avx2, SimdPath::avx512, SimdPath::neon})
        if (simd_path_supported(k)) paths.push_back(k);
    return paths;
}

// ---------------------------------------------------------------------------------------------

inline Case grazing() {
    Case c;
    c.id = "ssao-grazing";
    c.group = "SSAO";
    c.title = "A plane at grazing angles 0 .. 89 degrees";
    c.risk = "At grazing angles one texel spans a long stretch of depth: the occluder fetched "
             "for a sample lies above the sample by quantization alone and the plane occludes "
             "itself (the classic grey 'acne' on floors)";
    const int W = 128, H = 96;
    std::vector<std::vector<std::string>> rows;
    size_t dark_to_85 = 0;
    double worst_86_89 = 0, min_pixels = 1e9;
    for (int angle = 0; angle <= 89; ++angle) {
        // Tilted about x by `angle` from facing the camera (cos, sin from the rational form).
        const double a = angle * 0.017453292519943295;
        const glm::dvec2 cs(cos_deterministic(a), sin_deterministic(a));
        const glm::dvec3 u(200, 0, 0), v(0, 200 * cs.x, -200 * cs.y);
        const Mesh m =
            quad(glm::vec3(-u - v), glm::vec3(u - v), glm::vec3(u + v), glm::vec3(-u + v));
        const Render r = render_scene(m, camera({0, 0, 3}, {0, 0, 0}, 60, 0.1f, 100, W, H));
        const FloatPlane ao = compute_ao(r.g, r.proj, ao_params(0.3f), SimdPath::automatic, 1);
        size_t px = 0, dark = 0;
        double sum = 0, lo = 1;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x)
                if (r.g.depth.at(x, y) < 1.0f) {
                    ++px;
                    sum += ao.at(x, y);
                    dark += ao.at(x, y) < 1.0f;
                    lo = std::min(lo, double(ao.at(x, y)));
                }
        const double mean = px ? sum / px : 1;
        min_pixels = std::min(min_pixels, double(px));
        if (angle <= 85)
            dark_to_85 += dark;
        else
            worst_86_89 = std::max(worst_86_89, 1 - mean);
        if (angle % 10 == 0 || angle >= 80)
            rows.push_back({fmt(angle), fmt(double(px)), fmt(mean), fmt(lo),
                            fmt(100.0 * dark / std::max<size_t>(px, 1)) + " %"});
    }
    c.check("plane pixels at every angle (minimum)", min_pixels, ">=", 4000);
    c.check("0 .. 85 deg: pixels with AO < 1", double(dark_to_85), "==", 0);
    // Measured: exactly 1 everywhere up to 89 degrees as well (the occluder is reconstructed at
    // its own texel centre, so on a plane it lies on the plane and the tangent test rejects it).
    c.check("86 .. 89 deg: worst 1 - mean AO", worst_86_89, "==", 0);
    c.details = "A 400 x 400 plane through the target, 3 units from the eye, tilted about x; "
                "radius 0.3, 16 samples, bias 0.02 R, 128 x 96 pixels, no blur (rows every 10 "
                "degrees and from 80 on).\n" +
                table({"angle", "plane px", "mean AO", "min AO", "px with AO < 1"}, rows);
    return c;
}

// ---------------------------------------------------------------------------------------------

inline Case halo() {
    Case c;
    c.id = "ssao-halo";
    c.group = "SSAO";
    c.title = "Depth discontinuities: halo width behind a foreground edge";
    c.risk = "Without a range check a foreground edge darkens the background far behind it (a "
             "dark halo around every silhouette); blurs spread it further";
    const int W = 160, H = 100;
    const float R = 0.3f;
    std::vector<std::vector<std::string>> rows;
    const Camera cam = camera({0, 0, 3}, {0, 0, 0}, 50, 0.1f, 100, W, H);
    double raw_excess = -1e9, depth_excess = -1e9, beyond_r = 0;
    size_t fg_dark_total = 0;
    for (const double gap_r : {0.25, 0.5, 0.9, 1.1, 2.0, 10.0}) {
        const double gap = gap_r * R;
        // Foreground: the left half-plane x < 0 at z = 0. Background: a wall at z = -gap.
        Mesh m = quad({-50, -50, 0}, {0, -50, 0}, {0, 50, 0}, {-50, 50, 0});
        append_mesh(m, quad({-50, -50, float(-gap)}, {50, -50, float(-gap)}, {50, 50, float(-gap)},
                            {-50, 50, float(-gap)}));
        const Render r = render_scene(m, cam);
        // The foreground edge column: first pixel column whose centre is on the background.
        int edge = 0;
        while (edge < W && r.g.prim_id.at(edge, H / 2) < 2) ++edge;
        std::vector<std::string> row = {fmt(gap_r) + " R"};
        // Expected reach in pixels on the background: sqrt(R^2 - gap^2) in eye units at depth
        // 3 + gap (occluders must be within R in 3D).
        const double reach_eye = gap < R ? std::sqrt(double(R) * R - gap * gap) : 0.0;
        const double px_per_unit = 0.5 * H * double(r.P[1][1]) / (3 + gap);
        const double reach_px = reach_eye * px_per_unit;
        row.push_back(fmt(reach_px));
        for (const BlurMode b : {BlurMode::none, BlurMode::box, BlurMode::depth}) {
            const SsaoParams p = ao_params(R, 32, b);
            const FloatPlane raw = compute_ao(r.g, r.proj, p, SimdPath::automatic, 1);
            const FloatPlane ao = blur_ao(raw, r.g, r.proj, p, SimdPath::automatic, 1);
            // Halo: the farthest background column (from the edge) with AO < 1 in any row.
            int width = 0;
            size_t fg_dark = 0;
            for (int y = 2; y < H - 2; ++y)
                for (int x = 0; x < W; ++x) {
                    const bool bg = r.g.prim_id.at(x, y) >= 2;
                    if (bg && ao.at(x, y) < 1.0f) width = std::max(width, x - edge + 1);
                    if (!bg && x < edge - 4 && ao.at(x, y) < 1.0f) ++fg_dark;
                }
            row.push_back(fmt(width));
            if (b == BlurMode::none) {
                raw_excess = std::max(raw_excess, width - reach_px);
                fg_dark_total += fg_dark;
            }
            if (b == BlurMode::depth) depth_excess = std::max(depth_excess, width - reach_px);
            if (b != BlurMode::box && gap >= R) beyond_r += width;
        }
        rows.push_back(row);
    }
    c.check("raw AO: halo width - expected reach, worst gap (px)", raw_excess, "<=", 1.0);
    c.check("raw AO: darkened foreground pixels, all gaps", double(fg_dark_total), "==", 0);
    c.check("gaps >= R: halo width, raw and depth blur (px)", double(beyond_r), "==", 0);
    c.check("depth blur: halo width - expected reach, worst gap (px; the blur adds 2 taps)",
            depth_excess, "<=", 3.0);
    c.details =
        "A foreground half-plane 3 units from the eye in front of a wall `gap` behind "
        "it; radius R = 0.3, 32 samples, 160 x 100 pixels. The halo is the farthest "
        "background column (counted from the foreground edge) with AO < 1. Expected "
        "reach: occluders count only within R in 3D, so the wall can be darkened at most "
        "sqrt(R^2 - gap^2) beyond the edge, none for gap >= R; the box blur (4 x 4) "
        "spreads the foreground's own AO over the edge as well.\n" +
        table({"gap", "expected reach (px)", "halo raw (px)", "halo box blur", "halo depth blur"},
              rows);
    return c;
}

// ---------------------------------------------------------------------------------------------

inline Case screen_edges() {
    Case c;
    c.id = "ssao-screen-edges";
    c.group = "SSAO";
    c.title = "Screen edges";
    c.risk = "Samples projected off screen read outside the buffer (a crash) or clamp to the "
             "border texel (dark or light bands along the frame)";
    const int W = 160, H = 96;
    const float R = 0.5f;
    // (a) A uniform tilted floor filling the screen: the border ring against the interior.
    const Render t = render_scene(quad({-40, -1, -40}, {-40, -1, 40}, {40, -1, 40}, {40, -1, -40}),
                                  camera({0, 0, 4}, {0, 0, 0}, 50, 0.1f, 100, W, H));
    const FloatPlane tao = compute_ao(t.g, t.proj, ao_params(R, 32), SimdPath::automatic, 1);
    double border = 0, interior = 0;
    size_t nb = 0, ni = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            if (t.g.depth.at(x, y) >= 1.0f) continue;
            const bool edge = x < 2 || y < 2 || x >= W - 2 || y >= H - 2;
            (edge ? border : interior) += tao.at(x, y);
            ++(edge ? nb : ni);
        }
    // (b) An inside corner (floor and wall) whose crease runs across the whole screen: the
    // crease darkens; near the left and right edges part of the kernel falls off screen and
    // counts as unoccluded.
    Mesh m = quad({-50, 0, 0}, {-50, 0, 5}, {50, 0, 5}, {50, 0, 0});
    append_mesh(m, quad({-50, 0, 0}, {50, 0, 0}, {50, 5, 0}, {-50, 5, 0}));
    const Render r = render_scene(m, camera({0, 1.2f, 3}, {0, 0.3f, 0}, 50, 0.1f, 100, W, H));
    const FloatPlane ao = compute_ao(r.g, r.proj, ao_params(R, 32), SimdPath::automatic, 1);
    // Per column: the darkest AO (the crease).
    std::vector<double> darkest(W, 1.0);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) darkest[x] = std::min(darkest[x], double(ao.at(x, y)));
    double centre = 0, edges = 0;
    for (int x = W / 2 - 8; x < W / 2 + 8; ++x) centre += darkest[x] / 16;
    for (int x : {0, 1, W - 2, W - 1}) edges += darkest[x] / 4;
    c.check("uniform floor: border ring mean AO - interior mean AO", border / nb - interior / ni,
            ">=", -1e-3);
    c.check("crease: darkest AO at the centre columns", centre, "<=", 0.9);
    c.check("crease: lightening at the left/right edge columns (edge - centre)", edges - centre,
            "<=", 0.25);
    c.details = "(a) A floor seen at a slant filling 160 x 96 pixels, R 0.5, 32 samples: border "
                "ring (2 pixels) mean " +
                fmt(border / nb) + ", interior " + fmt(interior / ni) +
                ". (b) A floor-wall crease across the whole screen: darkest AO " + fmt(centre) +
                " at the centre columns, " + fmt(edges) +
                " at the outermost two columns on each side. Off-screen samples count as "
                "unoccluded, so the frame edge lightens a crease a little (never darkens); "
                "AddressSanitizer runs of the suite check that no sample reads outside the "
                "buffer.\n";
    return c;
}

// ---------------------------------------------------------------------------------------------

inline Case background() {
    Case c;
    c.id = "ssao-background";
    c.group = "SSAO";
    c.title = "Background pixels";
    c.risk = "Pixels at depth 1.0 reconstruct to the far plane and get occluded (or produce "
             "NaN); blurs mix the background's 1.0 into foreground edges (a light rim)";
    const int W = 96, H = 72;
    Mesh sphere = builtin_mesh("sphere");
    const Render r = render_scene(sphere, camera({0, 0, 2}, {0, 0, 0}, 50, 0.1f, 10, W, H));
    size_t bad_bg = 0, bg = 0;
    for (SimdPath k : supported_paths()) {
        const FloatPlane ao = compute_ao(r.g, r.proj, ao_params(0.4f, 32), k, 1);
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x)
                if (r.g.depth.at(x, y) == 1.0f) {
                    ++bg;
                    bad_bg += ao.at(x, y) != 1.0f;
                }
    }
    // Blurs of an AO image that is 0 on the sphere and 1 on the background: the depth-aware blur
    // must keep the sphere at 0 (no background taps) and the background at 1.
    FloatPlane zero(W, H, 1.0f);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            if (r.g.depth.at(x, y) < 1.0f) zero.at(x, y) = 0.0f;
    double depth_leak = 0, box_leak = 0;
    for (const BlurMode b : {BlurMode::box, BlurMode::depth}) {
        const FloatPlane out =
            blur_ao(zero, r.g, r.proj, ao_params(0.4f, 16, b), SimdPath::automatic, 1);
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const bool fg = r.g.depth.at(x, y) < 1.0f;
                const double leak = fg ? out.at(x, y) : 1.0 - out.at(x, y);
                (b == BlurMode::depth ? depth_leak : box_leak) =
                    std::max(b == BlurMode::depth ? depth_leak : box_leak, leak);
            }
    }
    // An empty scene: everything is background.
    const Render e = render_scene(Mesh(), camera({0, 0, 2}, {0, 0, 0}, 50, 0.1f, 10, W, H));
    const FloatPlane eao = compute_ao(e.g, e.proj, ao_params(0.4f), SimdPath::automatic, 1);
    size_t empty_bad = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) empty_bad += eao.at(x, y) != 1.0f || e.g.depth.at(x, y) != 1.0f;
    c.check("background pixels compared (all paths)", double(bg), ">=", 10000);
    c.check("background pixels with raw AO != 1", double(bad_bg), "==", 0);
    c.check("depth blur: background leaking into the foreground (max)", depth_leak, "==", 0);
    c.check("empty scene: pixels with depth or AO != 1", double(empty_bad), "==", 0);
    c.details = "A sphere in empty space, 96 x 72 pixels. The plain box blur does mix the two "
                "(max leak " +
                fmt(box_leak) +
                " on a 0/1 image) - that is what depth-aware "
                "blurring is for.\n";
    return c;
}

// ---------------------------------------------------------------------------------------------

inline Case thin_occluders() {
    Case c;
    c.id = "ssao-thin-occluders";
    c.group = "SSAO";
    c.title = "Thin occluders: plates thinner and thicker than the bias on a floor";
    c.risk = "The depth buffer cannot tell a thin plate from a solid block: too small a bias "
             "makes paper-thin objects cast AO, too large a bias hides real contact shadows";
    const int W = 160, H = 120;
    const float R = 0.4f;
    const double bias_eye = 0.02 * R;
    std::vector<std::vector<std::string>> rows;
    bool thick_clean = false;
    size_t thin_dark = 0;
    double at_10 = 1;
    for (const double k : {0.25, 0.5, 0.9, 1.5, 3.0, 10.0, 50.0}) {
        const double th = k * bias_eye;
        Mesh m = quad({-20, 0, -20}, {-20, 0, 20}, {20, 0, 20}, {20, 0, -20}); // floor, faces +y
        Mesh plate = subdivided_box(1);
        for (glm::vec3& p : plate.positions)
            p = glm::vec3(glm::dvec3(p) * glm::dvec3(1, th, 1) + glm::dvec3(0, th / 2, 0));
        append_mesh(m, plate);
        const Camera cam = camera({0, 2.2f, 2.2f}, {0, 0, 0}, 50, 0.05f, 50, W, H);
        const Render r = render_scene(m, cam);
        const FloatPlane ao = compute_ao(r.g, r.proj, ao_params(R, 32), SimdPath::automatic, 1);
        // Floor pixels whose floor point lies within R of the plate's footprint, outside it.
        const glm::dmat4 inv_v = glm::inverse(glm::dmat4(r.V));
        double sum = 0;
        size_t n = 0, dark = 0;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                if (r.g.prim_id.at(x, y) >= 2) continue; // plate or background
                if (r.g.depth.at(x, y) >= 1.0f) continue;
                const glm::dvec3 dir = pixel_ray(r.P, x + 0.5, y + 0.5, W, H);
                // Intersect the exact floor plane y = 0 in world space.
                const glm::dvec3 o = glm::dvec3(inv_v * glm::dvec4(0, 0, 0, 1));
                const glm::dvec3 dw = glm::dvec3(inv_v * glm::dvec4(dir, 0));
                const glm::dvec3 p = o + dw * (-o.y / dw.y);
                const double dx = std::max(0.0, std::fabs(p.x) - 0.5),
                             dz = std::max(0.0, std::fabs(p.z) - 0.5);
                const double dist = std::sqrt(dx * dx + dz * dz);
                if (dist <= 0.02 || dist > R) continue;
                sum += ao.at(x, y);
                dark += ao.at(x, y) < 1.0f;
                ++n;
            }
        const double mean = n ? sum / n : 1;
        if (k < 1) thin_dark += dark;
        if (k > 1 && dark == 0) thick_clean = true;
        if (k == 10.0) at_10 = mean;
        rows.push_back({fmt(k) + " x bias", fmt(th), fmt(double(n)), fmt(mean), fmt(double(dark))});
    }
    c.check("plates thinner than the bias: darkened floor pixels around them", double(thin_dark),
            "==", 0);
    c.check("plates thicker than the bias that darken no floor pixel", thick_clean ? 1 : 0,
            "==", 0);
    c.check("plate of 10 x bias: mean AO of the floor ring", at_10, "<=", 0.995);
    c.details =
        "A unit square plate of thickness t on a floor, seen from 45 degrees above, R = 0.4, "
        "bias 0.02 R = 0.008, 32 samples. The ring: floor points 0.02 .. R from the "
        "plate's footprint, as far as visible (the thick plates hide part of it, so "
        "the means are not comparable between rows). The bias is a thickness "
        "threshold: anything thinner than 0.02 R casts no AO at all, contact shadows of "
        "thin objects included.\n" +
        table({"thickness", "t", "ring px", "mean AO", "px with AO < 1"}, rows);
    return c;
}

// ---------------------------------------------------------------------------------------------

inline Case samples_near_eye() {
    Case c;
    c.id = "ssao-w-near-zero";
    c.group = "SSAO";
    c.title = "Samples whose projection has w near 0 (camera inside or near geometry)";
    c.risk = "A sample behind or at the eye has clip w <= 0: dividing by it gives infinite or "
             "mirrored texture coordinates, an out-of-bounds fetch or NaN AO";
    const int W = 64, H = 48;
    size_t values = 0, bad = 0, mismatch = 0;
    std::vector<std::vector<std::string>> rows;
    struct Setup {
        const char* name;
        Mesh mesh;
        Camera cam;
        float radius;
    };
    std::vector<Setup> setups;
    Mesh box = builtin_mesh("box");
    setups.push_back({"inside a unit box, R = 2", box,
                      camera({0.1f, 0.05f, 0.2f}, {0.3f, 0.1f, -1}, 100, 0.01f, 10, W, H), 2.0f});
    setups.push_back({"1e-3 from a wall, R = 1",
                      quad({-5, -5, 0}, {5, -5, 0}, {5, 5, 0}, {-5, 5, 0}),
                      camera({0, 0, 1e-3f}, {0.7f, 0, -1}, 120, 1e-4f, 10, W, H), 1.0f});
    setups.push_back({"floor at eye height 1e-4, R = 10",
                      quad({-50, 0, -50}, {-50, 0, 50}, {50, 0, 50}, {50, 0, -50}),
                      camera({0, 1e-4f, 0}, {0, 0, -1}, 90, 1e-5f, 100, W, H), 10.0f});
    setups.push_back(
        {"inside a box, R = 1e30", box, camera({0, 0, 0}, {0, 0, -1}, 90, 0.01f, 10, W, H), 1e30f});
    for (const Setup& s : setups) {
        const Render r = render_scene(s.mesh, s.cam);
        double sum = 0;
        size_t fg = 0;
        for (const bool hemisphere : {true, false}) {
            SsaoParams p = ao_params(s.radius, 32);
            p.sampling.hemisphere = hemisphere;
            const FloatPlane ref = compute_ao(r.g, r.proj, p, SimdPath::scalar, 1);
            for (int y = 0; y < H; ++y)
                for (int x = 0; x < W; ++x) {
                    const float a = ref.at(x, y);
                    ++values;
                    bad += !(a >= 0.0f && a <= 1.0f);
                    if (r.g.depth.at(x, y) < 1.0f) sum += a, ++fg;
                }
            for (SimdPath k : supported_paths())
                mismatch += hash_plane(compute_ao(r.g, r.proj, p, k, 2)) != hash_plane(ref);
        }
        rows.push_back({s.name, fmt(double(fg)), fmt(fg ? sum / fg : 1.0)});
    }
    c.check("AO values outside [0, 1] or NaN", double(bad), "==", 0);
    c.check("SIMD paths differing from the scalar reference", double(mismatch), "==", 0);
    c.check("AO values checked", double(values), ">=", 20000);
    c.details = "Hemisphere and sphere kernels, 32 samples, 64 x 48 pixels.\n" +
                table({"set-up", "foreground px (both kernels)", "mean AO"}, rows);
    return c;
}

// ---------------------------------------------------------------------------------------------

inline Case horizon_ties() {
    Case c;
    c.id = "ssao-horizon-ties";
    c.group = "SSAO";
    c.title = "Horizon method: every step on the pixel's own tangent plane, bias 0";
    c.risk = "The horizon method's SIMD kernels take a step's square root and division only where "
             "a test from products says some lane's horizon may rise. On a plane with bias 0 "
             "every step lies on the tangent plane, so whether it is above it and whether it "
             "raises the horizon is decided by the last bit of the scalar reference's quotients: "
             "a rule-out that skipped one of those steps would change the bits of one path";
    const int W = 128, H = 96;
    const std::vector<SimdPath> paths = supported_paths();
    struct Config {
        const char* name;
        float thickness, lod;
        int resolution;
    };
    const Config configs[] = {{"3 x 16", 0.0f, 0.0f, 1},
                              {"3 x 16, thickness 0.5 R", 0.5f, 0.0f, 1},
                              {"3 x 16, coarse from 2 px", 0.0f, 2.0f, 1},
                              {"3 x 16 on 2 x 2 blocks", 0.0f, 0.0f, 2}};
    std::vector<std::vector<std::string>> rows;
    size_t compared = 0, differing = 0;
    for (const Config& k : configs) {
        size_t config_dark = 0, config_px = 0;
        double config_min = 1;
        for (int angle = 0; angle <= 85; angle += 10) {
            for (const int axis : {0, 1}) { // tilted about x, then about y
                const double a = angle * 0.017453292519943295;
                const double co = cos_deterministic(a), si = sin_deterministic(a);
                const glm::dvec3 u =
                    axis == 0 ? glm::dvec3(200, 0, 0) : glm::dvec3(200 * co, 0, -200 * si);
                const glm::dvec3 v =
                    axis == 0 ? glm::dvec3(0, 200 * co, -200 * si) : glm::dvec3(0, 200, 0);
                const Mesh m =
                    quad(glm::vec3(-u - v), glm::vec3(u - v), glm::vec3(u + v), glm::vec3(-u + v));
                const Render r =
                    render_scene(m, camera({0.1f, 0.2f, 3}, {0, 0, 0}, 60, 0.1f, 100, W, H));
                SsaoParams p;
                p.method = AoMethod::horizon;
                p.occlusion.radius = 0.3f;
                p.occlusion.bias = 0.0f;
                p.horizon.slices = 3;
                p.horizon.steps = 16;
                p.horizon.thickness = k.thickness;
                p.horizon.lod_pixels = k.lod;
                p.horizon.resolution = k.resolution;
                p.blur.mode = BlurMode::none;
                const FloatPlane ref = compute_ao(r.g, r.proj, p, SimdPath::scalar, 1);
                for (int y = 0; y < H; ++y)
                    for (int x = 0; x < W; ++x)
                        if (r.g.depth.at(x, y) < 1.0f) {
                            ++config_px;
                            config_dark += ref.at(x, y) < 1.0f;
                            config_min = std::min(config_min, double(ref.at(x, y)));
                        }
                for (const SimdPath path : paths) {
                    if (path == SimdPath::scalar) continue;
                    for (const int threads : {2}) {
                        const FloatPlane ao = compute_ao(r.g, r.proj, p, path, threads);
                        for (int y = 0; y < H; ++y)
                            for (int x = 0; x < W; ++x) {
                                ++compared;
                                differing +=
                                    std::memcmp(&ao.at(x, y), &ref.at(x, y), sizeof(float)) != 0;
                            }
                    }
                }
            }
        }
        rows.push_back(
            {k.name, fmt(double(config_px)),
             fmt(100.0 * double(config_dark) / double(std::max<size_t>(config_px, 1))) + " %",
             fmt(config_min)});
    }
    c.check("pixels compared with the scalar reference (every SIMD path, 2 threads)",
            double(compared), ">=", 100000);
    c.check("pixels whose bits differ from the scalar reference", double(differing), "==", 0);
    std::string names;
    for (const SimdPath path : paths)
        if (path != SimdPath::scalar)
            names += std::string(names.empty() ? "" : ", ") + to_string(path);
    c.details = "A 400 x 400 plane through the target, tilted 0 .. 80 degrees in steps of 10 "
                "about x and about y, seen from 3 units; radius 0.3, bias 0, falloff 1, no "
                "blur, 128 x 96 pixels; paths " +
                names +
                " against the scalar reference. The planes' own AO (the scalar reference's) "
                "below: with bias 0 the steps that round above the tangent plane count as "
                "occluders, which is what the default bias (0.02 R) is for (test_horizon.cpp: "
                "planes up to 85 degrees from the view do not occlude themselves at it).\n" +
                table({"configuration", "plane px (all tilts)", "px with AO < 1", "min AO"}, rows);
    return c;
}

} // namespace ssao::hard
