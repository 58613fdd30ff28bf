// ssao_golden: the project's own golden tests. Renders every case of the table below with its
// pinned SSAO parameters and compares the project hash of each raw buffer with
// tests/golden/expected.txt. `--update` (scripts/update-golden.sh) is the only way that file and
// the preview PNGs beside it change. Usage: ssao_golden --help.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>

#include <OpenImageIO/imageio.h>

#include "ssao/ao/pipeline.h"
#include "ssao/core/parallel.h"
#include "ssao/options/cli.h"
#include "ssao/scenes/scene.h"
#include "ssao/tool/check_command.h"
#include "ssao/tool/golden_check.h"
#include "ssao/tool/image_io.h"

namespace fs = std::filesystem;
using namespace ssao;
using namespace ssao::golden;

namespace {

// ---------------------------------------------------------------------------------------------
// The cases. Every SSAO parameter is pinned here, never taken from the tool's defaults, so that a
// change of a default cannot change (or silently re-bless) a golden.

struct Case {
    std::string name;
    std::string source; // "shared/..." is ../shared beside the checkout, anything else the repo
    int width, height;
    SsaoParams params; // blur = box; the depth blur runs on the same raw AO
    bool reduced;      // in the reduced set that the extra matrix builds run
};

SsaoParams pin(int samples, float radius, float bias, int falloff_power, int noise_size,
               uint64_t seed, bool hemisphere, int blur_size, float blur_depth_tolerance) {
    SsaoParams p;
    // Structured bindings name every field: when a parameter group gains or loses one, this stops
    // compiling, so that no new parameter can enter the goldens at a default nobody chose here.
    auto& [p_method, p_occlusion, p_sampling, p_horizon, p_blur] = p;
    auto& [p_radius, p_bias, p_falloff] = p_occlusion;
    auto& [p_samples, p_noise, p_seed, p_hemisphere] = p_sampling;
    auto& [p_blur_mode, p_blur_size, p_tolerance, p_plane_tolerance] = p_blur;
    p_method = AoMethod::seed;
    p_horizon = HorizonSampling{}; // read by the horizon method only
    p_samples = samples;
    p_radius = radius;
    p_bias = bias;
    p_falloff = falloff_power;
    p_noise = noise_size;
    p_seed = seed;
    p_hemisphere = hemisphere;
    p_blur_mode = BlurMode::box;
    p_blur_size = blur_size;
    p_tolerance = blur_depth_tolerance;
    p_plane_tolerance = 0.003f; // every seed case (the plane-aware buffer's only parameter)
    return p;
}

// The horizon method's cases: the same structured bindings, the seed method's group at its
// defaults (it is not read).
SsaoParams pin_horizon(int slices, int steps, int spacing_power, uint64_t seed, float radius,
                       float bias, int falloff_power, int blur_size, float blur_depth_tolerance,
                       float blur_plane_tolerance, float thickness = 0.0f, float lod_pixels = 0.0f,
                       int resolution = 1) {
    SsaoParams p;
    auto& [p_method, p_occlusion, p_sampling, p_horizon, p_blur] = p;
    auto& [p_radius, p_bias, p_falloff] = p_occlusion;
    auto& [p_slices, p_steps, p_spacing, p_seed, p_thickness, p_lod, p_resolution] = p_horizon;
    auto& [p_blur_mode, p_blur_size, p_tolerance, p_plane_tolerance] = p_blur;
    p_method = AoMethod::horizon;
    p_sampling = SeedSampling{}; // read by the seed method only
    p_radius = radius;
    p_bias = bias;
    p_falloff = falloff_power;
    p_slices = slices;
    p_steps = steps;
    p_spacing = spacing_power;
    p_seed = seed;
    p_thickness = thickness;
    p_lod = lod_pixels;
    p_resolution = resolution;
    p_blur_mode = BlurMode::box;
    p_blur_size = blur_size;
    p_tolerance = blur_depth_tolerance;
    p_plane_tolerance = blur_plane_tolerance;
    return p;
}

// Radii are 5 to 10 % of each scene's bounding-box diagonal (the tool's default is 3 %), so that
// the occlusion reads in the small previews and few values are exactly 1; the other parameters vary
// from case to case so that every kernel branch (hemisphere and sphere kernels, binary and
// power falloffs, odd noise and blur sizes, odd image sizes for the SIMD tails) is pinned.
const std::vector<Case>& all_cases() {
    static const std::vector<Case> cases = {
        {"sponza", "shared/meshes/sponza.view", 640, 360,
         pin(16, 2.0f, 0.02f, 1, 4, 1, true, 4, 0.05f), false},
        {"bun_zipper", "shared/meshes/bun_zipper.view", 640, 360,
         pin(24, 0.015f, 0.03f, 2, 4, 7, true, 0, 0.05f), false},
        {"CornellBox-Original", "shared/meshes/CornellBox-Original.view", 640, 360,
         pin(32, 0.25f, 0.01f, 0, 5, 3, false, 5, 0.1f), true},
        {"ogre", "shared/meshes/ogre.view", 640, 360, pin(12, 3.0f, 0.02f, 1, 4, 2, true, 3, 0.02f),
         false},
        {"teapot", "shared/meshes/teapot.view", 640, 360,
         pin(16, 0.8f, 0.05f, 3, 8, 11, true, 8, 0.05f), true},
        // The full 1280x720 once: the bundled default scene at its own size.
        {"default", "scenes/data/default.scene", 1280, 720,
         pin(16, 1.0f, 0.02f, 1, 4, 1, true, 4, 0.05f), false},
        {"builtin_stairs", "tests/golden/views/stairs.view", 333, 187,
         pin(16, 0.25f, 0.02f, 1, 4, 5, true, 4, 0.05f), true},
        {"builtin_box_inside", "tests/golden/views/box_inside.view", 320, 180,
         pin(20, 0.2f, 0.02f, 2, 6, 9, false, 6, 0.05f), true},
        // The horizon method: quadratic and linear spacing, every falloff kind, odd sizes.
        {"horizon_sponza", "shared/meshes/sponza.view", 640, 360,
         pin_horizon(2, 8, 2, 1, 2.0f, 0.02f, 1, 4, 0.05f, 0.003f), false},
        {"horizon_default", "scenes/data/default.scene", 640, 360,
         pin_horizon(3, 6, 1, 5, 1.0f, 0.02f, 2, 3, 0.05f, 0.01f), false},
        {"horizon_box_inside", "tests/golden/views/box_inside.view", 333, 187,
         pin_horizon(1, 5, 2, 3, 0.2f, 0.0f, 0, 0, 0.1f, 0.002f), true},
        {"horizon_thin_ogre", "shared/meshes/ogre.view", 320, 180,
         pin_horizon(2, 12, 2, 9, 3.0f, 0.02f, 1, 3, 0.05f, 0.003f, 0.25f), true},
        // Coarse fetches from 4 pixels on (levels 1..5 all reached at this radius).
        {"horizon_lod_sponza", "shared/meshes/sponza.view", 480, 270,
         pin_horizon(3, 10, 2, 4, 2.0f, 0.02f, 1, 3, 0.05f, 0.003f, 0.0f, 4.0f), true},
        // Slices marched on 2x2 blocks, an odd size (a grid of 201 x 113 with a half block at
        // the right and top), coarse fetches from 8 pixels.
        {"horizon_blocks_ogre", "shared/meshes/ogre.view", 401, 225,
         pin_horizon(3, 8, 2, 6, 3.0f, 0.02f, 1, 3, 0.05f, 0.003f, 0.0f, 8.0f, 2), true},
    };
    return cases;
}

fs::path source_dir() {
    return SSAO_SOURCE_DIR;
}
fs::path shared_dir() {
    if (const char* env = std::getenv("SSAO_SHARED_DIR")) return env;
    return SSAO_SHARED_DIR;
}
fs::path resolve(const std::string& source) {
    const std::string shared = "shared/";
    if (source.compare(0, shared.size(), shared) == 0)
        return shared_dir() / source.substr(shared.size());
    return source_dir() / source;
}

std::string params_text(const SsaoParams& p) {
    char buf[512];
    if (p.method == AoMethod::horizon) {
        std::snprintf(buf, sizeof buf,
                      "method=horizon slices=%d steps=%d spacing_power=%d seed=%llu radius=%.9g "
                      "bias=%.9g falloff_power=%d blur_size=%d blur_depth_tolerance=%.9g "
                      "blur_plane_tolerance=%.9g thickness=%.9g lod_pixels=%.9g",
                      p.horizon.slices, p.horizon.steps, p.horizon.spacing_power,
                      (unsigned long long)p.horizon.seed, double(p.occlusion.radius),
                      double(p.occlusion.bias), p.occlusion.falloff_power, p.blur.size,
                      double(p.blur.depth_tolerance), double(p.blur.plane_tolerance),
                      double(p.horizon.thickness), double(p.horizon.lod_pixels));
        std::string text = buf;
        if (p.horizon.resolution != 1)
            text += " resolution=" + std::to_string(p.horizon.resolution);
        return text;
    }
    std::snprintf(buf, sizeof buf,
                  "samples=%d radius=%.9g bias=%.9g falloff_power=%d noise_size=%d seed=%llu "
                  "hemisphere=%s blur_size=%d blur_depth_tolerance=%.9g",
                  p.sampling.samples, double(p.occlusion.radius), double(p.occlusion.bias),
                  p.occlusion.falloff_power, p.sampling.noise_size,
                  (unsigned long long)p.sampling.seed, p.sampling.hemisphere ? "true" : "false",
                  p.blur.size, double(p.blur.depth_tolerance));
    return buf;
}

// ---------------------------------------------------------------------------------------------
// Rendering one case in one cell of the matrix.

// A cell: the thread count and the kernel path (render_frame runs the SSAO kernels and the
// rasterizer's tile kernel of the path's ISA, the baseline tile kernel for scalar: SSE4.1 on
// x86-64, NEON on aarch64).
struct Cell {
    int threads;
    SimdPath kernel;
    std::string name() const {
        return std::string(to_string(kernel)) + "-t" + std::to_string(threads);
    }
};
const Cell kReferenceCell{1, SimdPath::scalar};

// One buffer: float channels, or the primitive ids.
struct Buffer {
    std::string name;
    const FloatPlane* channels[3] = {nullptr, nullptr, nullptr};
    int count = 0;
    const Plane<uint32_t>* ids = nullptr;
    uint64_t hash() const { return ids ? hash_plane(*ids) : hash_planes(channels, count); }
};

struct Render {
    Camera camera;
    Frame frame;
    FloatPlane ao_depth, ao_plane;
    std::vector<Buffer> buffers() const {
        std::vector<Buffer> b(7);
        b[0].name = "depth", b[0].channels[0] = &frame.gbuffer.depth, b[0].count = 1;
        b[1].name = "normal", b[1].count = 3;
        b[1].channels[0] = &frame.gbuffer.nx, b[1].channels[1] = &frame.gbuffer.ny;
        b[1].channels[2] = &frame.gbuffer.nz;
        b[2].name = "prim_id", b[2].ids = &frame.gbuffer.prim_id;
        b[3].name = "ao_raw", b[3].channels[0] = &frame.ao_raw, b[3].count = 1;
        b[4].name = "ao_box", b[4].channels[0] = &frame.ao, b[4].count = 1;
        b[5].name = "ao_depth", b[5].channels[0] = &ao_depth, b[5].count = 1;
        b[6].name = "ao_plane", b[6].channels[0] = &ao_plane, b[6].count = 1;
        return b;
    }
};

// Renders into `r`, reusing its buffers and `workspace` when the size matches (as the tool's
// --repeat and the benchmarks do): repeated renders must not see what the previous one left.
void render_into(const Scene& scene, const Case& c, const Cell& cell, Render& r,
                 SsaoWorkspace& workspace, bool moved_camera = false) {
    r.camera = scene.camera;
    if (moved_camera) r.camera.eye = 0.5f * (r.camera.eye + r.camera.target); // a closer view
    r.camera.width = c.width;
    r.camera.height = c.height;
    render_frame(scene.mesh, r.camera, c.params, cell.kernel, cell.threads, r.frame, workspace);
    SsaoParams depth_blur = c.params;
    depth_blur.blur.mode = BlurMode::depth;
    blur_ao(r.frame.ao_raw, r.frame.gbuffer, make_projection(projection_matrix(r.camera)),
            depth_blur, r.frame.path, cell.threads, r.ao_depth, workspace);
    SsaoParams plane_blur = c.params;
    plane_blur.blur.mode = BlurMode::plane;
    blur_ao(r.frame.ao_raw, r.frame.gbuffer, make_projection(projection_matrix(r.camera)),
            plane_blur, r.frame.path, cell.threads, r.ao_plane, workspace);
}

Render render(const Scene& scene, const Case& c, const Cell& cell) {
    Render r;
    SsaoWorkspace workspace;
    render_into(scene, c, cell, r, workspace);
    return r;
}

// ---------------------------------------------------------------------------------------------
// The expectation file: "case NAME" then "  key value" lines; '#' lines are comments.

using Entry = std::map<std::string, std::string>;
using Expectations = std::map<std::string, Entry>;

const char* const kHeader =
    "# Golden expectations of tests/golden/ssao_golden.cpp: for every case its inputs and the\n"
    "# project hash (README, \"hash\") of each raw buffer: depth, normal (x, y, z), prim_id,\n"
    "# raw AO, AO after the box blur, the depth-aware and the plane-aware blur. Every thread\n"
    "# count, SIMD path and supported compiler must give exactly these. Written by\n"
    "# scripts/update-golden.sh (ssao_golden --update); review its diff, never edit by hand.\n";

Entry entry_of(const Case& c, const Render& r) {
    Entry e;
    e["source"] = c.source;
    e["size"] = std::to_string(c.width) + "x" + std::to_string(c.height);
    e["params"] = params_text(c.params);
    for (const Buffer& b : r.buffers()) e[b.name] = hash_hex(b.hash());
    return e;
}

const char* const kKeyOrder[] = {"source",  "size",   "params", "depth",    "normal",
                                 "prim_id", "ao_raw", "ao_box", "ao_depth", "ao_plane"};

std::string expectations_text(const std::vector<std::pair<std::string, Entry>>& entries) {
    std::string s = kHeader;
    for (const auto& [name, e] : entries) {
        s += "\ncase " + name + "\n";
        for (const char* k : kKeyOrder) {
            std::string key = k;
            key.resize(9, ' ');
            s += "  " + key + e.at(k) + "\n";
        }
    }
    return s;
}

Expectations read_expectations(const fs::path& path) {
    std::ifstream in(path);
    if (!in) throw Error("cannot read " + path.string() + " (run scripts/update-golden.sh)");
    Expectations x;
    Entry* current = nullptr;
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream ls(line);
        std::string key, value;
        ls >> key;
        std::getline(ls >> std::ws, value);
        if (line.compare(0, 5, "case ") == 0) {
            if (x.count(value))
                throw Error(path.string() + ":" + std::to_string(n) + ": case " + value + " twice");
            current = &x[value];
        } else if (current && line[0] == ' ' && !key.empty()) {
            (*current)[key] = value;
        } else {
            throw Error(path.string() + ":" + std::to_string(n) + ": unexpected line '" + line +
                        "'");
        }
    }
    return x;
}

