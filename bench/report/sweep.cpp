// The sweep: both AO methods (seed: samples x blur; horizon: slices x steps x blur) x threads x
// size for every scene, timed (median of opt.runs frames per pass) and compared with the
// references. Writes results.csv, results.md, plots/ and strips/.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

#include <sched.h>

#include "images.h"
#include "report.h"
#include "ssao/core/parallel.h"

namespace ssao::report {

namespace {

// One configuration of either method: the seed method reads samples, the horizon method slices
// and steps; blur_size 0 = the method's default footprint.
struct Config {
    AoMethod method = AoMethod::seed;
    int samples = 0, slices = 0, steps = 0;
    BlurMode blur = BlurMode::none;
    int blur_size = 0;
    int resolution = 1; // the horizon method: slices marched once per resolution^2 pixels

    SsaoParams apply(SsaoParams p) const {
        p.method = method;
        if (method == AoMethod::seed)
            p.sampling.samples = samples;
        else
            p.horizon.slices = slices, p.horizon.steps = steps, p.horizon.resolution = resolution;
        p.blur.mode = blur;
        p.blur.size = blur == BlurMode::none ? 0 : blur_size;
        return p;
    }
    // The footprint side the blur uses (0 without a blur).
    int footprint() const { return blur == BlurMode::none ? 0 : blur_footprint(apply({})); }
    // Short and comma-free (CSV): "8 box", "3x16 plane 3", "2x16 none", "3x16/2 plane 3" (on 2x2
    // blocks).
    std::string name() const {
        std::string s = label();
        s += std::string(" ") + to_string(blur);
        if (method == AoMethod::horizon && blur != BlurMode::none) s += fmt(" %d", footprint());
        return s;
    }
    // The label of a plot point.
    std::string label() const {
        if (method == AoMethod::seed) return fmt("%d", samples);
        return resolution == 1 ? fmt("%dx%d", slices, steps)
                               : fmt("%dx%d/%d", slices, steps, resolution);
    }
    bool operator==(const Config& o) const {
        return method == o.method && samples == o.samples && slices == o.slices &&
               steps == o.steps && blur == o.blur && footprint() == o.footprint() &&
               resolution == o.resolution;
    }
};

// The sweep's configurations: the seed method's samples x blurs, then the horizon points (each
// swept over opt.horizon_blurs unless it names its blur), without repeats.
std::vector<Config> sweep_configs(const Options& opt) {
    std::vector<Config> c;
    auto add = [&](const Config& k) {
        if (std::find(c.begin(), c.end(), k) == c.end()) c.push_back(k);
    };
    for (int n : opt.samples)
        for (BlurMode b : opt.blurs) add({AoMethod::seed, n, 0, 0, b, 0});
    for (const HorizonPoint& hp : opt.horizon)
        for (BlurMode b : hp.has_blur ? std::vector<BlurMode>{hp.blur} : opt.horizon_blurs)
            add({AoMethod::horizon, 0, hp.slices, hp.steps, b, opt.horizon_blur_size,
                 hp.resolution});
    return c;
}

Config seed_preset(const Options& opt) {
    return {AoMethod::seed, opt.preset_samples, 0, 0, opt.preset_blur, 0};
}
Config horizon_preset(const Options& opt) {
    return {AoMethod::horizon,         0,
            opt.horizon_preset_slices, opt.horizon_preset_steps,
            opt.horizon_preset_blur,   opt.horizon_blur_size};
}

bool has_method(const std::vector<Config>& configs, AoMethod m) {
    for (const Config& c : configs)
        if (c.method == m) return true;
    return false;
}

struct Row {
    std::string scene;
    int width = 0, height = 0, threads = 0;
    Config config;
    uint64_t pixels = 0;
    double raster_ms = 0, ssao_ms = 0, blur_ms = 0;    // medians
    double raster_min = 0, ssao_min = 0, blur_min = 0; // minima (CSV only)
    reference::ErrorStats conv, rt; // conv: against the method's own converged estimate
    uint64_t ao_hash = 0;
    // Pareto-optimal in (ssao + blur ms, RMSE) among the rows of its method, scene, size, threads.
    bool front_conv = false, front_rt = false;
    int rejected = 0;  // frames retimed because another process preempted ours
    int contended = 0; // preempted frames kept anyway (no quiet frame in the attempts allowed)
    double ao_ms() const { return ssao_ms + blur_ms; }
};

// Monte Carlo error of the references of one scene and size (RMSE of their mean).
struct RefError {
    std::string scene;
    int width = 0, height = 0;
    double conv = 0, rt = 0, horizon = -1; // horizon < 0: not computed
};

// Pins the calling thread for the 1-thread timings (the two vCPUs differ in speed), and restores
// the previous mask afterwards. Only the calling thread: oneTBB's workers keep theirs.
class Pin {
  public:
    explicit Pin(int cpu) {
        if (cpu < 0) return;
        if (sched_getaffinity(0, sizeof old_, &old_) != 0) return;
        cpu_set_t one;
        CPU_ZERO(&one);
        CPU_SET(cpu, &one);
        active_ = sched_setaffinity(0, sizeof one, &one) == 0;
    }
    ~Pin() {
        if (active_) sched_setaffinity(0, sizeof old_, &old_);
    }
    Pin(const Pin&) = delete;
    Pin& operator=(const Pin&) = delete;

