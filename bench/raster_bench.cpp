// Rasterizer benchmark: the G-buffer pass (depth, eye normals, primitive IDs) for every shared mesh
// at 1280x720 and 1920x1080. Each thread count renders into its own reused G-buffer, as a frame
// loop would (rasterize(..., GBuffer&)), and 1 and 2 threads alternate frame by frame (in both
// orders) so that both see the same machine noise. Reported per frame: median wall time, median CPU
// time (the thread's for 1 thread, the process's for 2), triangles per second, the 2-thread
// speed-up; then single-thread runs pinned to each CPU, each kernel instruction set, bytes per
// pixel and peak memory; then where the pass's time goes (RasterProfile) for the first mesh at
// 1920x1080 and for the generated heavy scene (heavy_scene.h), this machine's memory bandwidth,
// and the pass's floor: the time its compulsory memory traffic takes at that bandwidth.
//
// Usage: raster_bench [frames=15] [mesh ...]   (frames after 3 warm-up rounds, at least 10)
#include <sched.h>
#include <sys/resource.h>
#include <time.h>

#include <emmintrin.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <string>
#include <vector>

#include "bench_util.h"
#include "heavy_scene.h"
#include "ssao/core/parallel.h"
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

bool same_bits(const GBuffer& a, const GBuffer& b) {
    auto same = [](const auto& p, const auto& q) {
        return p.bytes() == q.bytes() && std::memcmp(p.data(), q.data(), p.bytes()) == 0;
    };
    return same(a.depth, b.depth) && same(a.nx, b.nx) && same(a.ny, b.ny) && same(a.nz, b.nz) &&
           same(a.prim_id, b.prim_id);
}

// The mesh data a frame must read: indices, positions and (when present) normals.
size_t input_bytes(const Mesh& m) {
    return m.indices.size() * sizeof(uint32_t) + m.positions.size() * sizeof(glm::vec3) +
           m.normals.size() * sizeof(glm::vec3);
}

// Streaming bandwidth over one buffer of `bytes`, in 64 chunks handed out dynamically to
// `threads` threads (as the rasterizer hands out its tiles), GB/s (1e9 bytes), median of `runs`
// after two warm-up rounds (the first touches the pages). write: plain 16-byte stores, which read
// each line before writing it, as the rasterizer's stores do; write_nt: non-temporal stores,
// which skip that read; read: 16-byte loads, summed.
struct Bandwidth {
    double write = 0, write_nt = 0, read = 0;
};

Bandwidth measure_bandwidth(size_t bytes, int threads, int runs) {
    constexpr int kChunks = 64;
    const size_t per = bytes / 16 / kChunks; // 16-byte blocks per chunk
    const size_t n = per * kChunks;
    __m128i* buf = static_cast<__m128i*>(std::aligned_alloc(64, n * 16));
    std::vector<uint32_t> sums(kChunks);
    std::vector<double> w, wnt, r;
    uint32_t total = 0;
    for (int run = -2; run < runs; ++run) {
        // Not one repeated byte, so the loop stays stores and never becomes a memset call.
        const __m128i value = _mm_set1_epi32(0x3f800000 + (run & 1));
        const double t0 = bench::now_ms();
        parallel_chunks(threads, kChunks, 1, [&](int b, int e) {
            for (size_t i = size_t(b) * per; i < size_t(e) * per; ++i)
                _mm_store_si128(buf + i, value);
        });
        const double t1 = bench::now_ms();
        parallel_chunks(threads, kChunks, 1, [&](int b, int e) {
            for (size_t i = size_t(b) * per; i < size_t(e) * per; ++i)
                _mm_stream_si128(buf + i, value);
            _mm_sfence();
        });
        const double t2 = bench::now_ms();
        parallel_chunks(threads, kChunks, 1, [&](int b, int e) {
            for (int c = b; c < e; ++c) {
                __m128i acc = _mm_setzero_si128();
                for (size_t i = size_t(c) * per; i < size_t(c + 1) * per; ++i)
                    acc = _mm_add_epi32(acc, _mm_load_si128(buf + i));
                alignas(16) uint32_t lanes[4];
                _mm_store_si128(reinterpret_cast<__m128i*>(lanes), acc);
                sums[size_t(c)] = lanes[0] + lanes[1] + lanes[2] + lanes[3];
            }
        });
        const double t3 = bench::now_ms();
        for (uint32_t v : sums) total += v;
        if (run < 0) continue;
        const double gb = double(n) * 16 / 1e9;
        w.push_back(gb / ((t1 - t0) * 1e-3));
        wnt.push_back(gb / ((t2 - t1) * 1e-3));
        r.push_back(gb / ((t3 - t2) * 1e-3));
    }
    std::free(buf);
    if (total == 1) std::printf(" "); // keeps the loads: their sum is used
    return {bench::median(w), bench::median(wnt), bench::median(r)};
}

// One scene's pass with 1 and 2 threads, each with and without a RasterProfile: the four kinds of
// frames rotate frame by frame, so that all see the same machine. Prints the medians per row.
struct PhaseRun {
    double plain_ms[2] = {0, 0}; // median wall time without the profile, 1 and 2 threads
    size_t gbuffer_bytes = 0;
};

