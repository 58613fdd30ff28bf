// Small helpers shared by the benchmark programs: timing, medians, the scene list, peak memory.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <sys/resource.h>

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

} // namespace ssao::bench
