// The on-disk cache of ray-traced references: one float EXR per key, outside the repository. A
// reference costs minutes; its key covers every input that can change a bit of it, and the full
// key text travels in the file's header so that a (64-bit) hash collision is caught on reading.
#include <cstdlib>
#include <cstring>
#include <system_error>
#include <vector>

#include <unistd.h>

#include <OpenImageIO/imageio.h>

#include "ssao/reference/reference.h"

namespace ssao::reference {

namespace {

// FNV-1a 64, the project's hash (ssao/core/plane.h), over a byte stream.
struct Fnv {
    uint64_t h = 0xcbf29ce484222325ull;
    void bytes(const void* data, size_t n) {
        const auto* p = static_cast<const unsigned char*>(data);
        for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
    }
    template <class T> void value(const T& v) { bytes(&v, sizeof v); }
};

std::string hex(uint64_t v) {
    return hash_hex(v);
}

} // namespace

uint64_t hash_mesh_geometry(const std::vector<glm::vec3>& positions,
                            const std::vector<uint32_t>& indices) {
    Fnv mh;
    mh.value(uint64_t(positions.size()));
    for (const glm::vec3& v : positions) mh.value(v.x), mh.value(v.y), mh.value(v.z);
    mh.value(uint64_t(indices.size()));
    mh.bytes(indices.data(), indices.size() * sizeof(uint32_t));
    return mh.h;
}

std::string cache_key_text(const RayTracer& tracer, const Camera& camera, const GBuffer& g,
                           const RayAoParams& p) {
    // The camera enters only through its float matrices and size: hash exactly those bits.
    Fnv ch;
    const glm::mat4 view = view_matrix(camera), proj = projection_matrix(camera);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) ch.value(view[c][r]), ch.value(proj[c][r]);
    ch.value(camera.width), ch.value(camera.height);
    uint32_t radius_bits;
    std::memcpy(&radius_bits, &p.radius, sizeof radius_bits);
    char offset[64];
    std::snprintf(offset, sizeof offset, "%a", p.offset_ulps);
    return std::string(kReferenceVersion) + " " + tracer.backend() +
           " mesh=" + hex(tracer.mesh_hash()) + " camera=" + hex(ch.h) +
           " size=" + std::to_string(camera.width) + "x" + std::to_string(camera.height) +
           " gbuffer=" + hex(tracer.gbuffer_inputs_hash(camera, g)) +
           " rays=" + std::to_string(p.rays) + " radius=0x" + hex(radius_bits).substr(8) +
           " power=" + std::to_string(p.falloff_power) + " scramble=" + std::to_string(p.scramble) +
           " offset=" + offset;
}

namespace {

bool read_cached(const std::filesystem::path& path, const std::string& key, int w, int h,
                 FloatPlane& out) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return false;
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) return false;
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width != w || spec.height != h || spec.nchannels != 1 ||
        spec.get_string_attribute("ssao_reference_key") != key)
        return false;
    std::vector<float> pixels(size_t(w) * size_t(h));
    if (!in->read_image(0, 0, 0, 1, OIIO::TypeDesc::FLOAT, pixels.data())) return false;
    out = FloatPlane(w, h);
    for (int y = 0; y < h; ++y) // the file is top row first, planes bottom row first
        std::memcpy(out.row(y), &pixels[size_t(h - 1 - y) * size_t(w)], size_t(w) * sizeof(float));
    return true;
}

// Best effort: a failed write leaves no file behind and only costs the next run a re-trace.
void write_cached(const std::filesystem::path& path, const std::string& key, const FloatPlane& ao) {
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
    const int w = ao.width(), h = ao.height();
    std::vector<float> pixels(size_t(w) * size_t(h));
    for (int y = 0; y < h; ++y)
        std::memcpy(&pixels[size_t(h - 1 - y) * size_t(w)], ao.row(y), size_t(w) * sizeof(float));
    OIIO::ImageSpec spec(w, h, 1, OIIO::TypeDesc::FLOAT);
    spec.channelnames = {"Y"};
    spec.attribute("compression", "zip");
    spec.attribute("ssao_reference_key", key);
    // OpenImageIO picks the format from the extension, so the temporary keeps ".exr".
    std::filesystem::path tmp = path;
    tmp.replace_filename(path.stem().string() + ".tmp-" + std::to_string(::getpid()) + ".exr");
    auto out = OIIO::ImageOutput::create(path.string());
    bool ok = out && out->open(tmp.string(), spec) &&
              out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()) && out->close();
    if (ok) std::filesystem::rename(tmp, path, ec);
    if (!ok || ec) std::filesystem::remove(tmp, ec);
}

} // namespace

std::filesystem::path default_cache_dir() {
    if (const char* env = std::getenv("SSAO_REFERENCE_CACHE")) return env;
    if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
        return std::filesystem::path(xdg) / "ssao-reference";
    if (const char* home = std::getenv("HOME"); home && *home)
        return std::filesystem::path(home) / ".cache" / "ssao-reference";
    return {};
}

std::string cache_key(const RayTracer& tracer, const Camera& camera, const GBuffer& gbuffer,
                      const RayAoParams& params) {
    Fnv f;
    const std::string text = cache_key_text(tracer, camera, gbuffer, params);
    f.bytes(text.data(), text.size());
    return hex(f.h);
}

FloatPlane cached_ambient_occlusion(const RayTracer& tracer, const Camera& camera,
                                    const GBuffer& gbuffer, const RayAoParams& params, int threads,
                                    const std::filesystem::path& cache_dir, bool* cached,
                                    RayAoStats* stats) {
    validate(params);
    if (cached) *cached = false;
    if (cache_dir.empty()) return tracer.ambient_occlusion(camera, gbuffer, params, threads, stats);
    const std::string text = cache_key_text(tracer, camera, gbuffer, params);
    Fnv f;
    f.bytes(text.data(), text.size());
    const std::filesystem::path path = cache_dir / (hex(f.h) + ".exr");
    FloatPlane ao;
    if (read_cached(path, text, gbuffer.width(), gbuffer.height(), ao)) {
        if (cached) *cached = true;
        if (stats) *stats = RayAoStats{};
        return ao;
    }
    ao = tracer.ambient_occlusion(camera, gbuffer, params, threads, stats);
    write_cached(path, text, ao);
    return ao;
}

} // namespace ssao::reference
