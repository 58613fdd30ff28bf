// The hard-case suite's shared vocabulary: a case is a named risk with measured figures, each
// checked against the bound that tests/test_hard_cases.cpp asserts and that docs/hard-cases.md
// reports (written by tests/hard_cases/main.cpp from the same measuring code). Header-only.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "ssao/ao/pipeline.h"
#include "ssao/core/det_math.h"
#include "ssao/core/random.h"
#include "ssao/raster/rasterizer.h"
#include "ssao/scenes/camera.h"
#include "ssao/scenes/scene.h"

namespace ssao::hard {

// One measured figure and the bound it must respect.
struct Check {
    std::string what; // "max depth error (float ulps)"
    double value = 0; // measured
    std::string op;   // "<=", ">=", "==", "<"
    double bound = 0;
    bool ok() const {
        if (op == "<=") return value <= bound;
        if (op == ">=") return value >= bound;
        if (op == "<") return value < bound;
        if (op == ">") return value > bound;
        return value == bound;
    }
};

struct Case {
    std::string id;    // also the Catch2 test name suffix
    std::string group; // Geometry, Depth precision, SSAO, Sizes
    std::string title;
    std::string risk; // what could go wrong
    std::vector<Check> checks;
    std::string details; // markdown: tables of per-setting figures, notes
    double seconds = 0;  // wall time of the measurement (set by the runner)

    void check(const std::string& what, double value, const std::string& op, double bound) {
        checks.push_back({what, value, op, bound});
    }
    bool ok() const {
        return std::all_of(checks.begin(), checks.end(), [](const Check& c) { return c.ok(); });
    }
};

// Numbers in tables: integers as integers, the rest with 3 significant digits.
inline std::string fmt(double v) {
    char b[64];
    if (std::isnan(v)) return "NaN";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    if (v == std::floor(v) && std::fabs(v) < 1e12)
        std::snprintf(b, sizeof b, "%.0f", v);
    else if (std::fabs(v) >= 1e-3 && std::fabs(v) < 1e5)
        std::snprintf(b, sizeof b, "%.4g", v);
    else
        std::snprintf(b, sizeof b, "%.3g", v);
    return b;
}

// A markdown table from rows of cells.
inline std::string table(const std::vector<std::string>& head,
                         const std::vector<std::vector<std::string>>& rows) {
    std::string s = "\n|"; // a blank line first: a table must not continue a paragraph
    for (const std::string& h : head) s += " " + h + " |";
    s += "\n|";
    for (size_t i = 0; i < head.size(); ++i) s += "---|";
    s += "\n";
    for (const auto& r : rows) {
        s += "|";
        for (const std::string& c : r) s += " " + c + " |";
        s += "\n";
    }
    return s;
}

// ---------------------------------------------------------------------------------------------
// Deterministic inputs: the project's integer PRNG (SplitMix64) and rotations from random
// unit quaternions (uniform on SO(3), no trigonometry).

using Rng = SplitMix64;

inline glm::dmat3 random_rotation(Rng& rng) {
    double q[4], n2;
    do { // uniform in the unit 4-ball by rejection, then onto the sphere
        n2 = 0;
        for (double& c : q) {
            c = rng.range(-1, 1);
            n2 += c * c;
        }
    } while (n2 > 1.0 || n2 < 1e-6);
    const double inv = 1.0 / std::sqrt(n2);
    const double w = q[0] * inv, x = q[1] * inv, y = q[2] * inv, z = q[3] * inv;
    glm::dmat3 r; // column-major: r[col][row]
    r[0] = {1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)};
    r[1] = {2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)};
    r[2] = {2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)};
    return r;
}

// cos and sin of a rotation in the plane by rational parametrization, t = tan(angle / 2).
inline glm::dvec2 rotation2(double t) {
    return {(1 - t * t) / (1 + t * t), 2 * t / (1 + t * t)};
}

// ---------------------------------------------------------------------------------------------
// Scenes and cameras.

inline Camera camera(glm::vec3 eye, glm::vec3 target, float fovy, float near, float far, int w,
                     int h, glm::vec3 up = {0, 1, 0}) {
    Camera c;
    c.eye = eye;
    c.target = target;
    c.up = up;
    c.fovy_deg = fovy;
    c.near = near;
    c.far = far;
    c.width = w;
    c.height = h;
    return c;
}

inline RasterParams raster_params(int w, int h, bool cull = false, int threads = 1) {
    RasterParams p;
    p.width = w;
    p.height = h;
    p.cull_backfaces = cull;
    p.threads = threads;
    return p;
}

inline Mesh quad(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d) {
    Mesh m;
    m.positions = {a, b, c, d};
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

// A planar quad a + s u + t v, s, t in [0, 1], split into n x n cells sharing vertices.
inline Mesh grid_quad(glm::dvec3 a, glm::dvec3 u, glm::dvec3 v, int n) {
    Mesh m;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
            m.positions.push_back(glm::vec3(a + u * (double(i) / n) + v * (double(j) / n)));
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const uint32_t p = uint32_t(j * (n + 1) + i), q = p + 1, r = p + uint32_t(n + 1),
                           s = r + 1;
            m.indices.insert(m.indices.end(), {p, q, s, p, s, r});
        }
    return m;
}

