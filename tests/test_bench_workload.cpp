// The workload of `ssao bench` (tool/include/ssao/tool/bench_workload.h, header-only so that it is
// the same code here): deterministic across threads and kernel paths, its expected-hash table
// current, and a wrong hash really caught.
#include <catch2/catch.hpp>

#include <algorithm>
#include <string>
#include <vector>

#include "ssao/core/parallel.h"
#include "ssao/tool/bench_workload.h"
#include "test_support.h"

using namespace ssao;

namespace {

std::vector<SimdPath> supported_paths() {
    std::vector<SimdPath> v;
    for (SimdPath p :
         {SimdPath::scalar, SimdPath::sse41, SimdPath::avx2, SimdPath::avx512, SimdPath::neon})
        if (simd_path_supported(p)) v.push_back(p);
    return v;
}

FrameHashes render_item(const workload::Workload& w, const workload::Item& item, SimdPath path,
                        int threads) {
    const workload::BenchScene& s = w.scenes[item.scene];
    return hash_frame(render_frame(s.mesh, s.camera, item.params, path, threads));
}

} // namespace

TEST_CASE("bench workload: scenes, items and pinned presets", "[bench]") {
    const workload::Workload w = workload::standard_workload(64, 36);
    REQUIRE(w.scenes.size() == 2);
    CHECK(w.scenes[0].mesh.triangle_count() == 3192);   // the default scene
    CHECK(w.scenes[1].mesh.triangle_count() == 293888); // 2048 + 48 * (768 + 5120 + 192)
    REQUIRE(w.items.size() == 4);
    CHECK(w.items[0].name == "room/light");
    CHECK(w.items[3].name == "blocks/heavy");
    CHECK(w.expected.empty()); // the table is for 1920 x 1080 only
    for (const workload::Item& item : w.items) {
        CHECK_NOTHROW(validate(item.params));
        const bool light = item.preset == workload::Preset::light;
        CHECK(item.params.sampling.samples == (light ? 8 : 32));
        CHECK(item.params.blur.mode == (light ? BlurMode::box : BlurMode::depth));
        CHECK(item.params.occlusion.radius == w.scenes[item.scene].radius);
    }
    for (const workload::BenchScene& s : w.scenes) {
        CHECK(s.mesh.normals.size() == s.mesh.positions.size());
        CHECK_NOTHROW(validate_camera(s.camera));
    }
}

TEST_CASE("bench workload: the light preset renders the same hashes for 1 and 2 threads and "
          "every kernel path",
          "[bench]") {
    const workload::Workload w = workload::standard_workload(240, 136);
    for (const workload::Item& item : w.items) {
        if (item.preset != workload::Preset::light) continue;
        // Each path runs the SSAO kernels and the rasterizer's tile kernel of its ISA (scalar:
        // the SSE4.1 tile kernel).
        const FrameHashes ref = render_item(w, item, SimdPath::scalar, 1);
        for (SimdPath path : supported_paths())
            for (int threads : {1, 2}) {
                INFO(item.name << ", " << to_string(path) << ", " << threads << " threads");
                CHECK(render_item(w, item, path, threads) == ref);
            }
        CHECK(ref.ao != ref.ao_raw); // the blur ran
    }
}

TEST_CASE("bench workload: validation fails on a wrong expected hash", "[bench]") {
    workload::Workload w = workload::standard_workload(96, 54);
    const workload::Item& item = w.items[0];
    const FrameHashes good = render_item(w, item, SimdPath::automatic, 2);

    // No table entry: invalid, never silently accepted.
    std::vector<std::string> p = workload::check_frame(w, item.name, good);
    REQUIRE(p.size() == 1);
    CHECK(p[0].find("no expected hashes") != std::string::npos);

    w.expected = {{item.name, good}};
    CHECK(workload::check_frame(w, item.name, good).empty());

    uint64_t FrameHashes::*fields[] = {&FrameHashes::depth, &FrameHashes::normal,
                                       &FrameHashes::prim_id, &FrameHashes::ao_raw,
                                       &FrameHashes::ao};
    const char* names[] = {"depth", "normal", "prim_id", "ao_raw", "ao"};
    for (int i = 0; i < 5; ++i) {
        w.expected[0].hashes = good;
        w.expected[0].hashes.*fields[i] ^= 1u; // one bit off
        p = workload::check_frame(w, item.name, good);
        REQUIRE(p.size() == 1);
        CHECK(p[0].rfind(std::string(names[i]) + " hash ", 0) == 0);
        CHECK(p[0].find(hash_hex(good.*fields[i])) != std::string::npos);
    }
    // Another item's entry does not validate this one.
    w.expected = {{w.items[1].name, good}};
    CHECK(workload::check_frame(w, item.name, good).size() == 1);
}