void write_file_atomically(const fs::path& path, const std::string& text) {
    const fs::path tmp = path.string() + ".tmp-" + std::to_string(::getpid());
    {
        std::ofstream out(tmp, std::ios::binary);
        out << text;
        if (!out.flush()) throw Error("cannot write " + tmp.string());
    }
    fs::rename(tmp, path);
}

// ---------------------------------------------------------------------------------------------
// Previews: small 8-bit PNGs to look at. Each preview pixel is the mean of an F x F block of a
// per-pixel visualization (summed in double in a fixed order, so the bytes are reproducible);
// F brings the width down to at most 160. Also the coarse fallback when a failure has no exact
// expected buffer to compare with.

struct Preview {
    int width = 0, height = 0, channels = 0, factor = 1;
    std::vector<unsigned char> pixels; // top row first, channels interleaved
};

Preview make_preview(const Buffer& b, const Camera& cam) {
    const int w = b.ids ? b.ids->width() : b.channels[0]->width();
    const int h = b.ids ? b.ids->height() : b.channels[0]->height();
    Preview p;
    p.factor = (w + 159) / 160;
    p.width = (w + p.factor - 1) / p.factor;
    p.height = (h + p.factor - 1) / p.factor;
    p.channels = b.count;
    // Depth: linear eye depth (GL window depth to eye z), near = white, far = dark, normalized
    // over the foreground; the background is black.
    const double n = cam.near, f = cam.far;
    auto eye_z = [&](double d) { return 2.0 * n * f / (f + n - (2.0 * d - 1.0) * (f - n)); };
    double zmin = 1e300, zmax = -1e300;
    if (b.name == "depth")
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                if (const float d = b.channels[0]->at(x, y); d < 1.0f) {
                    zmin = std::min(zmin, eye_z(d));
                    zmax = std::max(zmax, eye_z(d));
                }
    auto visual = [&](int c, int x, int row) -> double {
        const float v = b.channels[c]->at(x, row);
        double u;
        if (b.name == "depth")
            u = v < 1.0f ? 1.0 - 0.8 * (eye_z(v) - zmin) / std::max(zmax - zmin, 1e-30) : 0.0;
        else if (b.name == "normal")
            u = 0.5 * double(v) + 0.5;
        else
            u = v;
        return u > 0.0 ? (u < 1.0 ? u : 1.0) : 0.0; // NaN maps to 0
    };
    p.pixels.resize(size_t(p.width) * p.height * p.channels);
    for (int py = 0; py < p.height; ++py)
        for (int px = 0; px < p.width; ++px)
            for (int c = 0; c < p.channels; ++c) {
                double sum = 0;
                int count = 0;
                for (int y = py * p.factor; y < std::min(h, (py + 1) * p.factor); ++y)
                    for (int x = px * p.factor; x < std::min(w, (px + 1) * p.factor); ++x, ++count)
                        sum += visual(c, x, h - 1 - y);
                p.pixels[(size_t(py) * p.width + px) * p.channels + c] =
                    (unsigned char)std::floor(sum / count * 255.0 + 0.5);
            }
    return p;
}

