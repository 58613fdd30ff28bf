// Ray-traced ambient occlusion from the G-buffer's pixels (Embree 3). For each foreground pixel:
//   1. p = the pixel-centre camera ray intersected with the plane of the visible triangle
//   (prim_id),
//      in double, from the same float view and projection matrices the rasterizer used;
//   2. n = that triangle's geometric normal, turned to face the camera;
//   3. AO = 1 - (1/N) sum_i w(d_i), over N cosine-weighted directions about n (Malley's method on
//      Owen-scrambled Sobol points), d_i = first hit distance from p + eps n, and
//      w(d) = [d < R] (binary obscurance, p = 0) or (1 - d/R)^p [d < R] (the SSAO's falloff).
// The cosine density cancels the cosine of the AO integral (1/pi) int_H V(w) cos(theta) dw, so each
// ray counts 1/N. Every pixel's work depends only on its own coordinates: any thread count gives
// the same bits.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include <embree3/rtcore.h>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/mat4x4.hpp>
#include <tbb/task_arena.h>

#include "low_discrepancy.h"
#include "ssao/core/parallel.h"
#include "ssao/reference/reference.h"

namespace ssao::reference {

uint64_t hash_mesh_geometry(const std::vector<glm::vec3>& positions,
                            const std::vector<uint32_t>& indices); // cache.cpp

namespace {

double now_ms() {
    using namespace std::chrono;
    return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

void embree_error(void* user, RTCError code, const char* message) {
    auto* last = static_cast<std::string*>(user);
    if (last->empty()) *last = "Embree error " + std::to_string(int(code)) + ": " + message;
}

// Everything a pixel's surface point needs, from the frame's float matrices widened to double.
struct FrameSetup {
    glm::dmat4 view, inv_view;
    double p00, p11, p22, p32;
    double origin[3]; // the camera centre the view matrix implies: inv_view * (0, 0, 0, 1)
    int width, height;
};

FrameSetup make_frame(const Camera& camera, const GBuffer& g) {
    validate_camera(camera);
    if (g.width() != camera.width || g.height() != camera.height ||
        g.prim_id.width() != g.width() || g.prim_id.height() != g.height())
        throw Error("ray-traced AO: the G-buffer's size does not match the camera's");
    const glm::mat4 proj = projection_matrix(camera);
    make_projection(proj); // throws unless it is the GL perspective form the SSAO assumes
    FrameSetup f;
    f.view = glm::dmat4(view_matrix(camera));
    f.inv_view = glm::inverse(f.view);
    f.p00 = proj[0][0];
    f.p11 = proj[1][1];
    f.p22 = proj[2][2];
    f.p32 = proj[3][2];
    for (int i = 0; i < 3; ++i) f.origin[i] = f.inv_view[3][i];
    f.width = camera.width;
    f.height = camera.height;
    return f;
}

inline double dot3(const double* a, const double* b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline void cross3(const double* a, const double* b, double* c) {
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

// Steps 1 and 2 for pixel (x, y); also the local coordinate magnitude M for the ray offset.
bool surface_point_impl(const FrameSetup& f, const std::vector<glm::vec3>& pos,
                        const std::vector<uint32_t>& idx, const GBuffer& g, int x, int y,
                        SurfacePoint& out, double& magnitude) {
    const uint32_t prim = g.prim_id.at(x, y);
    if (prim == kNoPrimitive) return false;
    if (size_t(prim) * 3 + 2 >= idx.size()) throw Error("ray-traced AO: prim_id out of range");
    // Pixel centre (x + 0.5, y + 0.5) in NDC, then the eye-space direction P^-1 (ndc, 1) with
    // w = 1 at z_eye = -1 (the same inverse as ssao::Projection, in double).
    const double ndc_x = (double(x) + 0.5) / double(f.width) * 2.0 - 1.0;
    const double ndc_y = (double(y) + 0.5) / double(f.height) * 2.0 - 1.0;
    const glm::dvec4 de(ndc_x / f.p00, ndc_y / f.p11, -1.0, 0.0);
    const glm::dvec4 dw4 = f.inv_view * de;
    const double d[3] = {dw4.x, dw4.y, dw4.z};

    double v[3][3];
    for (int k = 0; k < 3; ++k) {
        const glm::vec3& q = pos[idx[size_t(prim) * 3 + size_t(k)]];
        v[k][0] = q.x, v[k][1] = q.y, v[k][2] = q.z;
    }
    const double e1[3] = {v[1][0] - v[0][0], v[1][1] - v[0][1], v[1][2] - v[0][2]};
    const double e2[3] = {v[2][0] - v[0][0], v[2][1] - v[0][1], v[2][2] - v[0][2]};
    double n[3];
    cross3(e1, e2, n);
    const double n_len = std::sqrt(dot3(n, n)), d_len = std::sqrt(dot3(d, d));

    // Ray-plane intersection t = n.(v0 - o) / n.d; the ray leaves the eye at t = 0 and reaches
    // z_eye = -1 at t = 1, so t is also the eye depth -z_eye.
    const double ov0[3] = {v[0][0] - f.origin[0], v[0][1] - f.origin[1], v[0][2] - f.origin[2]};
    const double denom = dot3(n, d);
    double t = dot3(n, ov0) / denom;
    out.fallback = false;
    // Nearly edge-on (|cos| < 1e-9) the plane point is meaningless: use the depth buffer's
    // point, z_eye = -P32 / (ndc_z + P22) (inverse of ndc_z = (P22 z + P32) / -z).
    if (!(n_len > 0.0) || !(std::fabs(denom) > 1e-9 * n_len * d_len) || !(t > 0.0) ||
        !std::isfinite(t)) {
        const double ndc_z = double(g.depth.at(x, y)) * 2.0 - 1.0;
        t = f.p32 / (ndc_z + f.p22);
        out.fallback = true;
    }
    for (int i = 0; i < 3; ++i) out.p[i] = f.origin[i] + t * d[i];

    out.zero_area = !(n_len > 0.0);
    if (n_len > 0.0) {
        for (int i = 0; i < 3; ++i) n[i] = n[i] / n_len;
    } else { // zero-area triangle in double: the G-buffer's (eye-space) normal, back to world
        const glm::dvec4 ne(g.nx.at(x, y), g.ny.at(x, y), g.nz.at(x, y), 0.0);
        const glm::dvec4 nw = f.inv_view * ne;
        const double nn[3] = {nw.x, nw.y, nw.z};
        const double l = std::sqrt(dot3(nn, nn));
        if (!(l > 0.0)) throw Error("ray-traced AO: visible triangle without a normal");
        for (int i = 0; i < 3; ++i) n[i] = nn[i] / l;
    }
    // Face the camera: both sides of a surface are rendered, the visible one is towards d's origin.
    if (dot3(n, d) > 0.0)
        for (double& c : n) c = -c;
    for (int i = 0; i < 3; ++i) out.n[i] = n[i];

    // Window depth of p: z_eye = -t, ndc_z = (P22 z + P32) / -z, window = ndc_z / 2 + 1/2.
    const double z = -t;
    out.window_depth = ((f.p22 * z + f.p32) / -z) * 0.5 + 0.5;

    magnitude = 0.0;
    for (int i = 0; i < 3; ++i) {
        magnitude = std::max(magnitude, std::fabs(out.p[i]));
        for (int k = 0; k < 3; ++k) magnitude = std::max(magnitude, std::fabs(v[k][i]));
    }
    return true;
}

// w(d) of the estimator: 1 inside R for binary obscurance, (1 - d/R)^p for the falloff.
inline double occluder_weight(double t_over_r, int power) {
    if (!(t_over_r < 1.0)) return 0.0;
    const double base = 1.0 - t_over_r;
    double w = 1.0;
    for (int i = 0; i < power; ++i) w = w * base;
    return w;
}

} // namespace

struct RayTracer::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    std::string error;
    std::vector<glm::vec3> positions;
    std::vector<uint32_t> indices;
    ~Impl() {
        if (scene) rtcReleaseScene(scene);
        if (device) rtcReleaseDevice(device);
    }
};

void validate(const RayAoParams& p) {
    if (p.rays < 1 || p.rays > 65536)
        throw Error("ray-traced AO parameter rays = " + std::to_string(p.rays) +
                    " is out of range (1..65536)");
    if (!std::isfinite(p.radius) || !(p.radius > 0.0f))
        throw Error("ray-traced AO parameter radius = " + std::to_string(p.radius) +
                    " is out of range (finite, > 0)");
    if (p.falloff_power < 0 || p.falloff_power > 8)
        throw Error("ray-traced AO parameter falloff_power = " + std::to_string(p.falloff_power) +
                    " is out of range (0..8)");
    if (!std::isfinite(p.offset_ulps) || p.offset_ulps < 0.0 || p.offset_ulps > 1e9)
        throw Error("ray-traced AO parameter offset_ulps = " + std::to_string(p.offset_ulps) +
                    " is out of range (0..1e9)");
}

RayTracer::RayTracer(const Mesh& mesh, int threads) : impl_(std::make_unique<Impl>()) {
    if (mesh.indices.size() % 3 != 0)
        throw Error("ray-traced AO: index count is not a multiple of 3");
    for (uint32_t i : mesh.indices)
        if (i >= mesh.positions.size()) throw Error("ray-traced AO: vertex index out of range");
    impl_->positions = mesh.positions;
    impl_->indices = mesh.indices;
    mesh_hash_ = hash_mesh_geometry(impl_->positions, impl_->indices);

    // A fixed ISA, so that the cached bits do not depend on which CPU built them: AVX2 where the
    // CPU has it (Embree's AVX-512 single-ray path is no faster here), else Embree's choice.
    const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    const char* config = avx2 ? "isa=avx2,verbose=0" : "verbose=0";
    backend_ =
        std::string("embree-") + RTC_VERSION_STRING + (avx2 ? "/avx2" : "/native") + "/robust/high";
    impl_->device = rtcNewDevice(config);
    if (!impl_->device)
        throw Error("ray-traced AO: rtcNewDevice failed (" + std::string(config) + ")");
    rtcSetDeviceErrorFunction(impl_->device, embree_error, &impl_->error);

    RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    const size_t nv = mesh.positions.size(), nt = mesh.triangle_count();
    // Embree copies into its own (padded) buffers; primID is then the index of the input triangle.
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                           RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                           std::max<size_t>(nv, 1)));
    auto* ib = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), nt));
    if (!vb || (nt > 0 && !ib)) {
        rtcReleaseGeometry(geom);
        throw Error("ray-traced AO: " + impl_->error);
    }
    for (size_t i = 0; i < nv; ++i) {
        vb[3 * i + 0] = mesh.positions[i].x;
        vb[3 * i + 1] = mesh.positions[i].y;
        vb[3 * i + 2] = mesh.positions[i].z;
    }
    std::copy(mesh.indices.begin(), mesh.indices.end(), ib);
    rtcCommitGeometry(geom);
    impl_->scene = rtcNewScene(impl_->device);
    // Robust: watertight traversal and intersection, so rays through shared edges cannot leak.
    rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
    rtcAttachGeometry(impl_->scene, geom);
    rtcReleaseGeometry(geom);
    tbb::task_arena arena(std::max(1, threads));
    arena.execute([&] { rtcCommitScene(impl_->scene); });
    if (!impl_->error.empty()) throw Error("ray-traced AO: " + impl_->error);
}