PhaseRun phase_table(const Scene& s, int frames) {
    using R = RasterProfile;
    const glm::mat4 V = view_matrix(s.camera), P = projection_matrix(s.camera);
    RasterParams rp;
    rp.width = s.camera.width;
    rp.height = s.camera.height;
    GBuffer g[2][2]; // [threads - 1][profiled]
    Timing t[2][2];
    std::vector<R> prof[2];
    std::string kernel;
    for (int r = -3; r < frames; ++r)
        for (int k = 0; k < 4; ++k) {
            const int kind = (k + r + 4) & 3; // the order rotates frame by frame
            const int threads = 1 + (kind & 1), profiled = kind >> 1;
            R p;
            RasterStats st;
            rp.threads = threads;
            rp.profile = profiled ? &p : nullptr;
            frame(s, V, P, rp, g[threads - 1][profiled],
                  r >= 0 ? &t[threads - 1][profiled] : nullptr, &st);
            kernel = to_string(st.path);
            if (r >= 0 && profiled) prof[threads - 1].push_back(p);
        }
    const bool same =
        same_bits(g[0][0], g[0][1]) && same_bits(g[1][0], g[1][1]) && same_bits(g[0][0], g[1][0]);
    // cpu: a thread-time sum scaled by the frame's threads_cpu_ms / threads_wall_ms, which takes
    // out the time the threads spent preempted (spread evenly over the phases) on a busy machine.
    auto med = [&](int ti, std::initializer_list<double R::*> fields, bool cpu = false) {
        std::vector<double> v;
        for (const R& p : prof[ti]) {
            double x = 0;
            for (double R::*f : fields) x += p.*f;
            if (cpu && p.threads_wall_ms > 0) x *= p.threads_cpu_ms / p.threads_wall_ms;
            v.push_back(x);
        }
        return bench::median(v);
    };
    std::printf(
        "\n%s %dx%d, %zu triangles: where the G-buffer pass's time goes (kernel %s; "
        "median of %d frames per row, profiled and plain frames alternating; buffers %s)\n\n",
        s.name.c_str(), rp.width, rp.height, s.mesh.triangle_count(), kernel.c_str(), frames,
        same ? "bit-identical with and without the profile" : "DIFFER");
    std::printf("| phase | measured as | 1 thread ms | 2 threads ms |\n|---|---|---:|---:|\n");
    auto row = [&](const char* name, const char* how, std::initializer_list<double R::*> fields,
                   bool cpu = false) {
        std::printf("| %s | %s | %.2f | %.2f |\n", name, how, med(0, fields, cpu),
                    med(1, fields, cpu));
    };
    auto frame_row = [&](const char* name, const char* how, bool cpu, int profiled) {
        auto m = [&](int ti) {
            return bench::median(cpu ? t[ti][profiled].cpu : t[ti][profiled].wall);
        };
        std::printf("| %s | %s | %.2f | %.2f |\n", name, how, m(0), m(1));
    };
    const char* wall = "wall, stages one after the other";
    row("prepare: checks, sizing", wall, {&R::prepare_wall_ms});
    row("vertex stage (and waking the threads)", wall, {&R::vertex_wall_ms});
    row("set-up + binning stage", wall, {&R::setup_wall_ms});
    row("merge, G-buffer sizing", wall, {&R::merge_wall_ms});
    row("tiles: clear, scan, resolve (and the join)", wall, {&R::tiles_wall_ms});
    row("**sum of the stages**", wall,
        {&R::prepare_wall_ms, &R::vertex_wall_ms, &R::setup_wall_ms, &R::merge_wall_ms,
         &R::tiles_wall_ms});
    frame_row("frame, profiled", "wall, the bench's clock", false, 1);
    frame_row("frame, not profiled", "wall, the bench's clock", false, 0);
    const char* sum = "CPU, summed over threads (tasks in parallel)";
    row("vertex: transform, outcodes", sum, {&R::vertex_ms}, true);
    row("triangle set-up + placement in tiles", sum, {&R::setup_ms}, true);
    row("bin sort by tile", sum, {&R::bin_sort_ms}, true);
    row("merge", sum, {&R::merge_ms}, true);
    row("tile clear: depth, records", sum, {&R::clear_ms}, true);
    row("scan: edges, spans, depth test + writes", sum, {&R::scan_ms}, true);
    row("resolve: normals, ids + writes", sum, {&R::resolve_ms}, true);
    row("waiting for a stage to finish", sum, {&R::wait_ms}, true);
    row("**sum of the phases**", sum,
        {&R::vertex_ms, &R::setup_ms, &R::bin_sort_ms, &R::merge_ms, &R::clear_ms, &R::scan_ms,
         &R::resolve_ms, &R::wait_ms},
        true);
    row("threads in tasks", "CPU clock, summed over threads", {&R::threads_cpu_ms});
    row("threads in tasks", "monotonic clock, summed over threads", {&R::threads_wall_ms});
    frame_row("frame, profiled", "CPU clock: thread's (1T), process's (2T)", true, 1);
    const R none;
    const R& p0 = prof[0].empty() ? none : prof[0][0];
    std::printf(
        "\nCPU rows: each phase's monotonic thread-time sum times the frame's CPU / monotonic "
        "ratio of its threads (time spent preempted taken out evenly). (tile, triangle) "
        "pairs visited per frame: %zu; set-up scratch written and read back: %.1f MB.\n",
        p0.bin_entries, double(p0.scratch_bytes) / 1e6);
    PhaseRun out;
    out.plain_ms[0] = bench::median(t[0][0].wall);
    out.plain_ms[1] = bench::median(t[1][0].wall);
    out.gbuffer_bytes = gbuffer_bytes(g[0][0]);
    return out;
}

} // namespace

