// The fixed, versioned workload of `ssao bench` (docs/bench-score.md): its scenes, its pinned
// parameters, and the hashes its frames must have. Header-only so that the test suite can build
// exactly the same workload without linking the tool.
//
// Changing anything here that changes an output bit (a scene, a parameter, the image size) is a
// new workload: bump the version string and paste the table that `ssao bench --print-hashes`
// prints. A library change that changes output bits needs the same (the test
// "bench workload: the expected hashes are current" fails until then).
#pragma once

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

#include "ssao/ao/pipeline.h"
#include "ssao/scenes/builtin.h"
#include "ssao/scenes/scene.h"

namespace ssao::workload {

constexpr int kWidth = 1920, kHeight = 1080;
constexpr const char* kStandardVersion = "ssao-bench-1";
constexpr const char* kExtendedVersion = "ssao-bench-ext-2";
constexpr const char* kFrameVersion = "ssao-bench-frame-1";
constexpr int kFrame4kWidth = 3840, kFrame4kHeight = 2160;

// --- the two parameter presets -------------------------------------------------------------------

enum class Preset { light, heavy };

inline const char* to_string(Preset p) {
    return p == Preset::light ? "light" : "heavy";
}

// Every SsaoParams field is set here, so a change of a library default cannot change the workload.
inline SsaoParams preset_params(Preset p, float radius) {
    SsaoParams s;
    s.sampling.samples = p == Preset::light ? 8 : 32;
    s.occlusion.radius = radius;
    s.occlusion.bias = 0.02f;
    s.occlusion.falloff_power = 1;
    s.sampling.noise_size = 4;
    s.sampling.seed = 1;
    s.sampling.hemisphere = true;
    s.blur.mode = p == Preset::light ? BlurMode::box : BlurMode::depth;
    s.blur.size = 4; // both blurs: a footprint of side 4, offsets -2 .. 1
    s.blur.depth_tolerance = 0.05f;
    return s;
}

// --- procedural geometry (only + - * / and sqrt)
// ---------------------------------------------------
// The floor and the balls are the scenes library's grid_plane and icosphere
// (ssao/scenes/builtin.h); the subdivided boxes are built here.

namespace detail {

// Appends `part` scaled per axis, then translated, in float. Normals are copied unchanged, which is
// exact for a uniform scale and for axis-aligned normals (the only two cases used here).
inline void append_placed(Mesh& dst, const Mesh& part, glm::vec3 scale, glm::vec3 translate) {
    const uint32_t base = static_cast<uint32_t>(dst.positions.size());
    for (const glm::vec3& p : part.positions)
        dst.positions.emplace_back(p.x * scale.x + translate.x, p.y * scale.y + translate.y,
                                   p.z * scale.z + translate.z);
    dst.normals.insert(dst.normals.end(), part.normals.begin(), part.normals.end());
    for (uint32_t i : part.indices) dst.indices.push_back(base + i);
}

// Closed cube [-0.5, 0.5]^3, each face an n x n grid with its own vertices and flat normal. With n
// a power of two every grid coordinate is exact, so the faces meet without cracks.
inline Mesh subdivided_box(int n) {
    Mesh m;
    const float step = 1.0f / static_cast<float>(n);
    for (int a = 0; a < 3; ++a)
        for (const float sign : {1.0f, -1.0f}) {
            glm::vec3 nrm(0.0f), u(0.0f), v(0.0f);
            nrm[a] = sign;
            u[(a + 1) % 3] = 1.0f; // u x v = +axis a
            v[(a + 2) % 3] = 1.0f;
            if (sign < 0.0f) std::swap(u, v); // u x v = -axis a
            const uint32_t base = static_cast<uint32_t>(m.positions.size());
            for (int j = 0; j <= n; ++j)
                for (int i = 0; i <= n; ++i) {
                    const float s = -0.5f + step * static_cast<float>(i);
                    const float t = -0.5f + step * static_cast<float>(j);
                    m.positions.push_back(nrm * 0.5f + u * s + v * t);
                    m.normals.push_back(nrm);
                }
            const auto at = [&](int i, int j) {
                return base + static_cast<uint32_t>(j * (n + 1) + i);
            };
            for (int j = 0; j < n; ++j)
                for (int i = 0; i < n; ++i) // counter-clockwise about u x v
                    m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1),
                                                       at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    return m;
}

} // namespace detail

// --- the scenes
// ------------------------------------------------------------------------------------

struct BenchScene {
    std::string name;
    Mesh mesh;
    Camera camera;
    float radius = 0;                // the pinned SSAO radius for this scene
    std::filesystem::path mesh_file; // extended workload only: the shared mesh it loads
    uintmax_t mesh_file_bytes = 0;   // ... and that file's expected size
};

// "room": the bundled default scene (ssao::default_scene(), scenes/data/default.scene), 3192
// triangles: large planes and creases, little geometry, so SSAO dominates.
inline BenchScene room_scene(int width, int height) {
    Scene s = default_scene();
    BenchScene b{"room", std::move(s.mesh), s.camera, 0.45f, {}, 0};
    b.camera.width = width;
    b.camera.height = height;
    return b;
}

// "blocks": a 40 x 40 floor with an 8 x 6 grid of pedestals, each with a ball on top and a small
// cube beside it; 294k triangles, most of them small, so the G-buffer pass has real work.
inline BenchScene blocks_scene(int width, int height) {
    using detail::append_placed;
    BenchScene b;
    b.name = "blocks";
    b.radius = 0.5f;
    const Mesh floor = grid_plane(32), pedestal = detail::subdivided_box(8),
               cube = detail::subdivided_box(4), ball = icosphere(4);
    append_placed(b.mesh, floor, {40.0f, 1.0f, 40.0f}, {0.0f, 0.0f, 0.0f});
    for (int j = 0; j < 6; ++j)
        for (int i = 0; i < 8; ++i) {
            const float x = -7.7f + 2.2f * static_cast<float>(i);
            const float z = -5.5f + 2.2f * static_cast<float>(j);
            const float h = 0.3f + 0.3f * static_cast<float>((i * 3 + j * 5) % 5);
            const float r = 0.45f + 0.1f * static_cast<float>((i + 2 * j) % 3);
            append_placed(b.mesh, pedestal, {1.4f, h, 1.4f}, {x, 0.5f * h, z});
            append_placed(b.mesh, ball, {2.0f * r, 2.0f * r, 2.0f * r}, {x, h + r, z});
            append_placed(b.mesh, cube, {0.5f, 0.5f, 0.5f}, {x + 0.85f, 0.25f, z + 0.7f});
        }
    b.camera.eye = glm::vec3(7.0f, 4.2f, 8.0f);
    b.camera.target = glm::vec3(-1.0f, 0.4f, -1.5f);
    b.camera.up = glm::vec3(0.0f, 1.0f, 0.0f);
    b.camera.fovy_deg = 45.0f;
    b.camera.near = 0.1f;
    b.camera.far = 80.0f;
    b.camera.width = width;
    b.camera.height = height;
    return b;
}

// --- workloads
// -------------------------------------------------------------------------------------

struct Item {
    std::string name; // "scene/preset"
    size_t scene = 0; // index into Workload::scenes
    Preset preset = Preset::light;
    SsaoParams params;
};

struct ExpectedHashes {
    std::string item;
    FrameHashes hashes;
};

struct Workload {
    std::string name;    // "standard" or "extended"
    std::string version; // kStandardVersion or kExtendedVersion
    int width = kWidth, height = kHeight;
    std::vector<BenchScene> scenes;
    std::vector<Item> items;
    std::vector<ExpectedHashes> expected; // valid only at kWidth x kHeight
};

inline void add_items(Workload& w, size_t scene, std::initializer_list<Preset> presets) {
    for (Preset p : presets)
        w.items.push_back({w.scenes[scene].name + "/" + to_string(p), scene, p,
                           preset_params(p, w.scenes[scene].radius)});
}

// The expected hashes at 1920 x 1080 (identical for every thread count and kernel path). Paste the
// output of `ssao bench --print-hashes` here, and only on purpose.
inline std::vector<ExpectedHashes> standard_expected() {
    // clang-format off
    return {
        // @@standard-hashes
        {"room/light", {0x069885da3421d8a0u, 0xd0aaa996a3338d48u, 0x608b225d4cc0ed49u, 0xaf64390a818862f4u, 0x61b6312b0d830cd5u}},
        {"room/heavy", {0x069885da3421d8a0u, 0xd0aaa996a3338d48u, 0x608b225d4cc0ed49u, 0xc77ab7e3c7458a29u, 0xe3c49043fab1d931u}},
        {"blocks/light", {0x45cda4f59c3a4daau, 0x5bc9fa4b782f8f85u, 0x42cc9ec1b327c576u, 0x80e26b9c23d26b09u, 0xcd61c13ec229422fu}},
        {"blocks/heavy", {0x45cda4f59c3a4daau, 0x5bc9fa4b782f8f85u, 0x42cc9ec1b327c576u, 0x16d20c57193b67c3u, 0x1473da23a68ac20eu}},
        // @@end
    };
    // clang-format on
}

inline std::vector<ExpectedHashes> extended_expected() {
    // clang-format off
    return {
        // @@extended-hashes
        {"sponza/heavy", {0xdb46a2878c8d3b2eu, 0xd6083f86dd73acefu, 0x7d4fa1b816e6aaccu, 0x1eebad4c72f41a22u, 0x133938a20d8e5f44u}},
        {"bun_zipper/heavy", {0x752b22ae2de042e7u, 0x6d26b70c37b93e62u, 0xf8697af534358f07u, 0x0f2d225e48f23541u, 0x231ca088d57f8d99u}},
        {"CornellBox-Original/heavy", {0x55954e7747fae9dcu, 0x504a7abf0abb54efu, 0xca08346490af1455u, 0x704ed51b82939e23u, 0x8e867b9d8a356bc9u}},
        {"ogre/heavy", {0x637982b7fadf9ad9u, 0xdacb41989fee02bbu, 0x50c2a845b8be7691u, 0xcc36861a0efb4180u, 0x164a47eb9478b3dcu}},
        {"teapot/heavy", {0x0074a1438dd0c352u, 0x79a18b9c48c9cdedu, 0x2f2868893db76279u, 0x79c2da919449be99u, 0x823290f5a5d702bcu}},
        // @@end
    };
    // clang-format on
}

// The standard workload: room and blocks, each with both presets (4 items). `width` and `height`
// other than the defaults are for tests; the expected hashes then do not apply.
inline Workload standard_workload(int width = kWidth, int height = kHeight) {
    Workload w;
    w.name = "standard";
    w.version = kStandardVersion;
    w.width = width;
    w.height = height;
    w.scenes.push_back(room_scene(width, height));
    w.scenes.push_back(blocks_scene(width, height));
    add_items(w, 0, {Preset::light, Preset::heavy});
    add_items(w, 1, {Preset::light, Preset::heavy});
    if (width == kWidth && height == kHeight) w.expected = standard_expected();
    return w;
}

namespace detail {

// One of the five meshes of ../shared/meshes with its own .view camera, its file size checked first
// (a different file is a different workload) and its SSAO radius pinned (3 % of its bounding-box
// diagonal, rounded). Throws ssao::Error when a file is missing.
struct SharedMesh {
    const char* name;
    const char* file;
    uintmax_t bytes;
    float radius;
};

inline const SharedMesh (&shared_meshes())[5] {
    static const SharedMesh defs[5] = {
        {"sponza", "sponza.obj", 7607063u, 1.25f},
        {"bun_zipper", "bun_zipper.ply", 3033193u, 0.0075f},
        {"CornellBox-Original", "CornellBox-Original.obj", 2849u, 0.105f},
        {"ogre", "ogre.obj", 3723236u, 1.37f},
        {"teapot", "teapot.obj", 210614u, 0.246f},
    };
    return defs;
}

inline BenchScene shared_scene(const std::filesystem::path& meshes, const SharedMesh& d, int width,
                               int height) {
    const std::filesystem::path view = meshes / (std::string(d.name) + ".view");
    const std::filesystem::path file = meshes / d.file;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec) || !std::filesystem::is_regular_file(view, ec))
        throw Error("bench --extended: " + file.string() + " or " + view.string() +
                    " is missing (--meshes DIR or SSAO_SHARED_DIR names the folder)");
    Scene s = load_scene(view);
    BenchScene b{d.name, std::move(s.mesh), s.camera, d.radius, file, d.bytes};
    b.camera.width = width;
    b.camera.height = height;
    return b;
}

} // namespace detail

