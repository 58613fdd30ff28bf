// `ssao render`: one scene to depth, normal and AO images, with per-pass timings.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "check_command.h"
#include "cli_args.h"
#include "commands.h"
#include "image_io.h"
#include "ssao/ao/pipeline.h"
#include "ssao/core/parallel.h"
#include "ssao/scenes/scene.h"

namespace ssao::cli {

namespace {

struct RenderOptions {
    std::string file;
    int width = 0, height = 0; // 0: from the file
    int threads = 0;           // 0: all cores
    std::string out;
    int repeat = 1;
    bool json = false;
    bool radius_set = false;
    SsaoParams params;
    SimdPath kernel = SimdPath::automatic;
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
            const float inv_w = 1.0f / ((d * 2.0f - 1.0f) * p.inv_p32 + p.p22_over_p32);
            const float px = ndc_x * p.inv_p00 * inv_w, py = ndc_y * p.inv_p11 * inv_w, pz = -inv_w;
            const float len = std::sqrt(px * px + py * py + pz * pz);
            const float nx = g.nx.at(x, y), ny = g.ny.at(x, y), nz = g.nz.at(x, y);
            const float facing = std::fabs(nx * px + ny * py + nz * pz) / len;
            out.at(x, y) = 0.45f * f.ao.at(x, y) + 0.55f * facing;
        }
    return out;
}

std::string json_escape(const std::string& s) {
    std::string r;
    for (char c : s) {
        if (c == '"' || c == '\\') r += '\\';
        if (static_cast<unsigned char>(c) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            r += buf;
        } else {
            r += c;
        }
    }
    return r;
}

RenderOptions parse(int argc, char** argv) {
    RenderOptions o;
    Args a(argc, argv, 1);
    while (!a.done()) {
        const std::string arg = a.next();
        if (arg == "--help" || arg == "-h") {
            render_usage();
            std::exit(0);
        } else if (arg == "--width")
            o.width = parse_int(arg, a.value(arg), 1, 65536);
        else if (arg == "--height")
            o.height = parse_int(arg, a.value(arg), 1, 65536);
        else if (arg == "--threads")
            o.threads = parse_int(arg, a.value(arg), 1, 1024);
        else if (arg == "--out")
            o.out = a.value(arg);
        else if (arg == "--repeat")
            o.repeat = parse_int(arg, a.value(arg), 1, 100000);
        else if (arg == "--json")
            o.json = true;
        else if (arg == "--samples")
            o.params.sampling.samples = parse_int(arg, a.value(arg), 1, 4096);
        else if (arg == "--radius") {
            o.params.occlusion.radius = parse_float(arg, a.value(arg), 1e-30f, 1e30f);
            o.radius_set = true;
        } else if (arg == "--bias")
            o.params.occlusion.bias = parse_float(arg, a.value(arg), 0.0f, 0.999f);
        else if (arg == "--falloff")
            o.params.occlusion.falloff_power = parse_int(arg, a.value(arg), 0, 8);
        else if (arg == "--noise")
            o.params.sampling.noise_size = parse_int(arg, a.value(arg), 1, 64);
        else if (arg == "--seed")
            o.params.sampling.seed = uint64_t(parse_int(arg, a.value(arg), 0, 2147483647));
        else if (arg == "--no-hemisphere")
            o.params.sampling.hemisphere = false;
        else if (arg == "--blur")
            o.params.blur.mode = parse_blur_mode(a.value(arg));
        else if (arg == "--blur-size")
            o.params.blur.size = parse_int(arg, a.value(arg), 0, 64);
        else if (arg == "--kernel")
            o.kernel = parse_simd_path(a.value(arg));
        else if (arg == "--check")
            o.check = a.value(arg);
        else if (arg == "--tolerance")
            o.tolerance = parse_float(arg, a.value(arg), 0.0f, 1e30f);
        else if (!arg.empty() && arg[0] == '-')
            throw Error("render: unknown option " + arg);
        else if (o.file.empty())
            o.file = arg;
        else
            throw Error("render: more than one FILE given ('" + o.file + "', '" + arg + "')");
    }
    if (o.file.empty()) throw Error("render: no FILE given (try ssao render --help)");
    if (o.tolerance && o.check.empty()) throw Error("render: --tolerance needs --check");
    return o;
}

} // namespace

