// Camera with glm::lookAt / glm::perspective conventions, computed without libm so that the
// matrices have the same bits on every platform.
#pragma once

#include <string>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace ssao {

struct Camera {
    glm::vec3 eye{0.0f, 0.0f, 1.0f};
    glm::vec3 target{0.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    float fovy_deg = 60.0f; // vertical field of view, in (0, 180)
    float near = 0.1f;
    float far = 100.0f;
    int width = 1280;
    int height = 720;
};

// The first problem validate_camera would report: `field` is the .view key to blame ("eye",
// "fovy_deg", ...; empty when the camera is valid) and `message` says what is wrong with it.
struct CameraProblem {
    std::string field;
    std::string message;
    explicit operator bool() const { return !field.empty(); }
};
CameraProblem find_camera_problem(const Camera& camera);

// Throws ssao::Error naming the first bad field (non-finite values, eye == target, up parallel to
// the view direction, fov outside [0.01, 179.99] degrees, near <= 0, far <= near, sizes outside
// [1, 65536] or more than 2^28 pixels).
void validate_camera(const Camera& camera);

// Same matrix as glm::lookAt(eye, target, up) (right-handed, looking down -Z).
glm::mat4 view_matrix(const Camera& camera);

// Same matrix as glm::perspective(glm::radians(fovy), width / height, near, far), GL's [-1, 1]
// clip-space depth, with tan_deterministic in place of std::tan.
glm::mat4 projection_matrix(const Camera& camera);

} // namespace ssao