// The five meshes of ../shared/meshes with their own .view cameras (at 1920 x 1080), heavy preset
// each, radius pinned per mesh. The file sizes are checked before anything is loaded. Throws
// ssao::Error when a file is missing.
inline Workload extended_workload(const std::filesystem::path& meshes, int width = kWidth,
                                  int height = kHeight) {
    Workload w;
    w.name = "extended";
    w.version = kExtendedVersion;
    w.width = width;
    w.height = height;
    for (const detail::SharedMesh& d : detail::shared_meshes()) {
        w.scenes.push_back(detail::shared_scene(meshes, d, width, height));
        add_items(w, w.scenes.size() - 1, {Preset::heavy});
    }
    if (width == kWidth && height == kHeight) w.expected = extended_expected();
    return w;
}

inline std::vector<ExpectedHashes> frame_expected(int width, int height) {
    // clang-format off
    if (width == kWidth && height == kHeight)
        return {
        // @@frame-1080-hashes
        {"sponza/light", {0xdb46a2878c8d3b2eu, 0xd6083f86dd73acefu, 0x7d4fa1b816e6aaccu, 0x6ad0e91891ee6068u, 0x251b16f7af3b044cu}},
        // @@end
        };
    if (width == kFrame4kWidth && height == kFrame4kHeight)
        return {
        // @@frame-2160-hashes
        {"sponza/light", {0x071a65da6205e4c6u, 0x958c451a98b8f831u, 0xf958c2c474e0b9b5u, 0xca1edef0c7f4e503u, 0xf493bc216981a851u}},
        // @@end
        };
    // clang-format on
    return {};
}

