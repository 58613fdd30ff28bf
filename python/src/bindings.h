// The pieces of the Python module `_ssao`, one function per concern (module.cpp calls them in
// order: classes before the functions that take them).
#pragma once

#include <filesystem>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "ssao/core/error.h"
#include "ssao/core/plane.h"

namespace ssao::python {

namespace py = pybind11;

// ssao::Error is raised in Python as ssao.Error, a ValueError (module.cpp).

// FileNotFoundError(ENOENT, ..., path), as open() raises it, unless `path` exists.
void require_file(const std::filesystem::path& path);

// A plane as a NumPy array of shape (height, width) viewing its memory, top row first (a negative
// row stride over the bottom-up rows), writable; `owner` is kept alive by the array.
py::array plane_view(FloatPlane& plane, py::handle owner);
py::array plane_view(Plane<uint32_t>& plane, py::handle owner);
// A 2-D array of real numbers (top row first) as a FloatPlane (row 0 at the bottom); `what` names
// it in errors.
FloatPlane plane_from_array(const py::handle& image, const std::string& what);

void bind_mesh(py::module_& m);        // Mesh, load_mesh, builtin_mesh
void bind_camera(py::module_& m);      // Camera, load_view
void bind_frame(py::module_& m);       // Frame, _render, ao_options
void bind_images(py::module_& m);      // write_png, write_exr, the golden helpers of ssao.testing
void bind_bench_hooks(py::module_& m); // _time_render_frame, for python/bench/overhead.py

} // namespace ssao::python
