// What one fuzz input does, shared by the libFuzzer targets (fuzz_loaders.cpp, fuzz_raster.cpp)
// and by the regression replay in the normal test suite (tests/test_bad_input.cpp), so that a
// saved crash input replays exactly what crashed. Header-only: the test binary is built from
// tests/test_*.cpp alone.
//
// Each function returns "" when the input was handled correctly (loaded, or refused with an
// ssao::Error) and a description of the broken invariant otherwise. A crash, a sanitizer report,
// a hang or an exception other than ssao::Error escapes as such.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "ssao/ao/pipeline.h"
#include "ssao/ao/ssao.h"
#include "ssao/core/parallel.h"
#include "ssao/raster/rasterizer.h"
#include "ssao/scenes/camera.h"
#include "ssao/scenes/scene.h"

namespace ssao::fuzz {

// ---------------------------------------------------------------------------------------------
// Loaders: byte 0 picks the kind of file, the rest is its content.
//
// The loaders take a path, so the content goes to a file in a private temporary folder (one per
// process). .view and .scene inputs may name meshes; so that a fuzzed path can never reach the
// rest of the file system, inputs of those two kinds that contain '/' or '\' are skipped, and the
// folder holds small valid meshes m.obj, m.ply, m.off and m.stl for them to name.

inline const char* const kLoaderExtensions[] = {".obj",  ".ply",   ".off", ".stl",
                                                ".view", ".scene", ".OBJ", ".Ply"};
constexpr size_t kLoaderKinds = sizeof(kLoaderExtensions) / sizeof(kLoaderExtensions[0]);

class ScratchDir {
  public:
    ScratchDir() {
        dir_ = std::filesystem::temp_directory_path() /
               ("ssao-fuzz-" + std::to_string(long(::getpid())));
        std::filesystem::create_directories(dir_);
        put("m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
        put("m.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n"
                     "3 1 2 3\n");
        put("m.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float "
                     "y\nproperty float z\nelement face 1\nproperty list uchar int "
                     "vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
        put("m.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                     "vertex 0 1 0\nendloop\nendfacet\nendsolid t\n");
    }
    ~ScratchDir() {
        std::error_code ec;
        std::filesystem::remove_all(dir_, ec);
    }
    std::filesystem::path put(const std::string& name, const std::string& bytes) const {
        const std::filesystem::path p = dir_ / name;
        std::ofstream out(p, std::ios::binary | std::ios::trunc);
        out.write(bytes.data(), std::streamsize(bytes.size()));
        return p;
    }

  private:
    std::filesystem::path dir_;
};

inline const ScratchDir& scratch() {
    static const ScratchDir dir;
    return dir;
}

// What every successfully loaded mesh must satisfy (scenes/include/ssao/scenes/mesh.h).
inline std::string check_mesh(const Mesh& m) {
    if (m.indices.empty() || m.indices.size() % 3 != 0) return "index count not a multiple of 3";
    for (const uint32_t i : m.indices)
        if (i >= m.positions.size()) return "index out of range";
    for (const glm::vec3& p : m.positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            return "non-finite position";
    if (m.normals.size() != m.positions.size()) return "not one normal per position";
    for (const glm::vec3& n : m.normals) {
        const double len = std::sqrt(double(n.x) * n.x + double(n.y) * n.y + double(n.z) * n.z);
        if (!(std::fabs(len - 1.0) <= 1e-5)) return "normal not of unit length";
    }
    return "";
}

inline std::string loader_one_input(const uint8_t* data, size_t size) {
    if (size < 1) return "";
    const char* ext = kLoaderExtensions[data[0] % kLoaderKinds];
    const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
    const bool scene = !std::strcmp(ext, ".view") || !std::strcmp(ext, ".scene");
    if (scene && bytes.find_first_of("/\\") != std::string::npos) return "";
    const std::filesystem::path path = scratch().put(std::string("input") + ext, bytes);
    try {
        if (scene) {
            const Scene s = load_scene(path);
            validate_camera(s.camera); // a loaded camera must be usable
            const std::string problem = check_mesh(s.mesh);
            if (!problem.empty()) return "scene mesh: " + problem;
        } else {
            LoadStats stats;
            const Mesh m = load_mesh(path, &stats);
            const std::string problem = check_mesh(m);
            if (!problem.empty()) return problem;
            if (stats.triangles != m.triangle_count() || stats.vertices != m.positions.size())
                return "LoadStats disagree with the mesh";
        }
    } catch (const Error& e) {
        // Refusals must say which file.
        if (std::string(e.what()).find(path.string()) == std::string::npos)
            return std::string("error message does not name the file: ") + e.what();
    }
    return "";
}

// ---------------------------------------------------------------------------------------------
// Rasterizer + SSAO on fuzzed triangles, matrices and parameters, at most 40 x 40 pixels.

class Reader {
  public:
    Reader(const uint8_t* d, size_t n) : d_(d), n_(n) {}
    bool empty() const { return i_ >= n_; }
    uint8_t u8() { return i_ < n_ ? d_[i_++] : 0; }
    uint16_t u16() { return uint16_t(u8() | (u8() << 8)); }
    uint32_t u32() { return uint32_t(u16()) | (uint32_t(u16()) << 16); }
    float raw_float() {
        const uint32_t b = u32();
        float f;
        std::memcpy(&f, &b, 4);
        return f;
    }
    // Mostly tame values (a 16-bit fixed-point number scaled by a chosen power of two), sometimes
    // any bit pattern: NaN, infinities, denormals, 1e38.
    float number() {
        const uint8_t mode = u8();
        if (mode >= 240) return raw_float();
        const int16_t v = int16_t(u16());
        return std::ldexp(float(v), int(mode % 48) - 30);
    }
    glm::vec3 vec3() {
        const float x = number(), y = number();
        return {x, y, number()};
    }

  private:
    const uint8_t* d_;
    size_t n_, i_ = 0;
};

inline bool same_bits(const FloatPlane& a, const FloatPlane& b) {
    return hash_plane(a) == hash_plane(b);
}

inline std::string raster_one_input(const uint8_t* data, size_t size) {
    Reader in(data, size);
    const uint8_t flags = in.u8();
    const int matrix_mode = flags & 3; // 0, 1: camera; 2: raw view; 3: raw view and projection
    const bool cull = flags & 4;
    const bool with_normals = flags & 8;
    // Compared against 1 thread. Not more threads than this machine has: above that,
    // parallel_chunks raises TBB's global limit for the call, and rebuilding the thread pool
    // per call would make each input 10x slower.
    const int threads = std::min(2 + ((flags >> 4) & 1), std::max(2, hardware_threads()));

    Camera cam;
    cam.width = 1 + in.u8() % 40;
    cam.height = 1 + in.u8() % 40;
    cam.eye = in.vec3();
    cam.target = in.vec3();
    cam.up = (in.u8() & 1) ? in.vec3() : glm::vec3(0, 1, 0);
    cam.fovy_deg = (in.u8() & 1) ? in.number() : 10.0f + float(in.u8() % 160);
    cam.near = in.number();
    cam.far = in.number();
    glm::mat4 view(1.0f), proj(1.0f);
    if (matrix_mode < 2) {
        if (find_camera_problem(cam)) {
            // Refused cameras must be refused by the whole pipeline too.
            try {
                render_frame(Mesh(), cam, SsaoParams());
            } catch (const Error&) {
                return "";
            }
            return "render_frame accepted a camera that find_camera_problem refuses";
        }
        view = view_matrix(cam);
        proj = projection_matrix(cam);
    } else {
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) view[c][r] = in.number();
        if (matrix_mode == 3) {
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) proj[c][r] = in.number();
        } else { // a GL perspective with fuzzed entries
            proj = glm::mat4(0.0f);
            proj[0][0] = in.number();
            proj[1][1] = in.number();
            proj[2][2] = in.number();
            proj[2][3] = -1.0f;
            proj[3][2] = in.number();
        }
    }

    SsaoParams p;
    p.sampling.samples = 1 + in.u8() % 24;
    p.occlusion.radius = in.number();
    p.occlusion.bias = float(in.u8() % 100) / 100.0f;
    p.occlusion.falloff_power = in.u8() % 9;
    p.sampling.noise_size = 1 + in.u8() % 6;
    p.sampling.seed = in.u16();
    const uint8_t pf = in.u8();
    p.sampling.hemisphere = !(pf & 1);
    p.blur.mode = pf & 2 ? BlurMode::depth : (pf & 4 ? BlurMode::none : BlurMode::box);
    p.blur.size = (pf >> 3) % 7;
    p.blur.depth_tolerance = 0.01f + float(in.u8()) / 64.0f;

    Mesh mesh;
    const int nv = 3 + in.u8() % 30;
    for (int i = 0; i < nv && !in.empty(); ++i) mesh.positions.push_back(in.vec3());
    if (mesh.positions.empty()) return "";
    if (with_normals)
        for (size_t i = 0; i < mesh.positions.size(); ++i) mesh.normals.push_back(in.vec3());
    while (!in.empty() && mesh.indices.size() < 3 * 96)
        mesh.indices.push_back(uint32_t(in.u8() % mesh.positions.size()));
    mesh.indices.resize(mesh.indices.size() / 3 * 3);

    RasterParams rp;
    rp.width = cam.width;
    rp.height = cam.height;
    rp.cull_backfaces = cull;
    rp.threads = 1;
    RasterStats st;
    const GBuffer g = rasterize(mesh, view, proj, rp, &st);
    const int W = g.width(), H = g.height();
    if (W != cam.width || H != cam.height) return "G-buffer has the wrong size";
    if (st.triangles_in != mesh.triangle_count()) return "stats: triangles_in";
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const float d = g.depth.at(x, y);
            const uint32_t prim = g.prim_id.at(x, y);
            const float nx = g.nx.at(x, y), ny = g.ny.at(x, y), nz = g.nz.at(x, y);
            if (!(d >= 0.0f && d <= 1.0f)) return "depth outside [0, 1]";
            if ((d < 1.0f) != (prim != kNoPrimitive)) return "depth < 1 without a primitive";
            if (prim != kNoPrimitive && prim >= mesh.triangle_count()) return "bad prim_id";
            if (prim == kNoPrimitive) {
                if (nx != 0.0f || ny != 0.0f || nz != 0.0f) return "background normal not 0";
            } else {
                const double len = std::sqrt(double(nx) * nx + double(ny) * ny + double(nz) * nz);
                if (!(std::fabs(len - 1.0) <= 1e-5)) return "normal not of unit length";
            }
        }
    rp.threads = threads;
    const GBuffer g2 = rasterize(mesh, view, proj, rp);
    if (!same_bits(g.depth, g2.depth) || hash_plane(g.prim_id) != hash_plane(g2.prim_id) ||
        !same_bits(g.nx, g2.nx) || !same_bits(g.ny, g2.ny) || !same_bits(g.nz, g2.nz))
        return "rasterize depends on the thread count";
    const Plane<uint32_t> cover = count_coverage(mesh, view, proj, rp);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            if ((cover.at(x, y) > 0) != (g.depth.at(x, y) < 1.0f))
                return "count_coverage disagrees with the depth buffer";

    Projection pr;
    try {
        pr = make_projection(proj);
    } catch (const Error&) {
        return ""; // not a perspective: SSAO refuses it, nothing more to test
    }
    try {
        validate(p);
    } catch (const Error&) {
        try {
            compute_ao(g, pr, p, SimdPath::scalar, 1);
        } catch (const Error&) {
            return "";
        }
        return "compute_ao accepted parameters that validate refuses";
    }
    const FloatPlane ao = compute_ao(g, pr, p, SimdPath::scalar, 1);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const float a = ao.at(x, y);
            if (!(a >= 0.0f && a <= 1.0f)) return "raw AO outside [0, 1]";
            if (g.depth.at(x, y) == 1.0f && a != 1.0f) return "background AO is not 1";
        }
    const FloatPlane blurred = blur_ao(ao, g, pr, p, SimdPath::scalar, 1);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            if (!(blurred.at(x, y) >= 0.0f && blurred.at(x, y) <= 1.0f))
                return "blurred AO outside [0, 1]";
    for (SimdPath k : {SimdPath::sse41, SimdPath::avx2, SimdPath::avx512, SimdPath::neon}) {
        if (!simd_path_supported(k)) continue;
        const FloatPlane a = compute_ao(g, pr, p, k, threads);
        if (!same_bits(a, ao)) return std::string("raw AO differs on path ") + to_string(k);
        if (!same_bits(blur_ao(a, g, pr, p, k, threads), blurred))
            return std::string("blurred AO differs on path ") + to_string(k);
    }
    return "";
}

} // namespace ssao::fuzz
