// ssao.Mesh from NumPy arrays (validated element by element), ssao.load_mesh, ssao.builtin_mesh.
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>

#include <pybind11/stl/filesystem.h>

#include "bindings.h"
#include "mesh.h"
#include "ssao/scenes/scene.h"

namespace ssao::python {

namespace {

static_assert(sizeof(glm::vec3) == 3 * sizeof(float), "glm::vec3 must be three packed floats");

std::string number(double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

std::string shape_of(const py::array& a) {
    return std::string(py::str(a.attr("shape")));
}

std::string element(const char* what, py::ssize_t i, py::ssize_t j) {
    return std::string(what) + "[" + std::to_string(i) + ", " + std::to_string(j) + "]";
}

// `obj` as an (N, 3) array whose dtype is in `kinds`; `rows` < 0 takes any N.
py::array rows_of_three(const py::handle& obj, const char* what, const char* kinds,
                        const char* expected, py::ssize_t rows = -1) {
    const py::array a = py::array::ensure(obj);
    if (!a) throw py::type_error(std::string(what) + ": not an array of numbers");
    if (!std::strchr(kinds, a.dtype().kind()))
        throw py::type_error(std::string(what) + ": expected " + expected + ", got dtype " +
                             std::string(py::str(a.dtype())));
    if (a.ndim() != 2 || a.shape(1) != 3 || (rows >= 0 && a.shape(0) != rows))
        throw Error(std::string(what) + ": expected shape (" +
                    (rows >= 0 ? std::to_string(rows) : std::string("N")) + ", 3), got " +
                    shape_of(a));
    return a;
}

// Real (N, 3) values as float32 vectors: every value finite, and finite in float32.
std::vector<glm::vec3> vectors_of(const py::array& a, const char* what) {
    const auto converted =
        py::array_t<double, py::array::forcecast>::ensure(a); // owns the converted data
    const auto v = converted.unchecked<2>();
    std::vector<glm::vec3> out(size_t(v.shape(0)));
    for (py::ssize_t i = 0; i < v.shape(0); ++i)
        for (py::ssize_t j = 0; j < 3; ++j) {
            const double d = v(i, j);
            if (!std::isfinite(d))
                throw Error(element(what, i, j) + " is " + number(d) + ": values must be finite");
            const float f = float(d);
            if (!std::isfinite(f))
                throw Error(element(what, i, j) + " = " + number(d) + " is beyond float32's range");
            out[size_t(i)][int(j)] = f;
        }
    return out;
}

template <class I> std::vector<uint32_t> indices_of(const py::array& a, size_t vertex_count) {
    const auto converted =
        py::array_t<I, py::array::forcecast>::ensure(a); // owns the converted data
    const auto v = converted.template unchecked<2>();
    std::vector<uint32_t> out;
    out.reserve(size_t(v.shape(0)) * 3);
    for (py::ssize_t i = 0; i < v.shape(0); ++i)
        for (py::ssize_t j = 0; j < 3; ++j) {
            const I k = v(i, j);
            if (k < 0 || uint64_t(k) >= vertex_count)
                throw Error(element("indices", i, j) + " = " + std::to_string(k) +
                            (vertex_count
                                 ? " is out of range 0.." + std::to_string(vertex_count - 1)
                                 : std::string(" is out of range: there are no vertices")) +
                            " (" + std::to_string(vertex_count) + " vertices)");
            out.push_back(uint32_t(k));
        }
    return out;
}

// Normals are used as given (the rasterizer normalizes the interpolated normal of each pixel, so
// load_mesh's unit normals passed back render the same bits); a zero one has no direction.
std::vector<glm::vec3> nonzero(std::vector<glm::vec3> n) {
    for (size_t i = 0; i < n.size(); ++i)
        if (n[i].x == 0.0f && n[i].y == 0.0f && n[i].z == 0.0f)
            throw Error("normals[" + std::to_string(i) +
                        "] is (0, 0, 0): a normal needs a direction");
    return n;
}

PyMesh mesh_from_arrays(const py::object& vertices, const py::object& indices,
                        const py::object& normals) {
    PyMesh result;
    Mesh& mesh = result.mesh;
    mesh.positions =
        vectors_of(rows_of_three(vertices, "vertices", "fiu", "real numbers"), "vertices");
    if (mesh.positions.size() > size_t(std::numeric_limits<uint32_t>::max()))
        throw Error("vertices: more than 2^32 - 1, which 32-bit indices cannot address");
    const py::array idx = rows_of_three(indices, "indices", "iu", "an integer dtype");
    mesh.indices = idx.dtype().kind() == 'u' ? indices_of<uint64_t>(idx, mesh.positions.size())
                                             : indices_of<int64_t>(idx, mesh.positions.size());
    if (normals.is_none()) {
        mesh.normals = area_weighted_normals(mesh); // what load_mesh gives a file without normals
    } else {
        const py::array n = rows_of_three(normals, "normals", "fiu", "real numbers",
                                          py::ssize_t(mesh.positions.size()));
        mesh.normals = nonzero(vectors_of(n, "normals"));
    }
    return result;
}

// A read-only (rows, 3) view of a mesh's vectors or triangles, keeping the mesh alive.
template <class T> py::array rows_view(const T* data, size_t rows, py::handle owner) {
    if (rows == 0) return py::array_t<T>(std::vector<py::ssize_t>{0, 3});
    py::array a = py::array_t<T>({py::ssize_t(rows), py::ssize_t(3)},
                                 {py::ssize_t(3 * sizeof(T)), py::ssize_t(sizeof(T))}, data, owner);
    a.attr("setflags")(py::arg("write") = false); // a Mesh is validated once, at construction
    return a;
}

} // namespace

// FileNotFoundError(ENOENT, ..., path) for a missing file, as open() raises it.
void require_file(const std::filesystem::path& path) {
    if (std::filesystem::exists(path)) return;
    PyErr_SetObject(PyExc_FileNotFoundError,
                    py::make_tuple(ENOENT, std::strerror(ENOENT), path.string()).ptr());
    throw py::error_already_set();
}

void bind_mesh(py::module_& m) {
    py::class_<PyMesh>(m, "Mesh", R"(A triangle mesh in world space.

Mesh(vertices, indices, normals=None)
  vertices: (N, 3) real numbers (float32; other real dtypes are converted), all finite
  indices:  (M, 3) integers, each in 0..N-1 (converted to uint32)
  normals:  None (area-weighted vertex normals, as load_mesh gives a file without normals) or
            (N, 3) finite, non-zero vectors, used as given (each pixel's interpolated normal is
            normalized)
Raises ssao.Error (a ValueError) naming the array and its first bad element, TypeError for a dtype
that is not real (or not integer, for indices).)")
        .def(py::init(&mesh_from_arrays), py::arg("vertices"), py::arg("indices"),
             py::arg("normals") = py::none())
        .def_property_readonly(
            "vertices",
            [](py::object self) {
                const Mesh& mesh = self.cast<PyMesh&>().mesh;
                return rows_view(reinterpret_cast<const float*>(mesh.positions.data()),
                                 mesh.positions.size(), self);
            },
            "(N, 3) float32, read-only view")
        .def_property_readonly(
            "normals",
            [](py::object self) {
                const Mesh& mesh = self.cast<PyMesh&>().mesh;
                return rows_view(reinterpret_cast<const float*>(mesh.normals.data()),
                                 mesh.normals.size(), self);
            },
            "(N, 3) float32 unit normals, read-only view")
        .def_property_readonly(
            "indices",
            [](py::object self) {
                const Mesh& mesh = self.cast<PyMesh&>().mesh;
                return rows_view(mesh.indices.data(), mesh.triangle_count(), self);
            },
            "(M, 3) uint32, read-only view")
        .def_property_readonly("vertex_count",
                               [](const PyMesh& m) { return m.mesh.positions.size(); })
        .def_property_readonly("triangle_count",
                               [](const PyMesh& m) { return m.mesh.triangle_count(); })
        .def("__repr__", [](const PyMesh& m) {
            const Mesh& mesh = m.mesh;
            return "<ssao.Mesh: " + std::to_string(mesh.positions.size()) + " vertices, " +
                   std::to_string(mesh.triangle_count()) + " triangles>";
        });

    m.def(
        "load_mesh",
        [](const std::filesystem::path& path) {
            require_file(path);
            return PyMesh{load_mesh(path), {}};
        },
        py::arg("path"),
        "Loads an OBJ, PLY, OFF or STL file (by extension) as ssao render does; ssao.Error names "
        "the file and line of a bad one.");
    m.def(
        "builtin_mesh",
        [](const std::string& name) {
            return PyMesh{builtin_mesh(name), {}};
        },
        py::arg("name"),
        "A built-in procedural mesh by name: 'plane', 'box', 'sphere', ... "
        "(docs/scene-format.md).");
}

} // namespace ssao::python
