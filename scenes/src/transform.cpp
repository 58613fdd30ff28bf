#include "transform.h"

#include <cmath>
#include <utility>

#include "ssao/core/det_math.h"
#include "ssao/scenes/camera.h"
#include "vector_math.h"

namespace ssao::detail {

void sincos_degrees(double degrees, double& s, double& c) {
    const double turns = std::floor(degrees / 360.0);
    double a = degrees - 360.0 * turns;     // [0, 360), exactly for integral degrees
    if (!(a >= 0.0 && a <= 360.0)) a = 0.0; // only for non-finite or astronomically large input
    int q = static_cast<int>(std::floor(a / 90.0 + 0.5));
    a -= 90.0 * q;
    const double r = a * 0.017453292519943295; // pi / 180
    const double s0 = sin_deterministic(r), c0 = cos_deterministic(r);
    switch (q & 3) {
    case 0:
        s = s0, c = c0;
        break;
    case 1:
        s = c0, c = -s0;
        break;
    case 2:
        s = -s0, c = -c0;
        break;
    default:
        s = -c0, c = s0;
        break;
    }
}

namespace {

struct Mat3 {
    double m[3][3]; // row-major
    glm::dvec3 operator*(const glm::dvec3& v) const {
        return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
                m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
                m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
    }
};

// Rodrigues' rotation matrix.
Mat3 rotation(const glm::dvec3& axis, double angle_deg) {
    const double len = std::sqrt(axis.x * axis.x + axis.y * axis.y + axis.z * axis.z);
    const double x = axis.x / len, y = axis.y / len, z = axis.z / len;
    double s, c;
    sincos_degrees(angle_deg, s, c);
    const double k = 1.0 - c;
    return {{{c + x * x * k, x * y * k - z * s, x * z * k + y * s},
             {y * x * k + z * s, c + y * y * k, y * z * k - x * s},
             {z * x * k - y * s, z * y * k + x * s, c + z * z * k}}};
}

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

} // namespace

void apply_transform(Mesh& mesh, const Transform& t) {
    const bool identity =
        t.scale == glm::dvec3(1.0) && t.angle_deg == 0.0 && t.translate == glm::dvec3(0.0);
    if (identity) return;
    const Mat3 r = rotation(t.axis, t.angle_deg);
    for (glm::vec3& p : mesh.positions) {
        const glm::dvec3 q = r * glm::dvec3(t.scale.x * p.x, t.scale.y * p.y, t.scale.z * p.z);
        p = glm::vec3(static_cast<float>(q.x + t.translate.x),
                      static_cast<float>(q.y + t.translate.y),
                      static_cast<float>(q.z + t.translate.z));
        if (!finite(p))
            throw Error(
                "transformed position is not a finite float (scale or translate too large)");
    }
    for (glm::vec3& n : mesh.normals) {
        const glm::dvec3 q = r * glm::dvec3(n.x / t.scale.x, n.y / t.scale.y, n.z / t.scale.z);
        if (!normalized(q.x, q.y, q.z, n)) throw Error("transformed normal is zero or not finite");
    }
    if (t.scale.x * t.scale.y * t.scale.z < 0.0)
        for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3)
            std::swap(mesh.indices[i + 1], mesh.indices[i + 2]);
}

void add_part(Mesh& scene, Mesh part, const Transform& t) {
    apply_transform(part, t);
    append_mesh(scene, part);
}

} // namespace ssao::detail