void render_usage() {
    std::printf(
        "usage: ssao render FILE [options]\n\n"
        "FILE is a .view file (../shared/meshes/VIEW_FORMAT.md) or a .scene file\n"
        "(docs/scene-format.md). Writes PREFIX.depth.exr, PREFIX.normal.exr, PREFIX.ao_raw.exr,\n"
        "PREFIX.ao.exr, PREFIX.ao.png and PREFIX.shaded.png (each replaced atomically).\n\n"
        "  --width W, --height H   override the file's image size\n"
        "  --threads N             worker threads (default: all cores; 1 = serial)\n"
        "  --out PREFIX            output prefix (default: FILE's stem, in the current folder)\n"
        "  --repeat K              render K times, print the median time of each pass\n"
        "  --json                  print one JSON object (keys in README, 'ssao render --json')\n"
        "  --samples N             SSAO samples per pixel, 1..4096 (default 8)\n"
        "  --radius R              eye-space radius (default: 3%% of the scene's bounding-box "
        "diagonal)\n"
        "  --bias B                depth bias as a fraction of R (default 0.02)\n"
        "  --falloff P             occluder weight (1 - d/R)^P, 0 = binary (default 1)\n"
        "  --noise N               random-vector tile size (default 4)\n"
        "  --seed S                kernel and noise seed (default 1)\n"
        "  --no-hemisphere         sphere kernel reflected by the random vector (no normals)\n"
        "  --blur none|box|depth   blur after SSAO (default box)\n"
        "  --blur-size N           blur box side (default: the noise size)\n"
        "  --kernel scalar|sse4.1|avx2|avx512|auto   SIMD path (default auto: the widest here)\n"
        "  --check GOLDEN_PREFIX   compare each buffer with GOLDEN_PREFIX.<buffer>.exr where it\n"
        "                          exists (depth, normal, ao_raw, ao), every float bit; write\n"
        "                          PREFIX.<buffer>.diff.exr per mismatch; exit 4 on a mismatch\n"
        "                          or when none of those files exists\n"
        "  --tolerance T           with --check: accept |actual - golden| <= T per value\n");
}

int render_command(int argc, char** argv) {
    RenderOptions o = parse(argc, argv);
    Scene scene = load_scene(o.file);
    if (o.width) scene.camera.width = o.width;
    if (o.height) scene.camera.height = o.height;
    validate_camera(scene.camera);
    if (!o.radius_set) o.params.occlusion.radius = default_radius(scene.mesh);
    validate(o.params);
    const int threads = o.threads ? o.threads : hardware_threads();
    const std::string prefix = o.out.empty() ? scene.name : o.out;
    if (!o.check.empty()) golden::refuse_golden_overwrite(o.check, prefix);

    std::vector<double> raster_ms, ssao_ms, blur_ms, total_ms;
    Frame frame;
    SsaoWorkspace workspace;
    for (int r = 0; r < o.repeat; ++r) {
        render_frame(scene.mesh, scene.camera, o.params, o.kernel, threads, frame, workspace);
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
        std::printf("{\"file\": \"%s\", \"width\": %d, \"height\": %d, \"triangles\": %zu, "
                    "\"threads\": %d, \"kernel\": \"%s\", \"samples\": %d, \"radius\": %.9g, "
                    "\"bias\": %.9g, \"falloff\": %d, \"blur\": \"%s\", \"repeat\": %d,\n"
                    " \"median_ms\": {\"raster\": %.4f, \"ssao\": %.4f, \"blur\": %.4f, "
                    "\"total\": %.4f},\n"
                    " \"hashes\": {\"depth\": \"%s\", \"normal\": \"%s\", \"prim_id\": \"%s\", "
                    "\"ao_raw\": \"%s\", \"ao\": \"%s\"},\n \"outputs\": [",
                    json_escape(o.file).c_str(), g.width(), g.height(), scene.mesh.triangle_count(),
                    threads, to_string(frame.path), o.params.sampling.samples, o.params.occlusion.radius,
                    o.params.occlusion.bias, o.params.occlusion.falloff_power, to_string(o.params.blur.mode), o.repeat,
                    median(raster_ms), median(ssao_ms), median(blur_ms), median(total_ms),
                    hash_hex(h.depth).c_str(), hash_hex(h.normal).c_str(),
                    hash_hex(h.prim_id).c_str(), hash_hex(h.ao_raw).c_str(),
                    hash_hex(h.ao).c_str());
        for (size_t i = 0; i < outputs.size(); ++i)
            std::printf("%s\"%s\"", i ? ", " : "", json_escape(outputs[i]).c_str());
        std::printf("]}\n");
    } else {
        std::printf("%s: %dx%d, %zu triangles, %d thread%s, kernel %s, %d samples, radius %g, "
                    "blur %s\n",
                    o.file.c_str(), g.width(), g.height(), scene.mesh.triangle_count(), threads,
                    threads == 1 ? "" : "s", to_string(frame.path), o.params.sampling.samples,
                    o.params.occlusion.radius, to_string(o.params.blur.mode));
        std::printf("median of %d: raster %.2f ms, ssao %.2f ms, blur %.2f ms, total %.2f ms\n",
                    o.repeat, median(raster_ms), median(ssao_ms), median(blur_ms),
                    median(total_ms));
        std::printf("wrote %s.{depth,normal,ao_raw,ao}.exr and %s.{ao,shaded}.png\n",
                    prefix.c_str(), prefix.c_str());
    }
    return o.check.empty() ? 0 : golden::check_frame(frame, o.check, prefix, o.tolerance);
}

} // namespace ssao::cli
