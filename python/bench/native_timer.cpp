// The C++ side of python/bench/overhead.py: one render_frame call, timed in C++, on the Mesh and
// Camera objects of the ssao module (pybind11 shares the types between the two modules), with the
// parameters ssao.render uses when none is given (the option table's defaults, the scene's radius).
#include <chrono>
#include <utility>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "ssao/ao/pipeline.h"
#include "ssao/options/ao_options.h"

namespace py = pybind11;

namespace {

struct Reused {
    ssao::Frame frame;
    ssao::SsaoWorkspace workspace;
};

double now_ms() {
    using namespace std::chrono;
    return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

ssao::SsaoParams defaults_for(const ssao::Mesh& mesh) {
    return ssao::options::AoOptions{}.for_scene(mesh);
}

} // namespace

PYBIND11_MODULE(_ssao_bench, m) {
    py::class_<Reused>(m, "Reused").def(py::init<>());
    // A new Frame and workspace per call, as ssao.render(mesh, camera) without `out`.
    // Each returns (wall ms of the call, ms of its three passes as the frame times them).
    m.def("render_frame_ms", [](const ssao::Mesh& mesh, const ssao::Camera& camera, int threads) {
        const ssao::SsaoParams p = defaults_for(mesh);
        py::gil_scoped_release release;
        const double t0 = now_ms();
        const ssao::Frame f =
            ssao::render_frame(mesh, camera, p, ssao::SimdPath::automatic, threads);
        const double t1 = now_ms();
        return std::make_pair(t1 - t0, f.raster_ms + f.ssao_ms + f.blur_ms);
    });
    // Into `reused`, as ssao.render(mesh, camera, out=frame).
    m.def("render_frame_reused_ms",
          [](const ssao::Mesh& mesh, const ssao::Camera& camera, int threads, Reused& reused) {
              const ssao::SsaoParams p = defaults_for(mesh);
              py::gil_scoped_release release;
              const double t0 = now_ms();
              ssao::render_frame(mesh, camera, p, ssao::SimdPath::automatic, threads, reused.frame,
                                 reused.workspace);
              const double t1 = now_ms();
              const ssao::Frame& f = reused.frame;
              return std::make_pair(t1 - t0, f.raster_ms + f.ssao_ms + f.blur_ms);
          });
}
