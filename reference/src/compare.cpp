// The converged SSAO and the error statistics that compare an AO image with a reference.
#include <algorithm>
#include <cmath>
#include <vector>

#include "ssao/reference/reference.h"

namespace ssao::reference {

FloatPlane converged_ssao(const GBuffer& gbuffer, const Projection& projection, SsaoParams params,
                          int threads, int samples) {
    if (samples < kConvergedSamples || samples > 4096)
        throw Error("converged SSAO needs " + std::to_string(kConvergedSamples) +
                    "..4096 samples, got " + std::to_string(samples));
    params.sampling.samples = samples;
    params.blur.mode = BlurMode::none; // the limit of the estimator itself, not of a filter
    // The scalar path is the oracle and every SIMD path matches it bit for bit: take the fastest.
    return compute_ao(gbuffer, projection, params, SimdPath::automatic, threads);
}

ErrorStats compare_foreground(const FloatPlane& estimate, const FloatPlane& reference,
                              const GBuffer& gbuffer) {
    const int W = gbuffer.width(), H = gbuffer.height();
    if (estimate.width() != W || estimate.height() != H || reference.width() != W ||
        reference.height() != H)
        throw Error("compare_foreground: image sizes differ");
    std::vector<double> e;
    e.reserve(size_t(W) * size_t(H));
    double sum = 0, sum2 = 0, signed_sum = 0; // in pixel order: the same figures every run
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            if (gbuffer.prim_id.at(x, y) == kNoPrimitive) continue;
            const double d = double(estimate.at(x, y)) - double(reference.at(x, y));
            const double a = std::fabs(d);
            e.push_back(a);
            sum += a;
            sum2 += a * a;
            signed_sum += d;
        }
    ErrorStats s;
    s.pixels = e.size();
    if (e.empty()) return s;
    const double n = double(e.size());
    s.rmse = std::sqrt(sum2 / n);
    s.mae = sum / n;
    s.bias = signed_sum / n;
    // Nearest rank: the smallest e with at least 99% of the pixels at or below it.
    const size_t rank = size_t(std::ceil(0.99 * n)) - 1;
    std::nth_element(e.begin(), e.begin() + std::ptrdiff_t(rank), e.end());
    s.p99 = e[rank];
    s.max = *std::max_element(e.begin(), e.end());
    return s;
}

} // namespace ssao::reference