void write_preview(const fs::path& path, const Preview& p) {
    const fs::path tmp =
        path.parent_path() / (path.stem().string() + ".tmp-" + std::to_string(::getpid()) + ".png");
    auto out = OIIO::ImageOutput::create(path.string());
    OIIO::ImageSpec spec(p.width, p.height, p.channels, OIIO::TypeDesc::UINT8);
    if (!out || !out->open(tmp.string(), spec) ||
        !out->write_image(OIIO::TypeDesc::UINT8, p.pixels.data()) || !out->close())
        throw Error("cannot write " + path.string() + ": " + OIIO::geterror());
    fs::rename(tmp, path);
}

std::optional<Preview> read_preview(const fs::path& path) {
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) return std::nullopt;
    Preview p;
    p.width = in->spec().width, p.height = in->spec().height, p.channels = in->spec().nchannels;
    p.pixels.resize(size_t(p.width) * p.height * p.channels);
    if (!in->read_image(0, 0, 0, p.channels, OIIO::TypeDesc::UINT8, p.pixels.data()))
        return std::nullopt;
    return p;
}

// Preview channels as planes (row 0 at the bottom, like every Plane): 8-bit codes for the exact
// comparison, code / 255 for the difference image.
std::vector<Plane<uint32_t>> code_planes(const Preview& p) {
    std::vector<Plane<uint32_t>> planes;
    for (int c = 0; c < p.channels; ++c) {
        planes.emplace_back(p.width, p.height, 0u);
        for (int y = 0; y < p.height; ++y)
            for (int x = 0; x < p.width; ++x)
                planes.back().at(x, p.height - 1 - y) =
                    p.pixels[(size_t(y) * p.width + x) * p.channels + c];
    }
    return planes;
}
std::vector<FloatPlane> unit_planes(const Preview& p) {
    std::vector<FloatPlane> planes;
    for (const Plane<uint32_t>& codes : code_planes(p)) {
        planes.emplace_back(p.width, p.height, 0.0f);
        for (int y = 0; y < p.height; ++y)
            for (int x = 0; x < p.width; ++x)
                planes.back().at(x, y) = float(codes.at(x, y)) / 255.0f;
    }
    return planes;
}

