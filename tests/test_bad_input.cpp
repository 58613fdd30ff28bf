// Bad input that tests/test_scenes.cpp does not already cover: the `ssao` tool's exit codes and
// messages for broken mesh, view and scene files and command-line values; its output discipline
// (only PREFIX.* written, atomically, no temporary files left after success or failure); loader
// edge cases of the file system; API-level refusals; and the replay of every saved fuzz input
// (tests/fuzz/regressions, tests/fuzz/corpus) through the fuzz targets' own harness.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <set>

#include <sys/stat.h>
#include <unistd.h>

#include "fuzz/harness.h"
#include "hard_cases/process.h"
#include "ssao/ao/pipeline.h"
#include "ssao/scenes/scene.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using Catch::Contains;

fs::path fresh_dir(const std::string& name) {
    const fs::path dir = ssao::test::output_dir() / "bad_input" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

fs::path put(const fs::path& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    REQUIRE(out.good());
    return path;
}

std::string read(const fs::path& p) {
    return ssao::test::slurp(p);
}

// Every file below `dir`, relative, with its contents.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
    std::map<std::string, std::string> files;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        const std::string rel = e.path().lexically_relative(dir).string(); // no canonicalization
        files[rel] = e.is_symlink()        ? std::string("<link>")
                     : e.is_regular_file() ? read(e.path())
                     : e.is_directory()    ? std::string("<dir>")
                                           : std::string("<other>");
    }
    return files;
}

bool has_temp_files(const fs::path& dir) {
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.path().filename().string().find(".tmp-") != std::string::npos) return true;
    return false;
}

const char* const kOutputs[] = {".depth.exr", ".normal.exr", ".ao_raw.exr",
                                ".ao.exr",    ".ao.png",     ".shaded.png"};

const std::string kCamera = "eye = 1 2 3\ntarget = 0 0 0\nup = 0 1 0\nfovy_deg = 50\nnear = 0.1\n"
                            "far = 20\nwidth = 8\nheight = 6\n";

// The tool, run in `dir` (its outputs go there unless --out says otherwise). The scratch files
// for its stdout/stderr live beside `dir`, so they never show up in snapshots of it.
ssao::test::ProcessResult ssao_tool(const fs::path& dir, const std::vector<std::string>& args) {
    const fs::path tool = ssao::test::tool_path();
    REQUIRE(fs::exists(tool)); // build the ssao_cli target (tests/hard_cases adds the dependency)
    return ssao::test::run_process(tool, args, dir,
                                   dir.parent_path() / (dir.filename().string() + ".log"), 120);
}

// A refused input: exit status 1 (ssao::Error), no crash (signal), no internal error (3), no
// hang, one error line on stderr that contains each of `needles`, nothing written in `dir`.
void check_refused(const fs::path& dir, const std::vector<std::string>& args,
                   const std::vector<std::string>& needles) {
    const auto before = snapshot(dir);
    const ssao::test::ProcessResult r = ssao_tool(dir, args);
    std::string cmd;
    for (const std::string& a : args) cmd += " " + a;
    INFO("ssao" << cmd << "\n" << r.describe());
    CHECK_FALSE(r.timed_out);
    CHECK(r.signal == 0);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Contains("ssao: error: "));
    for (const std::string& n : needles) CHECK_THAT(r.err, Contains(n));
    // One line: OpenMesh's log or anything else must not reach the user.
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(snapshot(dir) == before);
}

// A view file for mesh `mesh` (relative to the view) in `dir`.
fs::path view_for(const fs::path& dir, const std::string& name, const std::string& mesh) {
    return put(dir / name, "mesh = " + mesh + "\n" + kCamera);
}

} // namespace

// ---------------------------------------------------------------------------------------------
// The tool: usage and files that are not there

TEST_CASE("tool: usage errors exit 2, help exits 0", "[bad_input][tool]") {
    const fs::path dir = fresh_dir("usage");
    auto r = ssao_tool(dir, {});
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.out, Contains("usage: ssao"));
    r = ssao_tool(dir, {"paint"});
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Contains("unknown command 'paint'"));
    CHECK(ssao_tool(dir, {"--help"}).exit_code == 0);
    r = ssao_tool(dir, {"render", "--help"});
    CHECK(r.exit_code == 0);
    CHECK_THAT(r.out, Contains("usage: ssao render"));
    CHECK(snapshot(dir).empty());
}

