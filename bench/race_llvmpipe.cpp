// The race: our pipeline (ssao::render_frame, kernel auto) against the same frame on llvmpipe
// through the GLSL twin, same scene, size, samples and thread count: ours with 2 threads against
// LP_NUM_THREADS=2, ours with 1 thread against LP_NUM_THREADS=0 (llvmpipe rasterizes on the calling
// thread). llvmpipe reads LP_NUM_THREADS when its screen is created, so each llvmpipe setting runs
// in a worker process of its own (this program, re-executed with --worker), which renders one
// timed frame per request on a pipe; the parent alternates its own frame with a worker's, so both
// see the same machine load. Every pass is bounded by glFinish on the GL side.
//
// Usage: race_llvmpipe [FILE.view | --heavy] [--width W] [--height H] [--samples N]
//                      [--blur none|box|depth] [--accurate] [--runs K]
// Default: ../shared/meshes/sponza.view at 1920x1080, the seed method with 16 samples, box blur,
// 9 timed runs each. --accurate: the horizon method at the accurate preset instead (3 slices x 16
// steps, the plane-aware blur, coarse fetches from 16 pixels; README), which has its own samples
// and blur.
// --heavy: the generated heavy scene of raster_bench (heavy_scene.h, 1.3 million triangles)
// instead of a file.
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bench_util.h"
#include "heavy_scene.h"
#include "ssao/ao/pipeline.h"
#include "ssao/glsl_twin/gl_renderer.h"
#include "ssao/scenes/scene.h"

using namespace ssao;

