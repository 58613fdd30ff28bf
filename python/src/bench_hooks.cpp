// For python/bench/overhead.py only: the C++ render_frame timed in C++, in this module's own copy
// of the library (the same thread pools and CPU probe as ssao.render), on the same Mesh and
// Camera objects, with the parameters ssao.render uses when none is given.
#include <chrono>
#include <utility>

#include "bindings.h"
#include "frame.h"
#include "mesh.h"
#include "ssao/options/ao_options.h"

namespace ssao::python {

namespace {

double now_ms() {
    using namespace std::chrono;
    return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

// (wall ms of the render_frame call, ms of its three passes as the frame times them). `into`:
// None renders a new frame (render_frame's first form), a Frame renders into it (the reusing
// form, with its workspace).
std::pair<double, double> time_render_frame(PyMesh& m, const Camera& camera, int threads,
                                            const py::object& into) {
    const Mesh& mesh = m.mesh;
    const SsaoParams p = options::AoOptions{}.for_scene(mesh);
    if (into.is_none()) {
        py::gil_scoped_release release;
        const double t0 = now_ms();
        const Frame f = render_frame(mesh, camera, p, SimdPath::automatic, threads);
        const double t1 = now_ms();
        return {t1 - t0, f.raster_ms + f.ssao_ms + f.blur_ms};
    }
    PyFrame& pf = into.cast<PyFrame&>();
    const FrameUse use(pf, "into");
    py::gil_scoped_release release;
    const double t0 = now_ms();
    render_frame(mesh, camera, p, SimdPath::automatic, threads, pf.frame, pf.workspace);
    const double t1 = now_ms();
    const Frame& f = pf.frame;
    return {t1 - t0, f.raster_ms + f.ssao_ms + f.blur_ms};
}

} // namespace

void bind_bench_hooks(py::module_& m) {
    m.def("_time_render_frame", &time_render_frame, py::arg("mesh"), py::arg("camera"),
          py::arg("threads"), py::arg("into"));
}

} // namespace ssao::python