TEST_CASE("tool: scene paths that are not readable files", "[bad_input][tool]") {
    const fs::path dir = fresh_dir("paths");
    put(dir / "plain.txt", "not a folder\n");
    fs::create_directories(dir / "folder.view");
    check_refused(dir, {"render"}, {"no FILE given"});
    check_refused(dir, {"render", "missing.view"}, {"missing.view", "no such file"});
    check_refused(dir, {"render", "folder.view"}, {"folder.view", "directory"});
    // chmod 000 does not stop root; a path through a regular file fails for everyone (ENOTDIR).
    check_refused(dir, {"render", "plain.txt/inner.view"}, {"plain.txt/inner.view"});
    check_refused(dir, {"render", "plain.txt"}, {"plain.txt", "expected .view or .scene"});
    check_refused(dir, {"render", "/dev/null/x.view"}, {"/dev/null/x.view"});
    fs::create_symlink("loop.view", dir / "loop.view");
    check_refused(dir, {"render", "loop.view"}, {"loop.view"});
    REQUIRE(::mkfifo((dir / "fifo.view").c_str(), 0644) == 0); // must not block on open
    check_refused(dir, {"render", "fifo.view"}, {"fifo.view", "not a regular file"});
    put(dir / "empty.view", "");
    check_refused(dir, {"render", "empty.view"}, {"empty.view", "empty"});
}

// ---------------------------------------------------------------------------------------------
// The tool: broken meshes behind a view file

TEST_CASE("tool: every kind of broken mesh file is refused with file and line",
          "[bad_input][tool]") {
    const fs::path dir = fresh_dir("meshes");
    const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    const std::string ply_head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                 "property float y\nproperty float z\nelement face 1\n"
                                 "property list uchar int vertex_indices\nend_header\n";
    std::string garbage;
    for (int i = 0; i < 3000; ++i) garbage += char((i * 2654435761u) >> 24);
    struct Bad {
        const char* file;
        std::string bytes;
        std::vector<std::string> needles; // beyond the view's "FILE:1:" and the mesh path
    };
    const std::vector<Bad> cases = {
        {"truncated.obj", tri + "f 1 2", {"truncated.obj:4:", "at least 3"}},
        {"cut_number.obj", tri + "v 0.5 0.", {"cut_number.obj:4:"}},
        {"index.obj", tri + "f 1 2 7\n", {"index.obj:4:", "out of range"}},
        {"negative.obj", tri + "f -1 -2 -9\n", {"negative.obj:4:", "before the first"}},
        {"nan.obj", tri + "v nan 0 0\nf 1 2 3\n", {"nan.obj:4:", "not a finite"}},
        {"inf.obj", "v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n", {"inf.obj:2:", "not a finite"}},
        {"empty.obj", "# nothing\n", {"empty.obj", "no faces"}},
        {"garbage.obj", garbage, {"garbage.obj", "NUL byte"}},
        {"huge.ply",
         "ply\nformat binary_little_endian 1.0\nelement vertex 1099511627776\n"
         "property float x\nproperty float y\nproperty float z\nend_header\n",
         {"huge.ply", "1099511627776"}},
        {"count.ply",
         ply_head.substr(0, ply_head.find("element face")) + "element face 2\n" +
             ply_head.substr(ply_head.find("property list")) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
         {"count.ply", "unexpected end of file"}},
        {"negative.ply", ply_head + "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", {"negative.ply:13:", "-1"}},
        {"nan.ply", ply_head + "0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n", {"nan.ply", "vertex 1"}},
        {"garbage.ply", "ply\n" + garbage, {"garbage.ply"}},
        {"range.off",
         "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
         {"range.off:6:", "out of range"}},
        {"negative.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", {"negative.off:6:"}},
        {"empty.off", "OFF\n0 0 0\n", {"empty.off", "no faces"}},
        {"counts.off", "OFF\n3 5 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", {"counts.off"}},
        {"garbage.stl", garbage, {"garbage.stl", "not an STL file"}},
        {"nan.stl",
         "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 nan 0\n",
         {"nan.stl:4:", "not finite"}},
        {"zero.stl", std::string(80, ' ') + std::string(4, '\0'), {"zero.stl", "no faces"}},
    };
    for (const Bad& b : cases) {
        put(dir / b.file, b.bytes);
        const std::string view = std::string(b.file) + ".view";
        view_for(dir, view, b.file);
        std::vector<std::string> needles = b.needles;
        needles.push_back(view + ":1:");
        needles.push_back(std::string("mesh: ") + b.file); // relative to the view, as written
        check_refused(dir, {"render", view}, needles);
    }
    // Not files at all.
    fs::create_directories(dir / "folder.obj");
    view_for(dir, "folder.view", "folder.obj");
    check_refused(dir, {"render", "folder.view"}, {"folder.view:1:", "folder.obj", "directory"});
    view_for(dir, "missing.view", "missing.obj");
    check_refused(dir, {"render", "missing.view"},
                  {"missing.view:1:", "missing.obj", "no such file"});
    put(dir / "plain.txt", "x");
    view_for(dir, "through.view", "plain.txt/mesh.obj");
    check_refused(dir, {"render", "through.view"}, {"through.view:1:", "plain.txt/mesh.obj"});
    view_for(dir, "dev.view", "/dev/zero.obj");
    check_refused(dir, {"render", "dev.view"}, {"dev.view:1:", "/dev/zero.obj"});
}

