// Hard case for mesh files whose corners give one position several normals (flat shading, creases):
// load_mesh must give every triangle corner its own file normal, which the G-buffer then carries.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <tuple>

#include "common.h"
#include "ssao/scenes/reference.h"

namespace ssao::hard {

namespace corner_normals_detail {

// A flat-shaded OBJ: positions, one normal per face, faces naming it at every corner.
struct FlatObj {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;           // per face, as written
    std::vector<std::vector<uint32_t>> faces; // 0-based, counter-clockwise from outside

    // The file text; floats printed with 9 significant digits read back as the same floats.
    std::string text() const {
        std::string s;
        char b[128];
        for (const glm::vec3& p : positions) {
            std::snprintf(b, sizeof b, "v %.9g %.9g %.9g\n", p.x, p.y, p.z);
            s += b;
        }
        for (const glm::vec3& n : normals) {
            std::snprintf(b, sizeof b, "vn %.9g %.9g %.9g\n", n.x, n.y, n.z);
            s += b;
        }
        for (size_t f = 0; f < faces.size(); ++f) {
            s += "f";
            for (const uint32_t v : faces[f])
                s += " " + std::to_string(v + 1) + "//" + std::to_string(f + 1);
            s += "\n";
        }
        return s;
    }
};

inline FlatObj flat_cube() {
    FlatObj o;
    o.positions = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                   {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
    o.normals = {{0, 0, -1}, {0, 0, 1}, {0, -1, 0}, {0, 1, 0}, {1, 0, 0}, {-1, 0, 0}};
    o.faces = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};
    return o;
}

// The builtin icosphere (radius 1 here) with the normal of each face at its three corners.
inline FlatObj flat_sphere() {
    const Mesh s = builtin_mesh("sphere");
    FlatObj o;
    for (const glm::vec3& p : s.positions) o.positions.push_back(p * 2.0f);
    for (size_t t = 0; t < s.triangle_count(); ++t) {
        const uint32_t* i = &s.indices[3 * t];
        const glm::dvec3 a(o.positions[i[0]]), b(o.positions[i[1]]), c(o.positions[i[2]]);
        o.normals.push_back(glm::vec3(glm::normalize(glm::cross(b - a, c - a))));
        o.faces.push_back({i[0], i[1], i[2]});
    }
    return o;
}

inline FlatObj rotated(const FlatObj& in, const glm::dmat3& r) {
    FlatObj o = in;
    for (glm::vec3& p : o.positions) p = glm::vec3(r * glm::dvec3(p));
    for (glm::vec3& n : o.normals) n = glm::vec3(r * glm::dvec3(n));
    return o;
}

struct Audit {
    size_t poses = 0, pixels = 0, away = 0, extra_vertices = 0, last_corner_off = 0,
           last_corner_away = 0;
    double max_error = 0;
};

constexpr double kCos29 = 0.87461970713939580; // cos(29 degrees)

// Loads `obj` from `file`, renders it and compares every foreground pixel's normal with the
// eye-space normal of its face; then the same file with OpenMesh's reader's normals (each position
// keeps the normal of its last corner).
inline void audit_pose(const FlatObj& obj, const std::filesystem::path& file, const glm::mat4& V,
                       const glm::mat4& P, int W, int H, Audit& a) {
    {
        std::ofstream out(file, std::ios::binary | std::ios::trunc);
        out << obj.text();
    }
    std::vector<size_t> triangle_face;
    for (size_t f = 0; f < obj.faces.size(); ++f)
        for (size_t k = 2; k < obj.faces[f].size(); ++k) triangle_face.push_back(f);
    const glm::dmat4 Vd(V);
    const glm::dmat3 R(Vd);
    std::vector<glm::dvec3> eye_normal(obj.faces.size());
    for (size_t f = 0; f < obj.faces.size(); ++f)
        eye_normal[f] = glm::normalize(R * glm::normalize(glm::dvec3(obj.normals[f])));

    const Mesh m = load_mesh(file);
    std::set<std::tuple<float, float, float, float, float, float>> distinct;
    for (size_t f = 0; f < obj.faces.size(); ++f)
        for (const uint32_t v : obj.faces[f]) {
            const glm::vec3 p = obj.positions[v], n = obj.normals[f];
            distinct.emplace(p.x, p.y, p.z, n.x, n.y, n.z);
        }
    a.extra_vertices += m.positions.size() - distinct.size();
    const GBuffer g = rasterize(m, V, P, raster_params(W, H));
    const Mesh r = read_mesh_with_openmesh(file);
    Mesh last = r;
    for (glm::vec3& n : last.normals) n = glm::vec3(glm::normalize(glm::dvec3(n)));
    const GBuffer gl = rasterize(last, V, P, raster_params(W, H));
    ++a.poses;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const uint32_t t = g.prim_id.at(x, y);
            if (t == kNoPrimitive) continue;
            ++a.pixels;
            const glm::dvec3 want = eye_normal[triangle_face.at(t)];
            const glm::dvec3 got(g.nx.at(x, y), g.ny.at(x, y), g.nz.at(x, y));
            for (int c = 0; c < 3; ++c)
                a.max_error = std::max(a.max_error, std::fabs(got[c] - want[c]));
            // Facing the eye: against the ray from the eye to the triangle (any point of its
            // plane gives the same sign). Pixels of back faces (a silhouette pixel can show one
            // at nearly the depth of the front face) are not counted.
            glm::dvec3 e[3];
            for (int k = 0; k < 3; ++k)
                e[k] =
                    glm::dvec3(Vd * glm::dvec4(glm::dvec3(m.positions[m.indices[3 * t + k]]), 1.0));
            const bool front = glm::dot(glm::cross(e[1] - e[0], e[2] - e[0]), e[0]) < 0;
            a.away += front && glm::dot(got, e[0]) >= 0;
            const uint32_t tl = gl.prim_id.at(x, y);
            if (tl == kNoPrimitive) continue; // same geometry, so not expected
            const glm::dvec3 old(gl.nx.at(x, y), gl.ny.at(x, y), gl.nz.at(x, y));
            a.last_corner_off += glm::dot(old, eye_normal[triangle_face.at(tl)]) < kCos29;
            a.last_corner_away += front && tl == t && glm::dot(old, e[0]) >= 0;
        }
}

} // namespace corner_normals_detail

