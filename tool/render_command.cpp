// `ssao render`: one scene to depth, normal and AO images, with per-pass timings.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "json_values.h"
#include "ssao/ao/pipeline.h"
#include "ssao/ao/view_space.h"
#include "ssao/core/parallel.h"
#include "ssao/options/ao_options.h"
#include "ssao/options/cli.h"
#include "ssao/scenes/scene.h"
#include "ssao/tool/check_command.h"
#include "ssao/tool/image_io.h"

namespace ssao::cli {

namespace {

struct RenderOptions {
    std::string file;
    int width = 0, height = 0; // 0: from the file
    int threads = 0;           // 0: all cores
    std::string out;
    int repeat = 1;
    bool json = false;
    options::AoOptions ao;
    SimdPath simd = SimdPath::automatic;
    std::string check;              // --check GOLDEN_PREFIX
    std::optional<float> tolerance; // --tolerance T; empty: bit-exact
};

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Ambient times AO plus a head-light diffuse term (light at the eye): enough shading to read the
// shapes, nothing the scenes do not need.
FloatPlane shade(const Frame& f, const Projection& p) {
    const GBuffer& g = f.gbuffer;
    const int w = g.width(), h = g.height();
    FloatPlane out(w, h, 1.0f);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float d = g.depth.at(x, y);
            if (!(d < 1.0f)) continue;
            const float ndc_x = (float(x) + 0.5f) / float(w) * 2.0f - 1.0f;
            const float ndc_y = (float(y) + 0.5f) / float(h) * 2.0f - 1.0f;
            const float dist = eye_distance(p, d);
            const float px = ndc_x * p.inv_p00 * dist, py = ndc_y * p.inv_p11 * dist, pz = -dist;
            const float len = std::sqrt(px * px + py * py + pz * pz);
            const float nx = g.nx.at(x, y), ny = g.ny.at(x, y), nz = g.nz.at(x, y);
            const float facing = std::fabs(nx * px + ny * py + nz * pz) / len;
            out.at(x, y) = 0.45f * f.ao.at(x, y) + 0.55f * facing;
        }
    return out;
}

// The command line; false when --help was given.
bool parse(int argc, char** argv, RenderOptions& o) {
    CLI::App app("Renders FILE, a .view file (../shared/meshes/VIEW_FORMAT.md) or a .scene file "
                 "(docs/scene-format.md), to PREFIX.depth.exr, PREFIX.normal.exr, "
                 "PREFIX.ao_raw.exr, PREFIX.ao.exr, PREFIX.ao.png and PREFIX.shaded.png (each "
                 "replaced atomically).",
                 "ssao render");
    options::configure(app);
    app.add_option("FILE", o.file, "the .view or .scene file")->type_name("");
    options::add_size_options(app, o.width, o.height);
    options::add_threads_option(app, o.threads, "worker threads, 1 = serial", "all cores");
    options::add_simd_option(app, o.simd);
    app.add_option("--out", o.out, "output prefix (default: FILE's stem, in the current folder)")
        ->type_name("PREFIX");
    options::add_number(app, "--repeat", o.repeat, options::Bounds<int>{1, 100000}, "K",
                        "render K times, print the median time of each pass",
                        options::number_text(o.repeat));
    app.add_flag("--json", o.json, "print one JSON object (keys in README, 'ssao render --json')");
    app.add_option("--check", o.check,
                   "compare each buffer with GOLDEN_PREFIX.<buffer>.exr where it exists (depth, "
                   "normal, ao_raw, ao), every float bit; write PREFIX.<buffer>.diff.exr per "
                   "mismatch; exit 4 on a mismatch or when none of those files exists")
        ->type_name("GOLDEN_PREFIX");
    float tolerance = 0.0f;
    CLI::Option* tolerance_opt =
        options::add_number(app, "--tolerance", tolerance, options::Bounds<float>{0.0f, 1e30f}, "T",
                            "with --check: accept |actual - golden| <= T per value", "every bit");
    options::add_ao_options(app, o.ao);
    if (!options::parse(app, argc, argv)) return false;
    if (tolerance_opt->count()) o.tolerance = tolerance;
    if (o.file.empty()) throw Error("render: no FILE given (try ssao render --help)");
    if (o.tolerance && o.check.empty()) throw Error("render: --tolerance needs --check");
    return true;
}

} // namespace

