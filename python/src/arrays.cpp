// NumPy arrays over the library's planes, and planes from NumPy arrays.
#include <string>

#include "bindings.h"
#include "ssao/core/error.h"

namespace ssao::python {

namespace {

template <class T> py::array view_of(Plane<T>& plane, py::handle owner) {
    const py::ssize_t w = plane.width(), h = plane.height();
    if (w == 0 || h == 0) return py::array_t<T>(std::vector<py::ssize_t>{h, w});
    // Rows are stored bottom-up (OpenGL's order): starting at the top row with a negative stride
    // gives the files' and the hash's order without a copy; the padding past `w` is skipped.
    const py::ssize_t row_bytes = py::ssize_t(plane.stride() * sizeof(T));
    return py::array_t<T>({h, w}, {-row_bytes, py::ssize_t(sizeof(T))},
                          plane.row(plane.height() - 1), owner);
}

} // namespace

py::array plane_view(FloatPlane& plane, py::handle owner) {
    return view_of(plane, owner);
}
py::array plane_view(Plane<uint32_t>& plane, py::handle owner) {
    return view_of(plane, owner);
}

FloatPlane plane_from_array(const py::handle& image, const std::string& what) {
    const py::array a = py::array::ensure(image);
    if (!a) throw py::type_error(what + ": not an array of numbers");
    const char kind = a.dtype().kind();
    if (kind != 'f' && kind != 'i' && kind != 'u')
        throw py::type_error(what + ": expected real numbers, got dtype " +
                             std::string(py::str(a.dtype())));
    if (a.ndim() != 2 || a.shape(0) < 1 || a.shape(1) < 1)
        throw Error(what + ": expected a 2-D array (height, width), got shape " +
                    std::string(py::str(a.attr("shape"))));
    if (a.shape(0) > 65536 || a.shape(1) > 65536)
        throw Error(what + ": at most 65536 pixels per side");
    const auto converted =
        py::array_t<float, py::array::forcecast>::ensure(a); // owns the converted data
    const auto values = converted.unchecked<2>();
    const int h = int(values.shape(0)), w = int(values.shape(1));
    FloatPlane plane(w, h, 0.0f);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) plane.at(x, h - 1 - y) = values(y, x);
    return plane;
}

} // namespace ssao::python
