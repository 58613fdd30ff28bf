#include "ssao/glsl_twin/compare.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

namespace ssao::glsl {

namespace {

void check_same_size(int w0, int h0, int w1, int h1, const char* what) {
    if (w0 != w1 || h0 != h1)
        throw Error(std::string("GLSL twin: compare: ") + what + " sizes differ (" +
                    std::to_string(w0) + "x" + std::to_string(h0) + " vs " + std::to_string(w1) +
                    "x" + std::to_string(h1) + ")");
}

DiffStats stats_of(std::vector<double>& d, size_t nonzero) {
    DiffStats s;
    s.count = d.size();
    s.nonzero = nonzero;
    if (d.empty()) return s;
    double sum = 0;
    for (double v : d) sum += v;
    s.mean = sum / double(d.size());
    // Nearest rank: the smallest value with at least 99.9% of the values at or below it.
    const size_t rank = size_t(std::ceil(0.999 * double(d.size())));
    const size_t k = (rank == 0 ? 1 : rank) - 1;
    std::nth_element(d.begin(), d.begin() + std::ptrdiff_t(k), d.end());
    s.p999 = d[k];
    s.max = *std::max_element(d.begin() + std::ptrdiff_t(k), d.end());
    return s;
}

bool same_bits(float a, float b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

// Distance in representable floats between two finite non-negative values.
uint32_t ulps_apart(float a, float b) {
    uint32_t ia, ib;
    std::memcpy(&ia, &a, 4);
    std::memcpy(&ib, &b, 4);
    return ia > ib ? ia - ib : ib - ia;
}

// A prim-id change between (x, y) and one of its 4 neighbours.
bool on_edge(const Plane<uint32_t>& id, int x, int y) {
    const uint32_t c = id.at(x, y);
    return (x > 0 && id.at(x - 1, y) != c) || (x + 1 < id.width() && id.at(x + 1, y) != c) ||
           (y > 0 && id.at(x, y - 1) != c) || (y + 1 < id.height() && id.at(x, y + 1) != c);
}

} // namespace

DiffStats diff_stats(const FloatPlane& a, const FloatPlane& b, const Plane<uint32_t>* mask) {
    check_same_size(a.width(), a.height(), b.width(), b.height(), "plane");
    if (mask) check_same_size(a.width(), a.height(), mask->width(), mask->height(), "mask");
    std::vector<double> d;
    d.reserve(size_t(a.width()) * size_t(a.height()));
    size_t nonzero = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) {
            if (mask && !mask->at(x, y)) continue;
            const float u = a.at(x, y), v = b.at(x, y);
            nonzero += !same_bits(u, v);
            d.push_back(std::fabs(double(u) - double(v)));
        }
    return stats_of(d, nonzero);
}

CoverageStats compare_coverage(const Plane<uint32_t>& ours, const Plane<uint32_t>& gl) {
    check_same_size(ours.width(), ours.height(), gl.width(), gl.height(), "primitive-ID");
    CoverageStats c;
    c.pixels = size_t(ours.width()) * size_t(ours.height());
    for (int y = 0; y < ours.height(); ++y)
        for (int x = 0; x < ours.width(); ++x) {
            const uint32_t a = ours.at(x, y), b = gl.at(x, y);
            if (a == b) continue;
            ++c.mismatched;
            c.background_ours_only += a == kNoPrimitive;
            c.background_gl_only += b == kNoPrimitive;
            if (on_edge(ours, x, y) || on_edge(gl, x, y))
                ++c.edge;
            else
                ++c.interior;
        }
    return c;
}

Equivalence compare_frames(const GBuffer& ours, const FloatPlane& ours_ao_raw,
                           const FloatPlane& ours_ao, const GBuffer& gl,
                           const FloatPlane& gl_ao_raw, const FloatPlane& gl_ao) {
    const int w = ours.width(), h = ours.height();
    for (const GBuffer* g : {&ours, &gl})
        for (const FloatPlane* p : {&g->nx, &g->ny, &g->nz, &g->depth})
            check_same_size(w, h, p->width(), p->height(), "G-buffer plane");
    Equivalence e;
    e.coverage = compare_coverage(ours.prim_id, gl.prim_id);
    Plane<uint32_t> same(w, h, 0u); // both show the same triangle
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            same.at(x, y) = ours.prim_id.at(x, y) == gl.prim_id.at(x, y) &&
                            ours.prim_id.at(x, y) != kNoPrimitive;
    e.depth = diff_stats(ours.depth, gl.depth, &same);
    std::vector<double> nd;
    size_t nonzero = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (!same.at(x, y)) continue;
            e.depth_max_ulps =
                std::max(e.depth_max_ulps, ulps_apart(ours.depth.at(x, y), gl.depth.at(x, y)));
            double m = 0;
            bool differ = false;
            for (const auto& c :
                 {std::make_pair(&ours.nx, &gl.nx), std::make_pair(&ours.ny, &gl.ny),
                  std::make_pair(&ours.nz, &gl.nz)}) {
                const float u = c.first->at(x, y), v = c.second->at(x, y);
                m = std::max(m, std::fabs(double(u) - double(v)));
                differ = differ || !same_bits(u, v);
            }
            nd.push_back(m);
            nonzero += differ;
        }
    e.normal = stats_of(nd, nonzero);
    e.ao_raw = diff_stats(ours_ao_raw, gl_ao_raw);
    e.ao = diff_stats(ours_ao, gl_ao);
    return e;
}

} // namespace ssao::glsl
