// ssao_report: measures our SSAO's speed against its error, where the error is taken against two
// references (the converged SSAO: the grain; the ray-traced AO: the accuracy). See
// bench/results/README.md for what it writes and how to read it.
#include "report.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <tuple>

#include <sys/resource.h>
#include <unistd.h>

#include "ssao/core/parallel.h"

#ifndef SSAO_SHARED_DIR
#define SSAO_SHARED_DIR "../shared"
#endif
#ifndef SSAO_SOURCE_DIR
#define SSAO_SOURCE_DIR "."
#endif
#ifndef SSAO_REPORT_DIR
#define SSAO_REPORT_DIR "bench/report"
#endif

namespace ssao::report {

double now_ms() {
    using namespace std::chrono;
    return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

std::string fmt(const char* format, ...) {
    char buf[1024];
    va_list ap;
    va_start(ap, format);
    std::vsnprintf(buf, sizeof buf, format, ap);
    va_end(ap);
    return buf;
}

void progress(const char* format, ...) {
    static const double start = now_ms();
    char buf[1024];
    va_list ap;
    va_start(ap, format);
    std::vsnprintf(buf, sizeof buf, format, ap);
    va_end(ap);
    const int s = int((now_ms() - start) / 1000.0);
    std::fprintf(stderr, "[%3d:%02d] %s\n", s / 60, s % 60, buf);
}

void write_text(const std::filesystem::path& path, const std::string& text) {
    std::filesystem::create_directories(path.parent_path());
    const std::filesystem::path tmp = path.string() + ".tmp";
    {
        std::ofstream f(tmp);
        f << text;
        if (!f) throw Error("cannot write " + tmp.string());
    }
    std::filesystem::rename(tmp, path);
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Involuntary context switches of the whole process (all threads): nonzero during a frame means
// another runnable process took a CPU from us, so that frame's time measures the machine's load.
long involuntary_switches() {
    rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_nivcsw;
}

namespace {
// Runnable threads on the machine right now (ours included), from /proc/stat.
int procs_running() {
    std::ifstream stat("/proc/stat");
    for (std::string line; std::getline(stat, line);)
        if (line.rfind("procs_running ", 0) == 0) return std::atoi(line.c_str() + 14);
    return 1;
}

// Waits until no other thread on the machine has been runnable for 0.5 s (polled every 50 ms),
// or max_wait_s passed.
void wait_for_quiet(double max_wait_s) {
    const double start = now_ms();
    int quiet_polls = 0;
    while (now_ms() - start < max_wait_s * 1000.0) {
        quiet_polls = procs_running() <= 1 ? quiet_polls + 1 : 0;
        if (quiet_polls >= 10) return;
        usleep(50000);
    }
}
} // namespace

Timing time_frames(int runs, double quiet_wait_s, const std::function<const Frame&()>& frame) {
    wait_for_quiet(quiet_wait_s);
    frame();
    std::vector<double> tr, ts, tb, cr, cs, cb;
    for (int attempt = 0; attempt < 4 * runs && int(tr.size()) < runs; ++attempt) {
        const long before = involuntary_switches();
        const Frame& f = frame();
        const bool quiet = involuntary_switches() - before <= 1; // one tick may land on us
        (quiet ? tr : cr).push_back(f.raster_ms);
        (quiet ? ts : cs).push_back(f.ssao_ms);
        (quiet ? tb : cb).push_back(f.blur_ms);
    }
    Timing t;
    t.rejected = int(cr.size());
    for (size_t i = 0; int(tr.size()) < runs && i < cr.size(); ++i, ++t.contended)
        tr.push_back(cr[i]), ts.push_back(cs[i]), tb.push_back(cb[i]);
    t.raster = median(tr), t.ssao = median(ts), t.blur = median(tb);
    auto least = [](const std::vector<double>& a, const std::vector<double>& b) {
        double m = INFINITY;
        for (double v : a) m = std::min(m, v);
        for (double v : b) m = std::min(m, v);
        return m;
    };
    t.raster_min = least(tr, cr), t.ssao_min = least(ts, cs), t.blur_min = least(tb, cb);
    return t;
}

std::vector<std::string> scene_names(const Options& opt) {
    std::vector<std::string> names = opt.scenes;
    if (names.empty()) {
        for (const auto& e : std::filesystem::directory_iterator(opt.meshes))
            if (e.path().extension() == ".view") names.push_back(e.path().stem().string());
        std::sort(names.begin(), names.end());
    }
    if (names.empty()) throw Error("no .view files in " + opt.meshes.string());
    return names;
}

LoadedScene load(const Options& opt, const std::string& name) {
    progress("loading %s", name.c_str());
    LoadedScene s;
    s.name = name;
    s.scene = load_scene(opt.meshes / (name + ".view"));
    s.diagonal = mesh_bounds(s.scene.mesh).diagonal();
    progress("  %zu triangles, bounding-box diagonal %g", s.scene.mesh.triangle_count(),
             double(s.diagonal));
    return s;
}

Camera sized(const Camera& camera, int width, int height) {
    Camera c = camera;
    c.width = width;
    c.height = height;
    return c;
}

GBuffer gbuffer_for(const Scene& scene, const Camera& camera, int threads) {
    RasterParams rp;
    rp.width = camera.width;
    rp.height = camera.height;
    rp.threads = threads;
    return rasterize(scene.mesh, view_matrix(camera), projection_matrix(camera), rp);
}

// The same float expression as ssao::default_radius for the 3% rule, so the default is bit-equal.
float radius_for(const LoadedScene& s, double fraction) {
    return float(fraction) * s.diagonal;
}

FloatPlane converged(const GBuffer& g, const Projection& proj, const SsaoParams& params,
                     int samples, int seeds, int first_seed) {
    const int W = g.width(), H = g.height();
    std::vector<double> sum(size_t(W) * size_t(H), 0.0);
    for (int k = 0; k < seeds; ++k) {
        SsaoParams p = params;
        p.sampling.seed = uint64_t(first_seed + k);
        const FloatPlane ao = reference::converged_ssao(g, proj, p, hardware_threads(), samples);
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) sum[size_t(y) * W + x] += double(ao.at(x, y));
    }
    FloatPlane out(W, H, 1.0f);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) out.at(x, y) = float(sum[size_t(y) * W + x] / double(seeds));
    return out;
}

FloatPlane raytraced(const reference::RayTracer& tracer, const Camera& camera, const GBuffer& g,
                     const Options& opt, float radius, int falloff_power, int rays,
                     uint32_t scramble) {
    reference::RayAoParams p;
    p.rays = rays;
    p.radius = radius;
    p.falloff_power = falloff_power;
    p.scramble = scramble;
    bool cached = false;
    reference::RayAoStats st;
    const double t0 = now_ms();
    FloatPlane ao = reference::cached_ambient_occlusion(tracer, camera, g, p, hardware_threads(),
                                                        opt.cache, &cached, &st);
    if (cached)
        progress("  ray-traced %dx%d, %d rays, p=%d, scramble %u: from the cache (%.0f ms)",
                 camera.width, camera.height, rays, falloff_power, scramble, now_ms() - t0);
    else
        progress("  ray-traced %dx%d, %d rays, p=%d, scramble %u: %.1f s, %.2f Mrays/s, "
                 "self-hits %llu, fallbacks %llu, max depth diff %.2g",
                 camera.width, camera.height, rays, falloff_power, scramble, st.ms / 1000.0,
                 double(st.rays) / st.ms / 1000.0, (unsigned long long)st.self_hits,
                 (unsigned long long)st.fallback_points, st.max_depth_error);
    return ao;
}

FloatPlane mean_of(const FloatPlane& a, const FloatPlane& b) {
    if (a.width() != b.width() || a.height() != b.height()) throw Error("mean_of: sizes differ");
    FloatPlane m(a.width(), a.height(), 1.0f);
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x)
            m.at(x, y) = float((double(a.at(x, y)) + double(b.at(x, y))) * 0.5);
    return m;
}

