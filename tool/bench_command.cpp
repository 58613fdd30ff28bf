// `ssao bench`: a fixed, versioned workload timed at 1 thread and at all threads, every frame
// checked against the workload's expected hashes, one score per thread count
// (docs/bench-score.md).
#include "bench_command.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

#include <sched.h>
#include <sys/resource.h>
#include <sys/utsname.h>
#include <unistd.h>

#include "json_values.h"
#include "ssao/ao/pipeline.h"
#include "ssao/core/parallel.h"
#include "ssao/options/cli.h"
#include "ssao/raster/rasterizer.h"
#include "ssao/tool/bench_workload.h"

#ifndef SSAO_VERSION
#define SSAO_VERSION "unknown"
#endif
#ifndef SSAO_BENCH_COMPILER_ID
#define SSAO_BENCH_COMPILER_ID "unknown"
#endif
#ifndef SSAO_BENCH_COMPILER_VERSION
#define SSAO_BENCH_COMPILER_VERSION "unknown"
#endif
#ifndef SSAO_BENCH_BUILD_TYPE
#define SSAO_BENCH_BUILD_TYPE "unknown"
#endif
#ifndef SSAO_BENCH_CXX_FLAGS
#define SSAO_BENCH_CXX_FLAGS "unknown"
#endif

