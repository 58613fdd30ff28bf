// Hard cases for the rasterizer: clipping, huge and tiny triangles, far-away coordinates, and
// watertightness of closed meshes as a property.
#pragma once

#include "common.h"

namespace ssao::hard {

// ---------------------------------------------------------------------------------------------
// Shared audits

// Compares a rendered depth buffer with an analytic per-pixel expectation. `expect(px, py)`
// returns the exact window depth at window point (px, py), or NaN where nothing is visible. A
// pixel counts only where the expectation is the same (covered or not) at its centre and at
// four points 1/64 pixel away: the snapped geometry is within 1/512 pixel of the exact one, so
// these pixels cannot legitimately go either way.
struct DepthAudit {
    size_t certain = 0, covered = 0, mismatched = 0, double_hits = 0, non_finite = 0;
    double max_ulps = 0;
    // `exact_depth(px, py, prim)`, if given, is the exact depth of the visible triangle `prim`
    // (for meshes whose triangles are not exactly coplanar after rounding to float).
    void add(const GBuffer& g, const Plane<uint32_t>& cover,
             const std::function<double(double, double)>& expect,
             const std::function<double(double, double, uint32_t)>& exact_depth = {}) {
        const double o = 1.0 / 64;
        for (int y = 0; y < g.height(); ++y)
            for (int x = 0; x < g.width(); ++x) {
                const float d = g.depth.at(x, y);
                if (!std::isfinite(d) || !std::isfinite(g.nx.at(x, y))) ++non_finite;
                if (cover.at(x, y) > 1) ++double_hits;
                const double cx = x + 0.5, cy = y + 0.5;
                const double e = expect(cx, cy);
                const bool want = !std::isnan(e);
                bool same = true;
                for (const glm::dvec2 off :
                     {glm::dvec2(o, 0), glm::dvec2(-o, 0), glm::dvec2(0, o), glm::dvec2(0, -o)})
                    same = same && !std::isnan(expect(cx + off.x, cy + off.y)) == want;
                if (!same) continue;
                ++certain;
                const bool got = d < 1.0f;
                if (want != got) {
                    ++mismatched;
                    continue;
                }
                if (!got) continue;
                ++covered;
                const double ref = exact_depth ? exact_depth(cx, cy, g.prim_id.at(x, y)) : e;
                max_ulps = std::max(max_ulps, std::fabs(double(d) - ref) / float_ulp(ref));
            }
    }
};

// Watertightness of a closed, consistently oriented mesh from two coverage counts: all faces
// (`all`) and front faces only (`front`, back-face culling). For a closed mesh seen from outside,
// every ray from the eye enters as often as it leaves, so at every pixel centre back = front,
// i.e. all == 2 front, exactly (the fill rule treats an edge shared by a front and a back face
// alike: the back face is turned counter-clockwise first, which gives the shared edge the same
// direction in both). A convex mesh has front <= 1. The silhouette is found analytically: a pixel
// centre at least 1/64 pixel inside some front-facing triangle (in double, from the same float
// vertices) must be covered (else: a crack); one more than 1/64 pixel outside every triangle must
// not be (else: spill). Snapping moves vertices by at most 1/512 pixel, so neither can happen
// legitimately.
struct WatertightAudit {
    size_t poses = 0, inside = 0, covered = 0, cracks = 0, doubles = 0, winding = 0, spill = 0;
    size_t skipped = 0; // poses that reached the near plane (not closed after clipping)
    void add(const Mesh& m, const glm::mat4& V, const glm::mat4& P, int W, int H, bool convex) {
        const Viewport vp(V, P, W, H);
        const double near_t = near_clip_depth(P);
        std::vector<glm::dvec2> win(m.positions.size());
        for (size_t i = 0; i < m.positions.size(); ++i) {
            const glm::dvec3 w = vp.window(glm::dvec3(m.positions[i]));
            if (!(w.z > near_t * 1.001)) {
                ++skipped;
                return;
            }
            win[i] = {w.x, w.y};
        }
        ++poses;
        const Plane<uint32_t> all = count_coverage(m, V, P, raster_params(W, H, false));
        const Plane<uint32_t> front = count_coverage(m, V, P, raster_params(W, H, true));
        std::vector<uint8_t> in(size_t(W) * H, 0), near_any(size_t(W) * H, 0);
        const double eps = 1.0 / 64;
        for (size_t t = 0; t < m.triangle_count(); ++t) {
            glm::dvec2 v[3] = {win[m.indices[3 * t]], win[m.indices[3 * t + 1]],
                               win[m.indices[3 * t + 2]]};
            const double area2 =
                (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[2].x - v[0].x) * (v[1].y - v[0].y);
            if (area2 == 0.0) continue;
            const bool is_front = area2 > 0;
            if (!is_front) std::swap(v[1], v[2]);
            const double lo_x = std::min({v[0].x, v[1].x, v[2].x}) - eps,
                         hi_x = std::max({v[0].x, v[1].x, v[2].x}) + eps;
            const double lo_y = std::min({v[0].y, v[1].y, v[2].y}) - eps,
                         hi_y = std::max({v[0].y, v[1].y, v[2].y}) + eps;
            const int x0 = std::max(0, int(std::ceil(lo_x - 0.5))),
                      x1 = std::min(W - 1, int(std::floor(hi_x - 0.5)));
            const int y0 = std::max(0, int(std::ceil(lo_y - 0.5))),
                      y1 = std::min(H - 1, int(std::floor(hi_y - 0.5)));
            double len[3];
            for (int e = 0; e < 3; ++e) len[e] = glm::length(v[(e + 1) % 3] - v[e]);
            for (int y = y0; y <= y1; ++y)
                for (int x = x0; x <= x1; ++x) {
                    const glm::dvec2 c(x + 0.5, y + 0.5);
                    double dmin = INFINITY;
                    for (int e = 0; e < 3; ++e) {
                        const glm::dvec2 a = v[e], b = v[(e + 1) % 3];
                        const double d =
                            ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)) / len[e];
                        dmin = std::min(dmin, d);
                    }
                    const size_t at = size_t(y) * W + x;
                    if (dmin > -eps) near_any[at] = 1;
                    if (is_front && dmin > eps) in[at] = 1;
                }
        }
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const uint32_t f = front.at(x, y), a = all.at(x, y);
                const size_t at = size_t(y) * W + x;
                if (a != 2 * f) ++winding;
                if (convex && f > 1) ++doubles;
                if (in[at]) {
                    ++inside;
                    if (f == 0) ++cracks;
                }
                if (!near_any[at] && a > 0) ++spill;
                covered += f > 0;
            }
    }
};

