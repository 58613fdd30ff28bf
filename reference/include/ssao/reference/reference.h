// References that judge the SSAO: ray-traced ambient occlusion (Embree) from the surface points of
// the G-buffer's pixels, the converged SSAO, and the error statistics between an AO image and one
// of them. See reference/README.md for the estimators and how they differ from our SSAO.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "ssao/ao/params.h"
#include "ssao/ao/ssao.h"
#include "ssao/raster/rasterizer.h"
#include "ssao/scenes/camera.h"
#include "ssao/scenes/mesh.h"

namespace ssao::reference {

// Bump when anything that changes a reference bit changes (it is part of the cache key).
constexpr const char* kReferenceVersion = "ssao-reference-1";

// Ray offset along the geometric normal, in units of the local coordinate magnitude
// M = max |coordinate| over the surface point and its triangle's vertices (float ulp(M) = M 2^-23):
// epsilon = kOffsetUlps * M * 2^-23. Measured in bench/results/README.md ("ray offset").
constexpr double kOffsetUlps = 16.0;

struct RayAoParams {
    int rays = 256;      // cosine-weighted rays per pixel, [1, 65536]; powers of two stratify best
    float radius = 0.5f; // R: hits at distance >= R do not occlude (SsaoParams::radius)
    int falloff_power = 1; // 0: binary obscurance; p >= 1: weight (1 - d/R)^p, as in the SSAO
    uint32_t scramble = 0; // Owen scramble seed; two seeds give independent estimates
    double offset_ulps = kOffsetUlps; // ray offset (see kOffsetUlps); tests and the study vary it
};

void validate(const RayAoParams& params); // throws ssao::Error naming the bad field

// Diagnostics of one ray-traced frame (sums over foreground pixels; never part of the result).
struct RayAoStats {
    uint64_t pixels = 0;          // foreground pixels traced
    uint64_t rays = 0;            // rays traced
    uint64_t hits = 0;            // rays that hit within R
    uint64_t self_hits = 0;       // hits on the pixel's own triangle: acne (needs count_self_hits)
    uint64_t fallback_points = 0; // pixel ray parallel to its triangle: point from the depth buffer
    double max_depth_error = 0;   // max |window depth of the surface point - G-buffer depth|
    double ms = 0;                // wall time of the tracing
};

// One Embree device and BVH for one mesh, reused for any number of frames. Not copyable.
class RayTracer {
  public:
    // Copies the mesh and builds the BVH with `threads` oneTBB workers. Throws ssao::Error if
    // Embree fails.
    explicit RayTracer(const Mesh& mesh, int threads = 1);
    ~RayTracer();
    RayTracer(const RayTracer&) = delete;
    RayTracer& operator=(const RayTracer&) = delete;

    // AO in [0, 1] (1 = unoccluded, and for background pixels) for every pixel of `gbuffer`, which
    // must come from rasterize(mesh, view_matrix(camera), projection_matrix(camera), ...).
    // Bit-identical for every thread count. count_self_hits traces with rtcIntersect1 everywhere
    // (same results, slower) so that stats->self_hits is filled.
    FloatPlane ambient_occlusion(const Camera& camera, const GBuffer& gbuffer,
                                 const RayAoParams& params, int threads,
                                 RayAoStats* stats = nullptr, bool count_self_hits = false) const;

    // The Embree ISA and version in use (part of the cache key: FMA use may move a last bit).
    const std::string& backend() const { return backend_; }
    // FNV-1a 64 of the copied positions and indices (part of the cache key).
    uint64_t mesh_hash() const { return mesh_hash_; }
    // Hash of exactly the G-buffer values a result depends on: prim_id everywhere, the depth where
    // the surface point falls back to it, the normal where the triangle has no area (cache key).
    uint64_t gbuffer_inputs_hash(const Camera& camera, const GBuffer& gbuffer) const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    std::string backend_;
    uint64_t mesh_hash_ = 0;
};

// The surface point of pixel (x, y) in world space: the pixel-centre camera ray intersected with
// the plane of triangle prim_id, and that triangle's unit geometric normal facing the camera.
// Returns false for background pixels. Exposed for tests.
struct SurfacePoint {
    double p[3], n[3];
    double window_depth; // of p, for comparison with the G-buffer
    bool fallback;       // ray parallel to the plane: p reconstructed from the G-buffer depth
    bool zero_area;      // triangle without area in double: n is the G-buffer's normal
};
bool surface_point(const Mesh& mesh, const Camera& camera, const GBuffer& gbuffer, int x, int y,
                   SurfacePoint& out);

// Cache of ray-traced references outside the repository, keyed by everything that changes them:
// kReferenceVersion, Embree version and ISA, the tracer's mesh (positions, indices), the camera's
// float view and projection matrices and size, gbuffer_inputs_hash (prim_id, and the depth and
// normal values where they are used), and every RayAoParams field.
std::filesystem::path default_cache_dir(); // $SSAO_REFERENCE_CACHE, else ~/.cache/ssao-reference
std::string cache_key_text(const RayTracer& tracer, const Camera& camera, const GBuffer& gbuffer,
                           const RayAoParams& params); // the full key, stored in the file
std::string cache_key(const RayTracer& tracer, const Camera& camera, const GBuffer& gbuffer,
                      const RayAoParams& params); // FNV-1a 64 of the text: 16 hex digits

// Reads <cache_dir>/<key>.exr if present and its stored key text matches, else traces and writes
// it (atomically). `cached` says which happened. An empty cache_dir disables the cache.
FloatPlane cached_ambient_occlusion(const RayTracer& tracer, const Camera& camera,
                                    const GBuffer& gbuffer, const RayAoParams& params, int threads,
                                    const std::filesystem::path& cache_dir, bool* cached = nullptr,
                                    RayAoStats* stats = nullptr);

// The converged SSAO: our estimator (compute_ao) with `samples` (>= 1024) kernel vectors and no
// blur; every other parameter as given. What a blurred low-sample SSAO should converge to.
constexpr int kConvergedSamples = 1024;
FloatPlane converged_ssao(const GBuffer& gbuffer, const Projection& projection, SsaoParams params,
                          int threads, int samples = kConvergedSamples);

// Error of `estimate` against `reference` over foreground pixels only (prim_id != kNoPrimitive):
// background is 1 in both by definition and would dilute the figures.
struct ErrorStats {
    double rmse = 0; // sqrt(mean e^2), e = |estimate - reference|
    double mae = 0;  // mean e
    double p99 = 0;  // 99th percentile of e (nearest rank)
    double max = 0;
    double bias = 0; // mean (estimate - reference): > 0 means the estimate is too bright
    uint64_t pixels = 0;
};
ErrorStats compare_foreground(const FloatPlane& estimate, const FloatPlane& reference,
                              const GBuffer& gbuffer);

} // namespace ssao::reference