namespace ssao::cli {

namespace {

using workload::Item;
using workload::Workload;

constexpr int kExitInvalid = 4;

// Frames per (item, thread count): untimed warm-up frames, then timed ones (odd, so the median is
// one of the measurements).
struct Repeats {
    int warmup, timed;
};
constexpr Repeats kFull{2, 21}, kQuick{1, 3};

struct BenchOptions {
    int threads = 0; // multi-thread count; 0 = all cores
    SimdPath simd = SimdPath::automatic;
    bool quick = false, json = false, extended = false, print_hashes = false;
    std::string meshes; // --meshes DIR
};

double now_s() {
    using namespace std::chrono;
    return duration<double>(steady_clock::now().time_since_epoch()).count();
}

// --- statistics and the score (docs/bench-score.md) ----------------------------------------------

// Round half away from zero to `decimals` decimals.
double round_decimals(double x, int decimals) {
    const double f = decimals == 1 ? 10.0 : 100.0;
    return std::round(x * f) / f;
}

// x as the JSON carries it, to the microsecond: the value a reader of the JSON gets.
double as_printed_3(double x) {
    return json_fixed(x, 3);
}

double median_of(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Every time is kept to the microsecond, as the JSON prints it, so that the score can be
// recomputed from the JSON exactly.
struct Stat {
    double median = 0, min = 0, max = 0, mad = 0; // ms
    std::vector<double> samples;
};

Stat stat_of(const std::vector<double>& raw) {
    Stat s;
    for (double v : raw) s.samples.push_back(as_printed_3(v));
    if (s.samples.empty()) return s;
    s.median = as_printed_3(median_of(s.samples));
    s.min = *std::min_element(s.samples.begin(), s.samples.end());
    s.max = *std::max_element(s.samples.begin(), s.samples.end());
    std::vector<double> dev;
    for (double v : s.samples) dev.push_back(std::fabs(v - s.median));
    s.mad = as_printed_3(median_of(dev));
    return s;
}

// score = 100000 / (geometric mean of the median frame times in ms), rounded to 0.1: 100 times
// the geometric mean of the items' frames per second.
double score_of(const std::vector<double>& median_frame_ms) {
    if (median_frame_ms.empty()) return 0;
    double log_sum = 0;
    for (double ms : median_frame_ms) log_sum += std::log(ms);
    const double geomean = std::exp(log_sum / double(median_frame_ms.size()));
    return round_decimals(100000.0 / geomean, 1);
}

// --- running
// ---------------------------------------------------------------------------------------

std::string threads_text(int threads) {
    return std::to_string(threads) + (threads == 1 ? " thread" : " threads");
}

struct Run {
    std::string item; // Item::name
    int threads = 1;
    SimdPath path = SimdPath::scalar;
    std::vector<double> raster, ssao, blur, frame; // timed frames only
    int frames_checked = 0, frames_invalid = 0;
    FrameHashes last;
    std::vector<std::string> problems; // each distinct problem once, with its frame count
    Stat raster_s, ssao_s, blur_s, frame_s;
    double fps = 0, mpx_samples_per_s = 0;
    bool valid() const { return frames_invalid == 0 && frames_checked > 0; }
};

struct Result {
    Workload w;
    std::vector<Run> runs; // every item at 1 thread, then every item at the multi-thread count
    std::vector<std::string> problems;
    double score_st = 0, score_mt = 0, scaling = 0;
    bool valid = false;
};

class Progress {
  public:
    explicit Progress(int total) : total_(total), tty_(isatty(STDERR_FILENO) == 1), t0_(now_s()) {}
    // Called before each frame; `run_start` is true for the first frame of a run.
    void frame(const std::string& what, int k, int of, bool warmup, bool run_start) {
        ++done_;
        char line[256];
        std::snprintf(line, sizeof line, "ssao bench: %3d/%d frames  %s, frame %d/%d%s  %.0f s",
                      done_, total_, what.c_str(), k, of, warmup ? " (warm-up)" : "",
                      now_s() - t0_);
        if (tty_) {
            std::fprintf(stderr, "\r%-100s", line);
            std::fflush(stderr);
        } else if (run_start) {
            std::fprintf(stderr, "%s\n", line);
        }
    }
    void finish() {
        if (tty_) std::fprintf(stderr, "\r%-100s\r", "");
        std::fflush(stderr);
    }

  private:
    int total_, done_ = 0;
    bool tty_;
    double t0_;
};

Run run_item(const Workload& w, const Item& item, int threads, SimdPath kernel, Repeats rep,
             Progress& progress) {
    const workload::BenchScene& scene = w.scenes[item.scene];
    Run r;
    r.item = item.name;
    r.threads = threads;
    const std::string what = w.name + " " + item.name + ", " + threads_text(threads);
    std::vector<std::pair<std::string, std::pair<int, int>>> seen; // line -> (frames, first)
    const int total = rep.warmup + rep.timed;
    // One frame and workspace per run: the warm-up frames allocate them, the timed frames reuse
    // them (rewriting every pixel), so the times are the passes and not the page faults.
    Frame f;
    SsaoWorkspace ws;
    for (int k = 0; k < total; ++k) {
        const bool warmup = k < rep.warmup;
        progress.frame(what, k + 1, total, warmup, k == 0);
        render_frame(scene.mesh, scene.camera, item.params, kernel, threads, f, ws);
        r.path = f.path;
        if (!warmup) {
            r.raster.push_back(f.raster_ms);
            r.ssao.push_back(f.ssao_ms);
            r.blur.push_back(f.blur_ms);
            r.frame.push_back(f.raster_ms + f.ssao_ms + f.blur_ms);
        }
        // Every frame, warm-up included, outside the timed passes.
        r.last = hash_frame(f);
        ++r.frames_checked;
        const std::vector<std::string> p = workload::check_frame(w, item.name, r.last);
        if (!p.empty()) ++r.frames_invalid;
        for (const std::string& line : p) {
            auto it = std::find_if(seen.begin(), seen.end(),
                                   [&](const auto& e) { return e.first == line; });
            if (it == seen.end())
                seen.push_back({line, {1, k + 1}});
            else
                ++it->second.first;
        }
    }
    for (const auto& [line, n] : seen)
        r.problems.push_back(line + " (" + std::to_string(n.first) + " of " +
                             std::to_string(r.frames_checked) + " frames, first frame " +
                             std::to_string(n.second) + ")");
    r.raster_s = stat_of(r.raster);
    r.ssao_s = stat_of(r.ssao);
    r.blur_s = stat_of(r.blur);
    r.frame_s = stat_of(r.frame);
    r.fps = r.frame_s.median > 0 ? 1000.0 / r.frame_s.median : 0;
    r.mpx_samples_per_s = r.ssao_s.median > 0 ? double(w.width) * double(w.height) *
                                                    double(item.params.sampling.samples) /
                                                    (r.ssao_s.median * 1000.0)
                                              : 0;
    return r;
}

Result run_workload(Workload w, int threads_mt, SimdPath kernel, Repeats rep, Progress& progress) {
    Result res;
    res.w = std::move(w);
    res.problems = workload::check_scene_files(res.w);
    // Item by item, at 1 thread and then at the multi-thread count, so that a change of the
    // machine's load during the run hits both scores alike. Stored as all single-thread runs, then
    // all multi-thread runs.
    const size_t n = res.w.items.size();
    res.runs.resize(2 * n);
    for (size_t i = 0; i < n; ++i) {
        res.runs[i] = run_item(res.w, res.w.items[i], 1, kernel, rep, progress);
        res.runs[n + i] = run_item(res.w, res.w.items[i], threads_mt, kernel, rep, progress);
    }
    std::vector<double> st, mt;
    for (size_t i = 0; i < res.runs.size(); ++i) {
        const Run& r = res.runs[i];
        (i < n ? st : mt).push_back(r.frame_s.median);
        for (const std::string& p : r.problems)
            res.problems.push_back(r.item + ", " + threads_text(r.threads) + ": " + p);
    }
    res.score_st = score_of(st);
    res.score_mt = score_of(mt);
    res.scaling = res.score_st > 0 ? round_decimals(res.score_mt / res.score_st, 2) : 0;
    res.valid = res.problems.empty();
    return res;
}

int frames_of(const Workload& w, Repeats rep) {
    return 2 * int(w.items.size()) * (rep.warmup + rep.timed);
}

// --- the machine
// -----------------------------------------------------------------------------------

std::string cpu_model() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("model name", 0) != 0) continue;
        const size_t colon = line.find(':');
        if (colon == std::string::npos) break;
        std::string v = line.substr(colon + 1);
        const size_t b = v.find_first_not_of(" \t");
        return b == std::string::npos ? "unknown" : v.substr(b);
    }
    return "unknown";
}

