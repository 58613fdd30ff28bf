// Small helpers shared by the benchmark programs: timing, medians, the scene list, peak memory, the
// cost of reading another core's writes.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <sys/resource.h>
#if defined(__linux__)
#include <pthread.h>
#include <sched.h>
#endif

namespace ssao::bench {

inline double now_ms() {
    using namespace std::chrono;
    return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

inline double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// ../shared/meshes beside the checkout, or $SSAO_SHARED_DIR/meshes.
inline std::filesystem::path shared_meshes() {
    if (const char* env = std::getenv("SSAO_SHARED_DIR"))
        return std::filesystem::path(env) / "meshes";
    return std::filesystem::path(SSAO_SHARED_DIR) / "meshes";
}

inline const std::vector<std::string>& shared_views() {
    static const std::vector<std::string> v = {"sponza", "bun_zipper", "CornellBox-Original",
                                               "ogre", "teapot"};
    return v;
}

inline double peak_rss_mib() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_maxrss) / 1024.0;
}

// How much longer reading 8 MiB takes right after CPU 1 wrote it than right after CPU 0 wrote it
// (the reader on CPU 0; best of 7 each). About 1 where the two CPUs share a last-level cache;
// cloud VMs place their vCPUs differently from boot to boot and even from hour to hour (2.5 was
// measured on this project's 2-vCPU VM one hour and 1.0 the next), and every pass that reads
// what the other core wrote pays for it, so a benchmark's ratios hold only for the placement
// they were measured under. 0 when there is no second CPU to pin to.
inline double cross_core_read_ratio() {
#if defined(__linux__)
    if (std::thread::hardware_concurrency() < 2) return 0;
    const size_t n = size_t(8) << 20;
    std::vector<unsigned char> buf(n);
    auto on_cpu = [](int cpu, auto&& fn) {
        bool pinned = false;
        std::thread t([&] {
            cpu_set_t set;
            CPU_ZERO(&set);
            CPU_SET(cpu, &set);
            pinned = pthread_setaffinity_np(pthread_self(), sizeof(set), &set) == 0;
            if (pinned) fn();
        });
        t.join();
        return pinned;
    };
    double best[2] = {1e30, 1e30};
    for (int r = 0; r < 7; ++r)
        for (int writer = 0; writer < 2; ++writer) {
            // One plain store per line: memset would use non-temporal stores at this size, which
            // leave nothing in any cache.
            const unsigned char v = static_cast<unsigned char>(r * 2 + writer);
            if (!on_cpu(writer, [&] {
                    for (size_t i = 0; i < n; i += 64) buf[i] = v;
                }))
                return 0;
            on_cpu(0, [&] {
                const double t0 = now_ms();
                unsigned sum = 0;
                for (size_t i = 0; i < n; i += 64) sum += buf[i];
                const double t = now_ms() - t0;
                if (sum != ~0u) best[writer] = std::min(best[writer], t); // keeps the loop
            });
        }
    return best[0] > 0 ? best[1] / best[0] : 0;
#else
    return 0;
#endif
}

} // namespace ssao::bench
