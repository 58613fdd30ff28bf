// scenes/: mesh loading (against OpenMesh's own readers), hostile input, .view/.scene files,
// builtins and the default scene.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include <glm/geometric.hpp>

#include "ssao/scenes/camera.h"
#include "ssao/scenes/mesh.h"
#include "ssao/scenes/reference.h"
#include "ssao/scenes/scene.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using Catch::Contains;

fs::path data_dir() {
    return fs::path(SSAO_SOURCE_DIR) / "tests" / "data";
}

// A fresh folder per test case (ctest may run cases in parallel).
fs::path temp_dir(const std::string& name) {
    const fs::path dir = ssao::test::output_dir() / "scenes" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

fs::path write_file(const fs::path& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    REQUIRE(out.good());
    return path;
}

template <class F> std::string error_of(F&& f) {
    try {
        f();
    } catch (const ssao::Error& e) {
        return e.what();
    } catch (const std::exception& e) {
        return std::string("not an ssao::Error: ") + e.what();
    }
    return "(no error)";
}

std::string mesh_error(const fs::path& p) {
    return error_of([&] { ssao::load_mesh(p); });
}
std::string scene_error(const fs::path& p) {
    return error_of([&] { ssao::load_scene(p); });
}

// "FILE:LINE:" for line-numbered messages, "FILE:" otherwise.
std::string where(const fs::path& p, int line) {
    return p.string() + (line > 0 ? ":" + std::to_string(line) + ":" : ":");
}

#define CHECK_MESH_ERROR(path, line, text)                                                         \
    do {                                                                                           \
        const std::string message_ = mesh_error(path);                                             \
        CHECK_THAT(message_, Contains(where(path, line)) && Contains(text));                       \
    } while (0)

#define CHECK_SCENE_ERROR(path, line, text)                                                        \
    do {                                                                                           \
        const std::string message_ = scene_error(path);                                            \
        CHECK_THAT(message_, Contains(where(path, line)) && Contains(text));                       \
    } while (0)

// Binary writer for PLY and STL test files.
struct Bytes {
    std::string s;
    bool big = false;
    template <class T> Bytes& put(T v) {
        char b[sizeof(T)];
        std::memcpy(b, &v, sizeof v);
        const uint16_t one = 1;
        const bool host_big = *reinterpret_cast<const unsigned char*>(&one) == 0;
        if (big != host_big) std::reverse(b, b + sizeof v);
        s.append(b, sizeof v);
        return *this;
    }
    Bytes& text(const std::string& t) {
        s += t;
        return *this;
    }
};

bool unit_normals(const ssao::Mesh& m) {
    if (m.normals.size() != m.positions.size()) return false;
    for (const glm::vec3& n : m.normals) {
        const double len = std::sqrt(double(n.x) * n.x + double(n.y) * n.y + double(n.z) * n.z);
        if (!std::isfinite(len) || std::fabs(len - 1.0) > 1e-6) return false;
    }
    return true;
}

bool same_bits(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
    return a.size() == b.size() &&
           std::memcmp(a.data(), b.data(), a.size() * sizeof(glm::vec3)) == 0;
}

// load_mesh's geometry must be exactly what OpenMesh's read_mesh gives, up to the copies of
// vertices whose corners have different normals: OpenMesh's vertices first, bit for bit and in its
// order, then the copies, each repeating one OpenMesh vertex and appended in the order of first
// use; OpenMesh's triangles in its order, each corner at OpenMesh's vertex or at a copy of it.
// Returns the number of copies.
size_t check_same_as_openmesh(const ssao::Mesh& m, const fs::path& p) {
    const ssao::Mesh r = ssao::read_mesh_with_openmesh(p);
    const size_t n = r.positions.size();
    REQUIRE(m.positions.size() >= n);
    CHECK(same_bits(std::vector<glm::vec3>(m.positions.begin(), m.positions.begin() + n),
                    r.positions));
    REQUIRE(m.indices.size() == r.indices.size());
    const uint32_t unset = ~0u;
    std::vector<uint32_t> copy_of(m.positions.size() - n, unset);
    size_t next_copy = n, moved = 0, wrong_copy = 0, out_of_order = 0, moved_corner = 0;
    for (size_t i = 0; i < m.indices.size(); ++i) {
        const uint32_t a = m.indices[i], b = r.indices[i];
        REQUIRE(a < m.positions.size());
        moved_corner += std::memcmp(&m.positions[a], &r.positions[b], sizeof(glm::vec3)) != 0;
        if (a < n) {
            moved += a != b;
            continue;
        }
        uint32_t& source = copy_of[a - n];
        if (source == unset) {
            out_of_order += a != next_copy++;
            source = b;
        }
        wrong_copy += source != b;
    }
    CHECK(moved_corner == 0); // every triangle corner at OpenMesh's position, bit for bit
    CHECK(moved == 0);        // a corner at an OpenMesh vertex is at OpenMesh's one
    CHECK(wrong_copy == 0);   // a copy stands for one OpenMesh vertex
    CHECK(out_of_order == 0); // copies are numbered in the order of their first corner
    CHECK(next_copy == m.positions.size()); // every copy is used
    return m.positions.size() - n;
}

// v / |v| in double, as the loader normalizes file normals.
glm::vec3 unit(const glm::vec3& v) {
    const double x = v.x, y = v.y, z = v.z, len = std::sqrt(x * x + y * y + z * z);
    return glm::vec3(float(x / len), float(y / len), float(z / len));
}

bool zero_or_bad(const glm::vec3& n) {
    return !std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z) ||
           n == glm::vec3(0.0f);
}

// The normal that each triangle corner of an OBJ file names, read independently of the loader
// (v, vn and f lines; repeated vertices removed from a face, the first corner staying; faces of
// fewer than 3 vertices skipped; fans from the first corner), in triangle order. NaN for a corner
// without a normal.
std::vector<glm::vec3> obj_triangle_corner_normals(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::vector<glm::vec3> vn, out;
    long long nv = 0;
    std::string line;
    const auto resolve = [](long long i, long long defined) { return i < 0 ? defined + i : i - 1; };
    while (std::getline(in, line)) {
        std::istringstream words(line);
        std::string keyword, word;
        words >> keyword;
        if (keyword == "v") {
            ++nv;
        } else if (keyword == "vn") {
            float c[3];
            for (float& f : c) {
                words >> word;
                f = std::strtof(word.c_str(), nullptr);
            }
            vn.emplace_back(c[0], c[1], c[2]);
        } else if (keyword == "f") {
            std::vector<long long> v;
            std::vector<long long> n;
            while (words >> word) {
                const size_t s1 = word.find('/');
                const size_t s2 = s1 == std::string::npos ? s1 : word.find('/', s1 + 1);
                const long long vi = resolve(std::stoll(word.substr(0, s1)), nv);
                const bool has_n = s2 != std::string::npos && s2 + 1 < word.size();
                const long long ni =
                    has_n ? resolve(std::stoll(word.substr(s2 + 1)), (long long)vn.size()) : -1;
                if (std::find(v.begin(), v.end(), vi) != v.end()) continue;
                v.push_back(vi);
                n.push_back(ni);
            }
            if (v.size() < 3) continue;
            const auto normal = [&](size_t k) {
                return n[k] < 0 ? glm::vec3(std::nanf("")) : vn.at(size_t(n[k]));
            };
            for (size_t k = 1; k + 1 < v.size(); ++k)
                for (const size_t c : {size_t(0), k, k + 1}) out.push_back(normal(c));
        }
    }
    return out;
}

struct CornerNormals {
    size_t repaired_corners = 0;  // corners whose file normal is missing, zero or non-finite
    size_t repaired_vertices = 0; // vertices used by such corners, and unused vertices
};

