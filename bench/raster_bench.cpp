// Rasterizer benchmark: the G-buffer pass (depth, eye normals, primitive IDs) for every shared mesh
// at 1280x720 and 1920x1080. Each thread count renders into its own reused G-buffer, as a frame
// loop would (rasterize(..., GBuffer&)), and 1 and 2 threads alternate frame by frame (in both
// orders) so that both see the same machine noise. Reported per frame: median wall time, median CPU
// time (the thread's for 1 thread, the process's for 2), triangles per second, the 2-thread
// speed-up; then single-thread runs pinned to each CPU, each kernel instruction set, bytes per
// pixel and peak memory.
//
// Usage: raster_bench [frames=15] [mesh ...]   (frames after 3 warm-up rounds, at least 10)
#include <sched.h>
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "bench_util.h"
#include "ssao/raster/rasterizer.h"
#include "ssao/scenes/scene.h"

using namespace ssao;

namespace {

double clock_ms(clockid_t id) {
    timespec t{};
    clock_gettime(id, &t);
    return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

long minor_faults() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_minflt;
}

std::string load_average() {
    std::ifstream f("/proc/loadavg");
    std::string a, b, c;
    f >> a >> b >> c;
    return a + " " + b + " " + c;
}

struct Timing {
    std::vector<double> wall, cpu;
    void add(double w, double c) {
        wall.push_back(w);
        cpu.push_back(c);
    }
};

// One frame into `g`; wall and CPU milliseconds into `t` (CPU: this thread's when single-threaded,
// the whole process's otherwise, so that pool threads count).
void frame(const Scene& s, const glm::mat4& V, const glm::mat4& P, const RasterParams& rp,
           GBuffer& g, Timing* t, RasterStats* st = nullptr) {
    const clockid_t cpu_clock =
        rp.threads == 1 ? CLOCK_THREAD_CPUTIME_ID : CLOCK_PROCESS_CPUTIME_ID;
    const double c0 = clock_ms(cpu_clock), w0 = bench::now_ms();
    rasterize(s.mesh, V, P, rp, g, st);
    const double w1 = bench::now_ms(), c1 = clock_ms(cpu_clock);
    if (t) t->add(w1 - w0, c1 - c0);
}

size_t gbuffer_bytes(const GBuffer& g) {
    return g.depth.bytes() + g.nx.bytes() + g.ny.bytes() + g.nz.bytes() + g.prim_id.bytes();
}

} // namespace