int render_command(int argc, char** argv) {
    RenderOptions o;
    if (!parse(argc, argv, o)) return 0;
    Scene scene = load_scene(o.file);
    if (o.width) scene.camera.width = o.width;
    if (o.height) scene.camera.height = o.height;
    validate_camera(scene.camera);
    const SsaoParams params = o.ao.for_scene(scene.mesh);
    const int threads = o.threads ? o.threads : hardware_threads();
    const std::string prefix = o.out.empty() ? scene.name : o.out;
    if (!o.check.empty()) golden::refuse_golden_overwrite(o.check, prefix);

    std::vector<double> raster_ms, ssao_ms, blur_ms, total_ms;
    Frame frame;
    SsaoWorkspace workspace;
    for (int r = 0; r < o.repeat; ++r) {
        render_frame(scene.mesh, scene.camera, params, o.simd, threads, frame, workspace);
        raster_ms.push_back(frame.raster_ms);
        ssao_ms.push_back(frame.ssao_ms);
        blur_ms.push_back(frame.blur_ms);
        total_ms.push_back(frame.raster_ms + frame.ssao_ms + frame.blur_ms);
    }

    const GBuffer& g = frame.gbuffer;
    const FloatPlane* depth[1] = {&g.depth};
    const FloatPlane* normal[3] = {&g.nx, &g.ny, &g.nz};
    const FloatPlane* ao_raw[1] = {&frame.ao_raw};
    const FloatPlane* ao[1] = {&frame.ao};
    std::vector<std::string> outputs = {prefix + ".depth.exr",  prefix + ".normal.exr",
                                        prefix + ".ao_raw.exr", prefix + ".ao.exr",
                                        prefix + ".ao.png",     prefix + ".shaded.png"};
    io::write_exr(outputs[0], depth, 1);
    io::write_exr(outputs[1], normal, 3);
    io::write_exr(outputs[2], ao_raw, 1);
    io::write_exr(outputs[3], ao, 1);
    io::write_png_grey(outputs[4], frame.ao);
    const glm::mat4 proj = projection_matrix(scene.camera);
    io::write_png_grey(outputs[5], shade(frame, make_projection(proj)));

    const FrameHashes h = hash_frame(frame);
    if (o.json) {
        Json j;
        j["file"] = o.file;
        j["width"] = g.width();
        j["height"] = g.height();
        j["triangles"] = scene.mesh.triangle_count();
        j["threads"] = threads;
        j["kernel"] = to_string(frame.path);
        j["method"] = to_string(params.method);
        if (params.method == AoMethod::seed) {
            j["samples"] = params.sampling.samples;
        } else {
            j["horizon_slices"] = params.horizon.slices;
            j["horizon_steps"] = params.horizon.steps;
        }
        j["radius"] = json_float(params.occlusion.radius);
        j["bias"] = json_float(params.occlusion.bias);
        j["falloff"] = params.occlusion.falloff_power;
        j["blur"] = to_string(params.blur.mode);
        j["repeat"] = o.repeat;
        j["median_ms"] = {{"raster", json_fixed(median(raster_ms), 4)},
                          {"ssao", json_fixed(median(ssao_ms), 4)},
                          {"blur", json_fixed(median(blur_ms), 4)},
                          {"total", json_fixed(median(total_ms), 4)}};
        j["hashes"] = {{"depth", hash_hex(h.depth)},
                       {"normal", hash_hex(h.normal)},
                       {"prim_id", hash_hex(h.prim_id)},
                       {"ao_raw", hash_hex(h.ao_raw)},
                       {"ao", hash_hex(h.ao)}};
        j["outputs"] = outputs;
        std::fputs(json_text(j).c_str(), stdout);
    } else {
        const std::string sampling = params.method == AoMethod::seed
                                         ? std::to_string(params.sampling.samples) + " samples"
                                         : std::to_string(params.horizon.slices) + " slices x " +
                                               std::to_string(params.horizon.steps) + " steps";
        std::printf("%s: %dx%d, %zu triangles, %d thread%s, SIMD path %s, method %s, %s, "
                    "radius %g, blur %s\n",
                    o.file.c_str(), g.width(), g.height(), scene.mesh.triangle_count(), threads,
                    threads == 1 ? "" : "s", to_string(frame.path), to_string(params.method),
                    sampling.c_str(), params.occlusion.radius, to_string(params.blur.mode));
        std::printf("median of %d: raster %.2f ms, ssao %.2f ms, blur %.2f ms, total %.2f ms\n",
                    o.repeat, median(raster_ms), median(ssao_ms), median(blur_ms),
                    median(total_ms));
        std::printf("wrote %s.{depth,normal,ao_raw,ao}.exr and %s.{ao,shaded}.png\n",
                    prefix.c_str(), prefix.c_str());
    }
    return o.check.empty() ? 0 : golden::check_frame(frame, o.check, prefix, o.tolerance);
}

} // namespace ssao::cli