// Every triangle corner of an OBJ mesh has the normal of its file corner, normalized, or (where
// the file gives none that normalizes) the area-weighted normal of its vertex in OpenMesh's mesh;
// and no vertex is split more than the normals require (one vertex per OpenMesh vertex and
// distinct normal). Needs a file where OpenMesh keeps each fan triangle once.
CornerNormals check_obj_corner_normals(const ssao::Mesh& m, const fs::path& p) {
    const ssao::Mesh r = ssao::read_mesh_with_openmesh(p);
    const std::vector<glm::vec3> want = obj_triangle_corner_normals(p);
    REQUIRE(want.size() == m.indices.size());
    REQUIRE(r.indices.size() == m.indices.size());
    const std::vector<glm::vec3> area_weighted = ssao::area_weighted_normals(r);
    CornerNormals out;
    size_t mismatched = 0;
    std::vector<char> repaired(m.positions.size(), 0), used(m.positions.size(), 0);
    std::set<std::tuple<uint32_t, uint32_t, uint32_t, uint32_t>> distinct;
    for (size_t i = 0; i < m.indices.size(); ++i) {
        const uint32_t v = m.indices[i];
        const bool bad = zero_or_bad(want[i]);
        const glm::vec3 expected = bad ? area_weighted[r.indices[i]] : unit(want[i]);
        mismatched += std::memcmp(&m.normals[v], &expected, sizeof expected) != 0;
        out.repaired_corners += bad;
        if (bad) repaired[v] = 1;
        used[v] = 1;
        uint32_t bits[3];
        std::memcpy(bits, &m.normals[v], sizeof bits);
        distinct.emplace(r.indices[i], bits[0], bits[1], bits[2]);
    }
    CHECK(mismatched == 0);
    const size_t n_used = size_t(std::count(used.begin(), used.end(), 1));
    CHECK(distinct.size() == n_used);
    out.repaired_vertices =
        size_t(std::count(repaired.begin(), repaired.end(), 1)) + (m.positions.size() - n_used);
    return out;
}

// Bounding box of all positions against the README's rounded figures.
void check_bbox(const ssao::Mesh& m, glm::vec3 lo, glm::vec3 hi, float tolerance) {
    glm::vec3 a = m.positions.at(0), b = a;
    for (const glm::vec3& p : m.positions)
        for (int k = 0; k < 3; ++k) a[k] = std::min(a[k], p[k]), b[k] = std::max(b[k], p[k]);
    for (int k = 0; k < 3; ++k) {
        CHECK(a[k] == Approx(lo[k]).margin(tolerance));
        CHECK(b[k] == Approx(hi[k]).margin(tolerance));
    }
}

struct SharedMesh {
    const char* file;
    size_t vertices, triangles;
    glm::vec3 lo, hi;
    float tolerance;
};

// Counts from ../shared/meshes/README.md ("OM V / F").
void check_shared_mesh(const SharedMesh& s) {
    const fs::path path = ssao::test::shared_mesh(s.file);
    ssao::LoadStats stats;
    const ssao::Mesh m = ssao::load_mesh(path, &stats);
    CHECK(stats.vertices == s.vertices);
    CHECK(stats.triangles == s.triangles);
    CHECK(m.positions.size() == s.vertices);
    CHECK(m.triangle_count() == s.triangles);
    CHECK(unit_normals(m));
    CHECK(check_same_as_openmesh(m, path) == 0);
    CHECK(stats.split_vertices == 0);
    check_bbox(m, s.lo, s.hi, s.tolerance);
    const ssao::Bounds b = ssao::mesh_bounds(m);
    CHECK_FALSE(b.empty);
    CHECK(b.diagonal() > 0.0f);
    CHECK_FALSE(stats.file_normals);
    CHECK(stats.normals_replaced == 0);
}

} // namespace

// ---------------------------------------------------------------------------------------------
// The shared meshes

TEST_CASE("sponza.obj: counts, OpenMesh's geometry, and the file's per-corner normals",
          "[scenes][shared]") {
    const fs::path path = ssao::test::shared_mesh("sponza.obj");
    ssao::LoadStats stats;
    const auto t0 = std::chrono::steady_clock::now();
    const ssao::Mesh m = ssao::load_mesh(path, &stats);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    WARN("sponza.obj loaded in " << seconds << " s");
    const size_t copies = check_same_as_openmesh(m, path);
    // Every corner of sponza names the vn of the same number as its v, so no vertex splits: the
    // mesh is OpenMesh's 41292 vertices (its 1293 duplicates carry the normals of the corners they
    // copy).
    CHECK(copies == 0);
    CHECK(m.positions.size() == 41292 + copies);
    CHECK(stats.vertices == m.positions.size());
    CHECK(stats.split_vertices == copies);
    CHECK(m.triangle_count() == 66454);
    CHECK(stats.file_vertices == 39999);
    CHECK(stats.file_normals);
    CHECK(unit_normals(m));
    const CornerNormals c = check_obj_corner_normals(m, path);
    CHECK(c.repaired_corners >= 1); // sponza has one zero vn
    CHECK(stats.normals_replaced == c.repaired_vertices);
    check_bbox(m, {-17.403f, -0.907f, -7.799f}, {17.417f, 15.653f, 7.801f}, 0.001f);
}

TEST_CASE("bun_zipper.ply: counts and OpenMesh's order", "[scenes][shared]") {
    check_shared_mesh({"bun_zipper.ply",
                       35947,
                       69451,
                       {-0.0947f, 0.0330f, -0.0619f},
                       {0.0610f, 0.1873f, 0.0588f},
                       0.0001f});
}

TEST_CASE("CornellBox-Original.obj: counts and OpenMesh's order", "[scenes][shared]") {
    check_shared_mesh(
        {"CornellBox-Original.obj", 72, 36, {-1.02f, 0, -1.04f}, {1.00f, 1.99f, 0.99f}, 0.01f});
}

TEST_CASE("ogre.obj: counts and OpenMesh's order", "[scenes][shared]") {
    check_shared_mesh(
        {"ogre.obj", 62194, 124008, {-15.61f, -0.008f, -5.456f}, {15.61f, 32.03f, 4.267f}, 0.01f});
}

TEST_CASE("teapot.obj: counts and OpenMesh's order", "[scenes][shared]") {
    check_shared_mesh({"teapot.obj", 3644, 6320, {-3, 0, -2}, {3.434f, 3.15f, 2}, 0.001f});
}

// ---------------------------------------------------------------------------------------------
// Valid files of every format, against OpenMesh

TEST_CASE("OBJ: fans, negative indices, non-manifold edges, repeated vertices, normals",
          "[scenes][obj]") {
    const fs::path path = data_dir() / "fan_and_fin.obj";
    ssao::LoadStats stats;
    const ssao::Mesh m = ssao::load_mesh(path, &stats);
    CHECK(check_same_as_openmesh(m, path) == 0); // normals 1 and 2 agree once normalized
    check_obj_corner_normals(m, path);
    CHECK(stats.file_vertices == 17);
    CHECK(m.positions.size() == 20); // the fin's third triangle got 3 new vertices
    CHECK(m.triangle_count() == 3 + 2 + 3 + 1);
    CHECK(stats.faces_dropped == 1);
    CHECK(stats.file_normals);
    CHECK(unit_normals(m));
    CHECK(m.normals[0] == glm::vec3(0, 0, 1));
    CHECK(m.normals[1] == glm::vec3(0, 0, 1)); // (0 0 2) normalized
    // Zero normal (vertex 5), 12 vertices without one, and the 3 duplicates (their corners name
    // no normal either).
    CHECK(stats.normals_replaced == 16);
}