// Primitive ids as floats for pictures and difference images (exact up to 2^24 triangles; no
// primitive is -1).
FloatPlane ids_as_floats(const Plane<uint32_t>& ids) {
    FloatPlane f(ids.width(), ids.height(), 0.0f);
    for (int y = 0; y < ids.height(); ++y)
        for (int x = 0; x < ids.width(); ++x)
            f.at(x, y) = ids.at(x, y) == kNoPrimitive ? -1.0f : float(ids.at(x, y));
    return f;
}

// ---------------------------------------------------------------------------------------------
// Reporting a mismatch: the actual buffer (EXR, and a PNG to look at), a difference image
// (ImageBufAlgo::absdiff) against the best expected image available, the first differing pixel
// and the largest difference.

struct Options {
    enum class Mode { check, matrix, update, repeat, dump, perturb, pixel } mode = Mode::check;
    std::set<std::string> only; // --cases
    bool reduced = false;       // --set reduced
    std::optional<int> threads;
    SimdPath simd = SimdPath::automatic;
    int repeat = 0;
    fs::path golden_dir = fs::path(SSAO_SOURCE_DIR) / "tests" / "golden";
    fs::path output_dir = SSAO_GOLDEN_OUTPUT_DIR;
    fs::path expected_dir; // --expected-dir: buffers from --dump of a known-good build
    fs::path dump_dir;
    std::optional<std::pair<int, int>> inject; // --inject-fault X,Y (self-test of the reports)
    std::vector<std::string> helper_args;      // --perturb, --pixel
};