int main(int argc, char** argv) {
    const int frames = argc > 1 ? std::max(10, std::atoi(argv[1])) : 15;
    std::vector<std::string> names;
    for (int i = 2; i < argc; ++i) names.push_back(argv[i]);
    if (names.empty()) names = bench::shared_views();
    const std::string load_before = load_average();
    const double cross_before = bench::cross_core_read_ratio();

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

    // Where the time goes: the first mesh and the heavy scene at 1920x1080.
    s.name = names[0];
    const Scene heavy = bench::heavy_scene(1920, 1080);
    const PhaseRun split = phase_table(s, frames);
    const PhaseRun heavy_split = phase_table(heavy, frames);
    const double heavy_tris = double(heavy.mesh.triangle_count());
    std::printf(
        "\nheavy scene %s, %.0f triangles: %.1f Mtri/s with 1 thread (%.2f ms), %.1f Mtri/s "
        "with 2 threads (%.2f ms), not profiled\n",
        heavy.name.c_str(), heavy_tris, heavy_tris / heavy_split.plain_ms[0] / 1e3,
        heavy_split.plain_ms[0], heavy_tris / heavy_split.plain_ms[1] / 1e3,
        heavy_split.plain_ms[1]);

    // The floor: the G-buffer's bytes written and the mesh's bytes read, at the bandwidth of
    // streaming a buffer of the G-buffer's size. No pass that writes its output to memory can be
    // faster.
    const int bw_runs = std::max(10, frames);
    Bandwidth bw[2];
    for (int threads : {1, 2})
        bw[threads - 1] = measure_bandwidth(split.gbuffer_bytes, threads, bw_runs);
    std::printf("\nMemory bandwidth over a %.1f MB buffer (the G-buffer's size), GB/s, median of "
                "%d:\n\n| threads | write (plain stores) | write (non-temporal) | read |\n"
                "|---|---:|---:|---:|\n",
                double(split.gbuffer_bytes) / 1e6, bw_runs);
    for (int i = 0; i < 2; ++i)
        std::printf("| %d | %.1f | %.1f | %.1f |\n", i + 1, bw[i].write, bw[i].write_nt,
                    bw[i].read);
    std::printf("\nThe pass's floor: the G-buffer's bytes at the plain-store bandwidth plus the "
                "mesh's bytes (indices, positions, normals) at the read bandwidth; pass = median "
                "not profiled:\n\n| scene | threads | written MB | read MB | floor ms | pass ms | "
                "pass / floor | floor ms, non-temporal writes |\n"
                "|---|---|---:|---:|---:|---:|---:|---:|\n");
    for (const Scene* sc : {static_cast<const Scene*>(&s), &heavy}) {
        const PhaseRun& pr = sc == &s ? split : heavy_split;
        const double wb = double(pr.gbuffer_bytes), rb = double(input_bytes(sc->mesh));
        for (int i = 0; i < 2; ++i) {
            const double floor_ms = (wb / bw[i].write + rb / bw[i].read) / 1e6;
            const double floor_nt = (wb / bw[i].write_nt + rb / bw[i].read) / 1e6;
            std::printf("| %s | %d | %.1f | %.2f | %.2f | %.2f | %.1fx | %.2f |\n",
                        sc->name.c_str(), i + 1, wb / 1e6, rb / 1e6, floor_ms, pr.plain_ms[i],
                        pr.plain_ms[i] / floor_ms, floor_nt);
        }
    }

    // Per pixel: depth 4 + normal 3 x 4 + primitive ID 4 bytes (rows padded to 16 elements); the
    // primitive ID plane doubles as the visibility buffer while rasterizing, so nothing else is
    // per pixel. Set-up scratch (per triangle and vertex) is kept between calls.
    std::printf(
        "\nG-buffer: %.2f bytes per pixel (20 unpadded), no other per-pixel buffer; peak RSS "
        "of this process %.0f MiB. Load average before %s, after %s. Reading another core's "
        "writes (bench_util.h): %.2fx before, %.2fx after.\n",
        bytes_per_pixel, bench::peak_rss_mib(), load_before.c_str(), load_average().c_str(),
        cross_before, bench::cross_core_read_ratio());
    return 0;
}
