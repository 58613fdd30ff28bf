// Rasterizer benchmark: median G-buffer time per frame, triangles per second and the 2-thread
// speed-up for every shared mesh at 1280x720 and 1920x1080. Threads alternate frame by frame so
// that both see the same machine noise. Usage: raster_bench [repeats=15] [mesh ...]
#include <cstdio>

#include "bench_util.h"
#include "ssao/raster/rasterizer.h"
#include "ssao/scenes/scene.h"

using namespace ssao;

int main(int argc, char** argv) {
    const int repeats = argc > 1 ? std::max(3, std::atoi(argv[1])) : 15;
    std::vector<std::string> names;
    for (int i = 2; i < argc; ++i) names.push_back(argv[i]);
    if (names.empty()) names = bench::shared_views();
    std::printf("| mesh | size | triangles | 1 thread ms | 2 threads ms | speed-up | Mtri/s (1T) | "
                "Mtri/s (2T) |\n|---|---|---|---|---|---|---|---|\n");
    for (const std::string& name : names) {
        Scene s = load_scene(bench::shared_meshes() / (name + ".view"));
        for (auto [w, h] : {std::pair{1280, 720}, std::pair{1920, 1080}}) {
            s.camera.width = w;
            s.camera.height = h;
            const glm::mat4 V = view_matrix(s.camera), P = projection_matrix(s.camera);
            RasterParams rp;
            rp.width = w;
            rp.height = h;
            std::vector<double> t1, t2;
            for (int r = -2; r < repeats; ++r) // two warm-up rounds
                for (int threads : {1, 2}) {
                    rp.threads = threads;
                    const double a = bench::now_ms();
                    const GBuffer g = rasterize(s.mesh, V, P, rp);
                    const double ms = bench::now_ms() - a;
                    if (r >= 0) (threads == 1 ? t1 : t2).push_back(ms);
                }
            const double m1 = bench::median(t1), m2 = bench::median(t2);
            const double tris = double(s.mesh.triangle_count());
            std::printf("| %s | %dx%d | %zu | %.2f | %.2f | %.2fx | %.1f | %.1f |\n", name.c_str(),
                        w, h, s.mesh.triangle_count(), m1, m2, m1 / m2, tris / m1 / 1e3,
                        tris / m2 / 1e3);
            std::fflush(stdout);
        }
    }
    // Per pixel: depth 4 + normal 3 x 4 + primitive ID 4 bytes in the G-buffer, plus a 4-byte
    // record index while rasterizing (rows padded to 16 elements).
    std::printf(
        "\nG-buffer: 20 bytes per pixel (+4 transient); peak RSS of this process %.0f MiB\n",
        bench::peak_rss_mib());
    return 0;
}
