// Image files from Python (write_png, write_exr) and the C++ pieces of ssao.testing: a frame's
// buffers written as the tool writes them, and compared with golden files as `ssao render --check`
// compares them (tool/check_command.cpp), so the messages are the same.
#include <optional>
#include <string>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.h"
#include "frame.h"
#include "ssao/tool/check_command.h"
#include "ssao/tool/image_io.h"

namespace ssao::python {

namespace {

golden::NamedBuffer buffer_of(const PyFrame& f, const std::string& name) {
    if (f.frame.gbuffer.width() == 0) throw Error("the frame is empty: render into it first");
    std::string names;
    for (const golden::NamedBuffer& b : golden::frame_buffers(f.frame)) {
        if (b.name == name) return b;
        names += (names.empty() ? "" : ", ") + b.name;
    }
    throw Error("no buffer '" + name + "' (the buffers: " + names + ")");
}

// (matched, message): the buffer against the EXR file `golden`, every bit when `tolerance` is
// None; on a mismatch the difference image is written to `diff`, on a match a stale one removed.
py::tuple check_buffer(PyFrame& f, const std::string& name, const std::filesystem::path& golden,
                       std::optional<float> tolerance, const std::filesystem::path& diff) {
    const golden::NamedBuffer b = buffer_of(f, name);
    const FrameUse use(f, "ssao.testing");
    golden::FileCheck r;
    {
        py::gil_scoped_release release;
        r = golden::check_against_file(b.channels, b.count, golden, tolerance, diff);
    }
    return py::make_tuple(r.matched, r.message);
}

void write_buffer_exr(PyFrame& f, const std::string& name, const std::filesystem::path& path) {
    const golden::NamedBuffer b = buffer_of(f, name);
    const FrameUse use(f, "ssao.testing");
    io::write_exr(path, b.channels, b.count);
}

void write_buffer_png(PyFrame& f, const std::string& name, const std::filesystem::path& path) {
    const golden::NamedBuffer b = buffer_of(f, name);
    const FrameUse use(f, "ssao.testing");
    if (b.count != 1) throw Error(name + ": a PNG preview takes one channel");
    io::write_png_grey(path, *b.channels[0]);
}

} // namespace

void bind_images(py::module_& m) {
    m.def(
        "write_png",
        [](const std::filesystem::path& path, const py::object& image) {
            const FloatPlane plane = plane_from_array(image, "image");
            io::write_png_grey(path, plane);
        },
        py::arg("path"), py::arg("image"),
        "Writes a (height, width) array of values in [0, 1] (top row first) as an 8-bit grey "
        "PNG, as ssao render writes PREFIX.ao.png: clamped, rounded to nearest, NaN as 0; "
        "replaced atomically.");
    m.def(
        "write_exr",
        [](const std::filesystem::path& path, const py::object& image) {
            const FloatPlane plane = plane_from_array(image, "image");
            const FloatPlane* channels[1] = {&plane};
            io::write_exr(path, channels, 1);
        },
        py::arg("path"), py::arg("image"),
        "Writes a (height, width) array (top row first) as a 1-channel float32 EXR, "
        "ZIP-compressed (lossless), as ssao render writes its buffers; replaced atomically.");
    m.def("_check_buffer", &check_buffer, py::arg("frame"), py::arg("buffer"), py::arg("golden"),
          py::arg("tolerance"), py::arg("diff"));
    m.def("_write_buffer_exr", &write_buffer_exr, py::arg("frame"), py::arg("buffer"),
          py::arg("path"));
    m.def("_write_buffer_png", &write_buffer_png, py::arg("frame"), py::arg("buffer"),
          py::arg("path"));
}

} // namespace ssao::python
