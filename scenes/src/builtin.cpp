// Procedural meshes, built from + - * / and sqrt only.
#include <algorithm>
#include <map>
#include <string>
#include <utility>

#include "ssao/scenes/builtin.h"
#include "ssao/scenes/scene.h"
#include "vector_math.h"

namespace ssao {

namespace {

// A quad corner + du, + dv with its own four vertices (flat normal `n`); wound so that the front
// side faces `n`.
void add_quad(Mesh& m, glm::vec3 corner, glm::vec3 du, glm::vec3 dv, glm::vec3 n) {
    const glm::vec3 c(du.y * dv.z - du.z * dv.y, du.z * dv.x - du.x * dv.z,
                      du.x * dv.y - du.y * dv.x);
    if (c.x * n.x + c.y * n.y + c.z * n.z < 0.0f) std::swap(du, dv);
    const uint32_t base = static_cast<uint32_t>(m.positions.size());
    m.positions.insert(m.positions.end(), {corner, corner + du, corner + du + dv, corner + dv});
    m.normals.insert(m.normals.end(), 4, n);
    m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
}

// Closed unit cube centred on the origin, four vertices per face.
Mesh box() {
    Mesh m;
    const glm::vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int a = 0; a < 3; ++a)
        for (const float sign : {1.0f, -1.0f}) {
            const glm::vec3 n = axes[a] * sign, u = axes[(a + 1) % 3], v = axes[(a + 2) % 3];
            add_quad(m, n * 0.5f - u * 0.5f - v * 0.5f, u, v, n);
        }
    return m;
}

// A closed staircase of n steps filling [-0.5, 0.5] x [0, 1] x [-0.5, 0.5]: the first step at the
// front (+z), rising towards -z. Flat-shaded faces, split on the n x n grid so that no edge ends
// inside another (no T-junctions, no cracks).
Mesh stairs(int n) {
    Mesh m;
    const float h = 1.0f / static_cast<float>(n);
    const glm::vec3 X(1, 0, 0), Y(0, h, 0), Z(0, 0, -h);
    for (int i = 0; i < n; ++i) {
        const float front = 0.5f - h * static_cast<float>(i), top = h * static_cast<float>(i + 1);
        add_quad(m, {-0.5f, top, front}, X, Z, {0, 1, 0});                        // tread
        add_quad(m, {-0.5f, top - h, front}, X, Y, {0, 0, 1});                    // riser
        add_quad(m, {-0.5f, 0.0f, front}, X, Z, {0, -1, 0});                      // bottom
        add_quad(m, {-0.5f, h * static_cast<float>(i), -0.5f}, X, Y, {0, 0, -1}); // back
        for (int k = 0; k <= i; ++k) {                                            // sides
            add_quad(m, {-0.5f, h * static_cast<float>(k), front}, Y, Z, {-1, 0, 0});
            add_quad(m, {0.5f, h * static_cast<float>(k), front}, Y, Z, {1, 0, 0});
        }
    }
    return m;
}

} // namespace

Mesh grid_plane(int n) {
    if (n < 1 || n > 4096)
        throw Error("grid_plane: n = " + std::to_string(n) + " is not in 1..4096");
    Mesh m;
    const float step = 1.0f / static_cast<float>(n);
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            m.positions.emplace_back(-0.5f + step * static_cast<float>(i), 0.0f,
                                     -0.5f + step * static_cast<float>(j));
            m.normals.emplace_back(0.0f, 1.0f, 0.0f);
        }
    const auto at = [n](int i, int j) { return static_cast<uint32_t>(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n;
             ++i) // (i, j), (i, j+1), (i+1, j) winds counter-clockwise seen from +y
            m.indices.insert(m.indices.end(), {at(i, j), at(i, j + 1), at(i + 1, j), at(i + 1, j),
                                               at(i, j + 1), at(i + 1, j + 1)});
    return m;
}

Mesh icosphere(int levels) {
    if (levels < 0 || levels > 8)
        throw Error("icosphere: levels = " + std::to_string(levels) + " is not in 0..8");
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    std::vector<glm::dvec3> dirs = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    std::vector<uint32_t> tris = {0, 11, 5, 0, 5,  1,  0,  1,  7,  0,  7, 10, 0, 10, 11,
                                  1, 5,  9, 5, 11, 4,  11, 10, 2,  10, 7, 6,  7, 1,  8,
                                  3, 9,  4, 3, 4,  2,  3,  2,  6,  3,  6, 8,  3, 8,  9,
                                  4, 9,  5, 2, 4,  11, 6,  2,  10, 8,  6, 7,  9, 8,  1};
    const auto unit = [](const glm::dvec3& v) {
        const double len = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
        return glm::dvec3(v.x / len, v.y / len, v.z / len);
    };
    for (auto& d : dirs) d = unit(d);
    for (int level = 0; level < levels; ++level) {
        std::map<std::pair<uint32_t, uint32_t>, uint32_t> midpoints;
        const auto mid = [&](uint32_t a, uint32_t b) {
            const auto key = std::minmax(a, b);
            const auto it = midpoints.find(key);
            if (it != midpoints.end()) return it->second;
            dirs.push_back(unit((dirs[a] + dirs[b]) * 0.5));
            const uint32_t idx = static_cast<uint32_t>(dirs.size() - 1);
            midpoints.emplace(key, idx);
            return idx;
        };
        std::vector<uint32_t> next;
        next.reserve(tris.size() * 4);
        for (size_t i = 0; i < tris.size(); i += 3) {
            const uint32_t a = tris[i], b = tris[i + 1], c = tris[i + 2];
            const uint32_t ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
            next.insert(next.end(), {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca});
        }
        tris = std::move(next);
    }
    Mesh m;
    for (const auto& d : dirs) {
        m.normals.emplace_back(static_cast<float>(d.x), static_cast<float>(d.y),
                               static_cast<float>(d.z));
        m.positions.emplace_back(static_cast<float>(d.x * 0.5), static_cast<float>(d.y * 0.5),
                                 static_cast<float>(d.z * 0.5));
    }
    m.indices = std::move(tris);
    return m;
}

Mesh builtin_mesh(const std::string& name) {
    if (name == "plane") return grid_plane(16);
    if (name == "box") return box();
    if (name == "sphere") return icosphere(3);
    if (name == "stairs") return stairs(4);
    throw Error("unknown builtin mesh '" + name + "' (available: plane, box, sphere, stairs)");
}

} // namespace ssao