// ---------------------------------------------------------------------------------------------
// Triangles crossing the near plane

inline Case near_plane() {
    Case c;
    c.id = "near-plane";
    c.group = "Geometry";
    c.title = "Triangles crossing the near plane";
    c.risk = "Clipping in the wrong space (or in float) shifts the clipped edge, leaves gaps "
             "between the pieces of a fan, or carries the rounding of far-away vertices into "
             "every pixel near the camera";
    struct Setup {
        const char* name;
        Camera cam;
        Mesh mesh;
        glm::dvec3 n;
        double d; // plane n . p = d (world)
    };
    const int W = 160, H = 120;
    std::vector<Setup> setups;
    // A 2000 x 2000 floor as 2 triangles and as 16 x 16 cells, seen at a slant from height 1.
    const glm::dvec3 up(0, 1, 0);
    setups.push_back({"floor, eye 1 above, near 0.1",
                      camera({0, 1, 0}, {0, 0.2f, -3}, 60, 0.1f, 50, W, H),
                      grid_quad({-1000, 0, 1000}, {2000, 0, 0}, {0, 0, -2000}, 1), up, 0});
    setups.push_back({"16x16 floor, eye 1 above, near 0.1",
                      camera({0, 1, 0}, {0, 0.2f, -3}, 60, 0.1f, 50, W, H),
                      grid_quad({-1000, 0, 1000}, {2000, 0, 0}, {0, 0, -2000}, 16), up, 0});
    // Grazing: eye 0.01 above the floor, near 0.001, 90 degree fov.
    setups.push_back({"16x16 floor, eye 0.01 above, near 0.001",
                      camera({0, 0.01f, 0}, {0, 0, -1}, 90, 0.001f, 100, W, H),
                      grid_quad({-1000, 0, 1000}, {2000, 0, 0}, {0, 0, -2000}, 16), up, 0});
    // Looking down at 45 degrees from 0.05 with near 0.1: the near plane cuts a hole in the floor.
    setups.push_back({"16x16 floor below a near plane at 45 deg",
                      camera({0, 0.05f, 0}, {0, 0, -0.05f}, 100, 0.1f, 10, W, H),
                      grid_quad({-1000, 0, 1000}, {2000, 0, 0}, {0, 0, -2000}, 16), up, 0});
    // A wall x + z = -0.125 at 45 degrees, 0.088 from the eye (inside the near distance 0.1);
    // every vertex is exactly on it in float.
    setups.push_back({"16x16 wall at 45 deg, 0.088 from the eye, near 0.1",
                      camera({0, 0, 0}, {0, 0, -1}, 70, 0.1f, 20, W, H),
                      grid_quad({-512, -512, 511.875}, {1024, 0, -1024}, {0, 1024, 0}, 16),
                      glm::normalize(glm::dvec3(1, 0, 1)), -0.125 / std::sqrt(2.0)});
    DepthAudit total;
    std::vector<std::vector<std::string>> rows;
    for (Setup& s : setups) {
        // The plane as stored: from the float vertices (the grid is planar up to float rounding
        // of the vertices; the reference uses the first triangle's plane).
        const glm::dvec3 a(s.mesh.positions[s.mesh.indices[0]]),
            b(s.mesh.positions[s.mesh.indices[1]]), cc(s.mesh.positions[s.mesh.indices[2]]);
        const glm::mat4 V = view_matrix(s.cam), P = projection_matrix(s.cam);
        const glm::dmat4 Vd(V);
        const glm::dvec3 ea(Vd * glm::dvec4(a, 1)), eb(Vd * glm::dvec4(b, 1)),
            ec(Vd * glm::dvec4(cc, 1));
        const glm::dvec3 n_eye = glm::normalize(glm::cross(eb - ea, ec - ea));
        const double d_eye = glm::dot(n_eye, ea);
        const double near_t = near_clip_depth(P);
        const auto expect = [&](double px, double py) {
            const glm::dvec3 dir = pixel_ray(P, px, py, W, H);
            const double denom = glm::dot(n_eye, dir);
            if (denom == 0) return double(NAN);
            const double t = d_eye / denom;
            if (!(t >= near_t)) return double(NAN);
            const double z = gl_window_depth(P, t);
            if (!(float(z) < 1.0f)) return double(NAN); // rounds to the clear value
            return z;
        };
        RasterStats st;
        const GBuffer g = rasterize(s.mesh, V, P, raster_params(W, H), &st);
        const Plane<uint32_t> cover = count_coverage(s.mesh, V, P, raster_params(W, H));
        DepthAudit one;
        one.add(g, cover, expect);
        total.certain += one.certain;
        total.covered += one.covered;
        total.mismatched += one.mismatched;
        total.double_hits += one.double_hits;
        total.non_finite += one.non_finite;
        total.max_ulps = std::max(total.max_ulps, one.max_ulps);
        rows.push_back({s.name, fmt(double(st.triangles_clipped)), fmt(double(one.covered)),
                        fmt(double(one.mismatched)), fmt(double(one.double_hits)),
                        fmt(one.max_ulps)});
    }
    c.check("covered pixels compared (all set-ups)", double(total.covered), ">=", 30000);
    c.check("pixels covered wrongly or not at all", double(total.mismatched), "==", 0);
    c.check("pixels covered twice", double(total.double_hits), "==", 0);
    c.check("max depth error (float ulps at that depth)", total.max_ulps, "<=", 1.0);
    c.check("non-finite depth or normal values", double(total.non_finite), "==", 0);
    c.details = table({"set-up (160 x 120)", "triangles clipped", "covered px", "wrong px",
                       "double px", "max depth error (ulps)"},
                      rows);
    return c;
}