TEST_CASE("tool: NaN and zero normals in a mesh file are repaired, not fatal",
          "[bad_input][tool]") {
    const fs::path dir = fresh_dir("normals");
    put(dir / "n.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn nan 0 1\nvn 0 0 0\nvn 0 0 inf\n"
                       "f 1//1 2//2 3//3\n");
    put(dir / "n.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float "
                       "y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float "
                       "nz\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                       "0 0 0 nan nan nan\n1 0 0 0 0 0\n0 1 0 inf 0 0\n3 0 1 2\n");
    put(dir / "n.off", "NOFF\n3 1 0\n0 0 0 nan 0 0\n1 0 0 0 0 0\n0 1 0 0 0 1\n3 0 1 2\n");
    for (const char* mesh : {"n.obj", "n.ply", "n.off"}) {
        const std::string view = std::string(mesh) + ".view";
        view_for(dir, view, mesh);
        const auto r = ssao_tool(dir, {"render", view, "--out", std::string(mesh) + "-out"});
        INFO(mesh << "\n" << r.describe());
        CHECK(r.exit_code == 0);
        CHECK(r.err.empty());
        for (const char* o : kOutputs) CHECK(fs::exists(dir / (std::string(mesh) + "-out" + o)));
    }
}

// ---------------------------------------------------------------------------------------------
// The tool: view and scene files

TEST_CASE("tool: bad view and scene files name the file and line", "[bad_input][tool]") {
    const fs::path dir = fresh_dir("views");
    const std::string mesh = "mesh = builtin:box\n";
    // camera lines: eye 2, target 3, up 4, fovy 5, near 6, far 7, width 8, height 9 (mesh = 1)
    auto with = [&](const std::string& key, const std::string& line) {
        std::string out = mesh;
        size_t pos = 0;
        while (pos < kCamera.size()) {
            const size_t nl = kCamera.find('\n', pos);
            const std::string l = kCamera.substr(pos, nl - pos);
            out += (l.rfind(key + " ", 0) == 0 ? line : l) + "\n";
            pos = nl + 1;
        }
        return out;
    };
    struct Bad {
        const char* file;
        std::string text;
        std::vector<std::string> needles;
    };
    const std::vector<Bad> cases = {
        {"unknown.view", mesh + kCamera + "zoom = 2\n", {"unknown.view:10:", "unknown key 'zoom'"}},
        {"missing.view", with("far", ""), {"missing.view", "missing key 'far'"}},
        {"no_mesh.view", kCamera, {"no_mesh.view", "missing key 'mesh'"}},
        {"nan.view", with("eye", "eye = nan 0 1"), {"nan.view:2:", "not a finite number"}},
        {"inf.view", with("near", "near = inf"), {"inf.view:6:"}},
        {"width0.view", with("width", "width = 0"), {"width0.view:8:", "width"}},
        {"height_neg.view", with("height", "height = -6"), {"height_neg.view:9:", "height"}},
        {"absurd.view", with("width", "width = 1000000"), {"absurd.view:8:"}},
        {"near_far.view", with("far", "far = 0.1"), {"near_far.view:7:", "greater than near"}},
        {"near_neg.view", with("near", "near = -1"), {"near_neg.view:6:", "near"}},
        {"fov0.view", with("fovy_deg", "fovy_deg = 0"), {"fov0.view:5:", "fovy_deg"}},
        {"fov180.view", with("fovy_deg", "fovy_deg = 180"), {"fov180.view:5:", "fovy_deg"}},
        {"fov_nan.view", with("fovy_deg", "fovy_deg = nan"), {"fov_nan.view:5:"}},
        {"dup.view", mesh + kCamera + "width = 9\n", {"dup.view:10:", "duplicate key 'width'"}},
        {"nul.view", std::string("mesh = x\0y\n", 11) + kCamera, {"nul.view", "NUL byte"}},
        {"unknown.scene", kCamera + mesh + "colour = red\n", {"unknown.scene:10:", "unknown key"}},
        {"no_mesh.scene", kCamera, {"no_mesh.scene", "no 'mesh' entry"}},
        {"scale0.scene", kCamera + mesh + "scale = 0\n", {"scale0.scene:10:", "scale"}},
        {"translate_nan.scene",
         kCamera + mesh + "translate = 0 nan 0\n",
         {"translate_nan.scene:10:"}},
        {"builtin.scene", kCamera + "mesh = builtin:teapot\n", {"builtin.scene:9:", "teapot"}},
    };
    for (const Bad& b : cases) {
        put(dir / b.file, b.text);
        check_refused(dir, {"render", b.file}, b.needles);
    }
}

// ---------------------------------------------------------------------------------------------
// The tool: command-line values

TEST_CASE("tool: bad command-line values name the option", "[bad_input][tool]") {
    const fs::path dir = fresh_dir("options");
    put(dir / "ok.view", "mesh = builtin:box\n" + kCamera);
    struct Bad {
        std::vector<std::string> args;
        std::string needle;
    };
    const std::vector<Bad> cases = {
        {{"--width", "0"}, "--width"},
        {{"--width", "-5"}, "--width"},
        {{"--width", "70000"}, "--width"},
        {{"--width", "abc"}, "--width"},
        {{"--width", ""}, "--width"},
        {{"--width", "1e3"}, "--width"},
        {{"--width", "12px"}, "--width"},
        {{"--height", "nan"}, "--height"},
        {{"--width", "60000", "--height", "60000"}, "2^28"},
        {{"--samples", "0"}, "--samples"},
        {{"--samples", "5000"}, "--samples"},
        {{"--samples", "1.5"}, "--samples"},
        {{"--radius", "nan"}, "--radius"},
        {{"--radius", "inf"}, "--radius"},
        {{"--radius", "-1"}, "--radius"},
        {{"--radius", "0"}, "--radius"},
        {{"--radius", "1e31"}, "--radius"},
        {{"--bias", "1"}, "--bias"},
        {{"--bias", "-0.1"}, "--bias"},
        {{"--falloff", "9"}, "--falloff"},
        {{"--noise", "0"}, "--noise"},
        {{"--noise", "65"}, "--noise"},
        {{"--seed", "-1"}, "--seed"},
        {{"--threads", "0"}, "--threads"},
        {{"--repeat", "0"}, "--repeat"},
        {{"--blur", "gauss"}, "gauss"},
        {{"--blur-size", "65"}, "--blur-size"},
        {{"--simd", "altivec"}, "--simd: unknown SIMD path 'altivec'"},
        {{"--frobnicate"}, "--frobnicate"},
        {{"--width"}, "--width: 1 required W missing"},
        {{"second.view"}, "not expected: second.view"},
    };
    for (const Bad& b : cases) {
        std::vector<std::string> args = {"render", "ok.view"};
        args.insert(args.end(), b.args.begin(), b.args.end());
        check_refused(dir, args, {b.needle});
    }
}

// ---------------------------------------------------------------------------------------------
// The tool: what it writes

TEST_CASE("tool: writes only PREFIX.*, atomically, and leaves no temporary files",
          "[bad_input][tool]") {
    const fs::path dir = fresh_dir("outputs");
    put(dir / "scene.view", "mesh = builtin:sphere\n" + kCamera);
    fs::create_directories(dir / "out");
    // Unrelated files, two of them matching PREFIX.* without being outputs.
    put(dir / "out" / "keep.txt", "keep me\n");
    put(dir / "out" / "frame.txt", "not an output\n");
    put(dir / "out" / "frame.depth.exr.bak", "backup\n");
    put(dir / "out" / "other.depth.exr", "another prefix\n");
    const auto before = snapshot(dir / "out");

    // Success: the six outputs appear, everything else is untouched.
    auto r = ssao_tool(dir, {"render", "scene.view", "--out", "out/frame", "--threads", "1"});
    REQUIRE(r.exit_code == 0);
    auto after = snapshot(dir / "out");
    std::set<std::string> added;
    for (const auto& [name, bytes] : after) {
        if (!before.count(name))
            added.insert(name);
        else
            CHECK(before.at(name) == bytes);
    }
    std::set<std::string> expected;
    for (const char* o : kOutputs) expected.insert(std::string("frame") + o);
    CHECK(added == expected);
    CHECK_FALSE(has_temp_files(dir));

    // The default prefix is the file's stem in the current folder.
    r = ssao_tool(dir, {"render", "scene.view", "--threads", "1"});
    REQUIRE(r.exit_code == 0);
    for (const char* o : kOutputs) CHECK(fs::exists(dir / (std::string("scene") + o)));
    CHECK_FALSE(has_temp_files(dir));

    // A second run replaces the outputs in place (different image size, different files).
    const std::string old_depth = read(dir / "out" / "frame.depth.exr");
    r = ssao_tool(dir, {"render", "scene.view", "--out", "out/frame", "--width", "5"});
    REQUIRE(r.exit_code == 0);
    CHECK(read(dir / "out" / "frame.depth.exr") != old_depth);
    CHECK(snapshot(dir / "out").size() == after.size());
    CHECK_FALSE(has_temp_files(dir));

    // Failure while writing: one output name is taken by a folder. The error names it, the
    // folder and the unrelated files survive, no temporary file is left behind.
    fs::remove(dir / "out" / "frame.ao.exr");
    fs::create_directories(dir / "out" / "frame.ao.exr" / "inside");
    r = ssao_tool(dir, {"render", "scene.view", "--out", "out/frame"});
    INFO(r.describe());
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Contains("frame.ao.exr"));
    CHECK(fs::is_directory(dir / "out" / "frame.ao.exr" / "inside"));
    for (const auto& [name, bytes] : before) CHECK(read(dir / "out" / name) == bytes);
    CHECK_FALSE(has_temp_files(dir));

    // Output folder missing, or a file where a folder should be: refused, nothing created.
    const auto all = snapshot(dir);
    r = ssao_tool(dir, {"render", "scene.view", "--out", "nowhere/frame"});
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Contains("nowhere/frame"));
    r = ssao_tool(dir, {"render", "scene.view", "--out", "out/keep.txt/frame"});
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Contains("keep.txt/frame"));
    auto now = snapshot(dir);
    // Only the tool's stdout/stderr capture files (beside dir, not in it) may differ.
    CHECK(now == all);
    CHECK_FALSE(fs::exists(dir / "nowhere"));
    CHECK_FALSE(has_temp_files(dir));

    // A refused scene writes nothing at all.
    put(dir / "bad.view", "mesh = builtin:sphere\n" + kCamera + "zoom = 3\n");
    const auto before_bad = snapshot(dir);
    r = ssao_tool(dir, {"render", "bad.view", "--out", "out/bad"});
    CHECK(r.exit_code == 1);
    CHECK(snapshot(dir) == before_bad);
}

