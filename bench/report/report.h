// The speed-against-error report: shared options, scene loading, references and small helpers.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "ssao/ao/pipeline.h"
#include "ssao/reference/reference.h"
#include "ssao/scenes/scene.h"

namespace ssao::report {

// One horizon configuration of the sweep: slices x steps per pixel (or per 2x2 block), and the
// blur; a point whose blur is unset is swept over Options::horizon_blurs.
struct HorizonPoint {
    int slices = 2, steps = 8;
    bool has_blur = false;
    BlurMode blur = BlurMode::plane;
    int resolution = 1; // "SxK/2": on 2x2 blocks
};

struct Options {
    std::filesystem::path meshes;    // folder of .view files
    std::filesystem::path out;       // bench/results
    std::filesystem::path cache;     // ray-traced reference cache ("" = none)
    std::vector<std::string> scenes; // .view stems; empty = every .view in `meshes`
    std::vector<std::pair<int, int>> sizes{{1280, 720}, {1920, 1080}};
    std::vector<int> samples{4, 8, 16, 32, 64};
    std::vector<BlurMode> blurs{BlurMode::none, BlurMode::box, BlurMode::depth};
    std::vector<int> threads{1, 2};
    // The horizon method's configurations (empty: the seed method only), the blurs swept for the
    // points that name none, and the footprint of its blurs.
    std::vector<HorizonPoint> horizon{{1, 8},
                                      {2, 8},
                                      {2, 12},
                                      {2, 16},
                                      {3, 16},
                                      {4, 16},
                                      {2, 16, true, BlurMode::none},
                                      {2, 16, true, BlurMode::depth},
                                      {2, 8, false, BlurMode::plane, 2},
                                      {3, 16, false, BlurMode::plane, 2}};
    std::vector<BlurMode> horizon_blurs{BlurMode::plane};
    int horizon_blur_size = 3;
    // The horizon method's own converged estimate (its "grain" reference): slices x steps, no blur,
    // mean of this many seeds. 64 x 64 is the most the parameters allow; 32 x 32 stays further
    // from it in the step count's bias and, with 2 seeds, twice as noisy.
    int horizon_converged_slices = 64, horizon_converged_steps = 64, horizon_converged_seeds = 2;
    int runs = 7;                  // timed frames per configuration (median)
    int rays = 512;                // rays per pixel of the ray-traced reference
    int converged_samples = 4096;  // kernel size of the converged SSAO
    int converged_seeds = 4;       // converged SSAO = mean of this many seeds
    double radius_fraction = 0.03; // R = fraction * bounding-box diagonal
    int preset_samples = 8;        // the seed method in the strips (SsaoParams defaults)
    BlurMode preset_blur = BlurMode::box;
    int horizon_preset_slices = 3, horizon_preset_steps = 16; // the horizon method in the strips
    BlurMode horizon_preset_blur = BlurMode::plane;           // footprint horizon_blur_size
    std::vector<std::string> method_filter; // methods: only the configurations naming one of these
    std::vector<double> fractions{0.01, 0.02, 0.03, 0.05, 0.08}; // radius study
    std::vector<double> offsets; // epsilon study (ulps); empty = built-in list
    std::vector<int> ray_counts; // mc-error study; empty = built-in list
    int pin_cpu = 0;             // CPU for 1-thread timings (-1: no pinning)
    double quiet_wait = 60;   // seconds to wait for a quiet machine before each timed configuration
    bool plots = true;        // run gnuplot after the sweep
    std::string command_line; // as typed, for the Markdown
};

struct LoadedScene {
    std::string name;
    Scene scene;
    float diagonal = 0; // of the mesh's bounding box
};

// Scenes named by opt.scenes (or all), sorted by name, with progress on stderr.
std::vector<std::string> scene_names(const Options& opt);
LoadedScene load(const Options& opt, const std::string& name);

Camera sized(const Camera& camera, int width, int height);
GBuffer gbuffer_for(const Scene& scene, const Camera& camera, int threads);
float radius_for(const LoadedScene& s, double fraction);

// The converged SSAO: mean of opt.converged_seeds independent seeds (seeds 101, 102, ...; never
// the tested seed 1) of compute_ao with opt.converged_samples and no blur.
FloatPlane converged(const GBuffer& g, const Projection& proj, const SsaoParams& params,
                     int samples, int seeds, int first_seed = 101);

// The horizon method's converged estimate for `params` (its radius, bias, falloff): mean of two
// halves a, b of opt.horizon_converged_seeds seeds (101, 102, ...; never the tested seed 1) at
// opt.horizon_converged_slices x steps, no blur; mc = RMS(a - b) / 2 as for References.
struct ConvergedHorizon {
    FloatPlane ao;
    double mc = 0;
};
ConvergedHorizon converged_horizon(const GBuffer& g, const Projection& proj, const Options& opt,
                                   const SsaoParams& params);

// Pixelwise mean of two planes of the same size (in double, rounded once).
FloatPlane mean_of(const FloatPlane& a, const FloatPlane& b);

// The ray-traced reference matching `params` (same R and falloff power), through the cache.
FloatPlane raytraced(const reference::RayTracer& tracer, const Camera& camera, const GBuffer& g,
                     const Options& opt, float radius, int falloff_power, int rays,
                     uint32_t scramble = 0);

// Both references of one frame, each the mean of two independent halves a, b (converged SSAO:
// two disjoint sets of opt.converged_seeds / 2 seeds; ray-traced: Owen scrambles 0 and 1 of
// opt.rays / 2 rays), whose difference measures its own Monte Carlo error at no extra cost:
// RMSE(mean) = RMS(a - b) / 2 (the *_mc fields).
struct References {
    FloatPlane conv, rt;
    double conv_mc = 0, rt_mc = 0;
};
References make_references(const reference::RayTracer& tracer, const Camera& camera,
                           const GBuffer& g, const Projection& proj, const Options& opt,
                           const SsaoParams& params);

// Root mean square of (a - b) over foreground pixels, divided by sqrt(2): the RMSE of one of two
// independent, unbiased estimates.
double single_estimate_rmse(const FloatPlane& a, const FloatPlane& b, const GBuffer& g);

// Timed frames: one warm-up, then `runs` frames during which no other process preempted ours
// (involuntary context switches <= 1), at most 4 x runs attempts; if the machine never goes quiet
// the preempted frames fill up and are counted as `contended`. Medians per pass.
struct Timing {
    double raster = 0, ssao = 0, blur = 0;             // medians
    double raster_min = 0, ssao_min = 0, blur_min = 0; // minima over every attempt
    int rejected = 0, contended = 0;
};
Timing time_frames(int runs, double quiet_wait_s, const std::function<const Frame&()>& frame);
double median(std::vector<double> v);

// Machine and run description for the Markdown headers.
std::string machine_description();
double now_ms();
std::string fmt(const char* format, ...) __attribute__((format(printf, 1, 2)));
void progress(const char* format, ...) __attribute__((format(printf, 1, 2)));
void write_text(const std::filesystem::path& path, const std::string& text);

// Subcommands.
int run_sweep(const Options& opt);
int run_mc_error(const Options& opt);
int run_epsilon(const Options& opt);
int run_radius(const Options& opt);
int run_refs(const Options& opt);
int run_strips(const Options& opt);
int run_methods(const Options& opt);

} // namespace ssao::report