TEST_CASE("OBJ: a vertex whose corners name 3 different normals becomes 3 vertices",
          "[scenes][obj][normals]") {
    const fs::path dir = temp_dir("corner_normals");
    // A closed fan of 4 triangles about vertex 1, whose corners name normals 1, 2, 3 and 4;
    // normal 4 is normal 1 at another length, so it is the same normal once normalized.
    const fs::path fan = write_file(dir / "fan.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv -1 0 0\n"
                                                     "v 0 -1 0\nvn 0 0 1\nvn 0 1 1\nvn 1 0 1\n"
                                                     "vn 0 0 3\nf 1//1 2//1 3//1\n"
                                                     "f 1//2 3//1 4//1\nf 1//3 4//1 5//1\n"
                                                     "f 1//4 5//1 2//1\n");
    ssao::LoadStats stats;
    const ssao::Mesh m = ssao::load_mesh(fan, &stats);
    CHECK(check_same_as_openmesh(m, fan) == 2);
    check_obj_corner_normals(m, fan);
    REQUIRE(m.positions.size() == 7);
    CHECK(stats.vertices == 7);
    CHECK(stats.split_vertices == 2);
    CHECK(stats.normals_replaced == 0);
    // Vertex 1 keeps the normal of its first corner; the copies follow in corner order.
    CHECK(m.indices == std::vector<uint32_t>{0, 1, 2, 5, 2, 3, 6, 3, 4, 0, 4, 1});
    CHECK(m.positions[5] == glm::vec3(0, 0, 0));
    CHECK(m.positions[6] == glm::vec3(0, 0, 0));
    CHECK(m.normals[0] == glm::vec3(0, 0, 1));
    CHECK(m.normals[5] == unit(glm::vec3(0, 1, 1)));
    CHECK(m.normals[6] == unit(glm::vec3(1, 0, 1)));
    for (const size_t v : {1, 2, 3, 4}) CHECK(m.normals[v] == glm::vec3(0, 0, 1));

    // Corners that name no normal get the area-weighted normal of their vertex (over both
    // triangles here), as a vertex without any file normal does, and split from the corners
    // that name one.
    const fs::path mixed = write_file(dir / "mixed.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 1\n"
                                                         "vn 0 0 1\nf 1//1 2//1 3//1\nf 2 4 3\n");
    const ssao::Mesh q = ssao::load_mesh(mixed, &stats);
    CHECK(check_same_as_openmesh(q, mixed) == 2);
    check_obj_corner_normals(q, mixed);
    CHECK(q.indices == std::vector<uint32_t>{0, 1, 2, 4, 3, 5});
    CHECK(stats.split_vertices == 2);
    CHECK(stats.normals_replaced == 3); // vertex 4 and the two copies
    REQUIRE(q.normals.size() == 6);
    CHECK(q.normals[1] == glm::vec3(0, 0, 1));
    CHECK(q.normals[3] == unit(glm::vec3(-1, -1, 1)));
    CHECK(q.normals[4] == unit(glm::vec3(-1, -1, 2)));
    CHECK(q.normals[5] == unit(glm::vec3(-1, -1, 2)));
}

TEST_CASE("OBJ: a flat-shaded cube gets 3 vertices per corner, each with its face's normal",
          "[scenes][obj][normals]") {
    const fs::path path = data_dir() / "flat_cube.obj";
    ssao::LoadStats stats;
    const ssao::Mesh m = ssao::load_mesh(path, &stats);
    CHECK(check_same_as_openmesh(m, path) == 16);
    check_obj_corner_normals(m, path);
    CHECK(m.positions.size() == 24);
    CHECK(m.triangle_count() == 12);
    CHECK(stats.split_vertices == 16);
    CHECK(stats.normals_replaced == 0);
    const glm::vec3 face[6] = {{0, 0, -1}, {0, 0, 1}, {0, -1, 0}, {0, 1, 0}, {1, 0, 0}, {-1, 0, 0}};
    for (size_t t = 0; t < m.triangle_count(); ++t)
        for (int k = 0; k < 3; ++k) CHECK(m.normals[m.indices[3 * t + k]] == face[t / 2]);
    // OpenMesh's own reader gives each position the normal of its last corner.
    const ssao::Mesh r = ssao::read_mesh_with_openmesh(path);
    REQUIRE(r.normals.size() == 8);
    size_t disagree = 0;
    for (size_t t = 0; t < r.triangle_count(); ++t)
        for (int k = 0; k < 3; ++k) disagree += r.normals[r.indices[3 * t + k]] != face[t / 2];
    CHECK(disagree == 24); // of 36 corners
}

TEST_CASE("OFF and ascii/binary STL match OpenMesh", "[scenes][off][stl]") {
    ssao::LoadStats stats;
    const fs::path off = data_dir() / "cube_quads.off";
    const ssao::Mesh cube = ssao::load_mesh(off, &stats);
    CHECK(check_same_as_openmesh(cube, off) == 0);
    CHECK(cube.positions.size() == 8);
    CHECK(cube.triangle_count() == 12);
    CHECK(unit_normals(cube));

    const fs::path stla = data_dir() / "tetra_ascii.stl";
    const ssao::Mesh tetra = ssao::load_mesh(stla, &stats);
    CHECK(check_same_as_openmesh(tetra, stla) == 0);
    CHECK(tetra.positions.size() == 4);
    CHECK(tetra.triangle_count() == 4);
    CHECK_FALSE(stats.file_normals);

    // The same tetrahedron as binary STL (whose 80-byte header starts with "solid", as many
    // exporters write it: the size decides), plus a degenerate triangle that OpenMesh skips.
    const fs::path dir = temp_dir("off_stl");
    Bytes b;
    b.text("solid binary written by a test").s.resize(80, ' ');
    b.put<uint32_t>(5);
    const float tris[5][9] = {{0, 0, 0, 0, 1, 0, 1, 0, 0},
                              {0, 0, 0, 1, 0, 0, 0, 0, 1},
                              {0, 0, 0, 0, 0, 1, 0, 1, 0},
                              {1, 0, 0, 0, 1, 0, 0, 0, 1},
                              {0, 0, 0, 0, 0, 0, 1, 1, 1}};
    for (const auto& t : tris) {
        for (int i = 0; i < 3; ++i) b.put(0.0f);
        for (const float f : t) b.put(f);
        b.put<uint16_t>(0);
    }
    const fs::path stlb = write_file(dir / "tetra.stl", b.s);
    const ssao::Mesh tetra_b = ssao::load_mesh(stlb, &stats);
    CHECK(check_same_as_openmesh(tetra_b, stlb) == 0);
    CHECK(stats.faces_dropped == 1);
    // The degenerate triangle's new corner (1 1 1) stays, unreferenced, as in OpenMesh.
    REQUIRE(tetra_b.positions.size() == 5);
    CHECK(tetra_b.positions[4] == glm::vec3(1, 1, 1));
    CHECK(std::equal(tetra.positions.begin(), tetra.positions.end(), tetra_b.positions.begin()));
    CHECK(tetra_b.indices == tetra.indices);

    // Corners closer than FLT_MIN (here -0 and a subnormal) are merged, as OpenMesh merges them.
    Bytes near;
    near.s.assign(80, ' ');
    near.put<uint32_t>(2);
    const float pair[2][9] = {{0, 0, 0, 1, 0, 0, 0, 1, 0}, {-0.0f, 1, 0, 1, 1e-39f, 0, 1, 1, 0}};
    for (const auto& t : pair) {
        for (int i = 0; i < 3; ++i) near.put(0.0f);
        for (const float f : t) near.put(f);
        near.put<uint16_t>(0);
    }
    const fs::path merged = write_file(dir / "merged.stl", near.s);
    const ssao::Mesh quad = ssao::load_mesh(merged);
    CHECK(check_same_as_openmesh(quad, merged) == 0);
    CHECK(quad.positions.size() == 4);

    // NOFF with comments and the counts on the header line (extensions OpenMesh lacks).
    const fs::path noff =
        write_file(dir / "tri.off", "NOFF 3 1 0  # counts here\n# a comment\n0 0 0 0 0 3\n1 0 0 0 "
                                    "0 0\n0 1 0 nan 0 1\n3 0 1 2\n");
    const ssao::Mesh tri = ssao::load_mesh(noff, &stats);
    CHECK(tri.triangle_count() == 1);
    CHECK(stats.file_normals);
    CHECK(stats.normals_replaced == 2);
    CHECK(tri.normals[0] == glm::vec3(0, 0, 1));
}

