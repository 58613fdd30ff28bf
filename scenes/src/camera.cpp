#include "ssao/scenes/camera.h"

#include <cmath>
#include <cstdio>

#include "ssao/core/det_math.h"
#include "ssao/scenes/mesh.h"

namespace ssao {

namespace {

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// glm's dot and cross for vec3, in glm's evaluation order.
float dot3(const glm::vec3& a, const glm::vec3& b) {
    const float x = a.x * b.x, y = a.y * b.y, z = a.z * b.z;
    return x + y + z;
}

glm::vec3 cross3(const glm::vec3& x, const glm::vec3& y) {
    return glm::vec3(x.y * y.z - y.y * x.z, x.z * y.x - y.z * x.x, x.x * y.y - y.x * x.y);
}

// glm::normalize: v * inversesqrt(dot(v, v)), inversesqrt being 1 / sqrt.
glm::vec3 normalize3(const glm::vec3& v) {
    const float inv = 1.0f / std::sqrt(dot3(v, v));
    return glm::vec3(v.x * inv, v.y * inv, v.z * inv);
}

bool all_finite(const glm::mat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}

std::string num(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

// Sine of the angle between a and b, in double.
double sin_angle(const glm::vec3& a, const glm::vec3& b) {
    const double ax = a.x, ay = a.y, az = a.z, bx = b.x, by = b.y, bz = b.z;
    const double cx = ay * bz - az * by, cy = az * bx - ax * bz, cz = ax * by - ay * bx;
    const double la = std::sqrt(ax * ax + ay * ay + az * az),
                 lb = std::sqrt(bx * bx + by * by + bz * bz);
    return std::sqrt(cx * cx + cy * cy + cz * cz) / (la * lb);
}

} // namespace

CameraProblem find_camera_problem(const Camera& c) {
    if (!finite(c.eye)) return {"eye", "must be three finite numbers"};
    if (!finite(c.target)) return {"target", "must be three finite numbers"};
    if (!finite(c.up)) return {"up", "must be three finite numbers"};
    if (!(c.fovy_deg >= 0.01f && c.fovy_deg <= 179.99f))
        return {"fovy_deg", num(c.fovy_deg) + " is outside [0.01, 179.99] degrees"};
    if (!(c.near > 0.0f) || !std::isfinite(c.near))
        return {"near", num(c.near) + " must be a finite number > 0"};
    if (!(c.far > c.near) || !std::isfinite(c.far))
        return {"far", num(c.far) + " must be finite and greater than near (" + num(c.near) + ")"};
    if (c.width < 1 || c.width > 65536)
        return {"width", std::to_string(c.width) + " is outside [1, 65536]"};
    if (c.height < 1 || c.height > 65536)
        return {"height", std::to_string(c.height) + " is outside [1, 65536]"};
    if (static_cast<long long>(c.width) * c.height > (1ll << 28))
        return {"height", std::to_string(c.width) + " x " + std::to_string(c.height) +
                              " is more than 2^28 pixels"};
    if (c.eye == c.target) return {"target", "equals eye"};
    const glm::vec3 d = c.target - c.eye;
    const float d2 = dot3(d, d);
    if (!(d2 > 0.0f) || !std::isfinite(d2))
        return {"target", "is too close to or too far from eye"};
    if (c.up == glm::vec3(0.0f)) return {"up", "is zero"};
    if (!(sin_angle(d, c.up) >= 1e-5)) return {"up", "is parallel to the view direction"};
    if (!all_finite(view_matrix(c)))
        return {"eye", "eye, target and up give a non-finite view matrix"};
    if (!all_finite(projection_matrix(c)))
        return {"far", "near and far give a non-finite projection matrix"};
    return {};
}

void validate_camera(const Camera& camera) {
    if (const CameraProblem p = find_camera_problem(camera))
        throw Error("camera " + p.field + ": " + p.message);
}

glm::mat4 view_matrix(const Camera& c) {
    // glm::lookAtRH, operation for operation.
    const glm::vec3 f = normalize3(c.target - c.eye);
    const glm::vec3 s = normalize3(cross3(f, c.up));
    const glm::vec3 u = cross3(s, f);
    glm::mat4 m(1.0f);
    m[0][0] = s.x;
    m[1][0] = s.y;
    m[2][0] = s.z;
    m[0][1] = u.x;
    m[1][1] = u.y;
    m[2][1] = u.z;
    m[0][2] = -f.x;
    m[1][2] = -f.y;
    m[2][2] = -f.z;
    m[3][0] = -dot3(s, c.eye);
    m[3][1] = -dot3(u, c.eye);
    m[3][2] = dot3(f, c.eye);
    return m;
}

glm::mat4 projection_matrix(const Camera& c) {
    // glm::perspectiveRH_NO with glm::radians' constant, and tan_deterministic for std::tan.
    const float fovy = c.fovy_deg * 0.01745329251994329576923690768489f;
    const float aspect = static_cast<float>(c.width) / static_cast<float>(c.height);
    const float tan_half = tan_deterministic(fovy / 2.0f);
    glm::mat4 m(0.0f);
    m[0][0] = 1.0f / (aspect * tan_half);
    m[1][1] = 1.0f / tan_half;
    m[2][2] = -(c.far + c.near) / (c.far - c.near);
    m[2][3] = -1.0f;
    m[3][2] = -(2.0f * c.far * c.near) / (c.far - c.near);
    return m;
}

} // namespace ssao
