// SSAO kernel benchmark: ns per pixel per sample for each ISA path at 1 and 2 threads, and the blur
// times, on sponza and ogre at 1280x720 and 1920x1080 with 8, 16 and 32 samples. All paths and
// thread counts alternate inside one run, so the ratios compare like with like.
// Usage: ssao_bench [repeats=7] [mesh ...]
#include <cstdio>

#include "bench_util.h"
#include "ssao/ao/pipeline.h"
#include "ssao/scenes/scene.h"

using namespace ssao;

int main(int argc, char** argv) {
    const int repeats = argc > 1 ? std::max(3, std::atoi(argv[1])) : 7;
    std::vector<std::string> names;
    for (int i = 2; i < argc; ++i) names.push_back(argv[i]);
    if (names.empty()) names = {"sponza", "ogre"};
    std::vector<SimdPath> paths;
    for (SimdPath k :
         {SimdPath::scalar, SimdPath::sse41, SimdPath::avx2, SimdPath::avx512, SimdPath::neon})
        if (simd_path_supported(k)) paths.push_back(k);

    std::printf(
        "ns per pixel per sample (all pixels of the frame, background included), median of %d\n\n",
        repeats);
    std::printf("| mesh | size | N |");
    for (SimdPath k : paths) std::printf(" %s 1T | %s 2T |", to_string(k), to_string(k));
    std::printf(" sse/scalar 1T | best 2T/1T |\n|---|---|---|");
    for (size_t i = 0; i < paths.size(); ++i) std::printf("---|---|");
    std::printf("---|---|\n");
    std::vector<std::string> blur_rows;
    for (const std::string& name : names) {
        Scene s = load_scene(bench::shared_meshes() / (name + ".view"));
        for (auto [w, h] : {std::pair{1280, 720}, std::pair{1920, 1080}}) {
            s.camera.width = w;
            s.camera.height = h;
            RasterParams rp;
            rp.width = w;
            rp.height = h;
            rp.threads = 2;
            const glm::mat4 P = projection_matrix(s.camera);
            const GBuffer g = rasterize(s.mesh, view_matrix(s.camera), P, rp);
            const Projection proj = make_projection(P);
            for (int n : {8, 16, 32}) {
                SsaoParams p;
                p.sampling.samples = n;
                p.occlusion.radius = default_radius(s.mesh);
                std::vector<std::vector<double>> t(paths.size() * 2);
                // Steady state, as in an application's frame loop: output and scratch planes are
                // reused, so the times are the kernel's, not fresh pages being faulted in.
                FloatPlane ao;
                SsaoWorkspace ws;
                for (int r = -1; r < repeats; ++r)
                    for (size_t k = 0; k < paths.size(); ++k)
                        for (int threads : {1, 2}) {
                            const double a = bench::now_ms();
                            compute_ao(g, proj, p, paths[k], threads, ao, ws);
                            const double ms = bench::now_ms() - a;
                            if (r >= 0) t[k * 2 + (threads - 1)].push_back(ms);
                        }
                const double px = double(w) * h * n;
                std::printf("| %s | %dx%d | %d |", name.c_str(), w, h, n);
                std::vector<double> med;
                for (auto& v : t) med.push_back(bench::median(v));
                for (double m : med) std::printf(" %.3f |", m * 1e6 / px);
                const double best1 = med[med.size() - 2], best2 = med.back();
                std::printf(" %.2fx | %.2fx |\n", med[0] / med[2], best1 / best2);
                std::fflush(stdout);
            }
            // Blur, once per size: box and depth-aware, each path, 1 and 2 threads.
            SsaoParams p;
            p.occlusion.radius = default_radius(s.mesh);
            const FloatPlane ao = compute_ao(g, proj, p, SimdPath::automatic, 2);
            for (BlurMode b : {BlurMode::box, BlurMode::depth}) {
                p.blur.mode = b;
                std::string row = "| " + name + " | " + std::to_string(w) + "x" +
                                  std::to_string(h) + " | " + to_string(b) + " |";
                for (SimdPath k : paths)
                    for (int threads : {1, 2}) {
                        std::vector<double> v;
                        FloatPlane out;
                        SsaoWorkspace ws;
                        for (int r = -1; r < repeats; ++r) {
                            const double a = bench::now_ms();
                            blur_ao(ao, g, proj, p, k, threads, out, ws);
                            if (r >= 0) v.push_back(bench::now_ms() - a);
                        }
                        char buf[32];
                        std::snprintf(buf, sizeof buf, " %.2f |", bench::median(v));
                        row += buf;
                    }
                blur_rows.push_back(row);
            }
        }
    }
    std::printf("\nblur ms (median of %d)\n\n| mesh | size | blur |", repeats);
    for (SimdPath k : paths) std::printf(" %s 1T | %s 2T |", to_string(k), to_string(k));
    std::printf("\n|---|---|---|");
    for (size_t i = 0; i < paths.size(); ++i) std::printf("---|---|");
    std::printf("\n");
    for (const std::string& r : blur_rows) std::printf("%s\n", r.c_str());
    return 0;
}