void report_mismatch(const Options& o, const Case& c, const Cell& cell, const Render& actual,
                     const Buffer& b, uint64_t golden_hash, const Render* reference) {
    fs::create_directories(o.output_dir);
    const std::string stem = c.name + "." + cell.name() + "." + b.name;
    std::printf("  MISMATCH %s %s: hash %s, expected %s\n", c.name.c_str(), b.name.c_str(),
                hash_hex(b.hash()).c_str(), hash_hex(golden_hash).c_str());
    FloatPlane ids;
    const FloatPlane* channels[3] = {b.channels[0], b.channels[1], b.channels[2]};
    int count = b.count;
    if (b.ids) ids = ids_as_floats(*b.ids), channels[0] = &ids, count = 1;
    const fs::path actual_exr = o.output_dir / (stem + ".actual.exr");
    io::write_exr(actual_exr, channels, count);
    if (b.ids) { // primitive ids have no preview (make_preview draws float channels)
        std::printf("    wrote %s\n", actual_exr.c_str());
    } else {
        const fs::path actual_png = o.output_dir / (stem + ".actual.png");
        write_preview(actual_png, make_preview(b, actual.camera));
        std::printf("    wrote %s and %s\n", actual_exr.c_str(), actual_png.c_str());
    }

    // 1. An exact expected buffer: the reference cell's render, when it has the golden hash (a
    // thread count or SIMD path that disagrees), or a dump of a known-good build.
    const Buffer* exact = nullptr;
    std::vector<Buffer> ref_buffers;
    if (reference) ref_buffers = reference->buffers();
    for (const Buffer& r : ref_buffers)
        if (r.name == b.name && r.hash() == golden_hash) exact = &r;
    FloatPlane loaded[3];
    Buffer from_dump;
    const char* exact_from = "the reference cell (scalar, 1 thread), which has the golden hash";
    if (!exact && !o.expected_dir.empty() && !b.ids) {
        const fs::path file = o.expected_dir / (c.name + "." + b.name + ".exr");
        if (fs::exists(file)) {
            const int n = io::read_exr(file, loaded, 3);
            from_dump.name = b.name, from_dump.count = n;
            for (int k = 0; k < n; ++k) from_dump.channels[k] = &loaded[k];
            // The hash does not cover the size: a file of another shape is never the expectation.
            const bool same_shape = n == b.count && loaded[0].width() == b.channels[0]->width() &&
                                    loaded[0].height() == b.channels[0]->height();
            if (same_shape && from_dump.hash() == golden_hash) {
                exact = &from_dump;
                exact_from = "--expected-dir, whose file has the golden hash";
            } else if (same_shape) {
                // Not the expectation, but another build's output: where this build differs from
                // it, or that this build renders it exactly and only the expected hash differs.
                const ImageDiff d = compare_images(b.channels, from_dump.channels, b.count);
                std::printf("    %s has hash %s, not the golden hash; against it: %s\n",
                            file.c_str(), hash_hex(from_dump.hash()).c_str(), describe(d).c_str());
                if (d.equal()) {
                    std::printf("    this build renders that file bit for bit: the expected hash "
                                "differs from both builds' output\n");
                    return;
                }
            } else {
                std::printf("    %s has another shape, not used\n", file.c_str());
            }
        }
    }
    if (exact) {
        const ImageDiff d = b.ids ? compare_images(*b.ids, *exact->ids)
                                  : compare_images(b.channels, exact->channels, b.count);
        FloatPlane exact_ids;
        const FloatPlane* expected[3] = {exact->channels[0], exact->channels[1],
                                         exact->channels[2]};
        if (b.ids) exact_ids = ids_as_floats(*exact->ids), expected[0] = &exact_ids;
        const fs::path diff = o.output_dir / (stem + ".diff.exr");
        write_difference_exr(diff, channels, expected, count);
        std::printf("    against %s: %s\n    wrote %s\n", exact_from, describe(d).c_str(),
                    diff.c_str());
        return;
    }

    // 2. Only the hash and the preview are committed: compare the previews.
    std::printf("    no exact expected buffer: the reference cell differs as well, so the output "
                "itself changed (or the expectation)\n");
    const fs::path committed = o.golden_dir / "png" / (c.name + "." + b.name + ".png");
    const std::optional<Preview> expected = b.ids ? std::nullopt : read_preview(committed);
    if (!expected) {
        std::printf("    no preview %s to compare with\n", committed.c_str());
    } else {
        const Preview now = make_preview(b, actual.camera);
        if (now.width != expected->width || now.height != expected->height ||
            now.channels != expected->channels) {
            std::printf("    preview %s has another size\n", committed.c_str());
        } else {
            const std::vector<Plane<uint32_t>> ca = code_planes(now), ce = code_planes(*expected);
            std::vector<const Plane<uint32_t>*> pa, pe;
            for (int k = 0; k < now.channels; ++k) pa.push_back(&ca[k]), pe.push_back(&ce[k]);
            const ImageDiff d = compare_images(pa.data(), pe.data(), now.channels);
            if (d.equal()) {
                std::printf("    the preview (1/%d scale, 8 bits) is unchanged: the change is "
                            "below its resolution\n",
                            now.factor);
            } else {
                const std::vector<FloatPlane> ua = unit_planes(now), ue = unit_planes(*expected);
                std::vector<const FloatPlane*> fa, fe;
                for (int k = 0; k < now.channels; ++k) fa.push_back(&ua[k]), fe.push_back(&ue[k]);
                const fs::path diff = o.output_dir / (stem + ".preview-diff.exr");
                write_difference_exr(diff, fa.data(), fe.data(), now.channels);
                std::printf("    against the committed preview (1/%d scale, 8-bit codes): %s; "
                            "the first differing preview pixel covers image pixels x %d..%d, "
                            "y %d..%d\n    wrote %s\n",
                            now.factor, describe(d).c_str(), d.first_x * now.factor,
                            d.first_x * now.factor + now.factor - 1, d.first_y * now.factor,
                            d.first_y * now.factor + now.factor - 1, diff.c_str());
            }
        }
    }
    if (!b.ids) // --dump writes the float buffers only
        std::printf("    for an exact difference image: build a known-good commit, run its "
                    "'ssao_golden --dump DIR', then rerun this with '--expected-dir DIR'\n");
}

// ---------------------------------------------------------------------------------------------