// ---------------------------------------------------------------------------------------------
// Loaders: file-system cases not in test_scenes.cpp

TEST_CASE("load_mesh and load_scene: paths through files, links, FIFOs and devices",
          "[bad_input][scenes]") {
    const fs::path dir = fresh_dir("fs");
    put(dir / "plain.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const auto error_of = [](auto&& f) -> std::string {
        try {
            f();
        } catch (const ssao::Error& e) {
            return e.what();
        }
        return "(no error)";
    };
    const auto mesh_error = [&](const fs::path& p) {
        return error_of([&] { ssao::load_mesh(p); });
    };
    CHECK_THAT(mesh_error(dir / "plain.obj" / "x.obj"),
               Contains((dir / "plain.obj" / "x.obj").string()));
    fs::create_symlink("nowhere.obj", dir / "dangling.obj");
    CHECK_THAT(mesh_error(dir / "dangling.obj"),
               Contains("dangling.obj") && Contains("no such file"));
    fs::create_symlink("loop.obj", dir / "loop.obj");
    CHECK_THAT(mesh_error(dir / "loop.obj"), Contains("loop.obj"));
    REQUIRE(::mkfifo((dir / "fifo.obj").c_str(), 0644) == 0);
    CHECK_THAT(mesh_error(dir / "fifo.obj"), Contains("not a regular file"));
    CHECK_THAT(mesh_error("/dev/null.obj"), Contains("/dev/null.obj"));
    CHECK_THAT(error_of([] { ssao::load_scene("/dev/null"); }), Contains("/dev/null"));
    CHECK_THAT(error_of([] { ssao::load_mesh(""); }), Contains("unsupported mesh format"));
    // A link to a good file is fine.
    fs::create_symlink("plain.obj", dir / "link.obj");
    CHECK(ssao::load_mesh(dir / "link.obj").triangle_count() == 1);
    // /proc files report size 0: refused as empty, not read forever.
    CHECK_THAT(error_of([] { ssao::load_scene("/proc/self/status.view"); }),
               Contains("status.view"));
}