// ---------------------------------------------------------------------------------------------
// Vertices at w close to 0 and behind the eye

inline Case w_near_zero() {
    Case c;
    c.id = "w-near-zero";
    c.group = "Geometry";
    c.title = "Vertices at w close to 0 and behind the eye";
    c.risk = "Dividing by a w near 0 gives huge or infinite window coordinates (overflowing the "
             "fixed-point edge functions); a triangle with vertices behind the eye projects "
             "through the eye and would cover the wrong side of the screen";
    const int W = 64, H = 48;
    const Camera cam = camera({0, 0, 0}, {0, 0, -1}, 90, 0.01f, 100, W, H);
    const glm::mat4 V = view_matrix(cam), P = projection_matrix(cam);
    const double near_t = near_clip_depth(P);
    Rng rng(20240601);
    // Eye depth of a vertex (z_eye = -depth): in front, within 1e-30..1e-3 of the eye plane on
    // either side, exactly on it, on the near plane, or behind the eye.
    auto depth = [&](int mode) -> double {
        switch (mode) {
        case 0:
            return rng.range(0.02, 10);
        case 1:
            return std::pow(10.0, rng.range(-30, -3)) * (rng.unit() < 0.5 ? -1 : 1);
        case 2:
            return 0.0;
        case 3:
            return near_t * (1 + rng.range(-1e-9, 1e-9));
        default:
            return -rng.range(0.001, 5);
        }
    };
    DepthAudit audit;
    size_t triangles = 0, drawn = 0;
    std::map<int, size_t> modes_seen;
    for (int i = 0; i < 3000; ++i) {
        Mesh m;
        for (int k = 0; k < 3; ++k) {
            const int mode = k == 0 ? int(rng.next() % 2) * 4 : int(rng.next() % 5);
            const double t = depth(mode);
            const double s = std::max(std::fabs(t), 0.05) * 3;
            m.positions.push_back(
                glm::vec3(float(rng.range(-s, s)), float(rng.range(-s, s)), float(-t)));
            ++modes_seen[mode];
        }
        m.indices = {0, 1, 2};
        const glm::dvec3 a(m.positions[0]), b(m.positions[1]), cc(m.positions[2]);
        const auto expect = [&](double px, double py) {
            const double t = ray_triangle(pixel_ray(P, px, py, W, H), a, b, cc);
            if (!(t >= near_t)) return double(NAN);
            const double z = gl_window_depth(P, t);
            if (!(float(z) < 1.0f)) return double(NAN);
            return z;
        };
        const GBuffer g = rasterize(m, V, P, raster_params(W, H));
        const Plane<uint32_t> cover = count_coverage(m, V, P, raster_params(W, H));
        const size_t before = audit.covered;
        audit.add(g, cover, expect);
        ++triangles;
        drawn += audit.covered > before;
    }
    c.check("random triangles (3000, at least one vertex near or behind the eye plane)",
            double(triangles), "==", 3000);
    c.check("triangles that covered a pixel", double(drawn), ">=", 500);
    c.check("pixels covered wrongly or not at all", double(audit.mismatched), "==", 0);
    c.check("max depth error (float ulps)", audit.max_ulps, "<=", 1.0);
    c.check("non-finite depth or normal values", double(audit.non_finite), "==", 0);
    c.details = "Vertex eye depths: in front (0.02..10), |z| in 1e-30..1e-3 on either side of the "
                "eye plane, exactly 0 (w = 0), on the near plane (relative 1e-9), behind the eye "
                "(up to 5). " +
                fmt(double(audit.certain)) + " pixels compared, " + fmt(double(audit.covered)) +
                " of them covered; every triangle is compared with a double-precision ray cast "
                "through each pixel centre (hit beyond the near clip plane).\n";
    return c;
}

// ---------------------------------------------------------------------------------------------
// Huge triangles