ConvergedHorizon converged_horizon(const GBuffer& g, const Projection& proj, const Options& opt,
                                   const SsaoParams& params) {
    const int W = g.width(), H = g.height();
    const int half = std::max(1, opt.horizon_converged_seeds / 2);
    auto mean_of_seeds = [&](int first_seed) {
        std::vector<double> sum(size_t(W) * size_t(H), 0.0);
        for (int k = 0; k < half; ++k) {
            SsaoParams p = params;
            p.method = AoMethod::horizon;
            p.horizon.slices = opt.horizon_converged_slices;
            p.horizon.steps = opt.horizon_converged_steps;
            p.horizon.seed = uint64_t(first_seed + k);
            p.blur.mode = BlurMode::none; // the limit of the estimator itself, not of a filter
            const FloatPlane ao = compute_ao(g, proj, p, SimdPath::automatic, hardware_threads());
            for (int y = 0; y < H; ++y)
                for (int x = 0; x < W; ++x) sum[size_t(y) * W + x] += double(ao.at(x, y));
        }
        FloatPlane out(W, H, 1.0f);
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) out.at(x, y) = float(sum[size_t(y) * W + x] / double(half));
        return out;
    };
    const double t0 = now_ms();
    const FloatPlane a = mean_of_seeds(101), b = mean_of_seeds(101 + half);
    ConvergedHorizon c;
    c.ao = mean_of(a, b);
    c.mc = reference::compare_foreground(a, b, g).rmse / 2.0;
    progress("  converged horizon %dx%d, %d seeds: %.1f s, MC RMSE %.2g",
             opt.horizon_converged_slices, opt.horizon_converged_steps, 2 * half,
             (now_ms() - t0) / 1000.0, c.mc);
    return c;
}