TEST_CASE("load_mesh: empty, overflowing and garbage-after-header files of every format",
          "[bad_input][scenes]") {
    const fs::path dir = fresh_dir("formats");
    const auto error_of = [](const fs::path& p) -> std::string {
        try {
            ssao::load_mesh(p);
        } catch (const ssao::Error& e) {
            return e.what();
        }
        return "(no error)";
    };
    std::string garbage;
    for (int i = 0; i < 2048; ++i) garbage += char(1 + (i * 40503u >> 7) % 255); // no NUL
    struct Bad {
        const char* file;
        std::string bytes;
        const char* needle;
    };
    const std::vector<Bad> cases = {
        {"empty.off", "OFF\n0 0 0\n", "no faces"},
        {"header_only.off", "OFF\n", "counts"},
        {"garbage.off", "OFF\n" + garbage, "garbage.off"},
        {"garbage_ascii.ply", "ply\nformat ascii 1.0\n" + garbage, "garbage_ascii.ply"},
        {"garbage.obj", garbage, "garbage.obj"},
        {"garbage_solid.stl", "solid x\n" + garbage, "garbage_solid.stl"},
        {"zero.stl", std::string(80, ' ') + std::string(4, '\0'), "no faces"},
        {"inf.ply",
         "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
         "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
         "end_header\n0 0 0\n1e39 0 0\n0 1 0\n3 0 1 2\n",
         "not finite"},
        {"inf.off", "OFF\n3 1 0\n0 0 0\n1 -inf 0\n0 1 0\n3 0 1 2\n", "not finite"},
        {"double_overflow.ply",
         "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
         "property double z\nelement face 1\nproperty list uchar int vertex_indices\n"
         "end_header\n0 0 0\n1e300 0 0\n0 1 0\n3 0 1 2\n",
         "not finite"},
        {"negative_count.off", "OFF\n-3 1 0\n", "negative_count.off:2:"},
        {"list_float.ply",
         "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
         "property float z\nelement face 1\nproperty list uchar float vertex_indices\n"
         "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
         "list_float.ply"},
    };
    for (const Bad& b : cases) {
        INFO(b.file);
        const std::string e = error_of(put(dir / b.file, b.bytes));
        CHECK_THAT(e, Contains((dir / b.file).string()) && Contains(b.needle));
    }
}