namespace {

// A cube of quads with colors, normals (one NaN), a custom element, in any PLY encoding.
std::string cube_ply(const std::string& format, bool nan_normal = false) {
    const float v[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                           {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
    const int f[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                         {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};
    Bytes b;
    b.big = format == "binary_big_endian";
    b.text("ply\nformat " + format +
           " 1.0\ncomment test cube\nelement vertex 8\n"
           "property float x\nproperty float y\nproperty float z\nproperty uchar red\n"
           "property double nx\nproperty double ny\nproperty double nz\n"
           "element face 6\nproperty list uchar int vertex_indices\nproperty uchar flags\n"
           "element material 1\nproperty float shininess\nend_header\n");
    const double nan = std::nan("");
    for (int i = 0; i < 8; ++i) {
        const double n[3] = {nan_normal && i == 2 ? nan : v[i][0], v[i][1], v[i][2]};
        if (format == "ascii") {
            char line[200];
            std::snprintf(line, sizeof line, "%g %g %g 200 %g %g %g\n", v[i][0], v[i][1], v[i][2],
                          n[0], n[1], n[2]);
            b.text(line);
        } else {
            b.put(v[i][0]).put(v[i][1]).put(v[i][2]).put<uint8_t>(200).put(n[0]).put(n[1]).put(
                n[2]);
        }
    }
    for (const auto& q : f) {
        if (format == "ascii")
            b.text("4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " +
                   std::to_string(q[2]) + " " + std::to_string(q[3]) + " 7\n");
        else
            b.put<uint8_t>(4)
                .put<int32_t>(q[0])
                .put<int32_t>(q[1])
                .put<int32_t>(q[2])
                .put<int32_t>(q[3])
                .put<uint8_t>(7);
    }
    if (format == "ascii")
        b.text("0.5\n");
    else
        b.put(0.5f);
    return b.s;
}

} // namespace

TEST_CASE("PLY ascii, binary little and big endian match OpenMesh", "[scenes][ply]") {
    const fs::path dir = temp_dir("ply");
    std::vector<ssao::Mesh> meshes;
    for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
        INFO(format);
        const fs::path p = write_file(dir / (std::string(format) + ".ply"), cube_ply(format));
        ssao::LoadStats stats;
        meshes.push_back(ssao::load_mesh(p, &stats));
        CHECK(check_same_as_openmesh(meshes.back(), p) == 0);
        CHECK(meshes.back().triangle_count() == 12);
        CHECK(stats.file_normals);
        CHECK(stats.normals_replaced == 0);
        CHECK(meshes.back().normals[6] == unit(glm::vec3(1, 1, 1)));
    }
    CHECK(same_bits(meshes[0].positions, meshes[1].positions));
    CHECK(same_bits(meshes[1].positions, meshes[2].positions));
    CHECK(same_bits(meshes[1].normals, meshes[2].normals));
    CHECK(meshes[0].indices == meshes[2].indices);

    // A NaN normal is replaced, not fatal.
    ssao::LoadStats stats;
    const ssao::Mesh m = ssao::load_mesh(
        write_file(dir / "nan_normal.ply", cube_ply("binary_little_endian", true)), &stats);
    CHECK(stats.normals_replaced == 1);
    CHECK(unit_normals(m));

    // Lists inside the vertex element are skipped properly (OpenMesh's ascii reader cannot).
    const fs::path lists =
        write_file(dir / "lists.ply",
                   "ply\nformat ascii 1.0\nelement vertex 3\nproperty list uchar float extra\n"
                   "property float x\nproperty float y\nproperty float z\n"
                   "element face 1\nproperty list uchar uint vertex_index\nend_header\n"
                   "2 9 9 0 0 0\n0 1 0 0\n1 9 0 1 0\n3 0 1 2\n");
    const ssao::Mesh tri = ssao::load_mesh(lists);
    CHECK(tri.positions == std::vector<glm::vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
}

// ---------------------------------------------------------------------------------------------
// Hostile and broken input

TEST_CASE("load_mesh: paths that are not readable mesh files", "[scenes][errors]") {
    const fs::path dir = temp_dir("bad_paths");
    CHECK_MESH_ERROR(dir / "missing.obj", 0, "no such file");
    fs::create_directories(dir / "folder.obj");
    CHECK_MESH_ERROR(dir / "folder.obj", 0, "directory");
    CHECK_MESH_ERROR(write_file(dir / "empty.obj", ""), 0, "empty");
    CHECK_MESH_ERROR(write_file(dir / "mesh.xyz", "v 0 0 0\n"), 0, "unsupported mesh format");
    CHECK_MESH_ERROR(write_file(dir / "noext", "v 0 0 0\n"), 0, "unsupported mesh format");
    // Binary garbage where text is expected.
    std::string garbage;
    for (int i = 0; i < 4096; ++i) garbage += static_cast<char>((i * 7919) % 256);
    CHECK_MESH_ERROR(write_file(dir / "garbage.obj", garbage), 0, "NUL byte");
    CHECK_MESH_ERROR(write_file(dir / "garbage.off", garbage), 0, "");
    CHECK_MESH_ERROR(write_file(dir / "garbage.ply", garbage), 0, "not a PLY file");
    CHECK_MESH_ERROR(write_file(dir / "garbage.stl", garbage), 0, "not an STL file");
    // Too big: refused from the size alone (a sparse file, so this costs nothing).
    const fs::path huge = write_file(dir / "huge.obj", "v 0 0 0\n");
    fs::resize_file(huge, (std::uintmax_t(1) << 30) + 1);
    CHECK_MESH_ERROR(huge, 0, "too large");
    fs::remove(huge);
#ifdef __unix__
    const fs::path locked = write_file(dir / "locked.obj", "v 0 0 0\n");
    fs::permissions(locked, fs::perms::none);
    if (std::ifstream(locked)) {
        WARN("running with permission to read a mode-000 file (root?): unreadable case skipped");
    } else {
        CHECK_MESH_ERROR(locked, 0, "cannot be opened");
    }
    fs::permissions(locked, fs::perms::owner_all);
#endif
}

TEST_CASE("load_mesh: broken OBJ files name the line", "[scenes][errors][obj]") {
    const fs::path dir = temp_dir("bad_obj");
    const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    const auto obj = [&](const std::string& name, const std::string& text) {
        return write_file(dir / name, text);
    };
    CHECK_MESH_ERROR(obj("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"), 2, "not a finite");
    CHECK_MESH_ERROR(obj("inf.obj", tri + "v 0 -inf 0\nf 1 2 3\n"), 4, "not a finite");
    CHECK_MESH_ERROR(obj("overflow.obj", tri + "v 1e39 0 0\nf 1 2 3\n"), 4, "not a finite");
    CHECK_MESH_ERROR(obj("word.obj", tri + "v 0 zero 0\nf 1 2 3\n"), 4, "'zero' is not a number");
    CHECK_MESH_ERROR(obj("short.obj", "v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n"), 2, "needs 3 numbers");
    CHECK_MESH_ERROR(obj("range.obj", tri + "f 1 2 4\n"), 4, "out of range");
    CHECK_MESH_ERROR(obj("zero.obj", tri + "f 0 1 2\n"), 4, "index 0");
    CHECK_MESH_ERROR(obj("before.obj", tri + "f -1 -2 -4\n"), 4, "before the first");
    CHECK_MESH_ERROR(obj("float_index.obj", tri + "f 1 2.5 3\n"), 4, "not an integer");
    CHECK_MESH_ERROR(obj("huge_index.obj", tri + "f 1 2 99999999999999999999\n"), 4,
                     "not an integer");
    CHECK_MESH_ERROR(obj("two.obj", tri + "f 1 2\n"), 4, "at least 3");
    CHECK_MESH_ERROR(obj("parts.obj", tri + "f 1/1/1/1 2 3\n"), 4, "more than 3 parts");
    CHECK_MESH_ERROR(obj("no_vertex.obj", tri + "f /1 2 3\n"), 4, "no vertex index");
    CHECK_MESH_ERROR(obj("normal_range.obj", tri + "vn 0 0 1\nf 1//1 2//2 3//1\n"), 5,
                     "normal index 2 is out of range");
    CHECK_MESH_ERROR(obj("tex_range.obj", tri + "f 1/1 2/1 3/1\n"), 4,
                     "texture coordinate index 1 is out of range");
    CHECK_MESH_ERROR(obj("comment.obj", tri + "f 1 2 3 # inline\n"), 4, "not an integer");
    CHECK_MESH_ERROR(obj("bad_normal.obj", tri + "vn 0 0\nf 1 2 3\n"), 4, "needs 3 numbers");
    CHECK_MESH_ERROR(obj("no_faces.obj", tri + "# nothing else\n"), 0, "no faces");
    CHECK_MESH_ERROR(obj("degenerate.obj", tri + "f 1 1 2\nf 3 3 3\n"), 0, "no usable faces");
    CHECK_MESH_ERROR(obj("truncated.obj", tri + "v 1 1"), 4, "needs 3 numbers");
    CHECK_MESH_ERROR(obj("crlf.obj", "v 0 0 0\r\nv 1 0 0\r\nv 0 1 x\r\nf 1 2 3\r\n"), 3, "'x'");

    // Legal oddities load: CRLF, tabs, '+' signs, extra vertex numbers (w or colors), NaN normals.
    ssao::LoadStats stats;
    const fs::path ok =
        obj("odd_but_fine.obj", "v\t+0 0 0 1\r\nv 1. 0 0 0.5 0.5 0.5\r\nv 0 .1e1 0\r\n"
                                "vn nan 0 1\r\nvn 0 0 1e39\r\nvt 0 0\r\nf 1/1/1 2/1/2 3/1/1\r\n");
    const ssao::Mesh m = ssao::load_mesh(ok, &stats);
    CHECK(m.positions[2] == glm::vec3(0, 1, 0));
    CHECK(stats.normals_replaced == 3);
    CHECK(unit_normals(m));
}

namespace {

std::string ply_header(const std::string& format, const std::string& vertex_count,
                       const std::string& face_count) {
    return "ply\nformat " + format + " 1.0\nelement vertex " + vertex_count +
           "\nproperty float x\nproperty float y\nproperty float z\nelement face " + face_count +
           "\nproperty list uchar int vertex_indices\nend_header\n";
}

} // namespace

TEST_CASE("load_mesh: a PLY header claiming 2^40 vertices fails fast", "[scenes][errors][ply]") {
    const fs::path dir = temp_dir("ply_huge");
    for (const char* format : {"binary_little_endian", "ascii"}) {
        const fs::path p = write_file(dir / (std::string(format) + ".ply"),
                                      ply_header(format, "1099511627776", "1") + "0 0 0\n");
        const auto t0 = std::chrono::steady_clock::now();
        CHECK_MESH_ERROR(p, 0, "1099511627776");
        CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 0.5);
    }
    // Within the vertex limit but far beyond the file size.
    const fs::path p =
        write_file(dir / "many.ply",
                   ply_header("binary_big_endian", "100000000", "0") + std::string(64, '\0'));
    CHECK_MESH_ERROR(p, 3, "bytes follow the header");
    const fs::path faces = write_file(dir / "faces.ply", ply_header("ascii", "3", "4000000000") +
                                                             "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    CHECK_MESH_ERROR(faces, 7, "4000000000");
}

TEST_CASE("load_mesh: broken PLY files name the line or element", "[scenes][errors][ply]") {
    const fs::path dir = temp_dir("bad_ply");
    const std::string body = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    const auto ply = [&](const std::string& name, const std::string& text) {
        return write_file(dir / name, text);
    };
    CHECK_MESH_ERROR(
        ply("no_end.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"), 0,
        "end_header");
    CHECK_MESH_ERROR(ply("format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n"), 2,
                     "unknown format");
    CHECK_MESH_ERROR(
        ply("type.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float128 x\nend_header\n"),
        4, "unknown property type");
    CHECK_MESH_ERROR(ply("keyword.ply", "ply\nformat ascii 1.0\nelemnt vertex 3\nend_header\n"), 3,
                     "unknown keyword");
    CHECK_MESH_ERROR(ply("no_z.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float "
                                     "x\nproperty float y\nend_header\n0 0\n"),
                     3, "x, y and z");
    CHECK_MESH_ERROR(ply("count.ply", "ply\nformat ascii 1.0\nelement vertex -3\nend_header\n"), 3,
                     "not a non-negative integer");
    CHECK_MESH_ERROR(
        ply("range.ply", ply_header("ascii", "3", "1") + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"), 13,
        "face 0: vertex index 3 is out of range");
    CHECK_MESH_ERROR(
        ply("negative.ply", ply_header("ascii", "3", "1") + "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"), 13,
        "vertex index -1");
    CHECK_MESH_ERROR(
        ply("word.ply", ply_header("ascii", "3", "1") + "0 0 0\n1 oops 0\n0 1 0\n3 0 1 2\n"), 11,
        "'oops' is not a number");
    CHECK_MESH_ERROR(
        ply("nan.ply", ply_header("ascii", "3", "1") + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n"), 0,
        "vertex 1: position is not finite");
    CHECK_MESH_ERROR(ply("two.ply", ply_header("ascii", "3", "1") + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n"),
                     13, "at least 3");
    CHECK_MESH_ERROR(
        ply("truncated_ascii.ply", ply_header("ascii", "3", "1") + "0 0 0\n1 0 0\n0 1 0\n3 0 1"), 0,
        "unexpected end of file");
    CHECK_MESH_ERROR(ply("trailing.ply", ply_header("ascii", "3", "1") + body + "7\n"), 14,
                     "after the last element");
    CHECK_MESH_ERROR(ply("no_faces.ply", ply_header("ascii", "3", "0") + "0 0 0\n1 0 0\n0 1 0\n"),
                     0, "no faces");

    Bytes b;
    b.text(ply_header("binary_little_endian", "3", "1"));
    for (const float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) b.put(f);
    const std::string vertices = b.s;
    b.put<uint8_t>(3).put<int32_t>(0).put<int32_t>(1).put<int32_t>(7);
    CHECK_MESH_ERROR(ply("binary_range.ply", b.s), 0, "PLY face 0: vertex index 7 is out of range");
    CHECK_MESH_ERROR(ply("binary_truncated.ply", b.s.substr(0, b.s.size() - 3)), 0,
                     "PLY face 0: list length 3 is impossible here (truncated");
    CHECK_MESH_ERROR(ply("binary_cut.ply", vertices.substr(0, vertices.size() - 2)), 3,
                     "3 vertex entries (at least 12 bytes each) but only 34 bytes");
    Bytes good;
    good.s = vertices;
    good.put<uint8_t>(3).put<int32_t>(0).put<int32_t>(1).put<int32_t>(2);
    CHECK(ssao::load_mesh(ply("binary_good.ply", good.s)).triangle_count() == 1);
    CHECK_MESH_ERROR(ply("binary_trailing.ply", good.s + "xyz"), 0, "3 unexpected bytes");
    Bytes nan;
    nan.text(ply_header("binary_little_endian", "3", "1"));
    for (const float f : {0.f, 0.f, 0.f, 1.f, std::nanf(""), 0.f, 0.f, 1.f, 0.f}) nan.put(f);
    nan.put<uint8_t>(3).put<int32_t>(0).put<int32_t>(1).put<int32_t>(2);
    CHECK_MESH_ERROR(ply("binary_nan.ply", nan.s), 0, "PLY vertex 1: position is not finite");
    // A uint list count of 4 billion must not be believed.
    Bytes count;
    count.text("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty "
               "float y\nproperty float z\n"
               "element face 1\nproperty list uint int vertex_indices\nend_header\n");
    count.s += vertices.substr(vertices.size() - 36);
    count.put<uint32_t>(0xFFFFFFFFu).put<int32_t>(0);
    CHECK_MESH_ERROR(ply("binary_count.ply", count.s), 0, "list length 4294967295 is impossible");
}

TEST_CASE("load_mesh: broken OFF and STL files", "[scenes][errors][off][stl]") {
    const fs::path dir = temp_dir("bad_off_stl");
    const auto file = [&](const std::string& name, const std::string& text) {
        return write_file(dir / name, text);
    };
    CHECK_MESH_ERROR(file("magic.off", "OBJ\n3 1 0\n"), 1, "not an OFF file");
    CHECK_MESH_ERROR(file("4d.off", "4OFF\n3 1 0\n"), 1, "unsupported OFF variant");
    CHECK_MESH_ERROR(file("binary.off", "OFF BINARY\n"), 1, "binary OFF");
    CHECK_MESH_ERROR(file("counts.off", "OFF\n3000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), 2,
                     "remaining bytes");
    CHECK_MESH_ERROR(file("range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n"), 6,
                     "vertex index 5 is out of range");
    CHECK_MESH_ERROR(file("nan.off", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n"), 4,
                     "not finite");
    CHECK_MESH_ERROR(
        file("short_face.off", "OFF\n3 1 0\n0.0 0.0 0.0\n1.0 0.0 0.0\n0.0 1.0 0.0\n3 0 1\n"), 6,
        "line is too short");
    CHECK_MESH_ERROR(
        file("short_face2.off", "OFF\n3 1 0\n0.0 0.0 0.0\n1.0 0.0 0.0\n0.0 1.0 0.0\n3 0   1\n"), 6,
        "fewer than 3");
    CHECK_MESH_ERROR(
        file("truncated.off",
             "OFF\n3 2 0\n0.000 0.000 0.000\n1.000 0.000 0.000\n0.000 1.000 0.000\n3 0 1 2\n"),
        0, "unexpected end of file while reading face 1");
    CHECK_MESH_ERROR(file("extra.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n"), 7,
                     "after the last face");

    // Binary STL whose count does not match the size, and which is not ascii either.
    Bytes b;
    b.s.assign(80, 'x');
    b.put<uint32_t>(1000);
    b.s += std::string(50, '\0');
    CHECK_MESH_ERROR(file("count.stl", b.s), 0, "claims 1000 triangles");
    Bytes nan;
    nan.s.assign(80, ' ');
    nan.put<uint32_t>(1);
    for (const float f : {0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, std::nanf(""), 0.f, 1.f, 0.f})
        nan.put(f);
    nan.put<uint16_t>(0);
    CHECK_MESH_ERROR(file("nan.stl", nan.s), 0, "triangle 0: vertex 1 is not finite");
    const std::string facet = "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex "
                              "0 1 0\nendloop\nendfacet\n";
    CHECK_MESH_ERROR(
        file("cut.stl", "solid t\n" + facet + "facet normal 0 0 1\nouter loop\nvertex 0 0 0\n"), 11,
        "unexpected end of file");
    CHECK_MESH_ERROR(file("word.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 zero 0\n"),
                     4, "'zero' is not a number");
    CHECK_MESH_ERROR(
        file("keyword.stl",
             "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n"),
        6, "expected 'vertex'");
    CHECK_MESH_ERROR(file("inf.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 inf 0\n"),
                     4, "not finite");
    CHECK_MESH_ERROR(file("empty.stl", "solid t\nendsolid t\n"), 0, "no faces");
    CHECK_MESH_ERROR(file("no_end.stl", "solid t\n" + facet), 8, "unexpected end of file");
}

// ---------------------------------------------------------------------------------------------
// mesh.h helpers

TEST_CASE("mesh_bounds, diagonal, area_weighted_normals, append_mesh", "[scenes][mesh]") {
    ssao::Mesh m;
    CHECK(ssao::mesh_bounds(m).empty);
    CHECK(ssao::mesh_bounds(m).diagonal() == 0.0f);
    m.positions = {{0, 0, 0}, {2, 0, 0}, {0, 1, 0}, {0, 0, -3}, {100, 100, 100}};
    m.indices = {0, 1, 2, 0, 3, 1};
    const ssao::Bounds b = ssao::mesh_bounds(m);
    CHECK(b.lo == glm::vec3(0, 0, -3)); // the unreferenced vertex 4 does not count
    CHECK(b.hi == glm::vec3(2, 1, 0));
    CHECK(b.diagonal() == std::sqrt(14.0f));

    // Vertex 0 and 1: area 1 facing +z plus area 3 facing -y; vertex 4 unreferenced.
    const std::vector<glm::vec3> n = ssao::area_weighted_normals(m);
    CHECK(n[0] == unit(glm::vec3(0, -6, 2)));
    CHECK(n[1] == n[0]);
    CHECK(n[2] == glm::vec3(0, 0, 1));
    CHECK(n[3] == glm::vec3(0, -1, 0));
    CHECK(n[4] == glm::vec3(0, 0, 1));
    ssao::Mesh degenerate;
    degenerate.positions = {{1, 1, 1}, {1, 1, 1}, {2, 2, 2}};
    degenerate.indices = {0, 1, 2};
    CHECK(ssao::area_weighted_normals(degenerate)[0] == glm::vec3(0, 0, 1));

    ssao::Mesh a = m;
    a.normals = n;
    ssao::Mesh dst;
    ssao::append_mesh(dst, a);
    ssao::append_mesh(dst, a);
    CHECK(dst.positions.size() == 10);
    CHECK(dst.normals.size() == 10);
    CHECK(dst.indices == std::vector<uint32_t>{0, 1, 2, 0, 3, 1, 5, 6, 7, 5, 8, 6});
    ssao::append_mesh(dst, m); // no normals: dropped
    CHECK(dst.positions.size() == 15);
    CHECK(dst.normals.empty());
    CHECK(dst.indices.back() == 11);
}

// ---------------------------------------------------------------------------------------------
// .view and .scene

namespace {

const char* const kCamera = "eye = 1 2 3\ntarget = 0 0 0\nup = 0 1 0\nfovy_deg = 50\nnear = "
                            "0.1\nfar = 20\nwidth = 640\nheight = 480\n";

// `text` (kCamera by default) with one key's line replaced, or removed when `line` is empty.
std::string camera_with(const std::string& key, const std::string& line,
                        const std::string& text = kCamera) {
    std::string out;
    size_t pos = 0;
    while (pos < text.size()) {
        const size_t nl = text.find('\n', pos);
        const std::string l = text.substr(pos, nl - pos);
        out += l.rfind(key + " ", 0) == 0 ? (line.empty() ? "" : line + "\n") : l + "\n";
        pos = nl + 1;
    }
    return out;
}

} // namespace

TEST_CASE(".view files: the shared format", "[scenes][view]") {
    const ssao::Scene cornell =
        ssao::load_scene(ssao::test::shared_mesh("CornellBox-Original.view"));
    CHECK(cornell.name == "CornellBox-Original");
    CHECK(cornell.mesh.triangle_count() == 36);
    CHECK(cornell.camera.eye == glm::vec3(0, 1, 3.9f));
    CHECK(cornell.camera.target == glm::vec3(0, 1, 0));
    CHECK(cornell.camera.fovy_deg == 40.0f);
    CHECK(cornell.camera.near == 0.1f);
    CHECK(cornell.camera.far == 10.0f);
    CHECK(cornell.camera.width == 1280);
    CHECK(cornell.camera.height == 720);

    // Relative mesh paths, comments, blank lines, CRLF, any key order.
    const fs::path dir = temp_dir("view");
    fs::create_directories(dir / "sub");
    fs::copy_file(data_dir() / "cube_quads.off", dir / "sub" / "cube.off");
    const fs::path view =
        write_file(dir / "My View.view",
                   "# a comment\r\n\r\nheight = 480 # trailing\r\nmesh = sub/cube.off\r\n" +
                       camera_with("height", ""));
    const ssao::Scene s = ssao::load_scene(view);
    CHECK(s.name == "My View");
    CHECK(s.mesh.triangle_count() == 12);
    CHECK(s.camera.eye == glm::vec3(1, 2, 3));
    CHECK(s.camera.width == 640);
    CHECK(s.camera.height == 480);
}

TEST_CASE(".view and .scene files: every mistake names file and line", "[scenes][view][errors]") {
    const fs::path dir = temp_dir("view_errors");
    const auto view = [&](const std::string& name, const std::string& text) {
        return write_file(dir / name, text);
    };
    const std::string mesh = "mesh = builtin:box\n";
    // Line numbers count from the mesh line (1), then kCamera's lines (eye = 2 ... height = 9).
    CHECK_SCENE_ERROR(view("unknown.view", mesh + kCamera + "zoom = 2\n"), 10,
                      "unknown key 'zoom'");
    CHECK_SCENE_ERROR(view("missing.view", mesh + camera_with("far", "")), 0, "missing key 'far'");
    CHECK_SCENE_ERROR(view("no_mesh.view", kCamera), 0, "missing key 'mesh'");
    CHECK_SCENE_ERROR(view("duplicate.view", mesh + kCamera + "eye = 1 1 1\n"), 10,
                      "duplicate key 'eye' (first on line 2)");
    CHECK_SCENE_ERROR(view("two_meshes.view", mesh + kCamera + mesh), 10, "duplicate key 'mesh'");
    CHECK_SCENE_ERROR(view("number.view", mesh + camera_with("near", "near = 0.1.2")), 6,
                      "'0.1.2' is not a number");
    CHECK_SCENE_ERROR(view("nan.view", mesh + camera_with("eye", "eye = 1 nan 3")), 2,
                      "not a finite number");
    CHECK_SCENE_ERROR(view("inf.view", mesh + camera_with("far", "far = inf")), 7,
                      "not a finite number");
    CHECK_SCENE_ERROR(view("vec2.view", mesh + camera_with("up", "up = 0 1")), 4,
                      "expected 3 numbers");
    CHECK_SCENE_ERROR(view("vec4.view", mesh + camera_with("up", "up = 0 1 0 0")), 4, "found more");
    CHECK_SCENE_ERROR(view("width0.view", mesh + camera_with("width", "width = 0")), 8, "width");
    CHECK_SCENE_ERROR(view("height_neg.view", mesh + camera_with("height", "height = -720")), 9,
                      "height");
    CHECK_SCENE_ERROR(view("width_float.view", mesh + camera_with("width", "width = 1280.5")), 8,
                      "not an integer");
    CHECK_SCENE_ERROR(view("absurd.view", mesh + camera_with("width", "width = 70000")), 8,
                      "65536");
    CHECK_SCENE_ERROR(
        view("pixels.view",
             mesh + camera_with("height", "height = 60000", camera_with("width", "width = 60000"))),
        9, "2^28");
    CHECK_SCENE_ERROR(view("near_far.view", mesh + camera_with("far", "far = 0.1")), 7,
                      "greater than near");
    CHECK_SCENE_ERROR(view("near0.view", mesh + camera_with("near", "near = 0")), 6, "near");
    CHECK_SCENE_ERROR(view("fov0.view", mesh + camera_with("fovy_deg", "fovy_deg = 0")), 5,
                      "fovy_deg");
    CHECK_SCENE_ERROR(view("fov180.view", mesh + camera_with("fovy_deg", "fovy_deg = 180")), 5,
                      "179.99");
    CHECK_SCENE_ERROR(view("eye_target.view", mesh + camera_with("target", "target = 1 2 3")), 3,
                      "equals eye");
    CHECK_SCENE_ERROR(view("parallel.view", mesh + camera_with("up", "up = 2 4 6")), 4, "parallel");
    CHECK_SCENE_ERROR(view("no_equals.view", mesh + kCamera + "width 640\n"), 10,
                      "expected 'key = value'");
    CHECK_SCENE_ERROR(view("no_value.view", mesh + kCamera + "far =   # nothing\n"), 10,
                      "has no value");
    CHECK_SCENE_ERROR(view("bad_key.view", mesh + kCamera + "Far = 3\n"), 10, "invalid key");
    CHECK_SCENE_ERROR(view("builtin.view", "mesh = builtin:teapot\n" + std::string(kCamera)), 1,
                      "unknown builtin mesh 'teapot'");
    CHECK_SCENE_ERROR(view("transform.view", mesh + kCamera + "scale = 2\n"), 10,
                      "unknown key 'scale'");
    const fs::path missing_mesh =
        view("missing_mesh.view", "mesh = nowhere.obj\n" + std::string(kCamera));
    CHECK_SCENE_ERROR(missing_mesh, 1, (dir / "nowhere.obj").string());
    view("broken.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    CHECK_SCENE_ERROR(view("broken_mesh.view", "mesh = broken.obj\n" + std::string(kCamera)), 1,
                      (dir / "broken.obj").string() + ":4:");
    CHECK_SCENE_ERROR(view("nul.view", std::string("mesh = a\0b\n", 11) + kCamera), 0, "NUL byte");
    CHECK_SCENE_ERROR(dir / "nothing.view", 0, "no such file");
    CHECK_SCENE_ERROR(view("camera.txt", kCamera), 0, "expected .view or .scene");

    const std::string cam = kCamera; // lines 1-8
    CHECK_SCENE_ERROR(view("early.scene", cam + "translate = 1 2 3\nmesh = builtin:box\n"), 9,
                      "before any 'mesh'");
    CHECK_SCENE_ERROR(view("twice.scene", cam + mesh + "scale = 2\nscale = 3\n"), 11,
                      "duplicate key 'scale' for this mesh (first on line 10)");
    CHECK_SCENE_ERROR(view("scale0.scene", cam + mesh + "scale = 1 0 1\n"), 10, "magnitude");
    CHECK_SCENE_ERROR(view("scale_big.scene", cam + mesh + "scale = 1e7\n"), 10, "magnitude");
    CHECK_SCENE_ERROR(view("scale2.scene", cam + mesh + "scale = 1 2\n"), 10, "1 or 3 numbers");
    CHECK_SCENE_ERROR(view("axis0.scene", cam + mesh + "rotate_deg = 0 0 0 45\n"), 10,
                      "axis is zero");
    CHECK_SCENE_ERROR(view("rotate3.scene", cam + mesh + "rotate_deg = 0 1 0\n"), 10, "4 numbers");
    CHECK_SCENE_ERROR(view("translate_nan.scene", cam + mesh + "translate = 0 nan 0\n"), 10,
                      "not a finite number");
    CHECK_SCENE_ERROR(view("overflow.scene", cam + mesh + "translate = 1e39 0 0\n"), 9,
                      "not a finite float");
    CHECK_SCENE_ERROR(view("no_mesh.scene", cam), 0, "no 'mesh' entry");
    CHECK_SCENE_ERROR(view("no_camera.scene", mesh), 0, "missing key 'eye'");
    CHECK_SCENE_ERROR(view("unknown.scene", cam + mesh + "color = red\n"), 10,
                      "unknown key 'color'");
}

TEST_CASE(".scene files: several meshes with transforms", "[scenes][scene]") {
    const ssao::Scene s = ssao::load_scene(data_dir() / "mixed.scene");
    CHECK(s.name == "mixed");
    CHECK(s.camera.width == 640);
    const ssao::Mesh plane = ssao::builtin_mesh("plane"), box = ssao::builtin_mesh("box"),
                     sphere = ssao::builtin_mesh("sphere");
    const ssao::Mesh fan = ssao::load_mesh(data_dir() / "fan_and_fin.obj");
    CHECK(s.mesh.positions.size() == plane.positions.size() + fan.positions.size() +
                                         box.positions.size() + sphere.positions.size());
    CHECK(s.mesh.triangle_count() == plane.triangle_count() + fan.triangle_count() +
                                         box.triangle_count() + sphere.triangle_count());
    CHECK(unit_normals(s.mesh));
    // The plane is scaled by 8 in x and z.
    CHECK(s.mesh.positions[0] == glm::vec3(-4, 0, -4));
    CHECK(s.mesh.normals[0] == glm::vec3(0, 1, 0));
    // rotate_deg 1 0 0 -90 maps (x, y, z) to (x, z, -y) exactly, then translate 1 0 0.
    const size_t f0 = plane.positions.size();
    for (size_t i = 0; i < fan.positions.size(); ++i) {
        const glm::vec3 p = fan.positions[i], n = fan.normals[i];
        REQUIRE(s.mesh.positions[f0 + i] == glm::vec3(p.x + 1, p.z, -p.y));
        REQUIRE(s.mesh.normals[f0 + i] == glm::vec3(n.x, n.z, n.y == 0 ? 0.0f : -n.y));
    }
    // The mirrored box: positions scaled, normals by the inverse transpose, windings reversed so
    // that each triangle's front still faces its normals.
    const size_t b0 = f0 + fan.positions.size();
    const size_t t0 = plane.indices.size() + fan.indices.size();
    for (size_t i = 0; i < box.positions.size(); ++i) {
        const glm::vec3 p = box.positions[i];
        CHECK(s.mesh.positions[b0 + i] == glm::vec3(p.x - 2, 2 * p.y + 1, -p.z));
    }
    for (size_t t = 0; t < box.indices.size(); t += 3) {
        const uint32_t a = s.mesh.indices[t0 + t], b = s.mesh.indices[t0 + t + 1],
                       c = s.mesh.indices[t0 + t + 2];
        const glm::vec3 e1 = s.mesh.positions[b] - s.mesh.positions[a],
                        e2 = s.mesh.positions[c] - s.mesh.positions[a];
        const glm::vec3 face(e1.y * e2.z - e1.z * e2.y, e1.z * e2.x - e1.x * e2.z,
                             e1.x * e2.y - e1.y * e2.x);
        CHECK(face.x * s.mesh.normals[a].x + face.y * s.mesh.normals[a].y +
                  face.z * s.mesh.normals[a].z >
              0.0f);
    }
}

TEST_CASE("rotate_deg: multiples of 90 degrees are exact, other angles are rotations",
          "[scenes][scene]") {
    const fs::path dir = temp_dir("rotate");
    const auto rotated_box = [&](const std::string& rotate) {
        return ssao::load_scene(write_file(dir / "r.scene",
                                           std::string(kCamera) +
                                               "mesh = builtin:box\nrotate_deg = " + rotate + "\n"))
            .mesh;
    };
    const ssao::Mesh box = ssao::builtin_mesh("box");
    const ssao::Mesh y90 = rotated_box("0 1 0 90"), y450 = rotated_box("0 2 0 450"),
                     yminus270 = rotated_box("0 1 0 -270");
    for (size_t i = 0; i < box.positions.size(); ++i) {
        const glm::vec3 p = box.positions[i];
        REQUIRE(y90.positions[i] == glm::vec3(p.z, p.y, -p.x)); // right-handed about +y
    }
    CHECK(same_bits(y90.positions, y450.positions));
    CHECK(same_bits(y90.positions, yminus270.positions));
    const ssao::Mesh y30 = rotated_box("0 1 0 30");
    const double kPi = 3.14159265358979323846;
    for (size_t i = 0; i < box.positions.size(); ++i) {
        const glm::vec3 p = box.positions[i], q = y30.positions[i];
        CHECK(q.x == Approx(p.x * std::cos(kPi / 6) + p.z * std::sin(kPi / 6)).margin(1e-6));
        CHECK(q.z == Approx(-p.x * std::sin(kPi / 6) + p.z * std::cos(kPi / 6)).margin(1e-6));
        CHECK(q.y == p.y);
    }
}

// ---------------------------------------------------------------------------------------------
// Builtins and the default scene

namespace {

// Every directed edge (by position) is matched by its reverse exactly once: closed and
// consistently wound.
bool closed(const ssao::Mesh& m) {
    using P = std::tuple<float, float, float>;
    std::map<std::pair<P, P>, int> edges;
    const auto key = [&](uint32_t i) {
        const glm::vec3 p = m.positions[i];
        return P(p.x, p.y, p.z);
    };
    for (size_t t = 0; t < m.indices.size(); t += 3)
        for (int k = 0; k < 3; ++k)
            ++edges[{key(m.indices[t + k]), key(m.indices[t + (k + 1) % 3])}];
    for (const auto& [e, n] : edges) {
        const auto rev = edges.find({e.second, e.first});
        if (n != 1 || rev == edges.end() || rev->second != 1) return false;
    }
    return true;
}

// Each triangle's geometric normal agrees with its vertices' normals.
bool fronts_match_normals(const ssao::Mesh& m) {
    for (size_t t = 0; t < m.indices.size(); t += 3) {
        const glm::vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]],
                        c = m.positions[m.indices[t + 2]];
        const glm::vec3 e1 = b - a, e2 = c - a;
        const glm::vec3 face(e1.y * e2.z - e1.z * e2.y, e1.z * e2.x - e1.x * e2.z,
                             e1.x * e2.y - e1.y * e2.x);
        for (int k = 0; k < 3; ++k) {
            const glm::vec3 n = m.normals[m.indices[t + k]];
            if (!(face.x * n.x + face.y * n.y + face.z * n.z > 0.0f)) return false;
        }
    }
    return true;
}

} // namespace

TEST_CASE("builtin meshes", "[scenes][builtin]") {
    for (const char* name : {"plane", "box", "sphere", "stairs"}) {
        INFO(name);
        const ssao::Mesh m = ssao::builtin_mesh(name);
        CHECK(m.triangle_count() > 0);
        CHECK(unit_normals(m));
        CHECK(std::all_of(m.indices.begin(), m.indices.end(),
                          [&](uint32_t i) { return i < m.positions.size(); }));
        CHECK(fronts_match_normals(m));
        CHECK(same_bits(m.positions, ssao::builtin_mesh(name).positions)); // deterministic
        const ssao::Bounds b = ssao::mesh_bounds(m);
        CHECK(b.lo.x == -0.5f);
        CHECK(b.hi.x == 0.5f);
        if (std::string(name) != "plane") CHECK(closed(m));
    }
    const ssao::Mesh plane = ssao::builtin_mesh("plane");
    CHECK(ssao::mesh_bounds(plane).lo == glm::vec3(-0.5f, 0, -0.5f));
    CHECK(ssao::mesh_bounds(plane).hi == glm::vec3(0.5f, 0, 0.5f));
    CHECK(plane.triangle_count() > 2); // subdivided
    const ssao::Mesh sphere = ssao::builtin_mesh("sphere");
    CHECK(sphere.triangle_count() == 1280);
    for (const glm::vec3& p : sphere.positions)
        CHECK(std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z) == Approx(0.5f).epsilon(1e-6));
    const ssao::Mesh stairs = ssao::builtin_mesh("stairs");
    CHECK(ssao::mesh_bounds(stairs).lo == glm::vec3(-0.5f, 0, -0.5f));
    CHECK(ssao::mesh_bounds(stairs).hi == glm::vec3(0.5f, 1, 0.5f));
    CHECK_THROWS_WITH(ssao::builtin_mesh("cone"),
                      Contains("unknown builtin mesh 'cone'") && Contains("sphere"));
}

TEST_CASE("default_scene equals scenes/data/default.scene", "[scenes][default]") {
    const ssao::Scene code = ssao::default_scene();
    const ssao::Scene file =
        ssao::load_scene(fs::path(SSAO_SOURCE_DIR) / "scenes" / "data" / "default.scene");
    CHECK(file.name == code.name);
    CHECK(code.name == "default");
    CHECK(same_bits(file.mesh.positions, code.mesh.positions));
    CHECK(same_bits(file.mesh.normals, code.mesh.normals));
    CHECK(file.mesh.indices == code.mesh.indices);
    const ssao::Camera &a = file.camera, &b = code.camera;
    CHECK(std::tie(a.fovy_deg, a.near, a.far, a.width, a.height) ==
          std::tie(b.fovy_deg, b.near, b.far, b.width, b.height));
    CHECK((a.eye == b.eye && a.target == b.target && a.up == b.up));

    CHECK_NOTHROW(ssao::validate_camera(code.camera));
    CHECK(code.camera.width == 1280);
    CHECK(code.camera.height == 720);
    CHECK(code.mesh.triangle_count() > 1000);
    CHECK(unit_normals(code.mesh));
    CHECK(fronts_match_normals(code.mesh));
    // The whole scene is within the far plane, and the camera looks at a point on the floor
    // inside the walls.
    for (const glm::vec3& p : code.mesh.positions)
        REQUIRE(glm::length(p - code.camera.eye) < code.camera.far);
    const ssao::Bounds box = ssao::mesh_bounds(code.mesh);
    CHECK(box.lo.x < code.camera.target.x);
    CHECK(box.hi.x > code.camera.eye.x);
    CHECK(box.lo.z < code.camera.target.z);
    CHECK(box.hi.z > code.camera.eye.z);
}