// The command line; false when --help was given.
bool parse(int argc, char** argv, Options& o) {
    CLI::App app("The project's golden tests: renders every case of tests/golden/ssao_golden.cpp "
                 "with its pinned SSAO parameters and compares the project hash of each raw "
                 "buffer with tests/golden/expected.txt. Without a mode: every case once, "
                 "compared with the expectations.",
                 "ssao_golden");
    options::configure(app);
    bool matrix = false, update = false;
    int repeat = 0;
    std::string dump;
    std::vector<std::string> perturb, pixel;
    const std::vector<CLI::Option*> modes = {
        app.add_flag("--matrix", matrix,
                     "every case in every cell: threads 1, 2, 3, 8 x SIMD paths scalar, sse4.1, "
                     "avx2, avx512, neon (those this CPU runs), each SSAO path with the "
                     "rasterizer's tile kernel of its ISA"),
        options::add_number(app, "--repeat", repeat, options::Bounds<int>{2, 100000}, "N",
                            "render each case N times in one process; all renders must give the "
                            "same bytes, and the golden hashes",
                            ""),
        app.add_flag("--update", update,
                     "rewrite tests/golden/expected.txt and tests/golden/png/ (use "
                     "scripts/update-golden.sh)"),
        app.add_option("--dump", dump, "write each case's float buffers to DIR/CASE.BUFFER.exr")
            ->type_name("DIR"),
        app.add_option("--perturb", perturb,
                       "copy IN with D added to channel 0 at image pixel (X, Y), top row first; "
                       "print the copy's project hash (for the tests of 'ssao render --check')")
            ->expected(5)
            ->option_text("IN OUT X Y D"),
        app.add_option("--pixel", pixel,
                       "print channel 0 of FILE at image pixel (X, Y), top row first")
            ->expected(3)
            ->option_text("FILE X Y"),
    };
    for (CLI::Option* m : modes) m->group("Modes (one at most)");
    std::vector<std::string> cases;
    app.add_option("--cases", cases, "only these cases")->delimiter(',')->option_text("A,B");
    options::add_value_option(
        app, "--set", "SET",
        [](const std::string& s) {
            return s == "reduced" || s == "full" ? std::string()
                                                 : "'" + s + "' is not reduced or full";
        },
        [&o](const std::string& s) { o.reduced = s == "reduced"; },
        options::describe("the case set", "reduced|full", "full"));
    int threads = 0;
    CLI::Option* threads_opt = options::add_threads_option(
        app, threads, "threads of the check and repeat modes", "all cores");
    options::add_simd_option(app, o.simd, "SIMD path of the check and repeat modes");
    std::string golden_dir = o.golden_dir.string(), output_dir = o.output_dir.string(),
                expected_dir;
    app.add_option("--golden-dir", golden_dir, "the expectations")
        ->type_name("DIR")
        ->description(options::describe("the expectations", "", golden_dir));
    app.add_option("--output-dir", output_dir, "")
        ->type_name("DIR")
        ->description(options::describe("where mismatches write images", "", output_dir));
    app.add_option("--expected-dir", expected_dir,
                   "exact expected buffers from --dump, for difference images")
        ->type_name("DIR");
    const options::Bounds<int> pixel_bounds{0, 65535};
    options::add_value_option(
        app, "--inject-fault", "X,Y",
        [pixel_bounds](const std::string& s) {
            const size_t comma = s.find(',');
            if (comma == std::string::npos) return "'" + s + "' is not X,Y";
            std::string why = options::check_number(s.substr(0, comma), pixel_bounds, "X");
            return why.empty() ? options::check_number(s.substr(comma + 1), pixel_bounds, "Y")
                               : why;
        },
        [&o, pixel_bounds](const std::string& s) {
            const size_t comma = s.find(',');
            o.inject = {options::parse_number("X", s.substr(0, comma), pixel_bounds),
                        options::parse_number("Y", s.substr(comma + 1), pixel_bounds)};
        },
        "flip the last bit of ao_raw at image pixel (X, Y) in every cell but the reference "
        "(a self-test of the failure reports)");
    if (!options::parse(app, argc, argv)) return false;

    std::string given;
    for (CLI::Option* m : modes)
        if (m->count()) given += (given.empty() ? "" : " and ") + m->get_name();
    if (given.find(" and ") != std::string::npos) throw Error(given + ": one mode at most");
    if (matrix) o.mode = Options::Mode::matrix;
    if (update) o.mode = Options::Mode::update;
    if (repeat) o.mode = Options::Mode::repeat, o.repeat = repeat;
    if (!dump.empty()) o.mode = Options::Mode::dump, o.dump_dir = dump;
    if (!perturb.empty()) o.mode = Options::Mode::perturb, o.helper_args = perturb;
    if (!pixel.empty()) o.mode = Options::Mode::pixel, o.helper_args = pixel;
    o.only.insert(cases.begin(), cases.end());
    if (threads_opt->count()) o.threads = threads;
    o.golden_dir = golden_dir;
    o.output_dir = output_dir;
    o.expected_dir = expected_dir;
    return true;
}

std::vector<Case> selected_cases(const Options& o) {
    std::vector<Case> out;
    for (const Case& c : all_cases())
        if ((o.only.empty() || o.only.count(c.name)) && (!o.reduced || c.reduced)) out.push_back(c);
    for (const std::string& name : o.only)
        if (std::none_of(all_cases().begin(), all_cases().end(),
                         [&](const Case& c) { return c.name == name; }))
            throw Error("--cases: no case " + name);
    return out;
}

// "for each mesh in ../shared/meshes": a .view file there without a case fails the full run.
std::vector<std::string> shared_views_without_case() {
    std::vector<std::string> missing;
    const fs::path dir = shared_dir() / "meshes";
    if (!fs::is_directory(dir)) throw Error(dir.string() + " is missing (CI lays ../shared)");
    for (const fs::directory_entry& f : fs::directory_iterator(dir)) {
        if (f.path().extension() != ".view") continue;
        const std::string source = "shared/meshes/" + f.path().filename().string();
        if (std::none_of(all_cases().begin(), all_cases().end(),
                         [&](const Case& c) { return c.source == source; }))
            missing.push_back(source);
    }
    std::sort(missing.begin(), missing.end());
    return missing;
}

// Each SSAO path is paired with the rasterizer's tile kernel of the same ISA (the scalar SSAO
// path with the baseline, SSE4.1 or NEON): the G-buffer is checked in every cell, so every tile
// kernel meets every thread count, and every SSAO path gets the G-buffer all tile kernels agree on.
std::vector<Cell> matrix_cells() {
    std::vector<Cell> cells;
    std::printf("matrix kernels (ssao path/raster tile kernel):");
    const SimdPath kernels[] = {SimdPath::scalar, SimdPath::sse41, SimdPath::avx2, SimdPath::avx512,
                                SimdPath::neon};
    for (SimdPath k : kernels)
        if (simd_path_supported(k)) {
            std::printf(" %s/%s", to_string(k), to_string(resolve_raster_path(k)));
            for (int t : {1, 2, 3, 8}) cells.push_back({t, k});
        } else {
            std::printf(" (%s: not on this CPU)", to_string(k));
        }
    std::printf("; threads 1 2 3 8\n");
    return cells;
}