RayTracer::~RayTracer() = default;

FloatPlane RayTracer::ambient_occlusion(const Camera& camera, const GBuffer& g,
                                        const RayAoParams& params, int threads, RayAoStats* stats,
                                        bool count_self_hits) const {
    validate(params);
    const FrameSetup f = make_frame(camera, g);
    const int W = g.width(), H = g.height();
    FloatPlane out(W, H, 1.0f);
    const double t0 = now_ms();

    // Per-row diagnostics, summed in row order afterwards (no shared counters).
    struct RowStats {
        uint64_t pixels = 0, rays = 0, hits = 0, self_hits = 0, fallback = 0;
        double max_depth_error = 0;
    };
    std::vector<RowStats> rows(static_cast<size_t>(H));
    const float radius = params.radius;
    const double inv_radius = 1.0 / double(params.radius);
    const bool binary = params.falloff_power == 0;
    const bool use_intersect = !binary || count_self_hits;
    const uint32_t n_rays = uint32_t(params.rays);
    RTCScene scene = impl_->scene;

    parallel_chunks(threads, H, 1, [&](int y0, int y1) {
        RTCIntersectContext context;
        for (int y = y0; y < y1; ++y) {
            RowStats& rs = rows[size_t(y)];
            float* row = out.row(y);
            for (int x = 0; x < W; ++x) {
                SurfacePoint sp;
                double magnitude = 0;
                if (!surface_point_impl(f, impl_->positions, impl_->indices, g, x, y, sp,
                                        magnitude))
                    continue;
                ++rs.pixels;
                rs.fallback += sp.fallback ? 1 : 0;
                rs.max_depth_error = std::max(
                    rs.max_depth_error, std::fabs(sp.window_depth - double(g.depth.at(x, y))));
                // Offset above the plane by offset_ulps float ulps of the local magnitude: covers
                // the rounding of the origin to float and Embree's intersection error (see
                // kOffsetUlps and the measurement in bench/results/README.md).
                const double eps = params.offset_ulps * magnitude * 0x1.0p-23;
                const float ox = float(sp.p[0] + eps * sp.n[0]);
                const float oy = float(sp.p[1] + eps * sp.n[1]);
                const float oz = float(sp.p[2] + eps * sp.n[2]);
                double tb[3], bb[3];
                detail::orthonormal_basis(sp.n, tb, bb);
                const uint32_t seed0 = detail::pixel_seed(x, y, params.scramble, 0);
                const uint32_t seed1 = detail::pixel_seed(x, y, params.scramble, 1);
                const uint32_t prim = g.prim_id.at(x, y);

                double occlusion = 0.0;
                for (uint32_t i = 0; i < n_rays; ++i) {
                    const double u =
                        detail::to_unit(detail::owen_scramble(detail::sobol_dim0(i), seed0));
                    const double v =
                        detail::to_unit(detail::owen_scramble(detail::sobol_dim1(i), seed1));
                    double lx, ly, lz;
                    detail::cosine_hemisphere(u, v, lx, ly, lz);
                    RTCRayHit rh;
                    rh.ray.org_x = ox;
                    rh.ray.org_y = oy;
                    rh.ray.org_z = oz;
                    rh.ray.tnear = 0.0f;
                    rh.ray.dir_x = float(lx * tb[0] + ly * bb[0] + lz * sp.n[0]);
                    rh.ray.dir_y = float(lx * tb[1] + ly * bb[1] + lz * sp.n[1]);
                    rh.ray.dir_z = float(lx * tb[2] + ly * bb[2] + lz * sp.n[2]);
                    rh.ray.time = 0.0f;
                    rh.ray.tfar = radius;
                    rh.ray.mask = 0xffffffffu;
                    rh.ray.id = 0;
                    rh.ray.flags = 0;
                    rtcInitIntersectContext(&context);
                    bool hit;
                    double t = 0.0;
                    if (use_intersect) {
                        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
                        rtcIntersect1(scene, &context, &rh);
                        hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
                        t = rh.ray.tfar;
                        if (hit && rh.hit.primID == prim) ++rs.self_hits;
                    } else {
                        rtcOccluded1(scene, &context, &rh.ray);
                        hit = rh.ray.tfar < 0.0f; // Embree sets tfar = -inf on a hit
                    }
                    if (!hit) continue;
                    ++rs.hits;
                    occlusion +=
                        binary ? 1.0 : occluder_weight(t * inv_radius, params.falloff_power);
                }
                rs.rays += n_rays;
                row[x] = float(1.0 - occlusion / double(n_rays));
            }
        }
    });
    if (stats) {
        *stats = RayAoStats{};
        for (const RowStats& rs : rows) {
            stats->pixels += rs.pixels;
            stats->rays += rs.rays;
            stats->hits += rs.hits;
            stats->self_hits += rs.self_hits;
            stats->fallback_points += rs.fallback;
            stats->max_depth_error = std::max(stats->max_depth_error, rs.max_depth_error);
        }
        stats->ms = now_ms() - t0;
    }
    return out;
}

