// ssao.Frame (the buffers of a render as NumPy views, hashes, timings) and ssao._render: the AO
// parameters go through the tools' option table (tool/options/), so names, defaults and checks are
// those of `ssao render`.
#include <charconv>
#include <string>

#include "bindings.h"
#include "frame.h"
#include "mesh.h"
#include "ssao/core/parallel.h"
#include "ssao/options/ao_options.h"
#include "ssao/options/cli.h"

namespace ssao::python {

namespace {

using options::AoOption;
using options::ValueKind;

const char* kind_name(ValueKind k) {
    switch (k) {
    case ValueKind::integer:
        return "int";
    case ValueKind::real:
        return "float";
    case ValueKind::choice:
        return "str";
    case ValueKind::flag:
        return "bool";
    }
    return "?";
}

[[noreturn]] void wrong_type(const std::string& keyword, ValueKind kind, const py::handle& v) {
    throw py::type_error(keyword + ": expected " + kind_name(kind) + ", got " +
                         std::string(py::str(py::type::handle_of(v).attr("__name__"))) + " " +
                         std::string(py::repr(v)));
}

bool is_bool(const py::handle& v) {
    return PyBool_Check(v.ptr()) || py::isinstance(v, py::module_::import("numpy").attr("bool_"));
}

// A Python value as the text the command line would carry: integers in full, floats in their
// shortest round-trip form (so radius=0.3 is read exactly as --radius 0.3).
std::string text_of(const AoOption& row, const std::string& keyword, const py::handle& v) {
    const bool number = !is_bool(v) && !PyUnicode_Check(v.ptr()) && !PyBytes_Check(v.ptr());
    switch (row.kind) {
    case ValueKind::integer:
        if (!number || !PyIndex_Check(v.ptr())) wrong_type(keyword, row.kind, v);
        return std::string(py::str(py::reinterpret_steal<py::object>(PyNumber_Index(v.ptr()))));
    case ValueKind::real: {
        if (!number) wrong_type(keyword, row.kind, v);
        if (PyIndex_Check(v.ptr()))
            return std::string(py::str(py::reinterpret_steal<py::object>(PyNumber_Index(v.ptr()))));
        if (!PyFloat_Check(v.ptr()) && !py::hasattr(v, "__float__"))
            wrong_type(keyword, row.kind, v);
        const double d = v.cast<double>();
        char buf[32];
        const auto r = std::to_chars(buf, buf + sizeof buf, d);
        return std::string(buf, r.ptr);
    }
    case ValueKind::choice:
        if (!PyUnicode_Check(v.ptr())) wrong_type(keyword, row.kind, v);
        return v.cast<std::string>();
    case ValueKind::flag:
        if (!is_bool(v)) wrong_type(keyword, row.kind, v);
        return {};
    }
    return {};
}

options::AoOptions ao_options_of(const py::dict& params) {
    options::AoOptions o;
    for (const auto& [key, value] : params) {
        const std::string keyword = py::str(key);
        const AoOption* row = options::find_ao_option(keyword);
        if (!row) {
            std::string names;
            for (const AoOption& r : options::ao_option_table())
                names += (names.empty() ? "" : ", ") + options::keyword_of(r);
            throw py::type_error("render() got an unexpected keyword argument '" + keyword +
                                 "' (the AO parameters: " + names + ")");
        }
        const std::string text = text_of(*row, keyword, value);
        if (row->kind == ValueKind::flag && !value.cast<bool>()) continue; // the default
        options::set_ao_option(o, *row, text);
    }
    return o;
}

// AoOptions::for_scene with the mesh's cached default radius (the same value, default_radius).
SsaoParams scene_params(const options::AoOptions& o, PyMesh& m) {
    SsaoParams p = o.params;
    if (!o.given.count("radius")) p.occlusion.radius = m.default_radius();
    validate(p);
    return p;
}

int threads_of(const py::object& threads) {
    if (threads.is_none()) return hardware_threads();
    if (is_bool(threads) || !PyIndex_Check(threads.ptr()))
        wrong_type("threads", ValueKind::integer, threads);
    const std::string text = py::str(threads);
    return options::parse_number("threads", text, options::kThreadBounds);
}

SimdPath path_of(const py::object& path) {
    if (!PyUnicode_Check(path.ptr())) wrong_type("path", ValueKind::choice, path);
    try {
        return resolve_simd_path(parse_simd_path(path.cast<std::string>()));
    } catch (const Error& e) {
        throw Error("path: " + std::string(e.what()));
    }
}

py::object render(PyMesh& m, const Camera& camera, const py::dict& params,
                  const py::object& threads, const py::object& path, py::object out) {
    const Mesh& mesh = m.mesh;
    const SsaoParams p = scene_params(ao_options_of(params), m);
    validate_camera(camera);
    const SimdPath simd = path_of(path);
    const int t = threads_of(threads);
    if (out.is_none())
        out = py::cast(new PyFrame(), py::return_value_policy::take_ownership);
    else if (!py::isinstance<PyFrame>(out))
        throw py::type_error("out: expected an ssao.Frame or None, got " +
                             std::string(py::str(py::type::handle_of(out).attr("__name__"))));
    PyFrame& f = out.cast<PyFrame&>();
    const int w = f.frame.gbuffer.width(), h = f.frame.gbuffer.height();
    // Arrays may view the frame's buffers: a render of another size would reallocate them under
    // those arrays, so a frame keeps the size of its first render.
    if (w != 0 && (w != camera.width || h != camera.height))
        throw Error("out: the frame is " + std::to_string(w) + "x" + std::to_string(h) +
                    ", the camera " + std::to_string(camera.width) + "x" +
                    std::to_string(camera.height) + "; a frame is reused at its first size only");
    const FrameUse use(f, "out");
    const Camera cam = camera; // another Python thread may change `camera` while this one renders
    {
        py::gil_scoped_release release;
        render_frame(mesh, cam, p, simd, t, f.frame, f.workspace);
    }
    f.threads = t;
    return out;
}

py::list option_rows() {
    py::list rows;
    for (const AoOption& r : options::ao_option_table()) {
        py::dict d;
        d["keyword"] = options::keyword_of(r);
        d["kind"] = kind_name(r.kind);
        d["section"] = r.section;
        d["value_name"] = r.value_name;
        d["help"] = r.help;
        d["range"] = r.range;
        d["default"] = r.default_text;
        rows.append(d);
    }
    return rows;
}

PyFrame& idle(py::object& self) {
    PyFrame& f = self.cast<PyFrame&>();
    if (f.busy) throw std::runtime_error("the frame is being rendered into by another thread");
    return f;
}

template <class T>
void buffer_property(py::class_<PyFrame>& c, const char* name, T Frame::*plane, const char* doc) {
    c.def_property_readonly(
        name, [plane](py::object self) { return plane_view(idle(self).frame.*plane, self); }, doc);
}

} // namespace

void bind_frame(py::module_& m) {
    py::class_<PyFrame> c(m, "Frame", R"(The buffers of one render, and its hashes and timings.

depth, ao_raw, ao (float32) and prim_id (uint32, 0xffffffff for background) are (height, width)
NumPy arrays, top row first, that view the frame's memory without a copy (each keeps the frame
alive); normal is the tuple (nx, ny, nz) of such arrays (numpy.dstack(frame.normal) copies them
into one (height, width, 3) array). The arrays are writable: writing changes the frame, and its
hashes. ssao.render(..., out=frame) renders again into the same memory (same size only).
Frame() is an empty frame for that use.)");
    c.def(py::init<>());
    buffer_property(c, "ao", &Frame::ao, "AO after the blur, (height, width) float32 view");
    buffer_property(c, "ao_raw", &Frame::ao_raw,
                    "AO before the blur, (height, width) float32 view");
    c.def_property_readonly(
        "depth", [](py::object self) { return plane_view(idle(self).frame.gbuffer.depth, self); },
        "window depth in [0, 1], 1 = background, (height, width) float32 view");
    c.def_property_readonly(
        "prim_id",
        [](py::object self) { return plane_view(idle(self).frame.gbuffer.prim_id, self); },
        "index of the visible triangle, 0xffffffff = background, (height, width) uint32 view");
    c.def_property_readonly(
        "normal",
        [](py::object self) {
            GBuffer& g = idle(self).frame.gbuffer;
            return py::make_tuple(plane_view(g.nx, self), plane_view(g.ny, self),
                                  plane_view(g.nz, self));
        },
        "eye-space unit normals: (nx, ny, nz), each a (height, width) float32 view");
    c.def_property_readonly("width",
                            [](py::object self) { return idle(self).frame.gbuffer.width(); });
    c.def_property_readonly("height",
                            [](py::object self) { return idle(self).frame.gbuffer.height(); });
    c.def_property_readonly(
        "kernel",
        [](py::object self) -> py::object {
            PyFrame& f = idle(self);
            if (f.frame.gbuffer.width() == 0) return py::none();
            return py::str(to_string(f.frame.path));
        },
        "the SIMD path that ran (ssao render --json's 'kernel'); None before a render");
    c.def_readonly("threads", &PyFrame::threads, "worker threads of the last render");
    c.def_property_readonly(
        "hashes",
        [](py::object self) {
            const FrameHashes h = hash_frame(idle(self).frame);
            py::dict d;
            d["depth"] = hash_hex(h.depth);
            d["normal"] = hash_hex(h.normal);
            d["prim_id"] = hash_hex(h.prim_id);
            d["ao_raw"] = hash_hex(h.ao_raw);
            d["ao"] = hash_hex(h.ao);
            return d;
        },
        "the project hash of each buffer now, 16 hex digits (ssao render --json's 'hashes')");
    c.def_property_readonly(
        "timings",
        [](py::object self) {
            const Frame& f = idle(self).frame;
            py::dict d;
            d["raster"] = f.raster_ms;
            d["ssao"] = f.ssao_ms;
            d["blur"] = f.blur_ms;
            d["total"] = f.raster_ms + f.ssao_ms + f.blur_ms;
            return d;
        },
        "wall time of each pass of the last render, in milliseconds");
    c.def("__repr__", [](py::object self) {
        const PyFrame& f = idle(self);
        if (f.frame.gbuffer.width() == 0) return std::string("<ssao.Frame: empty>");
        return "<ssao.Frame: " + std::to_string(f.frame.gbuffer.width()) + "x" +
               std::to_string(f.frame.gbuffer.height()) + ", " + to_string(f.frame.path) + ", " +
               std::to_string(f.threads) + " thread" + (f.threads == 1 ? "" : "s") + ">";
    });

    m.def("_render", &render, py::arg("mesh"), py::arg("camera"), py::arg("params"),
          py::arg("threads"), py::arg("path"), py::arg("out"));
    m.def("_ao_options", &option_rows, "the rows of the tools' AO option table");
}

} // namespace ssao::python