inline Case huge_triangles() {
    Case c;
    c.id = "huge-triangles";
    c.group = "Geometry";
    c.title = "Huge triangles (vertices 1e6 screen widths away)";
    c.risk = "Window coordinates of 1e8 pixels overflow 8-bit sub-pixel fixed point in 32 bits "
             "(and edge functions in 64 bits); clipping them can crack the diagonal of a quad";
    const int W = 64, H = 64;
    const glm::mat4 I(1.0f);
    Rng rng(7);
    size_t quads = 0, not_once = 0, edge_certain = 0, edge_wrong = 0;
    // (a) Quads whose corners are 1e6 screen widths away (NDC +-2e6), rotated and shifted so that
    // the diagonal crosses the screen at random: every pixel exactly once.
    for (int i = 0; i < 300; ++i) {
        const glm::dvec2 cs = rotation2(rng.range(-1, 1));
        const glm::dvec2 centre(rng.range(-0.9, 0.9), rng.range(-0.9, 0.9));
        const double r = 2e6;
        Mesh m;
        for (const glm::dvec2 k :
             {glm::dvec2(-1, -1), glm::dvec2(1, -1), glm::dvec2(1, 1), glm::dvec2(-1, 1)}) {
            const glm::dvec2 p =
                centre + r * glm::dvec2(cs.x * k.x - cs.y * k.y, cs.y * k.x + cs.x * k.y);
            m.positions.push_back(glm::vec3(float(p.x), float(p.y), 0.0f));
        }
        m.indices = {0, 1, 2, 0, 2, 3};
        const Plane<uint32_t> cover = count_coverage(m, I, I, raster_params(W, H));
        not_once += count_if_plane(cover, [](uint32_t v) { return v != 1; });
        ++quads;
    }
    // (b) One huge triangle with an edge across the screen: coverage against the exact edge.
    for (int i = 0; i < 300; ++i) {
        const glm::dvec2 cs = rotation2(rng.range(-1, 1));
        const glm::dvec2 through(rng.range(-0.8, 0.8), rng.range(-0.8, 0.8));
        const glm::dvec2 dir(cs.x, cs.y), normal(-cs.y, cs.x);
        const glm::dvec2 p0 = through - 2e6 * dir, p1 = through + 2e6 * dir,
                         p2 = through + 2e6 * normal;
        Mesh m;
        for (const glm::dvec2 p : {p0, p1, p2})
            m.positions.push_back(glm::vec3(float(p.x), float(p.y), 0.0f));
        m.indices = {0, 1, 2};
        const glm::dvec2 a(m.positions[0]), b(m.positions[1]);
        const Plane<uint32_t> cover = count_coverage(m, I, I, raster_params(W, H));
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                // Window -> NDC, then the signed distance to the edge a -> b in pixels.
                const glm::dvec2 q((x + 0.5) / (0.5 * W) - 1, (y + 0.5) / (0.5 * H) - 1);
                const glm::dvec2 e = b - a;
                const double side = (e.x * (q.y - a.y) - e.y * (q.x - a.x)) / glm::length(e);
                const double px = side * 0.5 * W;
                if (std::fabs(px) < 1.0 / 64) continue;
                ++edge_certain;
                edge_wrong += (cover.at(x, y) == 1) != (px > 0);
            }
    }
    // (c) Perspective: a slanted plane whose vertices are 1e6 screen widths away in x and y; it
    // crosses the near plane and reaches behind the eye. Depth against the exact plane.
    DepthAudit audit;
    const Camera cam = camera({0, 0, 0}, {0, 0, -1}, 60, 0.1f, 100, W, H);
    const glm::mat4 V = view_matrix(cam), P = projection_matrix(cam);
    const double near_t = near_clip_depth(P);
    for (int i = 0; i < 40; ++i) {
        const double depth = rng.range(1, 20);
        const double reach = 1e6 * 2 * depth * 0.57735; // 1e6 screen widths at that depth
        const glm::dvec3 n =
            glm::normalize(glm::dvec3(rng.range(-0.3, 0.3), rng.range(-0.3, 0.3), 1));
        const glm::dvec3 p0(rng.range(-1, 1), rng.range(-1, 1), -depth);
        const glm::dvec3 u = glm::normalize(glm::cross(n, glm::dvec3(0, 1, 0))),
                         v = glm::cross(n, u);
        Mesh m = grid_quad(p0 - reach * (u + v), 2 * reach * u, 2 * reach * v, 1);
        const glm::dvec3 a(m.positions[0]), b(m.positions[1]), cc(m.positions[3]);
        const glm::dvec3 ne = glm::normalize(glm::cross(b - a, cc - a));
        const double de = glm::dot(ne, a);
        const auto expect = [&](double px, double py) {
            const glm::dvec3 dir = pixel_ray(P, px, py, W, H);
            const double t = de / glm::dot(ne, dir);
            if (!(t >= near_t)) return double(NAN);
            const double z = gl_window_depth(P, t);
            if (!(float(z) < 1.0f)) return double(NAN);
            return z;
        };
        // The quad's two triangles are not exactly coplanar once their far corners are rounded
        // to float: depth is compared with the plane of the triangle that is visible.
        const auto exact = [&](double px, double py, uint32_t prim) {
            const uint32_t* t = &m.indices[3 * prim];
            const glm::dvec3 dir = pixel_ray(P, px, py, W, H);
            const glm::dvec3 p(m.positions[t[0]]), q(m.positions[t[1]]), r(m.positions[t[2]]);
            const glm::dvec3 nn = glm::cross(q - p, r - p);
            return gl_window_depth(P, glm::dot(nn, p) / glm::dot(nn, dir));
        };
        const GBuffer g = rasterize(m, V, P, raster_params(W, H));
        audit.add(g, count_coverage(m, V, P, raster_params(W, H)), expect, exact);
    }
    c.check("screen-filling quads (300): pixels not covered exactly once", double(not_once),
            "==", 0);
    c.check("huge edge across the screen (300 triangles): pixels on the wrong side",
            double(edge_wrong), "==", 0);
    c.check("pixels compared against the exact edge", double(edge_certain), ">=", 1000000);
    c.check("slanted planes (40): pixels covered wrongly", double(audit.mismatched), "==", 0);
    c.check("slanted planes: max depth error (float ulps)", audit.max_ulps, "<=", 1.0);
    c.check("non-finite depth or normal values", double(audit.non_finite), "==", 0);
    c.details = "Quads and triangles in NDC with corners at +-2e6 (1e6 screen widths; window "
                "coordinates around 6e7 pixels) under identity matrices, and perspective planes "
                "spanning 1e6 screen widths at their depth. " +
                fmt(double(quads)) + " quads, 64 x 64 pixels.\n";
    return c;
}