int affinity_cpus() {
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) != 0) return 0;
    return CPU_COUNT(&set);
}

std::string os_name() {
    utsname u{};
    if (uname(&u) != 0) return "unknown";
    return std::string(u.sysname) + " " + u.release + " " + u.machine;
}

std::vector<double> load_average() {
    std::ifstream in("/proc/loadavg");
    double a = 0, b = 0, c = 0;
    if (!(in >> a >> b >> c)) return {};
    return {a, b, c};
}

// CPU seconds (user + system) this process has used so far.
double cpu_seconds() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

std::string utc_now() {
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buf;
}

// The flags with runs of spaces collapsed (empty CMake variables leave some).
std::string compiler_flags() {
    std::string r;
    for (const char* p = SSAO_BENCH_CXX_FLAGS; *p; ++p)
        if (*p != ' ' || (!r.empty() && r.back() != ' ')) r += *p;
    while (!r.empty() && r.back() == ' ') r.pop_back();
    return r;
}

std::vector<SimdPath> supported_paths() {
    std::vector<SimdPath> v;
    for (SimdPath p :
         {SimdPath::scalar, SimdPath::sse41, SimdPath::avx2, SimdPath::avx512, SimdPath::neon})
        if (simd_path_supported(p)) v.push_back(p);
    return v;
}

// The shared meshes of the extended workload: not part of the tool, so they must be named.
std::filesystem::path meshes_dir(const BenchOptions& o) {
    if (!o.meshes.empty()) return o.meshes;
    if (const char* env = std::getenv("SSAO_SHARED_DIR"); env && *env)
        return std::filesystem::path(env) / "meshes";
    throw Error("bench --extended: the shared meshes are not part of the tool; name their folder "
                "with --meshes DIR or SSAO_SHARED_DIR (DIR/meshes)");
}

// --- JSON
// ------------------------------------------------------------------------------------------

Json jstat(const Stat& s) {
    return {{"median", s.median},
            {"min", s.min},
            {"max", s.max},
            {"mad", s.mad},
            {"samples", s.samples}};
}

Json jhashes(const FrameHashes& h) {
    return {{"depth", hash_hex(h.depth)},
            {"normal", hash_hex(h.normal)},
            {"prim_id", hash_hex(h.prim_id)},
            {"ao_raw", hash_hex(h.ao_raw)},
            {"ao", hash_hex(h.ao)}};
}

Json jparams(const SsaoParams& p) {
    return {{"method", to_string(p.method)},
            {"samples", p.sampling.samples},
            {"radius", json_float(p.occlusion.radius)},
            {"bias", json_float(p.occlusion.bias)},
            {"falloff_power", p.occlusion.falloff_power},
            {"noise_size", p.sampling.noise_size},
            {"seed", p.sampling.seed},
            {"hemisphere", p.sampling.hemisphere},
            {"blur", to_string(p.blur.mode)},
            {"blur_size", p.blur.size},
            {"blur_depth_tolerance", json_float(p.blur.depth_tolerance)}};
}

