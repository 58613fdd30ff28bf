// AO cost per pixel at 3840x2160 against 1920x1080 with the same world radius: the footprint in
// pixels doubles at 4K, so a kernel whose fetches stay in the caches costs the same per pixel and a
// kernel that falls out of them costs more. The two sizes' frames alternate inside one run, each
// configuration on the widest SIMD path, 2 threads.
// Usage: scaling_bench [repeats=5] [mesh ...] (default: sponza)
#include <cstdio>
#include <string>
#include <vector>

#include "bench_util.h"
#include "ssao/ao/pipeline.h"
#include "ssao/ao/ssao.h"
#include "ssao/scenes/scene.h"

using namespace ssao;

namespace {

struct Config {
    const char* name;
    SsaoParams params; // radius as a fraction of the diagonal, scaled per mesh below
    float radius_fraction;
    int work_per_pixel; // samples, or slices x steps x 2 sides
};

std::vector<Config> configs() {
    std::vector<Config> c;
    SsaoParams seed8; // the library's default preset
    c.push_back({"seed, 8 samples, R 3 %", seed8, 0.03f, 8});
    SsaoParams seed16;
    seed16.sampling.samples = 16;
    seed16.occlusion.bias = 0.025f;
    c.push_back({"seed, 16 samples, R 5 %", seed16, 0.05f, 16});
    SsaoParams horizon;
    horizon.method = AoMethod::horizon;
    horizon.horizon.slices = 3;
    horizon.horizon.steps = 16;
    c.push_back({"horizon 3x16, R 3 %", horizon, 0.03f, 3 * 16 * 2});
    horizon.horizon.lod_pixels = 16;
    c.push_back({"horizon 3x16, coarse from 16 px, R 3 %", horizon, 0.03f, 3 * 16 * 2});
    return c;
}

} // namespace

int main(int argc, char** argv) {
    const int repeats = argc > 1 ? std::max(3, std::atoi(argv[1])) : 5;
    std::vector<std::string> names;
    for (int i = 2; i < argc; ++i) names.push_back(argv[i]);
    if (names.empty()) names = {"sponza"};
    const double cross_before = bench::cross_core_read_ratio();
    std::printf("AO pass (no blur), 2 threads, SIMD path %s, median of %d frames, the two sizes "
                "alternating\n\n| mesh | configuration | 1920x1080 ms | 3840x2160 ms | ns per "
                "pixel-sample 1080p | 2160p | 2160p / 1080p per pixel |\n|---|---|---:|---:|---:|"
                "---:|---:|\n",
                to_string(resolve_simd_path(SimdPath::automatic)), repeats);
    for (const std::string& name : names) {
        Scene s = load_scene(bench::shared_meshes() / (name + ".view"));
        const float diagonal = default_radius(s.mesh) / 0.03f;
        struct Size {
            GBuffer g;
            Projection proj;
            int w, h;
        };
        std::vector<Size> sizes;
        for (auto [w, h] : {std::pair{1920, 1080}, std::pair{3840, 2160}}) {
            s.camera.width = w;
            s.camera.height = h;
            RasterParams rp;
            rp.width = w;
            rp.height = h;
            rp.threads = 2;
            const glm::mat4 P = projection_matrix(s.camera);
            sizes.push_back(
                {rasterize(s.mesh, view_matrix(s.camera), P, rp), make_projection(P), w, h});
        }
        for (Config c : configs()) {
            c.params.occlusion.radius = diagonal * c.radius_fraction;
            c.params.blur.mode = BlurMode::none;
            std::vector<double> t[2];
            FloatPlane ao[2];
            SsaoWorkspace ws[2];
            for (int r = -1; r < repeats; ++r)
                for (int k = 0; k < 2; ++k) {
                    const double a = bench::now_ms();
                    compute_ao(sizes[k].g, sizes[k].proj, c.params, SimdPath::automatic, 2, ao[k],
                               ws[k]);
                    if (r >= 0) t[k].push_back(bench::now_ms() - a);
                }
            const double ms[2] = {bench::median(t[0]), bench::median(t[1])};
            double ns[2];
            for (int k = 0; k < 2; ++k)
                ns[k] = ms[k] * 1e6 / (double(sizes[k].w) * sizes[k].h * c.work_per_pixel);
            std::printf("| %s | %s | %.1f | %.1f | %.3f | %.3f | %.2fx |\n", name.c_str(), c.name,
                        ms[0], ms[1], ns[0], ns[1], ns[1] / ns[0]);
            std::fflush(stdout);
        }
    }
    std::printf("\nReading another core's writes (bench_util.h): %.2fx before, %.2fx after.\n",
                cross_before, bench::cross_core_read_ratio());
    return 0;
}
