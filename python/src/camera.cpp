// ssao.Camera (the fields of ssao::Camera as settable attributes) and ssao.load_view.
#include <charconv>
#include <string>

#include <pybind11/stl/filesystem.h>

#include "bindings.h"
#include "mesh.h"
#include "ssao/scenes/scene.h"

namespace ssao::python {

namespace {

// Three real numbers (a tuple, a list, an array) as a vector; `what` names the field in errors.
glm::vec3 vec3_of(const py::handle& obj, const char* what) {
    const py::array a = py::array::ensure(obj);
    if (!a || !std::strchr("fiu", a.dtype().kind()))
        throw py::type_error(std::string(what) + ": expected three real numbers");
    if (a.ndim() != 1 || a.shape(0) != 3)
        throw Error(std::string(what) + ": expected three numbers, got shape " +
                    std::string(py::str(a.attr("shape"))));
    const auto converted =
        py::array_t<double, py::array::forcecast>::ensure(a); // owns the converted data
    const auto v = converted.unchecked<1>();
    return glm::vec3(float(v(0)), float(v(1)), float(v(2)));
}

py::tuple tuple_of(const glm::vec3& v) {
    return py::make_tuple(v.x, v.y, v.z);
}

std::string text(float v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

std::string text(const glm::vec3& v) {
    return "(" + text(v.x) + ", " + text(v.y) + ", " + text(v.z) + ")";
}

template <glm::vec3 Camera::*Field> void vec3_property(py::class_<Camera>& c, const char* name) {
    c.def_property(
        name, [](const Camera& cam) { return tuple_of(cam.*Field); },
        [name](Camera& cam, const py::object& v) { cam.*Field = vec3_of(v, name); });
}

} // namespace

void bind_camera(py::module_& m) {
    const Camera d;
    // The defaults as the signature shows them: 0.1, not the float's 0.10000000149011612.
    const std::string fovy = text(d.fovy_deg), near = text(d.near), far = text(d.far);
    py::class_<Camera> c(m, "Camera", R"(A camera with glm::lookAt / glm::perspective conventions.

Camera(eye, target, up, fovy_deg, near, far, width, height): every argument is also a settable
attribute (eye, target, up: three numbers; fovy_deg, near, far: floats; width, height: pixels).
Values are checked by validate() and by render(), which raise ssao.Error naming the field.)");
    c.def(py::init([](const py::object& eye, const py::object& target, const py::object& up,
                      float fovy_deg, float near, float far, int width, int height) {
              Camera cam;
              cam.eye = vec3_of(eye, "eye");
              cam.target = vec3_of(target, "target");
              cam.up = vec3_of(up, "up");
              cam.fovy_deg = fovy_deg, cam.near = near, cam.far = far;
              cam.width = width, cam.height = height;
              return cam;
          }),
          py::arg("eye") = tuple_of(d.eye), py::arg("target") = tuple_of(d.target),
          py::arg("up") = tuple_of(d.up), py::arg_v("fovy_deg", d.fovy_deg, fovy.c_str()),
          py::arg_v("near", d.near, near.c_str()), py::arg_v("far", d.far, far.c_str()),
          py::arg("width") = d.width, py::arg("height") = d.height);
    vec3_property<&Camera::eye>(c, "eye");
    vec3_property<&Camera::target>(c, "target");
    vec3_property<&Camera::up>(c, "up");
    c.def_readwrite("fovy_deg", &Camera::fovy_deg, "vertical field of view in degrees")
        .def_readwrite("near", &Camera::near)
        .def_readwrite("far", &Camera::far)
        .def_readwrite("width", &Camera::width, "image width in pixels")
        .def_readwrite("height", &Camera::height, "image height in pixels")
        .def("validate", &validate_camera, "Raises ssao.Error naming the first bad field.")
        .def("__copy__", [](const Camera& cam) { return cam; })
        .def("__deepcopy__", [](const Camera& cam, const py::object&) { return cam; })
        .def("__repr__", [](const Camera& cam) {
            return "ssao.Camera(eye=" + text(cam.eye) + ", target=" + text(cam.target) +
                   ", up=" + text(cam.up) + ", fovy_deg=" + text(cam.fovy_deg) +
                   ", near=" + text(cam.near) + ", far=" + text(cam.far) +
                   ", width=" + std::to_string(cam.width) +
                   ", height=" + std::to_string(cam.height) + ")";
        });

    m.def(
        "load_view",
        [](const std::filesystem::path& path) {
            require_file(path);
            Scene scene = load_scene(path);
            return py::make_tuple(PyMesh{std::move(scene.mesh), {}}, scene.camera);
        },
        py::arg("path"),
        "Reads a .view file (../shared/meshes/VIEW_FORMAT.md) or a .scene file "
        "(docs/scene-format.md), paths inside relative to the file: (Mesh, Camera).");
}

} // namespace ssao::python