uint64_t RayTracer::gbuffer_inputs_hash(const Camera& camera, const GBuffer& g) const {
    const FrameSetup f = make_frame(camera, g);
    // FNV-1a 64 over prim_id, then the depth of fallback pixels and the normal of pixels whose
    // triangle has no area in double: exactly the G-buffer values a result can depend on.
    uint64_t h = hash_plane(g.prim_id);
    auto mix = [&h](const float& v) {
        const auto* b = reinterpret_cast<const unsigned char*>(&v);
        for (size_t i = 0; i < sizeof v; ++i) h = (h ^ b[i]) * 0x100000001b3ull;
    };
    for (int y = 0; y < g.height(); ++y)
        for (int x = 0; x < g.width(); ++x) {
            SurfacePoint sp;
            double magnitude;
            if (!surface_point_impl(f, impl_->positions, impl_->indices, g, x, y, sp, magnitude))
                continue;
            if (sp.fallback) mix(g.depth.at(x, y));
            if (sp.zero_area) mix(g.nx.at(x, y)), mix(g.ny.at(x, y)), mix(g.nz.at(x, y));
        }
    return h;
}

bool surface_point(const Mesh& mesh, const Camera& camera, const GBuffer& gbuffer, int x, int y,
                   SurfacePoint& out) {
    const FrameSetup f = make_frame(camera, gbuffer);
    if (x < 0 || y < 0 || x >= f.width || y >= f.height)
        throw Error("surface_point: pixel outside");
    double magnitude;
    return surface_point_impl(f, mesh.positions, mesh.indices, gbuffer, x, y, out, magnitude);
}

} // namespace ssao::reference