// Fails whenever a change to the library (or to the workload) changes an output bit of the
// benchmark at full size: bump the workload version and paste `ssao bench --print-hashes`.
TEST_CASE("bench workload: the expected hashes are current", "[bench]") {
    const workload::Workload w = workload::standard_workload();
    REQUIRE(w.expected.size() == w.items.size());
    const int threads = std::max(2, hardware_threads());
    for (const workload::Item& item : w.items) {
        INFO(item.name << " (" << w.version << ")");
        const std::vector<std::string> p =
            workload::check_frame(w, item.name, render_item(w, item, SimdPath::automatic, threads));
        for (const std::string& line : p) UNSCOPED_INFO(line);
        CHECK(p.empty());
    }
}

// The extended workload (`ssao bench --extended`, `--meshes DIR`): the shared meshes it was made
// with, one heavy item each, and a hash table entry per item.
TEST_CASE("bench workload: the extended workload loads the shared meshes it was made with",
          "[bench]") {
    const workload::Workload w = workload::extended_workload(test::shared_dir() / "meshes", 64, 36);
    REQUIRE(w.items.size() == 5);
    CHECK(workload::check_scene_files(w).empty());
    const workload::Workload full = workload::extended_workload(test::shared_dir() / "meshes");
    REQUIRE(full.expected.size() == full.items.size());
    for (size_t i = 0; i < w.items.size(); ++i) {
        INFO(w.items[i].name);
        CHECK(w.items[i].preset == workload::Preset::heavy);
        CHECK(workload::find_expected(full, w.items[i].name) != nullptr);
    }
    CHECK_THROWS_WITH(workload::extended_workload(test::output_dir() / "no-meshes"),
                      Catch::Contains("is missing"));
}

// The frame workload (part of `--extended`): sponza at the library's default preset, expected
// hashes at 1920x1080 and 3840x2160 and nowhere else.
TEST_CASE("bench workload: the frame workload is sponza at the default preset, at 1080p and 4K",
          "[bench]") {
    const std::filesystem::path meshes = test::shared_dir() / "meshes";
    const workload::Workload w = workload::frame_workload(meshes, 64, 36);
    REQUIRE(w.items.size() == 1);
    CHECK(w.scenes[0].name == "sponza");
    CHECK(workload::check_scene_files(w).empty());
    CHECK(w.expected.empty());
    CHECK(!workload::check_frame(w, w.items[0].name, {}).empty());
    // Every field as the library's defaults would set it, so the frame is the default preset's.
    const SsaoParams defaults;
    const SsaoParams& p = w.items[0].params;
    CHECK(p.method == defaults.method);
    CHECK(p.sampling.samples == defaults.sampling.samples);
    CHECK(p.sampling.noise_size == defaults.sampling.noise_size);
    CHECK(p.sampling.hemisphere == defaults.sampling.hemisphere);
    CHECK(p.occlusion.bias == defaults.occlusion.bias);
    CHECK(p.occlusion.falloff_power == defaults.occlusion.falloff_power);
    CHECK(p.blur.mode == defaults.blur.mode);
    CHECK(blur_footprint(p) == blur_footprint(defaults));
    for (auto [width, height] : {std::pair{workload::kWidth, workload::kHeight},
                                 std::pair{workload::kFrame4kWidth, workload::kFrame4kHeight}}) {
        const workload::Workload full = workload::frame_workload(meshes, width, height);
        CHECK(full.scenes[0].camera.width == width);
        CHECK(full.scenes[0].camera.height == height);
        REQUIRE(full.expected.size() == 1);
        CHECK(workload::find_expected(full, "sponza/light") != nullptr);
        CHECK(workload::hash_marker(full) == "frame-" + std::to_string(height));
    }
}