// ---------------------------------------------------------------------------------------------
// Coordinates up to 1e6 from the origin

inline Case far_from_origin() {
    Case c;
    c.id = "far-from-origin";
    c.group = "Geometry";
    c.title = "Coordinates up to 1e6 from the origin";
    c.risk = "A float view matrix subtracts two large numbers: cancellation can shift geometry by "
             "pixels, make shared edges disagree (cracks) or make depth fight";
    const int W = 128, H = 96;
    const Mesh box = subdivided_box(4);
    const Mesh sphere = subdivide_sphere(builtin_mesh("sphere"), 0.5);
    std::vector<std::vector<std::string>> rows;
    size_t total_bad = 0, max_shift_px = 0;
    for (double offset : {0.0, 1e3, 1e4, 1e5, 1e6}) {
        WatertightAudit wt;
        size_t diff_px = 0, silhouette = 0;
        Rng rng(99);
        for (int i = 0; i < 25; ++i) {
            const glm::dmat3 r = random_rotation(rng);
            const glm::dvec3 o(offset, offset * 0.5, -offset);
            const glm::vec3 eye = glm::vec3(o + glm::dvec3(0.7, 0.9, 2.6)), target = glm::vec3(o);
            const Camera cam = camera(eye, target, 40, 0.1f, 100, W, H);
            const Camera cam0 =
                camera(glm::vec3(0.7f, 0.9f, 2.6f), glm::vec3(0.0f), 40, 0.1f, 100, W, H);
            for (const Mesh* base : {&box, &sphere}) {
                const Mesh m = transformed(*base, r, o), m0 = transformed(*base, r, glm::dvec3(0));
                const glm::mat4 V = view_matrix(cam), P = projection_matrix(cam);
                wt.add(m, V, P, W, H, true);
                const Plane<uint32_t> a = count_coverage(m, V, P, raster_params(W, H, true));
                const Plane<uint32_t> b = count_coverage(
                    m0, view_matrix(cam0), projection_matrix(cam0), raster_params(W, H, true));
                for (int y = 0; y < H; ++y)
                    for (int x = 0; x < W; ++x) {
                        diff_px += (a.at(x, y) > 0) != (b.at(x, y) > 0);
                        silhouette += b.at(x, y) > 0;
                    }
            }
        }
        // Not wt.doubles: rounded to float at 1e5..1e6 the vertices leave the meshes' faces
        // (no longer convex), so two front faces may legitimately overlap.
        total_bad += wt.cracks + wt.winding + wt.spill;
        max_shift_px = std::max(max_shift_px, diff_px);
        rows.push_back({fmt(offset), fmt(double(wt.poses)), fmt(double(wt.cracks)),
                        fmt(double(wt.doubles)), fmt(double(wt.winding)), fmt(double(wt.spill)),
                        fmt(100.0 * double(diff_px) / double(silhouette)) + " %"});
        if (offset == 1e6) {
            c.check("at 1e6: silhouette pixels that differ from the render at the origin (%)",
                    100.0 * double(diff_px) / double(silhouette), "<=", 25.0);
        }
        if (offset == 1e4) {
            c.check("at 1e4: silhouette pixels that differ from the render at the origin (%)",
                    100.0 * double(diff_px) / double(silhouette), "<=", 1.0);
        }
    }
    c.check("cracks, winding (front != back) or spill pixels at any offset", double(total_bad),
            "==", 0);
    c.details = "A subdivided box and a subdivided sphere (unit size), 25 random rotations each, "
                "translated by (o, o/2, -o) with the camera 2.9 units away; 128 x 96 pixels. The "
                "difference from the same render at the origin is float rounding of the input "
                "(vertices and eye are floats: at 1e6 their spacing is 0.0625 units, about 2.8 "
                "pixels here), not the rasterizer.\n" +
                table({"offset o", "poses", "cracks", "double front (not convex after rounding)",
                       "winding", "spill", "silhouette px differing from o = 0"},
                      rows);
    (void)max_shift_px;
    return c;
}

