// The extension module `ssao._ssao`; the package `ssao` (python/ssao/) wraps it.
#include "bindings.h"

PYBIND11_MODULE(_ssao, m) {
    namespace py = pybind11;
    m.doc() = "ssao: deterministic CPU rasterizer + screen-space ambient occlusion (C++ core)";
    // Every error a user can cause (a bad file, array, parameter) is an ssao::Error whose message
    // names what is wrong; in Python a ValueError, so `except ValueError` catches it too.
    py::register_exception<ssao::Error>(m, "Error", PyExc_ValueError);
    ssao::python::bind_mesh(m);
    ssao::python::bind_camera(m);
    ssao::python::bind_frame(m);
    ssao::python::bind_images(m);
    ssao::python::bind_bench_hooks(m);
}