Json jworkload(const Result& res, Repeats rep) {
    const Workload& w = res.w;
    Json j;
    j["name"] = w.name;
    j["version"] = w.version;
    j["width"] = w.width;
    j["height"] = w.height;
    j["warmup_frames"] = rep.warmup;
    j["timed_frames"] = rep.timed;
    j["scenes"] = Json::array();
    for (const workload::BenchScene& s : w.scenes)
        j["scenes"].push_back({{"name", s.name}, {"triangles", s.mesh.triangle_count()}});
    j["items"] = Json::array();
    for (const Item& it : w.items)
        j["items"].push_back({{"name", it.name},
                              {"scene", w.scenes[it.scene].name},
                              {"preset", to_string(it.preset)},
                              {"params", jparams(it.params)}});
    j["runs"] = Json::array();
    for (const Run& x : res.runs) {
        Json r;
        r["item"] = x.item;
        r["threads"] = x.threads;
        r["kernel"] = to_string(x.path);
        r["valid"] = x.valid();
        r["frames_checked"] = x.frames_checked;
        r["frames_invalid"] = x.frames_invalid;
        r["hashes"] = jhashes(x.last);
        r["problems"] = x.problems;
        r["raster_ms"] = jstat(x.raster_s);
        r["ssao_ms"] = jstat(x.ssao_s);
        r["blur_ms"] = jstat(x.blur_s);
        r["frame_ms"] = jstat(x.frame_s);
        r["fps"] = json_fixed(x.fps, 3);
        r["ssao_mpx_samples_per_s"] = json_fixed(x.mpx_samples_per_s, 3);
        j["runs"].push_back(std::move(r));
    }
    j["scores"] = {{"single_thread", json_fixed(res.score_st, 1)},
                   {"multi_thread", json_fixed(res.score_mt, 1)},
                   {"scaling", json_fixed(res.scaling, 2)}};
    j["valid"] = res.valid;
    j["problems"] = res.problems;
    return j;
}

// --- human output
// ----------------------------------------------------------------------------------

void print_summary(const Result& res, int threads_mt) {
    const Workload& w = res.w;
    std::printf("\n%s workload %s, %dx%d\n", w.name.c_str(), w.version.c_str(), w.width, w.height);
    std::printf("  %-26s %7s %9s %9s %9s %15s %7s %15s\n", "item", "threads", "G-buffer", "SSAO",
                "blur", "frame (MAD)", "fps", "SSAO Mpx*smp/s");
    for (const Run& r : res.runs) {
        char frame[32];
        std::snprintf(frame, sizeof frame, "%.1f (%.1f)", r.frame_s.median, r.frame_s.mad);
        std::printf("  %-26s %7d %9.1f %9.1f %9.1f %15s %7.2f %15.1f%s\n", r.item.c_str(),
                    r.threads, r.raster_s.median, r.ssao_s.median, r.blur_s.median, frame, r.fps,
                    r.mpx_samples_per_s, r.valid() ? "" : "  INVALID");
    }
    std::printf("  (median ms of the timed frames; MAD = median absolute deviation)\n");
    const char* tag = res.valid ? "" : "  [INVALID]";
    std::printf("  score %s: single-thread %.1f, multi-thread (%d threads) %.1f, scaling %.2fx%s\n",
                w.version.c_str(), res.score_st, threads_mt, res.score_mt, res.scaling, tag);
}

void print_invalid(std::FILE* out, const std::vector<const Result*>& results) {
    std::fprintf(out, "\n*** INVALID RESULT: the output did not match the workload's expected "
                      "hashes. These scores are not comparable. ***\n");
    for (const Result* r : results)
        for (const std::string& p : r->problems)
            std::fprintf(out, "*** %s %s: %s\n", r->w.name.c_str(), r->w.version.c_str(),
                         p.c_str());
}

// --- --print-hashes
// --------------------------------------------------------------------------------

