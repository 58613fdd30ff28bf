// `ssao_report methods`: every AO method's error against the ray-traced reference beside its time,
// and the project's screen-space limit (the horizon method converged: many slices and steps, no
// blur), on each scene and size.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "report.h"
#include "ssao/core/parallel.h"

namespace ssao::report {

namespace {

struct MethodConfig {
    std::string name;
    SsaoParams params; // radius set per scene
};

std::vector<MethodConfig> method_configs() {
    std::vector<MethodConfig> c;
    {
        SsaoParams p; // the seed method at its default preset
        c.push_back({"seed 8, box", p});
    }
    // Slices x steps, step spacing, and the blur (mode, footprint side, plane tolerance).
    struct Variant {
        int slices, steps, power;
        BlurMode blur;
        int blur_size;
        float plane_tolerance;
        float thickness = 0.0f; // fraction of R, 0 = solid
        float lod = 0.0f;       // coarse fetches from this many pixels, 0 = full resolution
        int resolution = 1;     // marched once per resolution x resolution pixels
    };
    const float t = BlurParams{}.plane_tolerance;
    const Variant variants[] = {
        // At about the seed preset's budget: 8 steps per pixel or fewer.
        {1, 4, 2, BlurMode::plane, 3, t},
        {2, 4, 2, BlurMode::plane, 3, t, 0.0f, 0.0f, 2},
        {1, 8, 2, BlurMode::plane, 3, t, 0.0f, 0.0f, 2},
        {1, 8, 2, BlurMode::plane, 3, t},
        {1, 16, 2, BlurMode::plane, 3, t},
        {2, 8, 2, BlurMode::plane, 3, t},
        {2, 12, 2, BlurMode::plane, 3, t},
        {2, 16, 2, BlurMode::none, 0, t},
        {2, 16, 2, BlurMode::depth, 3, t},
        {2, 16, 2, BlurMode::plane, 3, 0.002f},
        {2, 16, 2, BlurMode::plane, 3, t},
        {2, 16, 2, BlurMode::plane, 3, 0.005f},
        {2, 16, 1, BlurMode::plane, 3, t},
        {2, 16, 2, BlurMode::plane, 5, t},
        {3, 12, 2, BlurMode::plane, 3, t},
        {3, 16, 2, BlurMode::plane, 3, t},
        {4, 16, 2, BlurMode::none, 0, t},
        {4, 16, 2, BlurMode::plane, 3, t},
        {2, 16, 2, BlurMode::plane, 3, t, 0.25f},
        {2, 16, 2, BlurMode::plane, 3, t, 0.5f},
        {2, 16, 2, BlurMode::plane, 3, t, 0.0f, 4.0f},
        {2, 16, 2, BlurMode::plane, 3, t, 0.0f, 8.0f},
        {3, 16, 2, BlurMode::plane, 3, t, 0.0f, 4.0f},
        {3, 16, 2, BlurMode::plane, 3, t, 0.0f, 8.0f},
        {3, 16, 2, BlurMode::plane, 3, t, 0.0f, 16.0f},
        {2, 8, 2, BlurMode::plane, 3, t, 0.0f, 0.0f, 2},
        {2, 16, 2, BlurMode::plane, 3, t, 0.0f, 0.0f, 2},
        {3, 16, 2, BlurMode::plane, 3, t, 0.0f, 0.0f, 2},
        {3, 16, 2, BlurMode::plane, 3, t, 0.0f, 16.0f, 2},
        {3, 16, 2, BlurMode::plane, 5, t, 0.0f, 16.0f, 2},
        {4, 16, 2, BlurMode::plane, 3, t, 0.0f, 0.0f, 2},
        {6, 16, 2, BlurMode::plane, 3, t, 0.0f, 0.0f, 2},
        {3, 24, 2, BlurMode::plane, 3, t, 0.0f, 0.0f, 2},
        {4, 24, 2, BlurMode::plane, 3, t, 0.0f, 0.0f, 2},
    };
    for (const Variant& v : variants) {
        SsaoParams p;
        p.method = AoMethod::horizon;
        p.horizon.slices = v.slices;
        p.horizon.steps = v.steps;
        p.horizon.spacing_power = v.power;
        p.blur.mode = v.blur;
        p.blur.size = v.blur_size;
        p.blur.plane_tolerance = v.plane_tolerance;
        p.horizon.thickness = v.thickness;
        p.horizon.lod_pixels = v.lod;
        p.horizon.resolution = v.resolution;
        std::string name = fmt("horizon %dx%d spacing^%d, ", v.slices, v.steps, v.power);
        if (v.blur == BlurMode::none)
            name += "no blur";
        else if (v.blur == BlurMode::plane)
            name += fmt("plane blur %d tolerance %g", v.blur_size, double(v.plane_tolerance));
        else
            name += fmt("%s blur %d", to_string(v.blur), v.blur_size);
        if (v.thickness > 0.0f) name += fmt(", thickness %g R", double(v.thickness));
        if (v.lod > 0.0f) name += fmt(", coarse from %g px", double(v.lod));
        if (v.resolution > 1) name += fmt(", on %dx%d blocks", v.resolution, v.resolution);
        c.push_back({name, p});
    }
    SsaoParams limit;
    limit.method = AoMethod::horizon;
    limit.horizon.slices = 32;
    limit.horizon.steps = 32;
    limit.blur.mode = BlurMode::none;
    c.push_back({"screen-space limit (horizon 32x32, no blur)", limit});
    // The plane-aware blur's own cost: the limit blurred.
    limit.blur.mode = BlurMode::plane;
    limit.blur.size = 3;
    c.push_back({"screen-space limit, plane blur 3", limit});
    return c;
}

} // namespace

int run_methods(const Options& opt) {
    const int threads = hardware_threads();
    std::string md = "# AO methods against the ray-traced reference\n\n" + machine_description() +
                     "\n\nCommand: `" + opt.command_line + "`\n\n";
    for (const auto& [w, h] : opt.sizes) {
        md += fmt("## %dx%d, %d threads, SIMD path %s\n\n", w, h, threads,
                  to_string(resolve_simd_path(SimdPath::automatic)));
        md += "| scene | method | RMSE | bias | mean occlusion ours / ray traced | SSAO + blur ms "
              "|\n|---|---|---|---|---|---|\n";
        for (const std::string& name : scene_names(opt)) {
            const LoadedScene s = load(opt, name);
            const reference::RayTracer tracer(s.scene.mesh, threads);
            const Camera cam = sized(s.scene.camera, w, h);
            const GBuffer g = gbuffer_for(s.scene, cam, threads);
            const Projection proj = make_projection(projection_matrix(cam));
            const float radius = radius_for(s, opt.radius_fraction);
            const SsaoParams defaults;
            const int power = defaults.occlusion.falloff_power;
            const FloatPlane rt_a = raytraced(tracer, cam, g, opt, radius, power, opt.rays / 2, 0);
            const FloatPlane rt_b = raytraced(tracer, cam, g, opt, radius, power, opt.rays / 2, 1);
            FloatPlane rt(w, h);
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) rt.at(x, y) = 0.5f * (rt_a.at(x, y) + rt_b.at(x, y));
            const double rt_occlusion = 1.0 - [&] {
                double sum = 0;
                uint64_t n = 0;
                for (int y = 0; y < h; ++y)
                    for (int x = 0; x < w; ++x)
                        if (g.prim_id.at(x, y) != kNoPrimitive) sum += rt.at(x, y), ++n;
                return n ? sum / double(n) : 1.0;
            }();
            for (const MethodConfig& c : method_configs()) {
                if (!opt.method_filter.empty() &&
                    std::none_of(
                        opt.method_filter.begin(), opt.method_filter.end(),
                        [&](const std::string& f) { return c.name.find(f) != std::string::npos; }))
                    continue;
                SsaoParams p = c.params;
                p.occlusion.radius = radius;
                SsaoWorkspace ws;
                FloatPlane raw, ao;
                std::vector<double> ms;
                for (int run = 0; run < opt.runs; ++run) {
                    const double t0 = now_ms();
                    compute_ao(g, proj, p, SimdPath::automatic, threads, raw, ws);
                    blur_ao(raw, g, proj, p, SimdPath::automatic, threads, ao, ws);
                    ms.push_back(now_ms() - t0);
                }
                const reference::ErrorStats e = reference::compare_foreground(ao, rt, g);
                const double occlusion = rt_occlusion - e.bias;
                md += fmt("| %s | %s | %.4f | %+.4f | %.4f / %.4f | %.1f |\n", name.c_str(),
                          c.name.c_str(), e.rmse, e.bias, occlusion, rt_occlusion, median(ms));
                progress("  %s %dx%d %s: RMSE %.4f bias %+.4f occlusion %.4f / %.4f, %.1f ms",
                         name.c_str(), w, h, c.name.c_str(), e.rmse, e.bias, occlusion,
                         rt_occlusion, median(ms));
            }
        }
        md += "\n";
    }
    write_text(opt.out / "methods.md", md);
    return 0;
}

} // namespace ssao::report
