#include "ssao/scenes/mesh.h"

#include <cmath>
#include <limits>

#include "vector_math.h"

namespace ssao {

float Bounds::diagonal() const {
    if (empty) return 0.0f;
    const double dx = double(hi.x) - lo.x, dy = double(hi.y) - lo.y, dz = double(hi.z) - lo.z;
    return static_cast<float>(std::sqrt(dx * dx + dy * dy + dz * dz));
}

Bounds mesh_bounds(const Mesh& mesh) {
    Bounds b;
    for (const uint32_t i : mesh.indices) {
        if (i >= mesh.positions.size())
            throw Error("mesh_bounds: index " + std::to_string(i) + " out of range");
        const glm::vec3& p = mesh.positions[i];
        if (b.empty) {
            b.lo = b.hi = p;
            b.empty = false;
            continue;
        }
        for (int k = 0; k < 3; ++k) {
            if (p[k] < b.lo[k]) b.lo[k] = p[k];
            if (p[k] > b.hi[k]) b.hi[k] = p[k];
        }
    }
    return b;
}

std::vector<glm::vec3> area_weighted_normals(const Mesh& mesh) {
    const size_t n = mesh.positions.size();
    // Sums in double, face by face in index order, so the result does not depend on how the
    // work might be split.
    std::vector<double> sum(3 * n, 0.0);
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const uint32_t i[3] = {mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]};
        if (i[0] >= n || i[1] >= n || i[2] >= n)
            throw Error("area_weighted_normals: triangle " + std::to_string(t / 3) +
                        " has an index out of range");
        const glm::vec3 &a = mesh.positions[i[0]], &b = mesh.positions[i[1]],
                        &c = mesh.positions[i[2]];
        const double e1x = double(b.x) - a.x, e1y = double(b.y) - a.y, e1z = double(b.z) - a.z;
        const double e2x = double(c.x) - a.x, e2y = double(c.y) - a.y, e2z = double(c.z) - a.z;
        const double cx = e1y * e2z - e1z * e2y;
        const double cy = e1z * e2x - e1x * e2z;
        const double cz = e1x * e2y - e1y * e2x;
        for (const uint32_t v : i) {
            sum[3 * v] += cx;
            sum[3 * v + 1] += cy;
            sum[3 * v + 2] += cz;
        }
    }
    std::vector<glm::vec3> normals(n);
    for (size_t v = 0; v < n; ++v)
        if (!detail::normalized(sum[3 * v], sum[3 * v + 1], sum[3 * v + 2], normals[v]))
            normals[v] = glm::vec3(0.0f, 0.0f, 1.0f);
    return normals;
}

void append_mesh(Mesh& dst, const Mesh& src) {
    const size_t base = dst.positions.size();
    if (base + src.positions.size() > std::numeric_limits<uint32_t>::max())
        throw Error("append_mesh: more than 2^32 - 1 vertices");
    if (base == 0) dst.normals.clear();
    const bool keep_normals = (base == 0 || !dst.normals.empty()) && !src.normals.empty();
    dst.positions.insert(dst.positions.end(), src.positions.begin(), src.positions.end());
    if (keep_normals)
        dst.normals.insert(dst.normals.end(), src.normals.begin(), src.normals.end());
    else
        dst.normals.clear();
    dst.indices.reserve(dst.indices.size() + src.indices.size());
    for (const uint32_t i : src.indices) dst.indices.push_back(static_cast<uint32_t>(base + i));
}

} // namespace ssao