  private:
    cpu_set_t old_{};
    bool active_ = false;
};

void mark_fronts(std::vector<Row>& rows) {
    std::map<std::string, std::vector<Row*>> groups;
    for (Row& r : rows) {
        r.front_conv = r.front_rt = false;
        groups[r.scene +
               fmt("/%dx%d/%d/%s", r.width, r.height, r.threads, to_string(r.config.method))]
            .push_back(&r);
    }
    for (auto& [key, g] : groups) {
        std::stable_sort(g.begin(), g.end(),
                         [](const Row* a, const Row* b) { return a->ao_ms() < b->ao_ms(); });
        double best_conv = INFINITY, best_rt = INFINITY;
        for (Row* r : g) {
            if (r->conv.rmse < best_conv) r->front_conv = true, best_conv = r->conv.rmse;
            if (r->rt.rmse < best_rt) r->front_rt = true, best_rt = r->rt.rmse;
        }
    }
}

std::string csv(const std::vector<Row>& rows) {
    std::string s =
        "scene,width,height,foreground_pixels,method,config,samples,slices,steps,blur,blur_size,"
        "threads,raster_ms,ssao_ms,blur_ms,conv_rmse,conv_mae,conv_p99,conv_bias,rt_rmse,rt_mae,"
        "rt_p99,rt_bias,front_conv,front_rt,frames_retimed,frames_contended,raster_min_ms,"
        "ssao_min_ms,blur_min_ms,ao_hash\n";
    for (const Row& r : rows) {
        const Config& c = r.config;
        s += fmt("%s,%d,%d,%llu,%s,%s,%d,%d,%d,%s,%d,%d,%.3f,%.3f,%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,"
                 "%.6f,%.6f,%.6f,%d,%d,%d,%d,%.3f,%.3f,%.3f,%s\n",
                 r.scene.c_str(), r.width, r.height, (unsigned long long)r.pixels,
                 to_string(c.method), c.name().c_str(), c.samples, c.slices, c.steps,
                 to_string(c.blur), c.footprint(), r.threads, r.raster_ms, r.ssao_ms, r.blur_ms,
                 r.conv.rmse, r.conv.mae, r.conv.p99, r.conv.bias, r.rt.rmse, r.rt.mae, r.rt.p99,
                 r.rt.bias, int(r.front_conv), int(r.front_rt), r.rejected, r.contended,
                 r.raster_min, r.ssao_min, r.blur_min, hash_hex(r.ao_hash).c_str());
    }
    return s;
}

const Row* find(const std::vector<Row>& rows, const std::string& scene, int w, int h,
                const Config& config, int threads) {
    for (const Row& r : rows)
        if (r.scene == scene && r.width == w && r.height == h && r.config == config &&
            r.threads == threads)
            return &r;
    return nullptr;
}

std::string ms_pair(const Row* a, const Row* b, double (*get)(const Row&)) {
    std::string s = a ? fmt("%.2f", get(*a)) : "-";
    if (b) s += fmt(" / %.2f", get(*b));
    return s;
}

std::string config_cells(const Config& c) {
    if (c.method == AoMethod::seed)
        return fmt("seed | %d samples, %s", c.samples,
                   c.blur == BlurMode::none ? "no blur" : to_string(c.blur));
    return fmt("horizon | %d x %d%s, %s", c.slices, c.steps,
               c.resolution == 1 ? "" : fmt(" on %dx%d blocks", c.resolution, c.resolution).c_str(),
               c.blur == BlurMode::none ? "no blur"
                                        : fmt("%s %d", to_string(c.blur), c.footprint()).c_str());
}

std::string markdown(const Options& opt, const std::vector<Row>& rows,
                     const std::vector<std::string>& scenes, const std::string& machine,
                     const std::vector<RefError>& ref_errors) {
    const std::vector<Config> configs = sweep_configs(opt);
    const bool horizon = has_method(configs, AoMethod::horizon);
    const int t_lo = *std::min_element(opt.threads.begin(), opt.threads.end());
    const int t_hi = *std::max_element(opt.threads.begin(), opt.threads.end());
    std::string load;
    std::ifstream la("/proc/loadavg");
    std::getline(la, load);
    std::string s = "# SSAO speed against error (generated by ssao_report sweep)\n\n";
    s += "Command: `" + opt.command_line + "`\n\n";
    s += "Machine: " + machine +
         "; load average when this file was written: " + load.substr(0, 14) + ".\n\n";
    s += fmt("Every time is the median of %d frames (after one warm-up frame) of "
             "ssao::render_frame; 1-thread runs pinned to CPU %d; times compare within this run "
             "only. SSAO parameters: the SsaoParams defaults except the method, its sampling and "
             "the blur, radius = %.3g x bounding-box diagonal. Two methods: **seed** (the seed "
             "text's kernel: samples, blur with its default 4 x 4 footprint) and **horizon** "
             "(slices x steps per side of each slice, quadratic step spacing, blur footprint "
             "given per row). Errors are over foreground pixels only (prim_id != none), AO in "
             "[0, 1]:\n\n",
             opt.runs, opt.pin_cpu, opt.radius_fraction);
    s += fmt("- **grain** = against the method's own converged estimate, no blur: for the seed "
             "method the converged SSAO (compute_ao, %d samples, mean of %d seeds), for the "
             "horizon method %d x %d slices x steps (mean of %d seeds): how far this sampling "
             "and blur are from what the estimator converges to (so grain compares within a "
             "method, not across methods);\n",
             opt.converged_samples, opt.converged_seeds, opt.horizon_converged_slices,
             opt.horizon_converged_steps, 2 * std::max(1, opt.horizon_converged_seeds / 2));
    s += fmt("- **accuracy** = against ray-traced AO (Embree, %d cosine-weighted rays per pixel "
             "as the mean of two Owen scrambles of %d, same R, falloff (1 - d/R)^p with the same "
             "p): how far our AO is from the AO of the real geometry, including what no sample "
             "count can fix (depth buffer only; for the seed method also the ball kernel and the "
             "distance to the occluder instead of along the ray; see reference/README.md). Both "
             "methods are judged by the same reference.\n\n",
             opt.rays, opt.rays / 2);
    int clean = 0, kept = 0;
    for (const Row& r : rows) clean += r.contended == 0, kept += r.contended;
    s += fmt("Timing hygiene (the machine is shared): before each configuration the sweep waits up "
             "to %g s for no other runnable process; a frame during which another process "
             "preempted ours (more than one involuntary context switch) is timed again, up to %d "
             "attempts; %d of %zu configurations got %d clean frames, the others kept %d "
             "preempted frames in total (CSV column frames_contended).\n\n",
             opt.quiet_wait, 4 * opt.runs, clean, rows.size(), opt.runs, kept);
    s += "RMSE / MAE / P99 = root-mean-square, mean and 99th-percentile absolute error. "
         "`C` / `R`: on the Pareto front of (SSAO + blur ms, RMSE) against the method's converged "
         "estimate / the ray-traced reference, among the configurations of that method, scene, "
         "size and thread count " +
         fmt("(front shown for %d threads).\n\n", t_hi);
    // The references' own error against the smallest error each has to judge.
    s += "## The references' own Monte Carlo error\n\n"
         "Each reference is the mean of two independent halves a, b (ray-traced: two Owen "
         "scrambles of half the rays; converged SSAO and converged horizon: two disjoint sets of "
         "seeds); its RMSE is RMS(a - b) / 2. `ratio` = the smallest error it judges in this "
         "sweep / its own error (the brief asks for >= 10).\n\n"
         "| scene | size | converged SSAO MC RMSE | smallest seed grain RMSE | ratio |";
    if (horizon) s += " converged horizon MC RMSE | smallest horizon grain RMSE | ratio |";
    s += " ray-traced MC RMSE | smallest accuracy RMSE | ratio |\n|---|---|---|---|---|";
    if (horizon) s += "---|---|---|";
    s += "---|---|---|\n";
    for (const RefError& re : ref_errors) {
        double min_conv = INFINITY, min_hor = INFINITY, min_rt = INFINITY;
        for (const Row& r : rows)
            if (r.scene == re.scene && r.width == re.width && r.height == re.height) {
                double& m = r.config.method == AoMethod::seed ? min_conv : min_hor;
                m = std::min(m, r.conv.rmse);
                min_rt = std::min(min_rt, r.rt.rmse);
            }
        s += fmt("| %s | %dx%d | %.2e | %.4f | %.0f |", re.scene.c_str(), re.width, re.height,
                 re.conv, min_conv, min_conv / re.conv);
        if (horizon) {
            if (re.horizon >= 0)
                s += fmt(" %.2e | %.4f | %.0f |", re.horizon, min_hor, min_hor / re.horizon);
            else
                s += " - | - | - |";
        }
        s += fmt(" %.2e | %.4f | %.0f |\n", re.rt, min_rt, min_rt / re.rt);
    }
    s += "\n";

    // Summary over scenes.
    s += "## Summary: mean over scenes\n\n";
    for (const auto& [w, h] : opt.sizes) {
        s += fmt("### %dx%d, %d threads\n\n", w, h, t_hi);
        s += "| method | configuration | SSAO + blur ms (mean) | grain RMSE (mean) | accuracy RMSE "
             "(mean) | accuracy RMSE (worst scene) |\n|---|---|---|---|---|---|\n";
        for (const Config& c : configs) {
            double ms = 0, conv = 0, rt = 0, rt_max = 0;
            int k = 0;
            for (const std::string& sc : scenes)
                if (const Row* r = find(rows, sc, w, h, c, t_hi)) {
                    ms += r->ao_ms(), conv += r->conv.rmse, rt += r->rt.rmse, ++k;
                    rt_max = std::max(rt_max, r->rt.rmse);
                }
            if (k == 0) continue;
            s += fmt("| %s | %.2f | %.4f | %.4f | %.4f |\n", config_cells(c).c_str(), ms / k,
                     conv / k, rt / k, rt_max);
        }
        s += "\n";
    }

    for (const std::string& sc : scenes)
        for (const auto& [w, h] : opt.sizes) {
            const Row* any = nullptr;
            for (const Row& r : rows)
                if (r.scene == sc && r.width == w && r.height == h) any = &r;
            if (!any) continue;
            s += fmt("## %s, %dx%d (%llu foreground pixels)\n\n", sc.c_str(), w, h,
                     (unsigned long long)any->pixels);
            const std::string th = t_lo == t_hi ? fmt("%dt", t_lo) : fmt("%dt / %dt", t_lo, t_hi);
            s += "| method | configuration | raster ms " + th + " | SSAO ms " + th + " | blur ms " +
                 th +
                 " | grain RMSE | MAE | P99 | accuracy RMSE | MAE | P99 | bias | front |\n"
                 "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
            for (const Config& c : configs) {
                const Row* lo = find(rows, sc, w, h, c, t_lo);
                const Row* hi = t_lo == t_hi ? nullptr : find(rows, sc, w, h, c, t_hi);
                const Row* e = lo ? lo : hi;
                if (!e) continue;
                const Row* f = hi ? hi : lo;
                s += fmt("| %s | %s | %s | %s | %.4f | %.4f | %.4f | %.4f | %.4f | %.4f | %+.4f "
                         "| %s%s |\n",
                         config_cells(c).c_str(),
                         ms_pair(lo, hi, [](const Row& r) { return r.raster_ms; }).c_str(),
                         ms_pair(lo, hi, [](const Row& r) { return r.ssao_ms; }).c_str(),
                         ms_pair(lo, hi, [](const Row& r) { return r.blur_ms; }).c_str(),
                         e->conv.rmse, e->conv.mae, e->conv.p99, e->rt.rmse, e->rt.mae, e->rt.p99,
                         e->rt.bias, f->front_conv ? "C" : "", f->front_rt ? "R" : "");
            }
            s += "\n";
        }
    return s;
}

// One data file per scene for plot_pareto.gp. For each method m present (seed first) and each
// of n sizes k, blocks (gnuplot `index`) 3 n m + k = all points, 3 n m + n + k = the grain front,
// 3 n m + 2 n + k = the accuracy front, each sorted by time.
void write_plot(const Options& opt, const std::vector<Row>& rows, const std::string& scene) {
    const int t_hi = *std::max_element(opt.threads.begin(), opt.threads.end());
    const std::vector<Config> configs = sweep_configs(opt);
    const std::filesystem::path dir = opt.out / "plots";
    std::string dat = "# ao_ms conv_rmse rt_rmse label blur(0 none, 1 box, 2 depth, 3 plane)\n";
    std::string methods, blurs[2];
    for (AoMethod m : {AoMethod::seed, AoMethod::horizon}) {
        if (!has_method(configs, m)) continue;
        std::string& mb = blurs[methods.empty() ? 0 : 1];
        methods += std::string(methods.empty() ? "" : " ") + to_string(m);
        for (BlurMode b : {BlurMode::none, BlurMode::box, BlurMode::depth, BlurMode::plane})
            for (const Config& c : configs)
                if (c.method == m && c.blur == b) {
                    mb += fmt("%s%d", mb.empty() ? "" : " ", int(b));
                    break;
                }
        for (int which = 0; which < 3; ++which) // 0 all, 1 grain front, 2 accuracy front
            for (const auto& [w, h] : opt.sizes) {
                std::vector<const Row*> g;
                for (const Row& r : rows)
                    if (r.scene == scene && r.width == w && r.height == h && r.threads == t_hi &&
                        r.config.method == m &&
                        (which == 0 || (which == 1 ? r.front_conv : r.front_rt)))
                        g.push_back(&r);
                std::stable_sort(g.begin(), g.end(), [](const Row* a, const Row* b) {
                    return a->ao_ms() < b->ao_ms();
                });
                for (const Row* r : g)
                    dat += fmt("%.4f %.6f %.6f %s %d\n", r->ao_ms(), r->conv.rmse, r->rt.rmse,
                               r->config.label().c_str(), int(r->config.blur));
                if (g.empty()) dat += "NaN NaN NaN - 0\n"; // keeps the block count
                dat += "\n\n";
            }
    }
    const std::filesystem::path dat_path = dir / ("pareto_" + scene + ".dat");
    write_text(dat_path, dat);
    if (!opt.plots) return;
    std::string sizes;
    for (const auto& [w, h] : opt.sizes) sizes += fmt("%s%dx%d", sizes.empty() ? "" : " ", w, h);
    const std::filesystem::path script = std::filesystem::path(SSAO_REPORT_DIR) / "plot_pareto.gp";
    const std::string cmd =
        fmt("gnuplot -c '%s' '%s' '%s' '%s' '%s' %d '%s' '%s' '%s'", script.c_str(),
            dat_path.c_str(), (dir / ("pareto_" + scene + ".png")).c_str(), scene.c_str(),
            sizes.c_str(), t_hi, methods.c_str(), blurs[0].c_str(), blurs[1].c_str());
    if (std::system(cmd.c_str()) != 0) progress("warning: gnuplot failed: %s", cmd.c_str());
}

// One strip per scene at the first size: the seed method at its preset, the horizon method at its
// preset, ray-traced AO, then |seed - ray traced| and |horizon - ray traced| as heat maps.
void write_strip(const Options& opt, const LoadedScene& s, const Camera& cam, const GBuffer& g,
                 const FloatPlane& rt, const SsaoParams& base) {
    std::vector<FloatPlane> ours;
    for (const Config& c : {seed_preset(opt), horizon_preset(opt)}) {
        Frame f = render_frame(s.scene.mesh, cam, c.apply(base), SimdPath::automatic, 2);
        if (hash_plane(f.gbuffer.prim_id) != hash_plane(g.prim_id))
            throw Error("strip: the G-buffer differs from the reference's");
        const reference::ErrorStats e = reference::compare_foreground(f.ao, rt, g);
        progress("  strip %s %s: accuracy RMSE %.4f", to_string(c.method), c.name().c_str(),
                 e.rmse);
        ours.push_back(std::move(f.ao));
    }
    const int factor = cam.width >= 1800 ? 4 : 3;
    const float heat_max = 0.25f;
    const Picture strip = hstack({grey_panel(ours[0], factor), grey_panel(ours[1], factor),
                                  grey_panel(rt, factor), heat_panel(ours[0], rt, factor, heat_max),
                                  heat_panel(ours[1], rt, factor, heat_max)},
                                 4);
    write_png(opt.out / "strips" / ("strip_" + s.name + ".png"), strip);
}

} // namespace

int run_sweep(const Options& opt) {
    const std::string machine = machine_description();
    const std::vector<std::string> names = scene_names(opt);
    const std::vector<Config> configs = sweep_configs(opt);
    const bool horizon = has_method(configs, AoMethod::horizon);
    std::vector<Row> rows;
    std::vector<RefError> ref_errors;
    const size_t total = names.size() * opt.sizes.size() * configs.size() * opt.threads.size();
    for (const std::string& name : names) {
        const LoadedScene s = load(opt, name);
        const reference::RayTracer tracer(s.scene.mesh, hardware_threads());
        SsaoParams base;
        base.occlusion.radius = radius_for(s, opt.radius_fraction);
        for (const auto& [w, h] : opt.sizes) {
            const Camera cam = sized(s.scene.camera, w, h);
            const GBuffer g = gbuffer_for(s.scene, cam, hardware_threads());
            const Projection proj = make_projection(projection_matrix(cam));
            progress("%s %dx%d: references (R = %g)", name.c_str(), w, h,
                     double(base.occlusion.radius));
            const References refs = make_references(tracer, cam, g, proj, opt, base);
            const ConvergedHorizon hconv =
                horizon ? converged_horizon(g, proj, opt, base) : ConvergedHorizon{};
            const FloatPlane &conv = refs.conv, &rt = refs.rt;
            RefError re;
            re.scene = name, re.width = w, re.height = h;
            re.conv = refs.conv_mc, re.rt = refs.rt_mc;
            re.horizon = horizon ? hconv.mc : -1.0;
            ref_errors.push_back(re);
            if (w == opt.sizes.front().first && h == opt.sizes.front().second)
                write_strip(opt, s, cam, g, rt, base);

            std::map<size_t, uint64_t> hashes; // config index -> AO hash
            for (int threads : opt.threads) {
                const Pin pin(threads == 1 ? opt.pin_cpu : -1);
                for (size_t ci = 0; ci < configs.size(); ++ci) {
                    const Config& c = configs[ci];
                    const SsaoParams p = c.apply(base);
                    Frame f;
                    const Timing tm = time_frames(opt.runs, opt.quiet_wait, [&]() -> const Frame& {
                        f = render_frame(s.scene.mesh, cam, p, SimdPath::automatic, threads);
                        return f;
                    });
                    Row r;
                    r.raster_ms = tm.raster, r.ssao_ms = tm.ssao, r.blur_ms = tm.blur;
                    r.rejected = tm.rejected, r.contended = tm.contended;
                    r.raster_min = tm.raster_min, r.ssao_min = tm.ssao_min;
                    r.blur_min = tm.blur_min;
                    r.scene = name, r.width = w, r.height = h, r.config = c;
                    r.threads = threads;
                    r.ao_hash = hash_plane(f.ao);
                    if (hashes.count(ci) && hashes[ci] != r.ao_hash)
                        throw Error("AO differs between thread counts: " + name + " " + c.name());
                    hashes[ci] = r.ao_hash;
                    r.conv = reference::compare_foreground(
                        f.ao, c.method == AoMethod::seed ? conv : hconv.ao, g);
                    r.rt = reference::compare_foreground(f.ao, rt, g);
                    r.pixels = r.conv.pixels;
                    rows.push_back(r);
                    progress("%s %dx%d %dt %-7s %-13s: raster %.2f ssao %.2f blur %.2f ms (%d "
                             "retimed, %d contended), grain %.4f, accuracy %.4f (%zu/%zu)",
                             name.c_str(), w, h, threads, to_string(c.method), c.name().c_str(),
                             r.raster_ms, r.ssao_ms, r.blur_ms, r.rejected, r.contended,
                             r.conv.rmse, r.rt.rmse, rows.size(), total);
                }
            }
        }
        mark_fronts(rows);
        write_text(opt.out / "results.csv", csv(rows)); // after each scene: a partial run is kept
        write_text(opt.out / "results.md", markdown(opt, rows, names, machine, ref_errors));
        write_plot(opt, rows, name);
    }
    progress("wrote %s", (opt.out / "results.md").c_str());
    return 0;
}

// The sweep's ray-traced references only (the long part), so that the timed sweep can run later
// when the machine is quiet and find them in the cache.
int run_refs(const Options& opt) {
    for (const std::string& name : scene_names(opt)) {
        const LoadedScene s = load(opt, name);
        const reference::RayTracer tracer(s.scene.mesh, hardware_threads());
        const SsaoParams defaults;
        for (const auto& [w, h] : opt.sizes) {
            const Camera cam = sized(s.scene.camera, w, h);
            const GBuffer g = gbuffer_for(s.scene, cam, hardware_threads());
            for (uint32_t scramble : {0u, 1u})
                raytraced(tracer, cam, g, opt, radius_for(s, opt.radius_fraction),
                          defaults.occlusion.falloff_power, opt.rays / 2, scramble);
        }
    }
    return 0;
}

// Only the strips (for other presets): the ray-traced reference from the cache.
int run_strips(const Options& opt) {
    const auto [w, h] = opt.sizes.front();
    for (const std::string& name : scene_names(opt)) {
        const LoadedScene s = load(opt, name);
        const reference::RayTracer tracer(s.scene.mesh, hardware_threads());
        SsaoParams base;
        base.occlusion.radius = radius_for(s, opt.radius_fraction);
        const Camera cam = sized(s.scene.camera, w, h);
        const GBuffer g = gbuffer_for(s.scene, cam, hardware_threads());
        const int power = base.occlusion.falloff_power;
        const float r = base.occlusion.radius;
        const FloatPlane rt = mean_of(raytraced(tracer, cam, g, opt, r, power, opt.rays / 2, 0),
                                      raytraced(tracer, cam, g, opt, r, power, opt.rays / 2, 1));
        write_strip(opt, s, cam, g, rt, base);
    }
    return 0;
}

} // namespace ssao::report
