#include "ssao/tool/image_io.h"

#include <cmath>
#include <system_error>
#include <vector>

#include <unistd.h>

#include <OpenImageIO/imageio.h>

#include "ssao/scenes/mesh.h"

namespace ssao::io {

namespace {

// OpenImageIO picks the format from the extension, so the temporary keeps it: "a.ao.exr" is
// written as "a.ao.tmp-PID.exr" in the same folder, then renamed over the final name.
std::filesystem::path temp_name(const std::filesystem::path& path) {
    std::filesystem::path t = path;
    t.replace_filename(path.stem().string() + ".tmp-" + std::to_string(::getpid()) +
                       path.extension().string());
    return t;
}

void write_pixels(const std::filesystem::path& path, const OIIO::ImageSpec& spec,
                  const void* top_first) {
    const std::filesystem::path tmp = temp_name(path);
    auto out = OIIO::ImageOutput::create(path.string());
    if (!out) throw Error("cannot write " + path.string() + ": " + OIIO::geterror());
    if (!out->open(tmp.string(), spec) || !out->write_image(spec.format, top_first) ||
        !out->close()) {
        const std::string err = out->geterror();
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw Error("cannot write " + path.string() + ": " + err);
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::filesystem::remove(tmp, ec);
        throw Error("cannot rename " + tmp.string() + " to " + path.string() + ": " + ec.message());
    }
}

} // namespace

void write_exr(const std::filesystem::path& path, const FloatPlane* const* channels, int count) {
    const int w = channels[0]->width(), h = channels[0]->height();
    std::vector<float> pixels(size_t(w) * size_t(h) * size_t(count));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < count; ++c)
                pixels[(size_t(h - 1 - y) * w + x) * count + c] = channels[c]->at(x, y);
    OIIO::ImageSpec spec(w, h, count, OIIO::TypeDesc::FLOAT);
    if (count == 3) spec.channelnames = {"X", "Y", "Z"};
    if (count == 1) spec.channelnames = {"Y"};
    spec.attribute("compression", "zip");
    write_pixels(path, spec, pixels.data());
}

void write_png_grey(const std::filesystem::path& path, const FloatPlane& plane) {
    const int w = plane.width(), h = plane.height();
    std::vector<unsigned char> pixels(size_t(w) * size_t(h));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float v = plane.at(x, y);
            v = v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f; // NaN maps to 0
            pixels[size_t(h - 1 - y) * w + x] = (unsigned char)(std::floor(v * 255.0f + 0.5f));
        }
    OIIO::ImageSpec spec(w, h, 1, OIIO::TypeDesc::UINT8);
    write_pixels(path, spec, pixels.data());
}

int read_exr(const std::filesystem::path& path, FloatPlane* channels, int max_channels) {
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) throw Error("cannot read " + path.string() + ": " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    const int w = spec.width, h = spec.height, n = spec.nchannels;
    if (n < 1 || n > max_channels || w < 1 || h < 1 || size_t(w) * size_t(h) > (size_t(1) << 28))
        throw Error(path.string() + ": unexpected image layout " + std::to_string(w) + "x" +
                    std::to_string(h) + "x" + std::to_string(n));
    std::vector<float> pixels(size_t(w) * size_t(h) * size_t(n));
    if (!in->read_image(0, 0, 0, n, OIIO::TypeDesc::FLOAT, pixels.data()))
        throw Error("cannot read " + path.string() + ": " + in->geterror());
    for (int c = 0; c < n; ++c) {
        channels[c] = FloatPlane(w, h, 0.0f);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                channels[c].at(x, y) = pixels[(size_t(h - 1 - y) * w + x) * n + c];
    }
    return n;
}

} // namespace ssao::io