// Renders each item at the chosen thread count and kernel, and again serially on the scalar path;
// refuses to print a table when the two disagree (the determinism guarantee would be broken).
int print_hashes(const std::vector<Workload>& workloads, int threads, SimdPath kernel) {
    int frames = 0;
    for (const Workload& w : workloads) frames += 2 * int(w.items.size());
    Progress progress(frames);
    std::vector<std::string> out;
    for (const Workload& w : workloads) {
        out.push_back("// ssao bench --print-hashes: workload " + w.version + " (" + w.name +
                      ") at " + std::to_string(w.width) + "x" + std::to_string(w.height) +
                      ", ssao " SSAO_VERSION);
        out.push_back("// paste between the @@" + workload::hash_marker(w) +
                      "-hashes and @@end lines of tool/include/ssao/tool/bench_workload.h");
        for (const Item& item : w.items) {
            const workload::BenchScene& s = w.scenes[item.scene];
            progress.frame(w.name + " " + item.name, 1, 2, false, true);
            const FrameHashes a =
                hash_frame(render_frame(s.mesh, s.camera, item.params, kernel, threads));
            progress.frame(w.name + " " + item.name + " (scalar, 1 thread)", 2, 2, false, false);
            const FrameHashes b =
                hash_frame(render_frame(s.mesh, s.camera, item.params, SimdPath::scalar, 1));
            if (a != b) {
                progress.finish();
                throw Error("bench --print-hashes: " + item.name + " renders different hashes at " +
                            std::to_string(threads) + " threads / " +
                            to_string(resolve_simd_path(kernel)) +
                            " and at 1 thread / scalar; no table printed");
            }
            out.push_back(workload::hash_table_line(item.name, a));
        }
    }
    progress.finish();
    for (const std::string& line : out) std::printf("%s\n", line.c_str());
    return 0;
}

// The command line; false when --help was given.
bool parse(int argc, char** argv, BenchOptions& o) {
    CLI::App app(
        "Renders the fixed workload " + std::string(workload::kStandardVersion) +
            " (2 procedural scenes built into the tool, no file read, x 2 pinned "
            "presets at 1920x1080) at 1 thread and at all threads, checks every frame against the "
            "expected hashes, and prints a single-thread and a multi-thread score "
            "(docs/bench-score.md). Exit status: 0 valid, 4 INVALID (a hash mismatch), "
            "1 error.",
        "ssao bench");
    options::configure(app);
    options::add_threads_option(app, o.threads, "threads of the multi-thread run",
                                "all " + std::to_string(hardware_threads()) + " logical cores");
    options::add_simd_option(app, o.simd);
    app.add_flag("--quick", o.quick,
                 std::to_string(kQuick.timed) + " timed frames per item instead of " +
                     std::to_string(kFull.timed) + " (under 30 s; noisier)");
    app.add_flag("--json", o.json, "print the full record as one JSON object on stdout");
    app.add_flag("--extended", o.extended,
                 "also run the extended workload " + std::string(workload::kExtendedVersion) +
                     " on the five shared meshes and the frame workload " +
                     std::string(workload::kFrameVersion) +
                     " (sponza at the default preset, 1920x1080 and 3840x2160); the meshes are "
                     "not part of the tool: --meshes DIR, or $SSAO_SHARED_DIR/meshes");
    app.add_option("--meshes", o.meshes,
                   "the shared meshes folder; implies --extended (default: "
                   "$SSAO_SHARED_DIR/meshes)")
        ->type_name("DIR");
    app.add_flag("--print-hashes", o.print_hashes,
                 "render each item once and print the expected-hash table to paste into "
                 "tool/include/ssao/tool/bench_workload.h (only when the workload changes)");
    if (!options::parse(app, argc, argv)) return false;
    if (!o.meshes.empty()) o.extended = true;
    return true;
}

} // namespace