// Closed unit cube [-0.5, 0.5]^3 with each face split into n x n quads; the vertices of a face
// edge are bit-identical on both faces (-0.5 + i / n is exact for n a power of two). Fronts face
// outwards.
inline Mesh subdivided_box(int n) {
    Mesh m;
    const double h = 0.5;
    struct Face {
        glm::dvec3 corner, du, dv;
    };
    // du x dv points outwards.
    const Face faces[6] = {
        {{h, -h, -h}, {0, 1, 0}, {0, 0, 1}}, {{-h, -h, -h}, {0, 0, 1}, {0, 1, 0}},
        {{-h, h, -h}, {0, 0, 1}, {1, 0, 0}}, {{-h, -h, -h}, {1, 0, 0}, {0, 0, 1}},
        {{-h, -h, h}, {1, 0, 0}, {0, 1, 0}}, {{-h, -h, -h}, {0, 1, 0}, {1, 0, 0}}};
    for (const Face& f : faces) {
        Mesh g = grid_quad(f.corner, f.du, f.dv, n);
        append_mesh(m, g);
    }
    return m;
}

// Midpoint subdivision of a mesh whose vertices lie on a sphere of radius r about the origin,
// new vertices pushed back onto the sphere (in double). Orientation is kept; normals are dropped.
inline Mesh subdivide_sphere(const Mesh& in, double r) {
    Mesh m;
    m.positions = in.positions;
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
        const auto key = std::make_pair(std::min(a, b), std::max(a, b));
        const auto it = mid.find(key);
        if (it != mid.end()) return it->second;
        const glm::dvec3 p = (glm::dvec3(m.positions[a]) + glm::dvec3(m.positions[b])) * 0.5;
        m.positions.push_back(glm::vec3(p * (r / glm::length(p))));
        const uint32_t idx = uint32_t(m.positions.size() - 1);
        mid.emplace(key, idx);
        return idx;
    };
    for (size_t t = 0; t < in.triangle_count(); ++t) {
        const uint32_t a = in.indices[3 * t], b = in.indices[3 * t + 1], c = in.indices[3 * t + 2];
        const uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
        m.indices.insert(m.indices.end(), {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca});
    }
    return m;
}

inline Mesh transformed(const Mesh& in, const glm::dmat3& r, glm::dvec3 t, double scale = 1.0) {
    Mesh m = in;
    for (glm::vec3& p : m.positions) p = glm::vec3(r * (glm::dvec3(p) * scale) + t);
    if (!m.normals.empty())
        for (glm::vec3& n : m.normals) n = glm::vec3(glm::normalize(r * glm::dvec3(n)));
    return m;
}

// ---------------------------------------------------------------------------------------------
// Analytic references, in double, from the same float matrices the rasterizer receives.

struct Viewport {
    glm::dmat4 view, proj;
    int w, h;
    Viewport(const glm::mat4& v, const glm::mat4& p, int w_, int h_)
        : view(v), proj(p), w(w_), h(h_) {}
    glm::dvec4 clip(glm::dvec3 world) const { return proj * (view * glm::dvec4(world, 1.0)); }
    // Window position (x, y) and clip w.
    glm::dvec3 window(glm::dvec3 world) const {
        const glm::dvec4 c = clip(world);
        return {(c.x / c.w) * 0.5 * w + 0.5 * w, (c.y / c.w) * 0.5 * h + 0.5 * h, c.w};
    }
};

// Spacing of float32 values at |x| (the unit in the last place of a float of that magnitude).
inline double float_ulp(double x) {
    const float f = float(std::fabs(x));
    if (f == 0.0f) return 0x1p-149;
    return double(std::nextafter(f, INFINITY)) - double(f);
}

// GL window depth of eye depth t (> 0, the distance along -z) for the float projection P.
inline double gl_window_depth(const glm::mat4& P, double t) {
    const double zc = double(P[2][2]) * -t + double(P[3][2]);
    return 0.5 * (zc / t) + 0.5;
}

// The ray through pixel centre (x, y), in eye space with z = -1.
inline glm::dvec3 pixel_ray(const glm::mat4& P, double px, double py, int w, int h) {
    const double ndc_x = px / w * 2 - 1, ndc_y = py / h * 2 - 1;
    return {ndc_x / double(P[0][0]), ndc_y / double(P[1][1]), -1.0};
}

// Eye depth at which the rasterizer's near clip plane lies for P: clip z + w = (P22 - 1) z_eye +
// P32 >= 0, i.e. eye depth -z_eye >= P32 / (P22 - 1).
inline double near_clip_depth(const glm::mat4& P) {
    return double(P[3][2]) / (double(P[2][2]) - 1.0);
}

// Ray (origin 0) against a triangle (Moller-Trumbore, double): eye depth t of the hit, or NaN.
inline double ray_triangle(const glm::dvec3& dir, const glm::dvec3& a, const glm::dvec3& b,
                           const glm::dvec3& c) {
    const glm::dvec3 e1 = b - a, e2 = c - a, p = glm::cross(dir, e2);
    const double det = glm::dot(e1, p);
    if (det == 0.0) return NAN;
    const double inv = 1.0 / det;
    const glm::dvec3 s = -a;
    const double u = glm::dot(s, p) * inv;
    if (u < 0.0 || u > 1.0) return NAN;
    const glm::dvec3 q = glm::cross(s, e1);
    const double v = glm::dot(dir, q) * inv;
    if (v < 0.0 || u + v > 1.0) return NAN;
    return glm::dot(e2, q) * inv; // the ray parameter; dir.z = -1, so this is the eye depth
}

inline size_t count_if_plane(const Plane<uint32_t>& p, const std::function<bool(uint32_t)>& f) {
    size_t n = 0;
    for (int y = 0; y < p.height(); ++y)
        for (int x = 0; x < p.width(); ++x) n += f(p.at(x, y));
    return n;
}

} // namespace ssao::hard
