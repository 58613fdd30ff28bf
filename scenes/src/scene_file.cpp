// .view and .scene files: `key = value` lines (docs/scene-format.md).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <optional>

#include "ssao/scenes/scene.h"
#include "text_io.h"
#include "transform.h"

namespace ssao {

namespace {

namespace fs = std::filesystem;
using detail::fail;
using detail::fail_at_line;
using detail::quote_token;

struct Entry {
    std::string key, value;
    size_t line;
};

std::vector<Entry> read_entries(const std::string& name, std::string_view text) {
    detail::require_text(name, text, "scene");
    std::vector<Entry> entries;
    detail::LineReader lines(text);
    std::string_view line;
    while (lines.next(line)) {
        const size_t ln = lines.line_number();
        const size_t hash = line.find('#');
        line = detail::trim(line.substr(0, hash));
        if (line.empty()) continue;
        const size_t eq = line.find('=');
        if (eq == std::string_view::npos)
            fail_at_line(name, ln, "expected 'key = value', found " + quote_token(line));
        const std::string_view key = detail::trim(line.substr(0, eq)),
                               value = detail::trim(line.substr(eq + 1));
        if (key.empty()) fail_at_line(name, ln, "missing key before '='");
        for (const char c : key)
            if (!(std::islower(static_cast<unsigned char>(c)) ||
                  std::isdigit(static_cast<unsigned char>(c)) || c == '_'))
                fail_at_line(name, ln,
                             "invalid key " + quote_token(key) +
                                 " (keys are lower case letters, digits and '_')");
        if (value.empty()) fail_at_line(name, ln, "key '" + std::string(key) + "' has no value");
        entries.push_back({std::string(key), std::string(value), ln});
    }
    return entries;
}

// Parses a value of exactly `n` finite numbers.
template <class T>
void numbers(const std::string& file, const Entry& e, T* out, int n, const char* shape) {
    detail::Tokens tokens(e.value);
    std::string_view token;
    for (int i = 0; i < n; ++i) {
        if (!tokens.next(token)) fail_at_line(file, e.line, e.key + ": expected " + shape);
        bool ok;
        if constexpr (std::is_same_v<T, float>)
            ok = detail::parse_float(token, out[i]);
        else
            ok = detail::parse_double(token, out[i]);
        if (!ok) fail_at_line(file, e.line, e.key + ": " + quote_token(token) + " is not a number");
        if (!std::isfinite(out[i]))
            fail_at_line(file, e.line,
                         e.key + ": " + quote_token(token) + " is not a finite number");
    }
    if (!tokens.empty_rest())
        fail_at_line(file, e.line, e.key + ": expected " + shape + ", found more");
}

glm::vec3 vec3f(const std::string& file, const Entry& e) {
    float v[3];
    numbers(file, e, v, 3, "3 numbers");
    return glm::vec3(v[0], v[1], v[2]);
}

glm::dvec3 vec3d(const std::string& file, const Entry& e) {
    double v[3];
    numbers(file, e, v, 3, "3 numbers");
    return glm::dvec3(v[0], v[1], v[2]);
}

int integer(const std::string& file, const Entry& e) {
    long long v;
    if (!detail::parse_int64(e.value, v))
        fail_at_line(file, e.line, e.key + ": " + quote_token(e.value) + " is not an integer");
    if (v < -(1ll << 30) || v > (1ll << 30))
        fail_at_line(file, e.line, e.key + ": " + e.value + " is out of range");
    return static_cast<int>(v);
}

const char* const kCameraKeys[] = {"eye",  "target", "up",    "fovy_deg",
                                   "near", "far",    "width", "height"};

// Camera keys, each required exactly once; remembers lines for later messages.
class CameraReader {
  public:
    explicit CameraReader(const std::string& file) : file_(file) {}

    bool read(const Entry& e) {
        if (std::find(std::begin(kCameraKeys), std::end(kCameraKeys), e.key) ==
            std::end(kCameraKeys))
            return false;
        const auto [it, fresh] = lines_.emplace(e.key, e.line);
        if (!fresh)
            fail_at_line(file_, e.line,
                         "duplicate key '" + e.key + "' (first on line " +
                             std::to_string(it->second) + ")");
        if (e.key == "eye")
            camera_.eye = vec3f(file_, e);
        else if (e.key == "target")
            camera_.target = vec3f(file_, e);
        else if (e.key == "up")
            camera_.up = vec3f(file_, e);
        else if (e.key == "fovy_deg")
            numbers(file_, e, &camera_.fovy_deg, 1, "one number");
        else if (e.key == "near")
            numbers(file_, e, &camera_.near, 1, "one number");
        else if (e.key == "far")
            numbers(file_, e, &camera_.far, 1, "one number");
        else if (e.key == "width")
            camera_.width = integer(file_, e);
        else
            camera_.height = integer(file_, e);
        return true;
    }

    Camera finish() const {
        for (const char* key : kCameraKeys)
            if (!lines_.count(key)) fail(file_, std::string("missing key '") + key + "'");
        if (const CameraProblem p = find_camera_problem(camera_))
            fail_at_line(file_, lines_.at(p.field), p.field + ": " + p.message);
        return camera_;
    }

