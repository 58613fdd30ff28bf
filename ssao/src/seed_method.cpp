// The seed method's set-up: its sample kernel and noise texture from the seed, the noise tile laid
// out along a row for the SIMD loads, then tiles of raw AO in parallel.
#include <vector>

#include "methods.h"
#include "ssao/ao/sampling.h"
#include "ssao/core/parallel.h"
#include "ssao/core/tiles.h"

namespace ssao::detail {

namespace {

// Pixels go out in tiles of 256 x 32 (a multiple of kSeedColumnBlock wide), the tiles in Morton
// order. A sample lands up to the radius away from its pixel, a few hundred pixels at 1920x1080;
// rows in order sweep that footprint across the whole width before coming back, so by the next
// row band the texels have left the caches. Along a Morton curve consecutive tiles neighbour in
// both directions and share most of their footprint. (seed_floor_bench, sponza, 16 samples at 5 %
// of the diagonal, alternating with row order on an AMD EPYC VM: 0.81x the time at 1920x1080,
// 0.71x at 3840x2160.) Each pixel is computed alone, so the order never changes a bit.
constexpr int kTileWidth = 256, kTileHeight = 32;
static_assert(kTileWidth % kSeedColumnBlock == 0, "tiles must not split a SIMD block");

} // namespace

void run_seed_method(const MethodInputs& in, FloatPlane& out, SsaoWorkspace& ws) {
    const SeedSampling& sp = in.params.sampling;
    const OcclusionParams& op = in.params.occlusion;
    const GBuffer& g = in.gbuffer;
    const Projection& proj = in.projection;
    const std::vector<glm::vec3> kernel = make_sample_kernel(sp.samples, sp.hemisphere, sp.seed);
    const std::vector<glm::vec3> noise = make_noise_texture(sp.noise_size, sp.hemisphere, sp.seed);
    std::vector<float> kx, ky, kz, rx, ry, rz;
    for (const glm::vec3& v : kernel) kx.push_back(v.x), ky.push_back(v.y), kz.push_back(v.z);
    for (const glm::vec3& v : noise) rx.push_back(v.x), ry.push_back(v.y), rz.push_back(v.z);

    // SeedJob::noise_rows, padding included (the kernels index it with the G-buffer's stride).
    const size_t ns = size_t(sp.noise_size), stride = g.depth.stride();
    std::vector<float>& noise_rows = ws.seed_noise_rows;
    noise_rows.resize(3 * ns * stride);
    for (size_t r = 0; r < ns; ++r) {
        float* row = noise_rows.data() + 3 * r * stride;
        for (size_t x = 0; x < stride; ++x) {
            const size_t at = r * ns + x % ns;
            row[x] = rx[at];
            row[stride + x] = ry[at];
            row[2 * stride + x] = rz[at];
        }
    }

    out.resize(g.width(), g.height());
    SeedJob j;
    j.depth = g.depth.data();
    j.nx = g.nx.data();
    j.ny = g.ny.data();
    j.nz = g.nz.data();
    j.stride = stride;
    j.width = g.width();
    j.height = g.height();
    j.eye_inv_w = in.view.eye_inv_w.data();
    j.out = out.data();
    j.two_over_width = 2.0f / float(j.width);
    j.two_over_height = 2.0f / float(j.height);
    j.kx = kx.data();
    j.ky = ky.data();
    j.kz = kz.data();
    j.samples = sp.samples;
    j.rx = rx.data();
    j.ry = ry.data();
    j.rz = rz.data();
    j.noise_size = sp.noise_size;
    j.noise_rows = noise_rows.data();
    j.ndc_x_inv_p00 = in.view.ndc_x_inv_p00.data();
    j.hemisphere = sp.hemisphere;
    j.p00 = proj.p00;
    j.p11 = proj.p11;
    j.inv_p00 = proj.inv_p00;
    j.inv_p11 = proj.inv_p11;
    j.inv_p32 = proj.inv_p32;
    j.p22_over_p32 = proj.p22_over_p32;
    j.radius = op.radius;
    j.inv_radius = 1.0f / op.radius;
    j.bias_eye = op.bias * op.radius;
    j.falloff_power = op.falloff_power;
    const SeedRowsFn rows = in.path.seed_rows;
    const std::vector<TileRect> tiles = morton_tiles(j.width, j.height, kTileWidth, kTileHeight);
    parallel_chunks(in.threads, int(tiles.size()), 1, [&](int t0, int t1) {
        for (int t = t0; t < t1; ++t) {
            const TileRect& r = tiles[size_t(t)];
            rows(j, r.x0, r.x1, r.y0, r.y1);
        }
    });
}

} // namespace ssao::detail