// The frame budget: sponza with its .view camera at the library's default preset (`light`: the
// seed method, 8 samples, box blur), one workload per size, 1920 x 1080 and 3840 x 2160, the same
// world radius at both. Part of `--extended`; expected hashes at those two sizes only.
inline Workload frame_workload(const std::filesystem::path& meshes, int width, int height) {
    Workload w;
    w.name = "frame";
    w.version = kFrameVersion;
    w.width = width;
    w.height = height;
    w.scenes.push_back(detail::shared_scene(meshes, detail::shared_meshes()[0], width, height));
    add_items(w, 0, {Preset::light});
    w.expected = frame_expected(width, height);
    return w;
}

// --- validation
// ------------------------------------------------------------------------------------

inline const FrameHashes* find_expected(const Workload& w, const std::string& item) {
    for (const ExpectedHashes& e : w.expected)
        if (e.item == item) return &e.hashes;
    return nullptr;
}

// Every way `got` differs from what the workload expects for `item`, one line each ("ao
// 0123456789abcdef, expected ..."); empty when the frame is valid. A missing table entry is a
// problem too: an unvalidated result is not a result.
inline std::vector<std::string> check_frame(const Workload& w, const std::string& item,
                                            const FrameHashes& got) {
    const FrameHashes* e = find_expected(w, item);
    if (!e)
        return {"no expected hashes for " + item + " in workload " + w.version + " at " +
                std::to_string(w.width) + "x" + std::to_string(w.height)};
    std::vector<std::string> problems;
    const auto cmp = [&](const char* buffer, uint64_t g, uint64_t x) {
        if (g != x)
            problems.push_back(std::string(buffer) + " hash " + hash_hex(g) + ", expected " +
                               hash_hex(x));
    };
    cmp("depth", got.depth, e->depth);
    cmp("normal", got.normal, e->normal);
    cmp("prim_id", got.prim_id, e->prim_id);
    cmp("ao_raw", got.ao_raw, e->ao_raw);
    cmp("ao", got.ao, e->ao);
    return problems;
}