// ---------------------------------------------------------------------------------------------
// API-level refusals not covered elsewhere

TEST_CASE("API: rasterize, make_projection, compute_ao and blur_ao refuse bad input",
          "[bad_input][api]") {
    using namespace ssao;
    const glm::mat4 I(1.0f);
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.indices = {0, 1, 2};
    RasterParams rp;
    rp.width = 8;
    rp.height = 8;
    Mesh odd = m;
    odd.indices.push_back(0);
    CHECK_THROWS_WITH(rasterize(odd, I, I, rp), Contains("multiple of 3"));
    Mesh normals = m;
    normals.normals = {{0, 0, 1}};
    CHECK_THROWS_WITH(rasterize(normals, I, I, rp), Contains("normals"));
    for (const auto& wh : {std::pair<int, int>{0, 8}, {8, -1}, {65537, 1}, {65536, 4097}}) {
        RasterParams bad = rp;
        bad.width = wh.first;
        bad.height = wh.second;
        INFO(wh.first << "x" << wh.second);
        CHECK_THROWS_AS(rasterize(m, I, I, bad), Error);
        CHECK_THROWS_AS(count_coverage(m, I, I, bad), Error);
    }
    // Non-finite matrices: nothing drawn, nothing thrown.
    glm::mat4 nan_m(1.0f);
    nan_m[1][1] = std::numeric_limits<float>::quiet_NaN();
    RasterStats st;
    const GBuffer g = rasterize(m, nan_m, I, rp, &st);
    CHECK(st.triangles_dropped == 1);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) CHECK(g.depth.at(x, y) == 1.0f);

    // make_projection: only a GL perspective.
    CHECK_THROWS_AS(make_projection(I), Error);
    glm::mat4 P = projection_matrix(Camera());
    CHECK_NOTHROW(make_projection(P));
    glm::mat4 Pn = P;
    Pn[2][2] = std::numeric_limits<float>::infinity();
    CHECK_THROWS_AS(make_projection(Pn), Error);
    glm::mat4 Pz = P;
    Pz[3][2] = 0.0f;
    CHECK_THROWS_AS(make_projection(Pz), Error);
    glm::mat4 Ps = P;
    Ps[2][0] = 0.25f; // off-centre (asymmetric) frustum
    CHECK_THROWS_AS(make_projection(Ps), Error);

    // compute_ao / blur_ao: empty or inconsistent G-buffers, and parameters validate() refuses.
    const Projection proj = make_projection(P);
    SsaoParams p;
    CHECK_THROWS_AS(compute_ao(GBuffer(), proj, p, SimdPath::scalar, 1), Error);
    GBuffer mismatched = rasterize(m, I, I, rp);
    mismatched.nx = FloatPlane(4, 4);
    CHECK_THROWS_WITH(compute_ao(mismatched, proj, p, SimdPath::scalar, 1), Contains("normal"));
    const GBuffer good = rasterize(m, I, I, rp);
    CHECK_THROWS_WITH(blur_ao(FloatPlane(3, 3), good, proj, p, SimdPath::scalar, 1),
                      Contains("sizes"));
    for (int k = 0; k < 5; ++k) {
        SsaoParams bad;
        if (k == 0) bad.occlusion.bias = 1.0f;
        if (k == 1) bad.blur.size = 65;
        if (k == 2) bad.blur.depth_tolerance = 0.0f;
        if (k == 3) bad.occlusion.radius = 1e31f;
        if (k == 4) bad.blur.mode = BlurMode(7);
        INFO("case " << k);
        CHECK_THROWS_AS(compute_ao(good, proj, bad, SimdPath::scalar, 1), Error);
        CHECK_THROWS_AS(blur_ao(FloatPlane(8, 8), good, proj, bad, SimdPath::scalar, 1), Error);
    }

    // render_frame names the bad camera field.
    Camera cam;
    cam.near = 0.0f;
    CHECK_THROWS_WITH(render_frame(m, cam, p), Contains("near"));
    cam = Camera();
    cam.width = 0;
    CHECK_THROWS_WITH(render_frame(m, cam, p), Contains("width"));
    cam = Camera();
    cam.fovy_deg = std::numeric_limits<float>::quiet_NaN();
    CHECK_THROWS_WITH(render_frame(m, cam, p), Contains("fovy_deg"));
}

