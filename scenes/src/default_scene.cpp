// The bundled scene: a floor in a wall corner with boxes, spheres and stairs, all with contact
// creases for AO. scenes/data/default.scene describes the same scene (a test keeps them equal).
#include "ssao/scenes/scene.h"
#include "transform.h"

namespace ssao {

namespace {

detail::Transform placed(glm::dvec3 scale, glm::dvec3 translate, double angle_y_deg = 0.0) {
    detail::Transform t;
    t.scale = scale;
    t.translate = translate;
    t.axis = glm::dvec3(0.0, 1.0, 0.0);
    t.angle_deg = angle_y_deg;
    return t;
}

} // namespace

Scene default_scene() {
    Scene s;
    s.name = "default";
    s.camera.eye = glm::vec3(2.6f, 2.2f, 3.0f);
    s.camera.target = glm::vec3(-2.2f, 0.6f, -2.6f);
    s.camera.up = glm::vec3(0.0f, 1.0f, 0.0f);
    s.camera.fovy_deg = 50.0f;
    s.camera.near = 0.1f;
    s.camera.far = 40.0f;
    s.camera.width = 1280;
    s.camera.height = 720;
    using detail::add_part;
    add_part(s.mesh, builtin_mesh("plane"), placed({10, 1, 10}, {0, 0, 0}));
    add_part(s.mesh, builtin_mesh("box"), placed({10, 4, 0.25}, {0, 2, -5.125}));
    add_part(s.mesh, builtin_mesh("box"), placed({0.25, 4, 10}, {-5.125, 2, 0}));
    add_part(s.mesh, builtin_mesh("box"), placed({1.2, 1.2, 1.2}, {-3.2, 0.6, -4.4}));
    add_part(s.mesh, builtin_mesh("box"), placed({0.9, 0.9, 0.9}, {-1.2, 0.45, -2.6}, 30));
    add_part(s.mesh, builtin_mesh("sphere"), placed({1.4, 1.4, 1.4}, {0.8, 0.7, -1.2}));
    add_part(s.mesh, builtin_mesh("sphere"), placed({0.6, 0.6, 0.6}, {-4.4, 0.3, -1.0}));
    add_part(s.mesh, builtin_mesh("stairs"), placed({2, 1.2, 2.4}, {-3.8, 0, 0.8}, 90));
    return s;
}

} // namespace ssao