// ---------------------------------------------------------------------------------------------
// Slivers

inline Case slivers() {
    Case c;
    c.id = "slivers";
    c.group = "Geometry";
    c.title = "Sliver triangles (aspect ratio 1e6)";
    c.risk = "Long, thin triangles snap to zero area or flip; their edge functions lose "
             "precision, so a strip of them leaves cracks or covers pixels twice";
    const int W = 768, H = 768;
    const glm::mat4 I(1.0f);
    size_t tris = 0, dropped = 0, bad = 0, inside = 0;
    std::vector<std::vector<std::string>> rows;
    for (double t : {0.0, 0.1, 0.37, -0.8}) {
        // A 700 x 48 pixel rectangle of 68571 strips 7e-4 pixels high (two triangles each,
        // aspect 700 / 7e-4 = 1e6), rotated about the screen centre.
        const glm::dvec2 cs = rotation2(t);
        const double L = 700, Hh = 48;
        const int strips = 68571;
        const glm::dvec2 centre(W / 2 + 0.3, H / 2 + 0.1);
        auto to_ndc = [&](double u, double v) {
            const glm::dvec2 p = centre + glm::dvec2(cs.x * u - cs.y * v, cs.y * u + cs.x * v);
            return glm::vec3(float(p.x / (0.5 * W) - 1), float(p.y / (0.5 * H) - 1), 0.0f);
        };
        Mesh m;
        for (int j = 0; j <= strips; ++j) {
            const double v = -Hh / 2 + Hh * j / strips;
            m.positions.push_back(to_ndc(-L / 2, v));
            m.positions.push_back(to_ndc(L / 2, v));
        }
        for (int j = 0; j < strips; ++j) {
            const uint32_t a = uint32_t(2 * j), b = a + 1, d = a + 2, e = a + 3;
            m.indices.insert(m.indices.end(), {a, b, e, a, e, d});
        }
        RasterStats st;
        const Plane<uint32_t> cover = count_coverage(m, I, I, raster_params(W, H), &st);
        size_t bad_here = 0, in_here = 0;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const glm::dvec2 d = glm::dvec2(x + 0.5, y + 0.5) - centre;
                const double u = cs.x * d.x + cs.y * d.y, v = -cs.y * d.x + cs.x * d.y;
                const uint32_t n = cover.at(x, y);
                if (n > 1) ++bad_here;
                if (std::fabs(u) < L / 2 - 1 && std::fabs(v) < Hh / 2 - 1) {
                    ++in_here;
                    if (n != 1) ++bad_here;
                }
                if (std::fabs(u) > L / 2 + 1 || std::fabs(v) > Hh / 2 + 1) bad_here += n != 0;
            }
        tris += st.triangles_in;
        dropped += st.triangles_dropped;
        bad += bad_here;
        inside += in_here;
        rows.push_back({fmt(std::atan2(cs.y, cs.x) * 57.29577951308232) + " deg",
                        fmt(double(st.triangles_in)), fmt(double(st.triangles_dropped)),
                        fmt(double(st.triangles_culled)), fmt(double(in_here)),
                        fmt(double(bad_here))});
    }
    c.check("sliver triangles", double(tris), ">=", 500000);
    c.check("inside pixels compared", double(inside), ">=", 100000);
    c.check("pixels not covered exactly once inside, covered outside, or covered twice",
            double(bad), "==", 0);
    c.details = "Each strip is a 700 x 7e-4 pixel rectangle split along its diagonal; most strips "
                "snap to zero area (their vertices are 7e-4 pixels apart, below the 1/256 pixel "
                "grid) and are dropped, the others must tile the rectangle exactly.\n" +
                table({"rotation", "triangles", "dropped (zero area)", "culled (no pixel centre)",
                       "inside px", "bad px"},
                      rows);
    (void)dropped;
    return c;
}

// ---------------------------------------------------------------------------------------------
// A million sub-pixel triangles