// Shared mesh files whose size is not the one the extended workload was made with.
inline std::vector<std::string> check_scene_files(const Workload& w) {
    std::vector<std::string> problems;
    for (const BenchScene& s : w.scenes) {
        if (s.mesh_file.empty()) continue;
        std::error_code ec;
        const uintmax_t size = std::filesystem::file_size(s.mesh_file, ec);
        if (ec || size != s.mesh_file_bytes)
            problems.push_back(s.mesh_file.string() + " is " + std::to_string(size) +
                               " bytes, the workload expects " + std::to_string(s.mesh_file_bytes));
    }
    return problems;
}

// The name of the marker lines that enclose the workload's hash table in this file.
inline std::string hash_marker(const Workload& w) {
    return w.name == "frame" ? "frame-" + std::to_string(w.height) : w.name;
}

// One line of the table that standard_expected() / extended_expected() / frame_expected() return.
inline std::string hash_table_line(const std::string& item, const FrameHashes& h) {
    return "        {\"" + item + "\", {0x" + hash_hex(h.depth) + "u, 0x" + hash_hex(h.normal) +
           "u, 0x" + hash_hex(h.prim_id) + "u, 0x" + hash_hex(h.ao_raw) + "u, 0x" + hash_hex(h.ao) +
           "u}},";
}

} // namespace ssao::workload