References make_references(const reference::RayTracer& tracer, const Camera& camera,
                           const GBuffer& g, const Projection& proj, const Options& opt,
                           const SsaoParams& params) {
    const int half_seeds = std::max(1, opt.converged_seeds / 2);
    const FloatPlane conv_a = converged(g, proj, params, opt.converged_samples, half_seeds, 101);
    const FloatPlane conv_b =
        converged(g, proj, params, opt.converged_samples, half_seeds, 101 + half_seeds);
    const FloatPlane rt_a = raytraced(tracer, camera, g, opt, params.occlusion.radius,
                                      params.occlusion.falloff_power, opt.rays / 2, 0);
    const FloatPlane rt_b = raytraced(tracer, camera, g, opt, params.occlusion.radius,
                                      params.occlusion.falloff_power, opt.rays / 2, 1);
    References r;
    r.conv = mean_of(conv_a, conv_b);
    r.rt = mean_of(rt_a, rt_b);
    r.conv_mc = reference::compare_foreground(conv_a, conv_b, g).rmse / 2.0;
    r.rt_mc = reference::compare_foreground(rt_a, rt_b, g).rmse / 2.0;
    progress("  reference MC RMSE: converged SSAO %.2g, ray-traced %.2g", r.conv_mc, r.rt_mc);
    return r;
}

double single_estimate_rmse(const FloatPlane& a, const FloatPlane& b, const GBuffer& g) {
    return reference::compare_foreground(a, b, g).rmse / std::sqrt(2.0);
}