inline Case million_subpixel() {
    Case c;
    c.id = "million-subpixel";
    c.group = "Geometry";
    c.title = "A million sub-pixel triangles";
    c.risk = "Per-triangle set-up cost and binning memory explode; sub-pixel triangles that "
             "cover no pixel centre are mishandled, leaving holes in a dense mesh";
    const int W = 400, H = 400, n = 708; // 708^2 quads = 1,002,528 triangles over 354 px
    const glm::dvec2 cs = rotation2(0.05);
    const glm::dvec2 centre(200.37, 199.81);
    const double side = 354;
    Mesh m;
    m.positions.reserve(size_t(n + 1) * (n + 1));
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const double u = side * (double(i) / n - 0.5), v = side * (double(j) / n - 0.5);
            const glm::dvec2 p = centre + glm::dvec2(cs.x * u - cs.y * v, cs.y * u + cs.x * v);
            // A tilted plane in depth, so that depth varies per triangle.
            m.positions.push_back(glm::vec3(float(p.x / (0.5 * W) - 1), float(p.y / (0.5 * H) - 1),
                                            float(0.3 * u / side)));
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const uint32_t a = uint32_t(j * (n + 1) + i), b = a + 1, d = a + uint32_t(n + 1),
                           e = d + 1;
            if ((i + j) % 2)
                m.indices.insert(m.indices.end(), {a, b, e, a, e, d});
            else
                m.indices.insert(m.indices.end(), {a, b, d, b, e, d});
        }
    const glm::mat4 I(1.0f);
    RasterStats st;
    const auto t0 = std::chrono::steady_clock::now();
    const GBuffer g = rasterize(m, I, I, raster_params(W, H, false, 2), &st);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const Plane<uint32_t> cover = count_coverage(m, I, I, raster_params(W, H, false, 2));
    size_t bad = 0, inside = 0;
    double max_ulps = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const glm::dvec2 d = glm::dvec2(x + 0.5, y + 0.5) - centre;
            const double u = cs.x * d.x + cs.y * d.y, v = -cs.y * d.x + cs.x * d.y;
            const uint32_t k = cover.at(x, y);
            if (k > 1) ++bad;
            if (std::fabs(u) < side / 2 - 1 && std::fabs(v) < side / 2 - 1) {
                ++inside;
                if (k != 1) ++bad;
                // Depth of the plane z = 0.3 u / side, window depth z / 2 + 1 / 2 (vertex z is
                // rounded to float, so allow for that: the bound is in float ulps of [0.5, 1)).
                const double e = 0.5 * (0.3 * u / side) + 0.5;
                max_ulps =
                    std::max(max_ulps, std::fabs(double(g.depth.at(x, y)) - e) / float_ulp(e));
            } else if (std::fabs(u) > side / 2 + 1 || std::fabs(v) > side / 2 + 1) {
                bad += k != 0;
            }
        }
    c.check("triangles", double(st.triangles_in), ">=", 1000000);
    c.check("inside pixels compared", double(inside), ">=", 120000);
    c.check("pixels not covered exactly once inside (or covered outside)", double(bad), "==", 0);
    c.check("depth error against the plane (float ulps)", max_ulps, "<=", 2.0);
    c.details = "A 354 x 354 pixel square of 708 x 708 quads (each triangle 1/8 pixel^2), rotated "
                "and offset by a fraction of a pixel, tilted in depth; 2 threads. Rasterize took " +
                fmt(ms) + " ms here (" + fmt(double(st.triangles_rasterized)) +
                " triangles reached scan conversion, " + fmt(double(st.triangles_culled)) +
                " covered no pixel centre).\n";
    return c;
}

// ---------------------------------------------------------------------------------------------
// Zero-area and repeated-vertex triangles

inline Case degenerate() {
    Case c;
    c.id = "degenerate";
    c.group = "Geometry";
    c.title = "Zero-area and repeated-vertex triangles";
    c.risk = "A zero-area triangle gives a zero determinant (division by zero in the depth "
             "plane, NaN normals) or, with a bad fill rule, a line of pixels";
    const int W = 128, H = 96;
    const Camera cam = camera({0.3f, 0.4f, 2.2f}, {0, 0, 0}, 45, 0.1f, 20, W, H);
    const glm::mat4 V = view_matrix(cam), P = projection_matrix(cam);
    size_t changed = 0, dropped_expected = 0, dropped_counted = 0;
    for (bool normals : {true, false}) {
        Mesh base = builtin_mesh("sphere");
        if (!normals) base.normals.clear();
        Mesh junk = base;
        const uint32_t nv = uint32_t(junk.positions.size());
        auto add_vertex = [&](glm::vec3 p) {
            junk.positions.push_back(p);
            if (normals) junk.normals.push_back({0, 0, 1});
            return uint32_t(junk.positions.size() - 1);
        };
        const uint32_t a = 0, b = 1;
        const glm::vec3 pa = base.positions[a], pb = base.positions[b];
        const uint32_t mid = add_vertex(0.5f * (pa + pb));             // collinear with a, b
        const uint32_t copy = add_vertex(pa);                          // a repeated by value
        const uint32_t tiny = add_vertex(pa + glm::vec3(1e-7f, 0, 0)); // snaps onto a
        const uint32_t tiny2 = add_vertex(pa + glm::vec3(0, 1e-7f, 0));
        const uint32_t list[][3] = {{a, a, b},       {a, a, a},    {a, b, mid},
                                    {b, mid, a},     {a, copy, b}, {a, tiny, tiny2},
                                    {copy, a, copy}, {b, a, b},    {nv - 1, nv - 1, nv - 1}};
        for (const auto& t : list) junk.indices.insert(junk.indices.end(), {t[0], t[1], t[2]});
        const size_t added = sizeof(list) / sizeof(list[0]);
        RasterStats s0, s1;
        const GBuffer g0 = rasterize(base, V, P, raster_params(W, H), &s0);
        const GBuffer g1 = rasterize(junk, V, P, raster_params(W, H), &s1);
        const FloatPlane* n0[3] = {&g0.nx, &g0.ny, &g0.nz};
        const FloatPlane* n1[3] = {&g1.nx, &g1.ny, &g1.nz};
        changed += hash_plane(g0.depth) != hash_plane(g1.depth);
        changed += hash_planes(n0, 3) != hash_planes(n1, 3);
        changed += hash_plane(g0.prim_id) != hash_plane(g1.prim_id);
        const Plane<uint32_t> c0 = count_coverage(base, V, P, raster_params(W, H));
        const Plane<uint32_t> c1 = count_coverage(junk, V, P, raster_params(W, H));
        changed += hash_plane(c0) != hash_plane(c1);
        // (a, tiny, tiny2) has area 5e-15, far below the snapping grid. All are dropped (zero
        // area after snapping) or culled (cover no pixel centre).
        dropped_expected += added;
        dropped_counted += (s1.triangles_dropped + s1.triangles_culled) -
                           (s0.triangles_dropped + s0.triangles_culled);
    }
    c.check("buffers (depth, normal, prim_id, coverage) changed by adding 9 degenerate triangles",
            double(changed), "==", 0);
    c.check("degenerate triangles not counted as dropped or culled",
            double(dropped_expected - dropped_counted), "==", 0);
    c.details = "The builtin sphere with and without vertex normals, plus (a, a, b), (a, a, a), "
                "collinear (a, b, midpoint) in both orders, a vertex repeated by value, a "
                "triangle of area 5e-15 (below the 1/256 pixel grid), (b, a, b) and the last "
                "vertex three times. The G-buffer and coverage hashes "
                "must not change.\n";
    return c;
}