namespace {

struct Options {
    std::string file;
    bool heavy = false;
    int width = 1920, height = 1080, samples = 16, runs = 9;
    BlurMode blur = BlurMode::box;
    bool accurate = false, samples_given = false, blur_given = false;
};

int parse_int(const char* opt, const char* v, int lo, int hi) {
    char* end = nullptr;
    errno = 0;
    const long x = std::strtol(v, &end, 10);
    if (errno || end == v || *end || x < lo || x > hi)
        throw Error(std::string(opt) + " needs an integer in " + std::to_string(lo) + ".." +
                    std::to_string(hi) + ", not '" + v + "'");
    return int(x);
}

Options parse(int argc, char** argv, int first) {
    Options o;
    o.file = (bench::shared_meshes() / "sponza.view").string();
    for (int i = first; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> const char* {
            if (i + 1 >= argc) throw Error(a + " needs a value");
            return argv[++i];
        };
        if (a == "--width")
            o.width = parse_int("--width", value(), 1, 16384);
        else if (a == "--height")
            o.height = parse_int("--height", value(), 1, 16384);
        else if (a == "--samples")
            o.samples = parse_int("--samples", value(), 1, 4096), o.samples_given = true;
        else if (a == "--runs")
            o.runs = parse_int("--runs", value(), 1, 1000);
        else if (a == "--blur")
            o.blur = parse_blur_mode(value()), o.blur_given = true;
        else if (a == "--accurate")
            o.accurate = true;
        else if (a == "--heavy")
            o.heavy = true;
        else if (!a.empty() && a[0] == '-')
            throw Error("unknown option " + a);
        else
            o.file = a;
    }
    if (o.accurate && (o.samples_given || o.blur_given))
        throw Error("--accurate sets the method, its sampling and its blur: not with --samples or "
                    "--blur");
    return o;
}

struct Setup {
    Scene scene;
    Camera camera;
    SsaoParams params;
};

Setup load(const Options& o) {
    Setup s{o.heavy ? bench::heavy_scene(o.width, o.height) : load_scene(o.file), {}, {}};
    s.camera = s.scene.camera;
    s.camera.width = o.width;
    s.camera.height = o.height;
    validate_camera(s.camera);
    s.params.sampling.samples = o.samples;
    s.params.blur.mode = o.blur;
    if (o.accurate) {
        s.params.method = AoMethod::horizon;
        s.params.horizon.slices = 3;
        s.params.horizon.steps = 16;
        s.params.horizon.lod_pixels = 16.0f;
        s.params.blur.mode = BlurMode::plane;
    }
    s.params.occlusion.radius = default_radius(s.scene.mesh);
    validate(s.params);
    return s;
}

void pin_to_cpu0() {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(0, &set);
    sched_setaffinity(0, sizeof set, &set); // best effort: the figures say whether it was pinned
}

// Worker: one GL context with this process's LP_NUM_THREADS; "run" on stdin renders one frame and
// answers "G S B" (ms) on stdout. The first line it writes is its renderer, or "error: ...".
int worker(int argc, char** argv) {
    try {
        const Options o = parse(argc, argv, 2);
        const Setup s = load(o);
        glsl::GlContext context;
        glsl::GlRenderer renderer(context);
        renderer.set_mesh(s.scene.mesh);
        for (int i = 0; i < 2; ++i) renderer.render_timed(s.camera, s.params); // JIT, first touches
        std::printf("%s\n", context.renderer().c_str());
        std::fflush(stdout);
        char line[64];
        while (std::fgets(line, sizeof line, stdin) && !std::strncmp(line, "run", 3)) {
            const glsl::GlTimings t = renderer.render_timed(s.camera, s.params);
            std::printf("%.6f %.6f %.6f\n", t.gbuffer_ms, t.ssao_ms, t.blur_ms);
            std::fflush(stdout);
        }
        return 0;
    } catch (const std::exception& e) {
        std::printf("error: %s\n", e.what());
        return 1;
    }
}

// A worker process with LP_NUM_THREADS set, talked to through two pipes.
class Worker {
  public:
    Worker(const char* self, const std::vector<std::string>& args, int lp_threads, bool pin) {
        int to[2], from[2];
        if (pipe(to) || pipe(from)) throw Error("race: pipe failed");
        pid_ = fork();
        if (pid_ < 0) throw Error("race: fork failed");
        if (pid_ == 0) {
            dup2(to[0], 0);
            dup2(from[1], 1);
            close(to[1]);
            close(from[0]);
            setenv("LP_NUM_THREADS", std::to_string(lp_threads).c_str(), 1);
            if (pin) pin_to_cpu0();
            std::vector<char*> av;
            av.push_back(const_cast<char*>(self));
            for (const std::string& a : args) av.push_back(const_cast<char*>(a.c_str()));
            av.push_back(nullptr);
            execv("/proc/self/exe", av.data());
            std::printf("error: exec failed\n");
            _exit(127);
        }
        close(to[0]);
        close(from[1]);
        in_ = fdopen(to[1], "w");
        out_ = fdopen(from[0], "r");
        renderer_ = line();
        if (renderer_.rfind("error:", 0) == 0 || renderer_.empty())
            throw Error("race: llvmpipe worker (LP_NUM_THREADS=" + std::to_string(lp_threads) +
                        ") failed: " + renderer_);
    }
    ~Worker() {
        if (in_) std::fclose(in_);
        if (out_) std::fclose(out_);
        if (pid_ > 0) waitpid(pid_, nullptr, 0);
    }
    const std::string& renderer() const { return renderer_; }
    glsl::GlTimings run() {
        std::fputs("run\n", in_);
        std::fflush(in_);
        glsl::GlTimings t;
        const std::string l = line();
        if (std::sscanf(l.c_str(), "%lf %lf %lf", &t.gbuffer_ms, &t.ssao_ms, &t.blur_ms) != 3)
            throw Error("race: llvmpipe worker answered '" + l + "'");
        return t;
    }