std::string machine_description() {
    std::string cpu = "unknown CPU";
    std::ifstream info("/proc/cpuinfo");
    for (std::string line; std::getline(info, line);)
        if (line.rfind("model name", 0) == 0) {
            cpu = line.substr(line.find(':') + 2);
            break;
        }
    std::string load;
    std::ifstream la("/proc/loadavg");
    std::getline(la, load);
    // The source state the figures belong to (colleagues commit while a sweep runs).
    std::string commit = "unknown";
    const std::string git = "git -C '" + std::string(SSAO_SOURCE_DIR) +
                            "' describe --always --dirty --abbrev=10 2>/dev/null";
    if (FILE* p = popen(git.c_str(), "r")) {
        char buf[128] = {0};
        if (std::fgets(buf, sizeof buf, p)) commit = std::string(buf, std::strcspn(buf, "\n"));
        pclose(p);
    }
    return fmt("%s, %d hardware threads (shared with other work; load average at start: %s), SSAO "
               "kernel path %s, source commit %s",
               cpu.c_str(), hardware_threads(), load.substr(0, 14).c_str(),
               to_string(resolve_simd_path(SimdPath::automatic)), commit.c_str());
}

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    for (std::string item; std::getline(ss, item, sep);)
        if (!item.empty()) out.push_back(item);
    return out;
}

int to_int(const std::string& s, const std::string& what) {
    size_t used = 0;
    int v = 0;
    try {
        v = std::stoi(s, &used);
    } catch (...) {
        used = 0;
    }
    if (used != s.size()) throw Error("bad number '" + s + "' for " + what);
    return v;
}

double to_double(const std::string& s, const std::string& what) {
    size_t used = 0;
    double v = 0;
    try {
        v = std::stod(s, &used);
    } catch (...) {
        used = 0;
    }
    if (used != s.size()) throw Error("bad number '" + s + "' for " + what);
    return v;
}

// "SxK" -> (S, K).
std::pair<int, int> slices_steps(const std::string& s, const std::string& what) {
    const auto x = s.find('x');
    if (x == std::string::npos) throw Error("bad '" + s + "' for " + what + " (SLICESxSTEPS)");
    return {to_int(s.substr(0, x), what), to_int(s.substr(x + 1), what)};
}

const char* kUsage =
    "usage: ssao_report COMMAND [options]\n"
    "commands:\n"
    "  sweep     both AO methods (seed: samples x blur; horizon: slices x steps x blur) x threads\n"
    "            x size for every scene: CSV, Markdown, plots, strips\n"
    "  mc-error  Monte Carlo error of both references on one scene (--scenes NAME)\n"
    "  epsilon   the ray-offset study (self-hits, contact shadows)\n"
    "  radius    the radius-fraction study (--scenes, --fractions)\n"
    "  refs      only fill the ray-traced reference cache for the sweep (no timing)\n"
    "  strips    only the strip images (first --sizes entry, --preset, --horizon-preset)\n"
    "  methods   every AO method against the ray-traced reference, and the screen-space limit\n"
    "options (lists are comma-separated):\n"
    "  --meshes DIR        folder with the .view files (default ../shared/meshes)\n"
    "  --out DIR           where results go (default bench/results of the source tree)\n"
    "  --cache DIR         ray-traced reference cache (default ~/.cache/ssao-reference;\n"
    "                      $SSAO_REFERENCE_CACHE overrides; 'none' disables)\n"
    "  --scenes LIST       .view stems (default: all)\n"
    "  --sizes LIST        WxH (default 1280x720,1920x1080)\n"
    "  --samples LIST      (default 4,8,16,32,64)\n"
    "  --blurs LIST        seed method's blurs: none,box,depth,plane (default none,box,depth)\n"
    "  --threads LIST      (default 1,2)\n"
    "  --horizon LIST      horizon configurations SxK (slices x steps, swept over "
    "--horizon-blurs)\n"
    "                      or SxK:BLUR (that blur only), SxK/2 on 2x2 blocks; 'none': the seed\n"
    "                      method only (default 1x8,2x8,2x12,2x16,3x16,4x16,2x16:none,\n"
    "                      2x16:depth,2x8/2,3x16/2)\n"
    "  --horizon-blurs LIST  blurs for the SxK horizon points (default plane)\n"
    "  --horizon-blur-size N  footprint side of the horizon method's blurs (default 3)\n"
    "  --horizon-converged SxK[xN]  the horizon method's converged estimate: S slices x K\n"
    "                      steps, no blur, mean of N seeds (default 64x64x2)\n"
    "  --runs N            timed frames per configuration, median taken (default 7)\n"
    "  --rays N            rays per pixel of the ray-traced reference (default 512)\n"
    "  --converged N[xK]   converged SSAO: N samples, mean of K seeds (default 4096x4)\n"
    "  --radius F          radius as a fraction of the bounding-box diagonal (default 0.03)\n"
    "  --preset S,BLUR     the seed configuration shown in the strips (default 8,box)\n"
    "  --horizon-preset SxK,BLUR  the horizon configuration shown in the strips (default\n"
    "                      3x16,plane; footprint --horizon-blur-size)\n"
    "  --only LIST         methods: only the configurations whose name contains one of these\n"
    "                      (e.g. 'seed,3x16'; default: all)\n"
    "  --fractions LIST    radius study fractions (default 0.01,0.02,0.03,0.05,0.08)\n"
    "  --offsets LIST      epsilon study offsets in ulps of the coordinate magnitude\n"
    "  --ray-counts LIST   mc-error study ray counts (default 64,256,1024)\n"
    "  --pin-cpu N         CPU for the 1-thread timings (default 0; -1: no pinning)\n"
    "  --quiet-wait S      before each timed configuration, wait up to S seconds (default 60)\n"
    "                      until no other process is runnable\n"
    "  --no-plots          do not run gnuplot\n";