// ---------------------------------------------------------------------------------------------
// Watertightness under random rotations

inline Case watertight() {
    Case c;
    c.id = "watertight";
    c.group = "Geometry";
    c.title = "Watertightness: closed meshes under 1000 random rotations and sub-pixel shifts";
    c.risk = "Inconsistent rounding of a shared edge (different set-up per triangle, clipping "
             "order, fill-rule ties) opens cracks or covers pixel centres twice";
    const int W = 96, H = 80;
    struct Subject {
        const char* name;
        Mesh mesh;
        bool convex;
        WatertightAudit audit;
    };
    std::vector<Subject> subjects;
    subjects.push_back({"sphere, subdivided once (5120 triangles)",
                        subdivide_sphere(builtin_mesh("sphere"), 0.5),
                        true,
                        {}});
    subjects.push_back({"box, 8 x 8 quads per face (768 triangles)", subdivided_box(8), true, {}});
    subjects.push_back({"stairs (builtin, not convex)", builtin_mesh("stairs"), false, {}});
    for (Subject& s : subjects) {
        // Centre the stairs' bounding box on the origin.
        const Bounds b = mesh_bounds(s.mesh);
        const glm::dvec3 centre = 0.5 * (glm::dvec3(b.lo) + glm::dvec3(b.hi));
        for (glm::vec3& p : s.mesh.positions) p = glm::vec3(glm::dvec3(p) - centre);
    }
    const float fovy = 40;
    const double dist = 2.6;
    const double px_world =
        2 * dist * double(tan_deterministic(fovy * 0.5f * 0.017453292519943295f)) / H;
    Rng rng(1000);
    const Camera cam = camera({0, 0, float(dist)}, {0, 0, 0}, fovy, 0.1f, 10, W, H);
    const glm::mat4 V = view_matrix(cam), P = projection_matrix(cam);
    for (int i = 0; i < 1000; ++i) {
        const glm::dmat3 r = random_rotation(rng);
        const glm::dvec3 t(rng.unit() * px_world, rng.unit() * px_world, rng.range(-0.3, 0.3));
        const double scale = rng.range(0.8, 1.3);
        for (Subject& s : subjects)
            s.audit.add(transformed(s.mesh, r, t, scale), V, P, W, H, s.convex);
    }
    std::vector<std::vector<std::string>> rows;
    size_t poses = 0, inside = 0, cracks = 0, doubles = 0, winding = 0, spill = 0;
    for (const Subject& s : subjects) {
        const WatertightAudit& a = s.audit;
        rows.push_back({s.name, fmt(double(a.poses)), fmt(double(a.inside)), fmt(double(a.cracks)),
                        s.convex ? fmt(double(a.doubles)) : "-", fmt(double(a.winding)),
                        fmt(double(a.spill))});
        poses += a.poses;
        inside += a.inside;
        cracks += a.cracks;
        doubles += a.doubles;
        winding += a.winding;
        spill += a.spill;
    }
    c.check("poses rendered (3 meshes x 1000)", double(poses), "==", 3000);
    c.check("pixel centres strictly inside the silhouette", double(inside), ">=", 3000000);
    c.check("cracks (inside pixels not covered by a front face)", double(cracks), "==", 0);
    // Culling uses the orientation of the snapped triangle (as GPUs do): a back face seen almost
    // exactly edge-on can snap to a front face. Measured: 1 pixel in 3.3 million (box, pose 229:
    // a back face of true area 0.0027 px^2 covering the centre of pixel (83, 47)).
    c.check("convex meshes: pixels covered by two front faces, per million inside pixels",
            1e6 * double(doubles) / double(std::max<size_t>(inside, 1)), "<=", 1.0);
    c.check("pixels where back-face count != front-face count", double(winding), "==", 0);
    c.check("pixels covered outside every triangle", double(spill), "==", 0);
    c.details =
        "Each pose: a random rotation from a uniform unit quaternion, a translation by "
        "[0, 1) pixel in x and y and +-0.3 in depth, a scale in [0.8, 1.3]; 96 x 80 pixels; "
        "count_coverage with and without back-face culling. Front == back holds exactly "
        "at every pixel: it is a property of the snapped geometry. 'Double front' on a "
        "convex mesh is not quite: back-face culling uses the snapped orientation, and "
        "a back face seen edge-on (true area a few thousandths of a pixel) can snap to "
        "a front face and hit a pixel centre.\n" +
        table({"mesh", "poses", "inside px", "cracks", "double front", "front != back px",
               "spill px"},
              rows);
    return c;
}

} // namespace ssao::hard