int bench_command(int argc, char** argv) {
    BenchOptions o;
    if (!parse(argc, argv, o)) return 0;
    const int threads_mt = o.threads ? o.threads : hardware_threads();
    const SimdPath path = resolve_simd_path(o.simd); // throws if unsupported here
    const Repeats rep = o.quick ? kQuick : kFull;

    std::vector<Workload> workloads;
    workloads.push_back(workload::standard_workload());
    if (o.extended) {
        const std::filesystem::path meshes = meshes_dir(o);
        workloads.push_back(workload::extended_workload(meshes));
        workloads.push_back(workload::frame_workload(meshes, workload::kWidth, workload::kHeight));
        workloads.push_back(
            workload::frame_workload(meshes, workload::kFrame4kWidth, workload::kFrame4kHeight));
    }
    if (o.print_hashes) return print_hashes(workloads, threads_mt, o.simd);

    const std::string date = utc_now();
    const std::vector<double> load_start = load_average();
    const double t0 = now_s(), cpu0 = cpu_seconds();
    int frames = 0;
    for (const Workload& w : workloads) frames += frames_of(w, rep);
    Progress progress(frames);
    std::vector<Result> results;
    for (Workload& w : workloads)
        results.push_back(run_workload(std::move(w), threads_mt, o.simd, rep, progress));
    progress.finish();
    const double wall_s = now_s() - t0, cpu_s = cpu_seconds() - cpu0;
    const std::vector<double> load_end = load_average();

    bool valid = true;
    std::vector<const Result*> all;
    for (const Result& r : results) {
        valid = valid && r.valid;
        all.push_back(&r);
    }
    const std::vector<SimdPath> supported = supported_paths();
    // render_frame runs the rasterizer's tile kernel of the same ISA.
    const std::string raster = to_string(resolve_raster_path(path));

    if (o.json) {
        const auto jload = [](const std::vector<double>& v) {
            Json a = Json::array();
            for (double x : v) a.push_back(json_fixed(x, 2));
            return a;
        };
        Json kernels = Json::array();
        for (SimdPath p : supported) kernels.push_back(to_string(p));
        Json j;
        j["benchmark"] = "ssao bench";
        j["result"] = valid ? "VALID" : "INVALID";
        j["valid"] = valid;
        j["quick"] = o.quick;
        j["score_definition"] = "docs/bench-score.md: score = 100000 / geometric mean of the "
                                "items' median frame_ms (as printed, in ms), rounded to 0.1; "
                                "scaling = multi_thread / single_thread, rounded to 0.01";
        j["date_utc"] = date;
        j["wall_s"] = json_fixed(wall_s, 1);
        j["cpu_s"] = json_fixed(cpu_s, 1);
        j["load_average"] = {{"start", jload(load_start)}, {"end", jload(load_end)}};
        j["machine"] = {{"cpu_model", cpu_model()},
                        {"logical_cores", hardware_threads()},
                        {"affinity_cpus", affinity_cpus()},
                        {"os", os_name()},
                        {"kernel_requested", to_string(o.simd)},
                        {"kernel", to_string(path)},
                        {"kernels_supported", kernels},
                        {"raster_kernel", raster},
                        {"compiler",
                         {{"id", SSAO_BENCH_COMPILER_ID},
                          {"version", SSAO_BENCH_COMPILER_VERSION},
                          {"build_type", SSAO_BENCH_BUILD_TYPE},
                          {"flags", compiler_flags()}}},
                        {"library_version", SSAO_VERSION}};
        j["threads"] = {{"single", 1}, {"multi", threads_mt}};
        j["workloads"] = Json::array();
        for (const Result& r : results) j["workloads"].push_back(jworkload(r, rep));
        std::fputs(json_text(j).c_str(), stdout);
    } else {
        std::printf("ssao bench %s%s: %s, %d logical cores; SSAO kernel %s, raster kernel %s; "
                    "%s %s %s (%s)\n",
                    SSAO_VERSION, o.quick ? " --quick" : "", cpu_model().c_str(),
                    hardware_threads(), to_string(path), raster.c_str(), SSAO_BENCH_COMPILER_ID,
                    SSAO_BENCH_COMPILER_VERSION, SSAO_BENCH_BUILD_TYPE, compiler_flags().c_str());
        std::printf("%d warm-up + %d timed frames per item and thread count, every frame "
                    "checked; %.1f s wall, %.1f s CPU; load average %.2f before, %.2f after\n",
                    rep.warmup, rep.timed, wall_s, cpu_s, load_start.empty() ? 0.0 : load_start[0],
                    load_end.empty() ? 0.0 : load_end[0]);
        for (const Result& r : results) print_summary(r, threads_mt);
        if (valid)
            std::printf("\nVALID: every frame matched the workload's expected hashes.\n");
        else
            print_invalid(stdout, all);
    }
    if (!valid) {
        print_invalid(stderr, all);
        return kExitInvalid;
    }
    return 0;
}

} // namespace ssao::cli