int main(int argc, char** argv) {
    const int frames = argc > 1 ? std::max(10, std::atoi(argv[1])) : 15;
    std::vector<std::string> names;
    for (int i = 2; i < argc; ++i) names.push_back(argv[i]);
    if (names.empty()) names = bench::shared_views();
    const std::string load_before = load_average();

    std::printf("| mesh | size | triangles | 1 thread ms | 2 threads ms | speed-up | Mtri/s (1T) | "
                "Mtri/s (2T) | CPU ms (1T) | CPU ms (2T) |\n"
                "|---|---|---|---|---|---|---|---|---|---|\n");
    std::string kernel;
    double bytes_per_pixel = 0;
    long faults = 0, faulted_frames = 0;
    for (const std::string& name : names) {
        Scene s = load_scene(bench::shared_meshes() / (name + ".view"));
        for (auto [w, h] : {std::pair{1280, 720}, std::pair{1920, 1080}}) {
            s.camera.width = w;
            s.camera.height = h;
            const glm::mat4 V = view_matrix(s.camera), P = projection_matrix(s.camera);
            RasterParams rp;
            rp.width = w;
            rp.height = h;
            GBuffer g[2];
            Timing t[2];
            RasterStats st;
            for (int r = -3; r < frames; ++r) // three warm-up rounds
                for (int k = 0; k < 2; ++k) {
                    const int threads = 1 + ((k + r) & 1); // 1, 2 then 2, 1
                    rp.threads = threads;
                    const long f0 = minor_faults();
                    frame(s, V, P, rp, g[threads - 1], r >= 0 ? &t[threads - 1] : nullptr, &st);
                    if (r >= 0) {
                        faults += minor_faults() - f0;
                        ++faulted_frames;
                    }
                }
            kernel = to_string(st.path);
            bytes_per_pixel = double(gbuffer_bytes(g[0])) / (double(w) * h);
            const double m1 = bench::median(t[0].wall), m2 = bench::median(t[1].wall);
            const double tris = double(s.mesh.triangle_count());
            std::printf("| %s | %dx%d | %zu | %.2f | %.2f | %.2fx | %.1f | %.1f | %.2f | %.2f |\n",
                        name.c_str(), w, h, s.mesh.triangle_count(), m1, m2, m1 / m2,
                        tris / m1 / 1e3, tris / m2 / 1e3, bench::median(t[0].cpu),
                        bench::median(t[1].cpu));
            std::fflush(stdout);
        }
    }
    std::printf("\nKernel: %s. Minor page faults per timed frame: %.1f.\n", kernel.c_str(),
                faulted_frames ? double(faults) / faulted_frames : 0.0);

    // The two vCPUs are not equally fast: the first mesh at 1920x1080, single-threaded, pinned to
    // each CPU this process may use in turn, then each instruction set.
    Scene s = load_scene(bench::shared_meshes() / (names[0] + ".view"));
    s.camera.width = 1920;
    s.camera.height = 1080;
    const glm::mat4 V = view_matrix(s.camera), P = projection_matrix(s.camera);
    RasterParams rp;
    rp.width = 1920;
    rp.height = 1080;
    rp.threads = 1;
    GBuffer g;
    cpu_set_t all;
    CPU_ZERO(&all);
    if (sched_getaffinity(0, sizeof all, &all) == 0) {
        std::printf("\n%s 1920x1080, 1 thread pinned to one CPU (median of %d):\n",
                    names[0].c_str(), frames);
        for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
            if (!CPU_ISSET(cpu, &all)) continue;
            cpu_set_t one;
            CPU_ZERO(&one);
            CPU_SET(cpu, &one);
            if (sched_setaffinity(0, sizeof one, &one) != 0) continue;
            Timing t;
            for (int r = -3; r < frames; ++r) frame(s, V, P, rp, g, r >= 0 ? &t : nullptr);
            std::printf("  cpu %d: %.2f ms wall, %.2f ms CPU\n", cpu, bench::median(t.wall),
                        bench::median(t.cpu));
        }
        sched_setaffinity(0, sizeof all, &all);
    }
    std::printf("\n%s 1920x1080 per kernel (bit-identical), 1 and 2 threads alternating (median of "
                "%d):\n",
                names[0].c_str(), frames);
    for (SimdPath path : {SimdPath::sse41, SimdPath::avx2, SimdPath::avx512, SimdPath::neon}) {
        const char* isa = to_string(path);
        if (!simd_path_supported(path)) {
            std::printf("  %s: not supported by this CPU\n", isa);
            continue;
        }
        rp.path = path;
        Timing t[2];
        RasterStats st;
        GBuffer g2[2];
        for (int r = -3; r < frames; ++r)
            for (int k = 0; k < 2; ++k) {
                rp.threads = 1 + ((k + r) & 1);
                frame(s, V, P, rp, g2[rp.threads - 1], r >= 0 ? &t[rp.threads - 1] : nullptr, &st);
            }
        std::printf("  %-6s: 1 thread %.2f ms (CPU %.2f), 2 threads %.2f ms, speed-up %.2fx\n", isa,
                    bench::median(t[0].wall), bench::median(t[0].cpu), bench::median(t[1].wall),
                    bench::median(t[0].wall) / bench::median(t[1].wall));
    }

    // Per pixel: depth 4 + normal 3 x 4 + primitive ID 4 bytes (rows padded to 16 elements); the
    // primitive ID plane doubles as the visibility buffer while rasterizing, so nothing else is
    // per pixel. Set-up scratch (per triangle and vertex) is kept between calls.
    std::printf(
        "\nG-buffer: %.2f bytes per pixel (20 unpadded), no other per-pixel buffer; peak RSS "
        "of this process %.0f MiB. Load average before %s, after %s.\n",
        bytes_per_pixel, bench::peak_rss_mib(), load_before.c_str(), load_average().c_str());
    return 0;
}
