// Hard cases for depth precision: what a float depth buffer keeps of the eye depth for far/near
// ratios 1e2 .. 1e7, what SSAO reconstructs from it, what vanishes against the clear value, and
// the GL convention against reversed-Z float depth.
#pragma once

#include "common.h"

namespace ssao::hard {

inline const double kRatios[] = {1e2, 1e3, 1e4, 1e5, 1e6, 1e7};
constexpr double kNear = 0.1;

inline Camera depth_camera(double ratio, int w = 2, int h = 2) {
    return camera({0, 0, 0}, {0, 0, -1}, 60, float(kNear), float(kNear * ratio), w, h);
}

// The depth the rasterizer stores for a fronto-parallel quad at eye depth t (a float).
inline float rendered_depth(const Camera& cam, float t) {
    const float s = 4.0f * t;
    const Mesh m = quad({-s, -s, -t}, {s, -s, -t}, {s, s, -t}, {-s, s, -t});
    const GBuffer g = rasterize(m, view_matrix(cam), projection_matrix(cam),
                                raster_params(cam.width, cam.height));
    return g.depth.at(0, 0);
}

// SSAO's reconstruction of the eye-space position of pixel (0, 0) of a 2 x 2 image from a
// stored GL window depth (ssao_reference.cpp, reconstruct_eye_position: float arithmetic, the
// Projection's float constants).
inline glm::dvec3 ssao_eye_position(const Projection& p, float depth) {
    const float ndc_x = (0.0f + 0.5f) / 2.0f * 2.0f - 1.0f, ndc_y = ndc_x;
    const float inv_w = 1.0f / ((depth * 2.0f - 1.0f) * p.inv_p32 + p.p22_over_p32);
    return {ndc_x * p.inv_p00 * inv_w, ndc_y * p.inv_p11 * inv_w, -inv_w};
}

// The exact eye-space point at eye depth t on the ray through pixel (0, 0) of a 2 x 2 image.
inline glm::dvec3 exact_eye_position(const glm::mat4& P, double t) {
    return pixel_ray(P, 0.5, 0.5, 2, 2) * t;
}

inline double relative_position_error(const Projection& pr, const glm::mat4& P, float d, double t) {
    const glm::dvec3 e = exact_eye_position(P, t);
    return glm::length(ssao_eye_position(pr, d) - e) / glm::length(e);
}

// Exact inverse of the GL window depth, in double, for the float matrix entries.
inline double gl_eye_depth_exact(const glm::mat4& P, double depth) {
    const double ndc = 2 * depth - 1;
    return double(P[3][2]) / (ndc + double(P[2][2]));
}

// Eye depths t, log-spaced over [near, far], with `n` points.
inline std::vector<double> log_depths(double near, double far, int n) {
    std::vector<double> t;
    for (int i = 0; i < n; ++i) t.push_back(near * std::pow(far / near, double(i) / (n - 1)));
    return t;
}

// ---------------------------------------------------------------------------------------------

inline Case depth_reconstruction() {
    Case c;
    c.id = "depth-reconstruction";
    c.group = "Depth precision";
    c.title = "Eye position SSAO reconstructs from the depth buffer, far/near 1e2 .. 1e7";
    c.risk = "GL window depth crowds towards 1 with distance: far from the camera one float step "
             "of depth spans a large eye-depth interval, and SSAO's reconstruction "
             "(ndc * inv_p32 + p22/p32) cancels catastrophically there";
    std::vector<std::vector<std::string>> rows;
    for (const double r : kRatios) {
        const Camera cam = depth_camera(r);
        const glm::mat4 P = projection_matrix(cam);
        const Projection pr = make_projection(P);
        double worst = 0, worst_exact = 0, at_mid = 0, at_half = 0, at_10n = 0;
        size_t vanished = 0, n = 0;
        for (const double td : log_depths(kNear, kNear * r, 401)) {
            const float t = float(td);
            if (!(t < cam.far)) continue;
            ++n;
            const float d = rendered_depth(cam, t);
            if (!(d < 1.0f)) {
                ++vanished;
                continue;
            }
            const double rel = relative_position_error(pr, P, d, t);
            const double rel_exact = std::fabs(gl_eye_depth_exact(P, d) - t) / t;
            worst = std::max(worst, rel);
            worst_exact = std::max(worst_exact, rel_exact);
        }
        const auto rel_at = [&](double td) {
            const float t = float(td);
            const float d = rendered_depth(cam, t);
            return d < 1.0f ? relative_position_error(pr, P, d, t) : 1.0;
        };
        at_10n = rel_at(10 * kNear);
        at_mid = rel_at(kNear * std::sqrt(r));
        at_half = rel_at(kNear * r / 2);
        // Prediction for the storage alone: half a float step of depth near 1 is 2^-25, which
        // is a relative eye-depth error of 2^-25 t (f - n) / (f n) ~ 2^-25 t / n.
        const double predicted_far = 0x1p-25 * (r - 1);
        rows.push_back({fmt(r), fmt(at_10n), fmt(at_mid), fmt(at_half), fmt(worst_exact),
                        fmt(worst), fmt(predicted_far)});
        c.check("f/n " + fmt(r) + ": max relative eye-position error (SSAO's reconstruction)",
                worst, "<=", 0x1p-22 * r);
        if (r == 1e7)
            c.check("f/n 1e7: relative error at z = f/2 (a 50 % error means no usable depth)",
                    at_half, ">=", 0.01);
        (void)vanished;
    }
    c.details =
        "Near 0.1, far = 0.1 x ratio, fovy 60. A fronto-parallel quad at each of 401 "
        "log-spaced eye depths is rasterized (so the stored value is the rasterizer's) and the "
        "eye-space position of the pixel is reconstructed as compute_ao does (float); "
        "relative error |p' - p| / |p|. The exact inverse (double, from the stored float) "
        "gives the storage error alone, as a relative eye-depth error |t' - t| / t. The bound "
        "asserted is 2^-22 x ratio (about "
        "4x the prediction 2^-25 (f/n - 1) for storage alone at the far plane: the float "
        "reconstruction adds about as much again).\n" +
        table({"far/near", "SSAO at 10 n", "SSAO at sqrt(n f)", "SSAO at f/2",
               "max, exact inverse (storage)", "max, SSAO", "predicted at f (storage)"},
              rows);
    return c;
}

// ---------------------------------------------------------------------------------------------

inline Case depth_precision_ao() {
    Case c;
    c.id = "depth-precision-ao";
    c.group = "Depth precision";
    c.title = "What depth precision does to AO (a 60 degree plane far from the camera)";
    c.risk = "Once the reconstruction error exceeds the bias (0.02 R), a flat surface occludes "
             "itself: speckled darkening that grows with distance and far/near";
    const int W = 96, H = 64;
    std::vector<std::vector<std::string>> rows;
    size_t dark_small_ratios = 0;
    for (const double r : kRatios) {
        const double far = kNear * r;
        for (const double frac : {0.1, 0.5}) {
            const double D = far * frac; // distance to the plane's centre
            const Camera cam =
                camera({0, 0, float(D)}, {0, 0, 0}, 60, float(kNear), float(far), W, H);
            // A plane through the target tilted 60 degrees away from the viewer, 40 D wide.
            const double a = 60.0 * 0.017453292519943295;
            const glm::dvec2 cs(0.5, 0.8660254037844386); // cos, sin of 60 degrees
            (void)a;
            const glm::dvec3 u(20 * D, 0, 0), v(0, 20 * D * cs.x, -20 * D * cs.y);
            const Mesh m =
                quad(glm::vec3(-u - v), glm::vec3(u - v), glm::vec3(u + v), glm::vec3(-u + v));
            SsaoParams p;
            p.occlusion.radius = float(0.05 * D);
            p.sampling.samples = 16;
            p.blur.mode = BlurMode::none;
            const glm::mat4 P = projection_matrix(cam);
            const GBuffer g = rasterize(m, view_matrix(cam), P, raster_params(W, H));
            const FloatPlane ao = compute_ao(g, make_projection(P), p, SimdPath::automatic, 1);
            size_t px = 0, dark = 0;
            double sum = 0;
            for (int y = 0; y < H; ++y)
                for (int x = 0; x < W; ++x)
                    if (g.depth.at(x, y) < 1.0f) {
                        ++px;
                        dark += ao.at(x, y) < 1.0f;
                        sum += ao.at(x, y);
                    }
            const double mean = px ? sum / px : 1.0;
            rows.push_back({fmt(r), fmt(frac) + " f", fmt(double(px)),
                            fmt(100.0 * dark / std::max<size_t>(px, 1)) + " %", fmt(1 - mean)});
            if (r <= 1e4) dark_small_ratios += dark;
            // Measured (deterministic input; AO bits are the same on every path): 1.8e-4 at
            // 1e5, 0.013 at 1e6, 0.10 at 1e7 (plane at f/2).
            if (r >= 1e5 && frac == 0.5)
                c.check("f/n " + fmt(r) + ", plane at f/2: AO deficit 1 - mean (self-occlusion)",
                        1 - mean, "<=",
                        r == 1e5   ? 1e-3
                        : r == 1e6 ? 0.03
                                   : 0.2);
        }
    }
    c.check("f/n <= 1e4 (planes at 0.1 f and 0.5 f): pixels with AO < 1", double(dark_small_ratios),
            "==", 0);
    c.details = "96 x 64 pixels, 16 samples, radius 0.05 D (so the kernel covers the same part "
                "of the screen at every distance D), bias 0.02 R, no blur. A plane is exactly "
                "unoccluded in exact arithmetic; any darkening is depth-buffer error.\n" +
                table({"far/near", "plane at", "plane px", "px with AO < 1", "1 - mean AO"}, rows);
    return c;
}

// ---------------------------------------------------------------------------------------------

inline Case far_plane_vanish() {
    Case c;
    c.id = "far-plane-vanish";
    c.group = "Depth precision";
    c.title = "Geometry near the far plane that rounds to depth 1.0";
    c.risk = "A surface in front of the far plane whose window depth rounds to 1.0f fails LESS "
             "against the clear value 1.0 and disappears (SSAO then treats it as background)";
    std::vector<std::vector<std::string>> rows;
    double worst_agreement = 0;
    for (const double r : kRatios) {
        const Camera cam = depth_camera(r);
        const double far = double(cam.far), near = double(cam.near);
        const glm::mat4 P = projection_matrix(cam);
        // Largest float eye depth that is still drawn, by bisection over float bit patterns
        // between f/2 and 4f (window depth grows with t).
        uint32_t lo, hi;
        float flo = float(far / 2), fhi = float(4 * far);
        std::memcpy(&lo, &flo, 4);
        std::memcpy(&hi, &fhi, 4);
        while (hi - lo > 1) {
            const uint32_t mid = lo + (hi - lo) / 2;
            float t;
            std::memcpy(&t, &mid, 4);
            (rendered_depth(cam, t) < 1.0f ? lo : hi) = mid;
        }
        float last;
        std::memcpy(&last, &lo, 4);
        const double lost = (far - double(last)) / far;
        // d = (-m22 + m32 / t) / 2 + 1/2 rounds to 1.0f once it reaches 1 - 2^-25, i.e. for
        // t >= m32 / (1 + m22 - 2^-24), with the float matrix entries m22, m32.
        const double m22 = double(P[2][2]), m32 = double(P[3][2]);
        const double predicted_t = m32 / (1 + m22 - 0x1p-24);
        // With exact matrix entries: 1 - d = n (f - t) / (t (f - n)) < 2^-25.
        const double ideal = 1 - 1 / (1 + 0x1p-25 * (far - near) / near);
        const double agreement = std::fabs(double(last) / predicted_t - 1);
        worst_agreement = std::max(worst_agreement, agreement);
        rows.push_back({fmt(r), fmt(double(last)), fmt(lost * 100) + " %",
                        fmt((far - predicted_t) / far * 100) + " %", fmt(ideal * 100) + " %"});
        if (r <= 1e3)
            c.check("f/n " + fmt(r) + ": part of [0, f] lost (%)", lost * 100, "<=", 0.01);
        if (r == 1e7) c.check("f/n 1e7: part of [0, f] lost (%)", lost * 100, ">=", 20);
    }
    c.check("farthest drawn depth against the prediction from the float matrix (relative)",
            worst_agreement, "<=", 1e-6);
    c.details = "Fronto-parallel quads at eye depth t; the last float t still drawn (d < 1.0f), "
                "found by bisection over float bit patterns. d rounds to 1.0 once 1 - d < 2^-25. "
                "With the float matrix entries m22 = -(f+n)/(f-n) and m32 = -2fn/(f-n) that is "
                "t >= m32 / (1 + m22 - 2^-24). 1 + m22 = -2n/(f-n) is a small difference: m22 "
                "near -1 is rounded by up to 2^-25, a relative error of up to 2^-26 (f-n)/n in "
                "1 + m22, and the effective far plane moves by as much (0.15 % at 1e5, 15 % at "
                "1e7). At 1e4 and 1e5 it lands beyond f (negative loss: geometry slightly "
                "beyond the far plane is still drawn - the rasterizer clips only at the near "
                "plane and relies on the depth test against 1.0 at the far end, as GL's far "
                "clip would with the "
                "same matrix). With exact entries the loss would be the last column. "
                "Reversed-Z (next case) loses nothing: its d tends to 0, where floats are "
                "densest.\n" +
                table({"far/near", "farthest visible t", "lost part of [0, f]",
                       "predicted (float matrix)", "with exact matrix entries"},
                      rows);
    return c;
}

// ---------------------------------------------------------------------------------------------

struct ConventionError {
    double max_storage = 0, max_float = 0, median_float = 0, vanished = 0;
};

// Stores float32 depth for exact eye depths t under one convention and reconstructs t, exactly
// from the stored float (storage error) and with the shader's float formula (what SSAO gets).
inline ConventionError convention_error(double r, bool reversed) {
    const float n = float(kNear), f = float(kNear * r);
    ConventionError e;
    std::vector<double> rel;
    // Matrix entries in float, as projection_matrix computes them.
    float m22, m32;
    if (!reversed) { // GL: clip z in [-1, 1], window depth d = z / 2 + 1 / 2, near -> 0
        m22 = -(f + n) / (f - n);
        m32 = -(2.0f * f * n) / (f - n);
    } else { // reversed-Z, glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE): d = clip z / w, near -> 1
        m22 = n / (f - n);
        m32 = f * n / (f - n);
    }
    // The reconstruction constants of Projection (inv_p32, p22_over_p32), in float.
    const float inv_p32 = 1.0f / m32, p22_over_p32 = m22 / m32;
    const std::vector<double> ts = log_depths(double(n), double(f), 10001);
    size_t vanished = 0;
    for (const double t : ts) {
        if (!(t < double(f))) continue;
        const double clip_z = double(m22) * -t + double(m32);
        const double ndc = clip_z / t;
        const float d = float(reversed ? ndc : 0.5 * ndc + 0.5);
        const bool lost = reversed ? !(d > 0.0f) : !(d < 1.0f); // equal to the clear value
        if (lost) {
            ++vanished;
            continue;
        }
        const double stored_ndc = reversed ? double(d) : 2.0 * double(d) - 1.0;
        const double t_exact = double(m32) / (stored_ndc + double(m22));
        const float ndc_f = reversed ? d : d * 2.0f - 1.0f;
        const float t_float = 1.0f / (ndc_f * inv_p32 + p22_over_p32);
        e.max_storage = std::max(e.max_storage, std::fabs(t_exact - t) / t);
        const double rf = std::fabs(double(t_float) - t) / t;
        e.max_float = std::max(e.max_float, rf);
        rel.push_back(rf);
    }
    std::sort(rel.begin(), rel.end());
    e.median_float = rel.empty() ? 1.0 : rel[rel.size() / 2];
    e.vanished = double(vanished) / double(ts.size());
    return e;
}

inline Case reversed_z() {
    Case c;
    c.id = "reversed-z";
    c.group = "Depth precision";
    c.title = "GL depth against reversed-Z float depth ([0, 1] clip z)";
    c.risk = "Choosing the wrong convention wastes the float exponent: GL's window depth maps far "
             "depths to values near 1 (fixed 2^-24 spacing), reversed-Z maps them near 0 (spacing "
             "proportional to the value)";
    std::vector<std::vector<std::string>> rows;
    double win_min = INFINITY, gl_1e7 = 0, rz_1e7 = 0, rz_worst = 0, rz_lost = 0;
    for (const double r : kRatios) {
        const ConventionError gl = convention_error(r, false), rz = convention_error(r, true);
        rows.push_back({fmt(r), fmt(gl.max_storage), fmt(rz.max_storage), fmt(gl.max_float),
                        fmt(rz.max_float), fmt(gl.median_float), fmt(rz.median_float),
                        fmt(gl.max_float / rz.max_float) + "x", fmt(gl.vanished * 100) + " %",
                        fmt(rz.vanished * 100) + " %"});
        if (r >= 1e3) win_min = std::min(win_min, gl.max_float / rz.max_float);
        rz_worst = std::max(rz_worst, rz.max_float);
        if (r == 1e7) gl_1e7 = gl.max_float, rz_1e7 = rz.max_float;
        rz_lost += rz.vanished;
    }
    c.check("reversed-Z: max relative error over all ratios (float reconstruction)", rz_worst,
            "<=", 4 * 0x1p-24);
    c.check("reversed-Z: samples lost to the clear value, all ratios", rz_lost, "==", 0);
    c.check("GL: max relative error at f/n 1e7 (float reconstruction)", gl_1e7, ">=", 0.1);
    c.check("smallest gain of reversed-Z over GL for f/n >= 1e3 (max error ratio)", win_min,
            ">=", 10);
    char conclusion[1024];
    std::snprintf(conclusion, sizeof conclusion,
                  "**Conclusion: reversed-Z wins, by a factor that grows with far/near.** Its "
                  "relative eye-depth error stays at about %.2g (a few float ulps) for every "
                  "ratio up to 1e7, while GL's grows like 2^-25 f/n at the far plane: %.3g at "
                  "1e7, %.3gx worse. GL also loses the farthest part of the range to the clear "
                  "value (see far-plane-vanish); reversed-Z loses none. Reversed-Z needs a "
                  "[0, 1] clip z (glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE)), depth test "
                  "GREATER, clear 0.0, and the reconstruction 1/t = d / m32 + m22 / m32 with "
                  "m22 = n/(f-n), m32 = f n/(f-n). (Without glClipControl, a GPU computes the "
                  "window depth 0.5 z + 0.5 in float after the divide, which discards the small "
                  "values near 0 that reversed-Z relies on.)\n",
                  rz_worst, gl_1e7, gl_1e7 / rz_1e7);
    c.details = std::string("Near 0.1, far = 0.1 x ratio; 10001 log-spaced exact eye depths t in "
                            "[n, f). Each convention stores float32 depth (one rounding of the "
                            "double-precision value from the float matrix entries) and "
                            "reconstructs t exactly from that float (storage) and with the "
                            "shader's float formula. Relative error |t' - t| / t.\n") +
                table({"far/near", "GL storage", "RZ storage", "GL float", "RZ float", "GL median",
                       "RZ median", "GL / RZ (max)", "GL samples = clear", "RZ samples = clear"},
                      rows) +
                "\n" + conclusion;
    return c;
}

} // namespace ssao::hard