  private:
    const std::string& file_;
    Camera camera_;
    std::map<std::string, size_t> lines_;
};

struct MeshEntry {
    Entry source;
    detail::Transform transform;
    std::map<std::string, size_t> keys; // transform key -> line
};

// Loads a `mesh =` value: a builtin or a path relative to the scene file; errors name the line.
Mesh load_part(const std::string& file, const fs::path& dir, const Entry& e,
               std::map<std::string, Mesh>& cache) {
    const std::string prefix = "builtin:";
    const bool builtin = e.value.compare(0, prefix.size(), prefix) == 0;
    const fs::path path = builtin ? fs::path() : dir / fs::path(e.value);
    const std::string key = builtin ? e.value : path.lexically_normal().string();
    const auto it = cache.find(key);
    if (it != cache.end()) return it->second;
    Mesh mesh;
    try {
        mesh = builtin ? builtin_mesh(e.value.substr(prefix.size())) : load_mesh(path);
    } catch (const Error& err) {
        fail_at_line(file, e.line, std::string("mesh: ") + err.what());
    }
    cache.emplace(key, mesh);
    return mesh;
}

void transform_key(const std::string& file, const Entry& e, MeshEntry& m) {
    const auto [it, fresh] = m.keys.emplace(e.key, e.line);
    if (!fresh)
        fail_at_line(file, e.line,
                     "duplicate key '" + e.key + "' for this mesh (first on line " +
                         std::to_string(it->second) + ")");
    detail::Transform& t = m.transform;
    if (e.key == "translate") {
        t.translate = vec3d(file, e);
    } else if (e.key == "scale") {
        double s[3];
        detail::Tokens count(e.value);
        std::string_view tok;
        int n = 0;
        while (count.next(tok)) ++n;
        numbers(file, e, s, n == 1 ? 1 : 3, "1 or 3 numbers");
        if (n == 1) s[1] = s[2] = s[0];
        for (const double v : s)
            if (!(std::fabs(v) >= detail::kMinScale && std::fabs(v) <= detail::kMaxScale))
                fail_at_line(file, e.line, "scale: each factor's magnitude must be in [1e-6, 1e6]");
        t.scale = glm::dvec3(s[0], s[1], s[2]);
    } else {
        double r[4];
        numbers(file, e, r, 4, "4 numbers (axis x y z, angle in degrees)");
        if (r[0] == 0.0 && r[1] == 0.0 && r[2] == 0.0)
            fail_at_line(file, e.line, "rotate_deg: the axis is zero");
        if (std::fabs(r[3]) > 1e6)
            fail_at_line(file, e.line,
                         "rotate_deg: the angle's magnitude must be at most 1e6 degrees");
        t.axis = glm::dvec3(r[0], r[1], r[2]);
        t.angle_deg = r[3];
    }
}

Scene load_view(const fs::path& path, const std::string& name, const std::vector<Entry>& entries) {
    CameraReader camera(name);
    std::optional<Entry> mesh;
    for (const Entry& e : entries) {
        if (camera.read(e)) continue;
        if (e.key != "mesh")
            fail_at_line(name, e.line,
                         "unknown key " + quote_token(e.key) +
                             " (a .view file has mesh, eye, target, up, fovy_deg, near, far, "
                             "width, height)");
        if (mesh)
            fail_at_line(name, e.line,
                         "duplicate key 'mesh' (first on line " + std::to_string(mesh->line) + ")");
        mesh = e;
    }
    if (!mesh) fail(name, "missing key 'mesh'");
    Scene scene;
    scene.camera = camera.finish();
    std::map<std::string, Mesh> cache;
    scene.mesh = load_part(name, path.parent_path(), *mesh, cache);
    return scene;
}

Scene load_scene_file(const fs::path& path, const std::string& name,
                      const std::vector<Entry>& entries) {
    CameraReader camera(name);
    std::vector<MeshEntry> meshes;
    for (const Entry& e : entries) {
        if (camera.read(e)) continue;
        if (e.key == "mesh") {
            meshes.push_back({e, {}, {}});
        } else if (e.key == "translate" || e.key == "scale" || e.key == "rotate_deg") {
            if (meshes.empty())
                fail_at_line(name, e.line,
                             "'" + e.key + "' before any 'mesh' (it applies to the mesh above it)");
            transform_key(name, e, meshes.back());
        } else {
            fail_at_line(name, e.line,
                         "unknown key " + quote_token(e.key) +
                             " (a .scene file has the .view camera keys, mesh, translate, scale, "
                             "rotate_deg)");
        }
    }
    if (meshes.empty()) fail(name, "no 'mesh' entry");
    Scene scene;
    scene.camera = camera.finish();
    std::map<std::string, Mesh> cache;
    for (const MeshEntry& m : meshes) {
        Mesh part = load_part(name, path.parent_path(), m.source, cache);
        try {
            detail::add_part(scene.mesh, std::move(part), m.transform);
        } catch (const Error& err) {
            fail_at_line(name, m.source.line, std::string("mesh: ") + err.what());
        }
    }
    return scene;
}

} // namespace

Scene load_scene(const fs::path& path) {
    const std::string name = detail::display_name(path);
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext != ".view" && ext != ".scene")
        fail(name, "unsupported scene file " + quote_token(ext) + " (expected .view or .scene)");
    const std::string text = detail::read_file_bytes(path, detail::kMaxSceneFileBytes);
    const std::vector<Entry> entries = read_entries(name, text);
    Scene scene =
        ext == ".view" ? load_view(path, name, entries) : load_scene_file(path, name, entries);
    scene.name = path.stem().string();
    return scene;
}

} // namespace ssao