uint64_t golden_hash(const Case& c, const Entry& e, const std::string& buffer) {
    const auto it = e.find(buffer);
    unsigned long long h = 0;
    char rest = 0;
    if (it == e.end() || it->second.size() != 16 ||
        std::sscanf(it->second.c_str(), "%16llx%c", &h, &rest) != 1)
        throw Error("expected.txt: case " + c.name + " has no valid " + buffer + " hash");
    return h;
}

// Test hook for the failure reports: flips the lowest bit of one raw AO value.
void inject_fault(const Options& o, Render& r) {
    FloatPlane& ao = r.frame.ao_raw;
    const auto [x, y] = *o.inject;
    if (x >= ao.width() || y >= ao.height()) throw Error("--inject-fault outside the image");
    float& v = ao.at(x, ao.height() - 1 - y);
    uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    bits ^= 1u;
    std::memcpy(&v, &bits, sizeof bits);
}

// The inputs recorded beside the hashes; they must match what the table above pins.
bool inputs_match(const Case& c, const Entry& e) {
    const Entry inputs = {{"source", c.source},
                          {"size", std::to_string(c.width) + "x" + std::to_string(c.height)},
                          {"params", params_text(c.params)}};
    bool ok = true;
    for (const auto& [k, v] : inputs)
        if (!e.count(k) || e.at(k) != v) {
            std::printf("FAIL %s: %s is '%s' in the test but '%s' in expected.txt: the pinned "
                        "inputs changed (run scripts/update-golden.sh and review)\n",
                        c.name.c_str(), k.c_str(), v.c_str(), e.count(k) ? e.at(k).c_str() : "");
            ok = false;
        }
    return ok;
}

bool is_reference(const Cell& cell) {
    return cell.threads == kReferenceCell.threads && cell.kernel == kReferenceCell.kernel;
}

// Checks one case in every cell; returns the number of failures (mismatching buffers, repeats
// that differ).
int check_case(const Options& o, const Case& c, const Entry& e, const std::vector<Cell>& cells,
               int repeats, int& renders) {
    const Scene scene = load_scene(resolve(c.source));
    std::optional<Render> reference;
    int bad = 0;
    for (const Cell& cell : cells) {
        Render r = render(scene, c, cell);
        ++renders;
        if (o.inject && !is_reference(cell)) inject_fault(o, r);
        const std::vector<Buffer> buffers = r.buffers();
        std::vector<std::pair<const Buffer*, uint64_t>> mismatches;
        for (const Buffer& b : buffers)
            if (const uint64_t g = golden_hash(c, e, b.name); b.hash() != g)
                mismatches.emplace_back(&b, g);
        if (!mismatches.empty()) {
            std::printf("  %s in cell %s (ssao kernel %s, raster %s):\n", c.name.c_str(),
                        cell.name().c_str(), to_string(r.frame.path),
                        to_string(resolve_raster_path(r.frame.path)));
            // A differing cell is diffed against the reference cell (rendered once, on demand).
            if (!is_reference(cell) && !reference) {
                reference = render(scene, c, kReferenceCell);
                ++renders;
            }
            for (const auto& [b, g] : mismatches)
                report_mismatch(o, c, cell, r, *b, g, is_reference(cell) ? nullptr : &*reference);
            bad += int(mismatches.size());
        }
        // Repeated renders in this process must give these bytes again, not just the hash: all
        // into one frame and workspace, whose buffers keep the previous render's contents, and
        // each after a render of another view into them, so that nothing stale can pass.
        Render again;
        SsaoWorkspace workspace;
        for (int rep = 1; rep < repeats; ++rep) {
            render_into(scene, c, cell, again, workspace, true);
            render_into(scene, c, cell, again, workspace);
            renders += 2;
            const std::vector<Buffer> bb = again.buffers();
            for (size_t k = 0; k < bb.size(); ++k) {
                const Buffer &a = bb[k], &f = buffers[k];
                const ImageDiff d = a.ids ? compare_images(*a.ids, *f.ids)
                                          : compare_images(a.channels, f.channels, a.count);
                if (!d.equal()) {
                    std::printf("  REPEAT %s %s: render %d differs from render 1: %s\n",
                                c.name.c_str(), a.name.c_str(), rep + 1, describe(d).c_str());
                    ++bad;
                }
            }
        }
        if (is_reference(cell) && !reference) reference = std::move(r);
    }
    return bad;
}

int run_checks(const Options& o, const std::vector<Case>& cases) {
    const Expectations x = read_expectations(o.golden_dir / "expected.txt");
    int failures = 0;
    if (o.only.empty() && !o.reduced) {
        for (const std::string& v : shared_views_without_case()) {
            std::printf("FAIL: %s has no golden case (add one to tests/golden/ssao_golden.cpp, "
                        "then run scripts/update-golden.sh)\n",
                        v.c_str());
            ++failures;
        }
        for (const auto& entry : x)
            if (std::none_of(all_cases().begin(), all_cases().end(),
                             [&](const Case& c) { return c.name == entry.first; })) {
                std::printf("FAIL: expected.txt has case %s, which the test no longer has\n",
                            entry.first.c_str());
                ++failures;
            }
    }
    std::vector<Cell> cells;
    if (o.mode == Options::Mode::matrix)
        cells = matrix_cells();
    else
        cells = {{o.threads.value_or(hardware_threads()), o.simd}};
    const int repeats = o.mode == Options::Mode::repeat ? o.repeat : 1;
    int renders = 0;
    for (const Case& c : cases) {
        const auto it = x.find(c.name);
        if (it == x.end()) {
            std::printf("FAIL %s: no expectation (run scripts/update-golden.sh)\n", c.name.c_str());
            ++failures;
            continue;
        }
        if (!inputs_match(c, it->second)) {
            ++failures;
            continue;
        }
        const int bad = check_case(o, c, it->second, cells, repeats, renders);
        std::printf("%s %s (%dx%d, %zu cell%s", bad ? "FAIL" : "ok  ", c.name.c_str(), c.width,
                    c.height, cells.size(), cells.size() == 1 ? "" : "s");
        if (repeats > 1) std::printf(", %d renders each", repeats);
        std::printf(")\n");
        std::fflush(stdout);
        failures += bad != 0;
    }
    std::printf("%s: %zu case%s x %zu cell%s, %d renders\n", failures ? "FAILED" : "passed",
                cases.size(), cases.size() == 1 ? "" : "s", cells.size(),
                cells.size() == 1 ? "" : "s", renders);
    return failures ? 1 : 0;
}