Options parse(int argc, char** argv) {
    Options o;
    o.meshes = std::filesystem::path(SSAO_SHARED_DIR) / "meshes";
    o.out = std::filesystem::path(SSAO_SOURCE_DIR) / "bench" / "results";
    o.cache = reference::default_cache_dir();
    for (int i = 0; i < argc; ++i) o.command_line += (i ? " " : "") + std::string(argv[i]);
    for (int i = 2; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) throw Error(a + " needs a value");
            return argv[++i];
        };
        if (a == "--meshes")
            o.meshes = value();
        else if (a == "--out")
            o.out = value();
        else if (a == "--cache") {
            const std::string v = value();
            o.cache = v == "none" ? std::filesystem::path() : std::filesystem::path(v);
        } else if (a == "--scenes")
            o.scenes = split(value(), ',');
        else if (a == "--sizes") {
            o.sizes.clear();
            for (const std::string& s : split(value(), ',')) {
                const auto x = s.find('x');
                if (x == std::string::npos) throw Error("bad size '" + s + "' (WxH)");
                o.sizes.emplace_back(to_int(s.substr(0, x), "--sizes"),
                                     to_int(s.substr(x + 1), "--sizes"));
            }
        } else if (a == "--samples") {
            o.samples.clear();
            for (const std::string& s : split(value(), ',')) o.samples.push_back(to_int(s, a));
        } else if (a == "--blurs") {
            o.blurs.clear();
            for (const std::string& s : split(value(), ',')) o.blurs.push_back(parse_blur_mode(s));
        } else if (a == "--threads") {
            o.threads.clear();
            for (const std::string& s : split(value(), ',')) o.threads.push_back(to_int(s, a));
        } else if (a == "--horizon") {
            o.horizon.clear();
            const std::string v = value();
            if (v != "none")
                for (const std::string& item : split(v, ',')) {
                    const auto colon = item.find(':');
                    HorizonPoint hp;
                    std::string point = item.substr(0, colon);
                    if (const auto slash = point.find('/'); slash != std::string::npos) {
                        hp.resolution = to_int(point.substr(slash + 1), a);
                        if (hp.resolution < 1 || hp.resolution > 2)
                            throw Error("bad '" + item + "' for " + a + " (SxK/1 or SxK/2)");
                        point = point.substr(0, slash);
                    }
                    std::tie(hp.slices, hp.steps) = slices_steps(point, a);
                    if (colon != std::string::npos) {
                        hp.has_blur = true;
                        hp.blur = parse_blur_mode(item.substr(colon + 1));
                    }
                    o.horizon.push_back(hp);
                }
        } else if (a == "--horizon-blurs") {
            o.horizon_blurs.clear();
            for (const std::string& s : split(value(), ','))
                o.horizon_blurs.push_back(parse_blur_mode(s));
        } else if (a == "--horizon-blur-size")
            o.horizon_blur_size = to_int(value(), a);
        else if (a == "--horizon-converged") {
            const std::string v = value();
            const auto x2 = v.find('x', v.find('x') + 1);
            std::tie(o.horizon_converged_slices, o.horizon_converged_steps) =
                slices_steps(v.substr(0, x2), a);
            o.horizon_converged_seeds = x2 == std::string::npos ? 2 : to_int(v.substr(x2 + 1), a);
        } else if (a == "--horizon-preset") {
            const auto parts = split(value(), ',');
            if (parts.size() != 2) throw Error("--horizon-preset needs SLICESxSTEPS,BLUR");
            std::tie(o.horizon_preset_slices, o.horizon_preset_steps) = slices_steps(parts[0], a);
            o.horizon_preset_blur = parse_blur_mode(parts[1]);
        } else if (a == "--only")
            o.method_filter = split(value(), ',');
        else if (a == "--runs")
            o.runs = to_int(value(), a);
        else if (a == "--rays")
            o.rays = to_int(value(), a);
        else if (a == "--converged") {
            const std::string v = value();
            const auto x = v.find('x');
            o.converged_samples = to_int(v.substr(0, x), a);
            o.converged_seeds = x == std::string::npos ? 1 : to_int(v.substr(x + 1), a);
        } else if (a == "--radius")
            o.radius_fraction = to_double(value(), a);
        else if (a == "--preset") {
            const auto parts = split(value(), ',');
            if (parts.size() != 2) throw Error("--preset needs SAMPLES,BLUR");
            o.preset_samples = to_int(parts[0], a);
            o.preset_blur = parse_blur_mode(parts[1]);
        } else if (a == "--fractions") {
            o.fractions.clear();
            for (const std::string& s : split(value(), ',')) o.fractions.push_back(to_double(s, a));
        } else if (a == "--offsets") {
            o.offsets.clear();
            for (const std::string& s : split(value(), ',')) o.offsets.push_back(to_double(s, a));
        } else if (a == "--ray-counts") {
            o.ray_counts.clear();
            for (const std::string& s : split(value(), ',')) o.ray_counts.push_back(to_int(s, a));
        } else if (a == "--quiet-wait")
            o.quiet_wait = to_double(value(), a);
        else if (a == "--pin-cpu")
            o.pin_cpu = to_int(value(), a);
        else if (a == "--no-plots")
            o.plots = false;
        else
            throw Error("unknown option '" + a + "'\n" + kUsage);
    }
    if (o.runs < 1) throw Error("--runs must be >= 1");
    if (o.converged_seeds < 1) throw Error("--converged needs at least one seed");
    if (o.horizon_converged_seeds < 1) throw Error("--horizon-converged needs at least one seed");
    if (o.horizon_blur_size < 1) throw Error("--horizon-blur-size must be >= 1");
    if (o.horizon_blurs.empty()) throw Error("--horizon-blurs needs at least one blur");
    return o;
}

} // namespace

} // namespace ssao::report

int main(int argc, char** argv) {
    using namespace ssao::report;
    if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
        std::fputs(kUsage, argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    try {
        const Options opt = parse(argc, argv);
        const std::string cmd = argv[1];
        if (cmd == "sweep") return run_sweep(opt);
        if (cmd == "mc-error") return run_mc_error(opt);
        if (cmd == "epsilon") return run_epsilon(opt);
        if (cmd == "radius") return run_radius(opt);
        if (cmd == "refs") return run_refs(opt);
        if (cmd == "strips") return run_strips(opt);
        if (cmd == "methods") return run_methods(opt);
        std::fprintf(stderr, "unknown command '%s'\n%s", cmd.c_str(), kUsage);
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ssao_report: %s\n", e.what());
        return 1;
    }
}
