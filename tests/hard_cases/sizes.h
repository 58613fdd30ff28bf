// Hard cases for image sizes: 1 x 1, 1 x N, N x 1, widths that are not a multiple of the SIMD
// width, and 7680 x 4320 with its memory budget.
#pragma once

#include <filesystem>

#include "common.h"
#include "process.h"
#include "ssao_cases.h"

namespace ssao::hard {

inline Case odd_sizes() {
    Case c;
    c.id = "sizes-odd";
    c.group = "Sizes";
    c.title = "1 x 1, 1 x N, N x 1 and widths that are not a multiple of 8 or 16";
    c.risk = "SIMD loops that assume whole vectors read or write past a row (or skip the last "
             "pixels); tiling and threading that assume more than one tile or row";
    const int sizes[][2] = {{1, 1},   {1, 7},    {7, 1},    {2, 3},     {3, 5},    {9, 9},
                            {15, 17}, {17, 15},  {31, 33},  {33, 31},   {63, 1},   {1, 300},
                            {300, 1}, {129, 65}, {1001, 3}, {65536, 1}, {1, 65536}};
    const Scene scene = default_scene();
    size_t configs = 0, mismatches = 0, out_of_range = 0, pixels = 0;
    const std::vector<SimdPath> paths = supported_paths();
    for (const auto& wh : sizes) {
        Camera cam = scene.camera;
        cam.width = wh[0];
        cam.height = wh[1];
        const glm::mat4 V = view_matrix(cam), P = projection_matrix(cam);
        const Projection proj = make_projection(P);
        const GBuffer g = rasterize(scene.mesh, V, P, raster_params(cam.width, cam.height));
        for (int threads : {2, 3}) {
            const GBuffer g2 =
                rasterize(scene.mesh, V, P, raster_params(cam.width, cam.height, false, threads));
            const FloatPlane* a[3] = {&g.nx, &g.ny, &g.nz};
            const FloatPlane* b[3] = {&g2.nx, &g2.ny, &g2.nz};
            mismatches += hash_plane(g.depth) != hash_plane(g2.depth) ||
                          hash_planes(a, 3) != hash_planes(b, 3) ||
                          hash_plane(g.prim_id) != hash_plane(g2.prim_id);
        }
        SsaoParams p = ao_params(default_radius(scene.mesh), 16);
        const FloatPlane ref = compute_ao(g, proj, p, SimdPath::scalar, 1);
        pixels += size_t(cam.width) * cam.height;
        for (int y = 0; y < cam.height; ++y)
            for (int x = 0; x < cam.width; ++x)
                out_of_range += !(ref.at(x, y) >= 0.0f && ref.at(x, y) <= 1.0f);
        for (const BlurMode b : {BlurMode::box, BlurMode::depth}) {
            p.blur.mode = b;
            const FloatPlane ref_blur = blur_ao(ref, g, proj, p, SimdPath::scalar, 1);
            for (SimdPath k : paths)
                for (int threads : {1, 2, 3}) {
                    ++configs;
                    const FloatPlane ao = compute_ao(g, proj, p, k, threads);
                    mismatches += hash_plane(ao) != hash_plane(ref);
                    mismatches +=
                        hash_plane(blur_ao(ao, g, proj, p, k, threads)) != hash_plane(ref_blur);
                }
        }
    }
    c.check("size x path x thread x blur configurations", double(configs), ">=", 17 * 2 * 3);
    c.check("results differing from scalar / 1 thread", double(mismatches), "==", 0);
    c.check("AO values outside [0, 1]", double(out_of_range), "==", 0);
    std::string list;
    for (const auto& wh : sizes) list += (list.empty() ? "" : ", ") + fmt(wh[0]) + "x" + fmt(wh[1]);
    c.details = "The default scene at " + list + "; every SIMD path this CPU has (" +
                std::to_string(paths.size()) +
                ") and 1, 2, 3 threads, raw AO and both blurs, "
                "against the scalar path on 1 thread; rasterization on 2 and 3 threads against 1. "
                "AddressSanitizer runs catch reads past a row. " +
                fmt(double(pixels)) + " pixels.\n";
    return c;
}

// Bytes per pixel of the buffers of one frame at width w (rows padded to 16 floats).
inline double plane_bytes_per_pixel(int w) {
    const FloatPlane row(w, 1);
    return double(row.bytes()) / w;
}

inline Case size_8k() {
    Case c;
    c.id = "sizes-8k";
    c.group = "Sizes";
    c.title = "7680 x 4320: memory budget and peak RSS of `ssao render`";
    c.risk = "An 8K frame is 33 million pixels: buffers allocated per pass, copies for file "
             "output or 32-bit size arithmetic can exhaust memory or overflow";
    const int W = 7680, H = 4320;
    const double px = double(W) * H, plane = plane_bytes_per_pixel(W);
    // Planes per pixel, counted from the structures themselves so that the budget follows the
    // code: the G-buffer (depth, nx, ny, nz, prim_id), the frame's two AO planes, and the SSAO
    // workspace that the tool keeps for the whole run (SsaoWorkspace: planes, and the default
    // seed method's noise rows; the horizon method's and the plane-aware blur's planes are
    // allocated only when they run).
    static_assert(SsaoParams{}.method == AoMethod::seed &&
                      SsaoParams{}.blur.mode != BlurMode::plane,
                  "count the default method's and blur's planes");
    const double gbuffer_planes = double(sizeof(GBuffer)) / sizeof(FloatPlane);
    const double workspace_planes =
        double(sizeof(SsaoWorkspace) - sizeof(SsaoWorkspace::HorizonPlanes) -
               sizeof(SsaoWorkspace::PlaneBlurPlanes)) /
        sizeof(FloatPlane);
    const double gbuffer = gbuffer_planes * plane, ao = 2 * plane,
                 workspace = workspace_planes * plane;
    const double exr_staging = 3 * 4.0; // the interleaved copy for the normal EXR (the largest)
    const double budget = gbuffer + ao + workspace + exr_staging;
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("ssao-8k-" + std::to_string(long(::getpid())));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::filesystem::path scene =
        std::filesystem::path(SSAO_SOURCE_DIR) / "scenes" / "data" / "default.scene";
    const test::ProcessResult r =
        test::run_process(test::tool_path(),
                          {"render", scene.string(), "--width", "7680", "--height", "4320",
                           "--threads", "2", "--out", (dir / "frame").string(), "--json"},
                          dir, dir / "log", 900);
    // The tool's own pass timings from its JSON line ("median_ms": {"raster": ..., ...}).
    auto json_ms = [&](const char* key) {
        const size_t at = r.out.find(std::string("\"") + key + "\": ", r.out.find("median_ms"));
        return at == std::string::npos ? -1.0
                                       : std::atof(r.out.c_str() + at + std::strlen(key) + 4);
    };
    const double raster_ms = json_ms("raster"), ssao_ms = json_ms("ssao"),
                 blur_ms = json_ms("blur");
    size_t outputs = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        outputs += e.path().filename().string().rfind("frame.", 0) == 0;
    std::filesystem::remove_all(dir);
    const double rss_per_px = r.max_rss_mib * 1048576.0 / px;
#if defined(__SANITIZE_ADDRESS__)
    const double rss_bound = 2.5 * budget; // ASan: shadow memory, quarantine, redzones
#else
    const double rss_bound = 1.2 * budget; // libraries, the rasterizer's set-up arrays, OpenEXR
#endif
    c.check("exit status of ssao render at 7680 x 4320", r.exit_code, "==", 0);
    c.check("output files written", double(outputs), "==", 6);
    c.check("peak RSS (bytes per pixel)", rss_per_px, "<=", rss_bound);
    c.check("budget (bytes per pixel)", budget, "<=", 64);
    c.details =
        "Budget per pixel: G-buffer " + fmt(gbuffer) +
        " B (depth, 3 normal planes, "
        "prim_id), AO " +
        fmt(ao) + " B (raw and blurred), the SSAO workspace " + fmt(workspace) +
        " B (1/w, eye distance, blur intermediate; kept between frames) "
        "and, while the images are written, the EXR writer's interleaved copy of the "
        "normals " +
        fmt(exr_staging) + " B: " + fmt(budget) + " B/px = " + fmt(budget * px / 1048576.0) +
        " MiB at 7680 x 4320. Measured: `ssao render` of "
        "the default scene (2 threads, " +
        std::to_string(SsaoParams{}.sampling.samples) +
        " samples, box blur, six output files) peaked at " + fmt(r.max_rss_mib) + " MiB RSS (" +
        fmt(rss_per_px) + " B/px) in " + fmt(r.seconds) + " s (raster " + fmt(raster_ms) +
        " ms, SSAO " + fmt(ssao_ms) + " ms, blur " + fmt(blur_ms) +
        " ms; the rest is writing the images). A 16384 x 16384 frame (2^28 pixels, the largest "
        "accepted) would need " +
        fmt(budget * 268435456.0 / 1073741824.0) + " GiB.\n";
    return c;
}

} // namespace ssao::hard