// --update: the reference cell gives the hashes, and the fastest cell must agree before anything
// is written, so that a broken determinism guarantee is never blessed.
int run_update(const Options& o) {
    if (!o.only.empty() || o.reduced) throw Error("--update rewrites every case; no --cases/--set");
    if (const std::vector<std::string> missing = shared_views_without_case(); !missing.empty())
        throw Error(missing[0] + " has no golden case: add one to tests/golden/ssao_golden.cpp");
    const fs::path file = o.golden_dir / "expected.txt", png_dir = o.golden_dir / "png";
    Expectations old;
    if (fs::exists(file)) old = read_expectations(file);
    fs::create_directories(png_dir);
    std::vector<std::pair<std::string, Entry>> entries;
    std::set<fs::path> written;
    for (const Case& c : all_cases()) {
        const Scene scene = load_scene(resolve(c.source));
        const Render ref = render(scene, c, kReferenceCell);
        const Render fast = render(scene, c, {hardware_threads(), SimdPath::automatic});
        const std::vector<Buffer> rb = ref.buffers(), fb = fast.buffers();
        for (size_t k = 0; k < rb.size(); ++k)
            if (rb[k].hash() != fb[k].hash())
                throw Error(c.name + " " + rb[k].name + ": scalar/1 thread and " +
                            to_string(fast.frame.path) + "/" + std::to_string(hardware_threads()) +
                            " threads differ; determinism is broken, nothing was updated");
        const Entry e = entry_of(c, ref);
        std::string changes;
        if (!old.count(c.name))
            changes = "new";
        else
            for (const char* k : kKeyOrder)
                if (old.at(c.name).count(k) == 0 || old.at(c.name).at(k) != e.at(k))
                    changes += std::string(changes.empty() ? "" : ", ") + k;
        std::printf("%-20s %s\n", c.name.c_str(), changes.empty() ? "unchanged" : changes.c_str());
        entries.emplace_back(c.name, e);
        for (const Buffer& b : rb) {
            if (b.ids) continue; // ids have no picture worth looking at
            const fs::path png = png_dir / (c.name + "." + b.name + ".png");
            write_preview(png, make_preview(b, ref.camera));
            written.insert(png);
        }
    }
    for (const auto& entry : old)
        if (std::none_of(entries.begin(), entries.end(),
                         [&](const auto& n) { return n.first == entry.first; }))
            std::printf("%-20s removed\n", entry.first.c_str());
    for (const fs::directory_entry& f : fs::directory_iterator(png_dir))
        if (f.path().extension() == ".png" && !written.count(f.path())) {
            std::printf("removed stale %s\n", f.path().c_str());
            fs::remove(f.path());
        }
    write_file_atomically(file, expectations_text(entries));
    std::printf("wrote %s and %zu previews in %s\n", file.c_str(), written.size(), png_dir.c_str());
    return 0;
}

// --perturb IN OUT X Y D and --pixel FILE X Y.
int run_helper(const Options& o) {
    const std::vector<std::string>& a = o.helper_args;
    FloatPlane planes[3];
    const int n = io::read_exr(a[0], planes, 3);
    const int i = o.mode == Options::Mode::perturb ? 2 : 1;
    const int x = options::parse_number("X", a[i], options::Bounds<int>{0, planes[0].width() - 1});
    const int y =
        options::parse_number("Y", a[i + 1], options::Bounds<int>{0, planes[0].height() - 1});
    float& v = planes[0].at(x, planes[0].height() - 1 - y);
    if (o.mode == Options::Mode::pixel) {
        std::printf("%.9g\n", double(v));
        return 0;
    }
    v += options::parse_number("D", a[4], options::Bounds<float>{-1e30f, 1e30f});
    const FloatPlane* channels[3] = {&planes[0], &planes[1], &planes[2]};
    io::write_exr(a[1], channels, n);
    std::printf("%s\n", hash_hex(hash_planes(channels, n)).c_str()); // the new file's hash
    return 0;
}

// --dump DIR: the float buffers of the reference cell, for --expected-dir on another build.
int run_dump(const Options& o, const std::vector<Case>& cases) {
    fs::create_directories(o.dump_dir);
    for (const Case& c : cases) {
        const Scene scene = load_scene(resolve(c.source));
        const Render ref = render(scene, c, kReferenceCell);
        for (const Buffer& b : ref.buffers())
            if (!b.ids)
                io::write_exr(o.dump_dir / (c.name + "." + b.name + ".exr"), b.channels, b.count);
        std::printf("%s: wrote %s/%s.*.exr\n", c.name.c_str(), o.dump_dir.c_str(), c.name.c_str());
    }
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    try {
        Options o;
        if (!parse(argc, argv, o)) return 0;
        const std::vector<Case> cases = selected_cases(o);
        if (o.mode == Options::Mode::perturb || o.mode == Options::Mode::pixel)
            return run_helper(o);
        if (o.mode == Options::Mode::update) return run_update(o);
        if (o.mode == Options::Mode::dump) return run_dump(o, cases);
        return run_checks(o, cases);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ssao_golden: error: %s\n", e.what());
        return 2;
    }
}