// ---------------------------------------------------------------------------------------------
// Fuzz regressions: every saved input replays through the fuzz targets' harness

namespace {

std::vector<fs::path> files_in(const fs::path& dir) {
    std::vector<fs::path> files;
    if (!fs::exists(dir)) return files;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.is_regular_file() && e.path().filename().string()[0] != '.' &&
            e.path().extension() != ".md")
            files.push_back(e.path());
    std::sort(files.begin(), files.end());
    return files;
}

void replay(const std::string& target, std::string (*one_input)(const uint8_t*, size_t)) {
    const fs::path root = fs::path(SSAO_SOURCE_DIR) / "tests" / "fuzz";
    size_t n = 0;
    for (const char* kind : {"regressions", "corpus"})
        for (const fs::path& f : files_in(root / kind / target)) {
            const std::string bytes = read(f);
            INFO(f.string());
            std::string problem;
            CHECK_NOTHROW(
                problem = one_input(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
            CHECK(problem == "");
            ++n;
        }
    CHECK(n > 0);
}

} // namespace

TEST_CASE("fuzz regressions and seeds replay cleanly: loaders", "[bad_input][fuzz]") {
    replay("loaders", ssao::fuzz::loader_one_input);
}

TEST_CASE("fuzz regressions and seeds replay cleanly: rasterizer and SSAO", "[bad_input][fuzz]") {
    replay("raster", ssao::fuzz::raster_one_input);
}