inline Case corner_normals() {
    using namespace corner_normals_detail;
    Case c;
    c.id = "corner-normals";
    c.group = "Geometry";
    c.title = "Per-corner normals that disagree";
    c.risk = "A position used by corners with different file normals (flat shading, creases) gets "
             "one of them for all its corners, as OpenMesh's reader does (the last wins): the "
             "G-buffer then blends the wrong normals, and some face away from the eye";
    const int W = 96, H = 96, poses = 24;
    const Camera cam = camera({0, 0, 5.5f}, {0, 0, 0}, 40, 0.5f, 20, W, H);
    const glm::mat4 V = view_matrix(cam), P = projection_matrix(cam);
    const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                      ("ssao-corner-normals-" + std::to_string(long(::getpid())));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    struct Subject {
        const char* name;
        FlatObj obj;
        Audit audit;
    };
    std::vector<Subject> subjects;
    subjects.push_back({"cube: 8 positions, 6 face normals, quads", flat_cube(), {}});
    subjects.push_back({"icosphere: 642 positions, 1280 face normals", flat_sphere(), {}});
    Rng rng(2024);
    for (int i = 0; i < poses; ++i) {
        const glm::dmat3 r = random_rotation(rng);
        for (Subject& s : subjects)
            audit_pose(rotated(s.obj, r), dir / "flat.obj", V, P, W, H, s.audit);
    }
    std::filesystem::remove_all(dir);
    std::vector<std::vector<std::string>> rows;
    Audit all;
    for (const Subject& s : subjects) {
        const Audit& a = s.audit;
        rows.push_back(
            {s.name, fmt(double(a.poses)), fmt(double(a.pixels)), fmt(a.max_error),
             fmt(double(a.away)), fmt(double(a.extra_vertices)),
             fmt(100.0 * double(a.last_corner_off) / double(std::max<size_t>(a.pixels, 1))),
             fmt(double(a.last_corner_away))});
        all.poses += a.poses;
        all.pixels += a.pixels;
        all.away += a.away;
        all.extra_vertices += a.extra_vertices;
        all.last_corner_off += a.last_corner_off;
        all.last_corner_away += a.last_corner_away;
        all.max_error = std::max(all.max_error, a.max_error);
    }
    c.check("poses rendered (2 meshes x 24)", double(all.poses), "==", 2 * poses);
    c.check("max |G-buffer normal - eye-space file normal| (per component)", all.max_error,
            "<=", 1e-6);
    c.check("pixels of front faces whose normal faces away from the eye", double(all.away),
            "==", 0);
    c.check("vertices beyond one per distinct (position, normal)", double(all.extra_vertices),
            "==", 0);
    c.check("last corner wins (OpenMesh's reader): % of pixels > 29 degrees off their face",
            100.0 * double(all.last_corner_off) / double(std::max<size_t>(all.pixels, 1)),
            ">=", 10);
    c.details =
        "Each pose: a random rotation (uniform unit quaternion) applied to the positions "
        "and normals written to an OBJ file, every face naming its own normal at all its "
        "corners; loaded with `load_mesh`, rendered at 96 x 96 without culling; every "
        "foreground pixel's normal against the file normal of its face, normalized and "
        "rotated by the view in double. The last column renders the same file with "
        "OpenMesh's reader's normals (`read_mesh_with_openmesh`: a position keeps the normal "
        "of its last corner), which is the failure this case guards against.\n" +
        table({"mesh", "poses", "pixels", "max error", "facing away px", "extra vertices",
               "last corner wins: % px > 29 deg off", "last corner wins: facing away px"},
              rows);
    return c;
}

} // namespace ssao::hard