  private:
    std::string line() {
        char buf[512];
        if (!std::fgets(buf, sizeof buf, out_)) return "";
        std::string s(buf);
        while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
        return s;
    }
    pid_t pid_ = -1;
    FILE* in_ = nullptr;
    FILE* out_ = nullptr;
    std::string renderer_;
};

struct Series {
    std::vector<double> g, s, b, total;
    void add(double gm, double sm, double bm) {
        g.push_back(gm);
        s.push_back(sm);
        b.push_back(bm);
        total.push_back(gm + sm + bm);
    }
};

void print_row(const char* pass, std::vector<double> ours, std::vector<double> gl) {
    const double o = bench::median(ours), l = bench::median(gl);
    std::printf("| %-8s | %9.2f | %11.2f | %6.1fx |\n", pass, o, l, o > 0 ? l / o : 0.0);
}

int race(int argc, char** argv) {
    const Options o = parse(argc, argv, 1);
    const Setup s = load(o);
    std::vector<std::string> wargs = {"--worker", o.file,
                                      "--width",  std::to_string(o.width),
                                      "--height", std::to_string(o.height)};
    if (o.accurate)
        wargs.push_back("--accurate");
    else
        wargs.insert(wargs.end(),
                     {"--samples", std::to_string(o.samples), "--blur", to_string(o.blur)});
    if (o.heavy) wargs.push_back("--heavy");
    const std::string method = o.accurate ? std::string("horizon 3 x 16, coarse from 16 px")
                                          : "seed " + std::to_string(o.samples) + " samples";
    const double cross_before = bench::cross_core_read_ratio();
    std::printf("race: %s, %dx%d, %zu triangles, %s, radius %g, %s blur; %d timed runs each "
                "(after 2 untimed), ours and llvmpipe alternating; medians in ms\n",
                o.heavy ? "heavy scene (generated)" : o.file.c_str(), o.width, o.height,
                s.scene.mesh.triangle_count(), method.c_str(), s.params.occlusion.radius,
                to_string(s.params.blur.mode), o.runs);
    cpu_set_t all;
    sched_getaffinity(0, sizeof all, &all);
    struct Pairing {
        int ours_threads, lp_threads;
        bool pin;
    };
    for (const Pairing& p : {Pairing{2, 2, false}, Pairing{1, 0, true}}) {
        Worker w(argv[0], wargs, p.lp_threads, p.pin);
        if (p.pin) pin_to_cpu0();
        Series ours, gl;
        SimdPath path = SimdPath::automatic;
        Frame f; // reused: llvmpipe keeps its framebuffer between frames too
        SsaoWorkspace workspace;
        for (int r = -2; r < o.runs; ++r) {
            render_frame(s.scene.mesh, s.camera, s.params, SimdPath::automatic, p.ours_threads, f,
                         workspace);
            const glsl::GlTimings t = w.run();
            path = f.path;
            if (r < 0) continue;
            ours.add(f.raster_ms, f.ssao_ms, f.blur_ms);
            gl.add(t.gbuffer_ms, t.ssao_ms, t.blur_ms);
        }
        sched_setaffinity(0, sizeof all, &all);
        std::printf("\nours %d thread%s (kernel %s) vs %s, LP_NUM_THREADS=%d%s:\n\n",
                    p.ours_threads, p.ours_threads == 1 ? "" : "s", to_string(path),
                    w.renderer().c_str(), p.lp_threads, p.pin ? "; both pinned to CPU 0" : "");
        std::printf("| pass     |   ours ms | llvmpipe ms |  ratio |\n|---|---:|---:|---:|\n");
        print_row("G-buffer", ours.g, gl.g);
        print_row("SSAO", ours.s, gl.s);
        print_row("blur", ours.b, gl.b);
        print_row("frame", ours.total, gl.total);
        const double tris = double(s.scene.mesh.triangle_count());
        std::printf("\nG-buffer pass, million triangles per second: ours %.2f, llvmpipe %.2f\n",
                    tris / bench::median(ours.g) / 1e3, tris / bench::median(gl.g) / 1e3);
    }
    std::printf(
        "\nratio = llvmpipe / ours (how many times faster ours is); frame = median of per-run "
        "sums. llvmpipe with LP_NUM_THREADS=2 also runs vertex shading and binning on its "
        "calling thread.\n");
    std::printf("\nReading another core's writes (bench_util.h): %.2fx before, %.2fx after.\n",
                cross_before, bench::cross_core_read_ratio());
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    std::signal(SIGPIPE, SIG_IGN); // a worker that died is reported by the read, not by a signal
    try {
        if (argc > 1 && !std::strcmp(argv[1], "--worker")) return worker(argc, argv);
        return race(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "race_llvmpipe: error: %s\n", e.what());
        return 1;
    }
}
