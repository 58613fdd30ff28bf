#include "images.h"

#include <algorithm>
#include <cmath>
#include <system_error>

#include <unistd.h>

#include <OpenImageIO/imageio.h>

#include "ssao/scenes/mesh.h"

namespace ssao::report {

namespace {

unsigned char to_byte(double v) {
    v = v > 0.0 ? (v < 1.0 ? v : 1.0) : 0.0;
    return (unsigned char)(std::floor(v * 255.0 + 0.5));
}

// Mean of the factor x factor block whose top-left is (bx, by) in file order.
template <class F> double block_mean(int h, int bx, int by, int factor, F value) {
    double sum = 0.0;
    for (int j = 0; j < factor; ++j)
        for (int i = 0; i < factor; ++i) sum += value(bx * factor + i, h - 1 - (by * factor + j));
    return sum / double(factor * factor);
}

// Black -> red -> yellow -> white: monotone in brightness, so it reads in grey print too.
Rgb8 heat(double t) {
    t = t > 0.0 ? (t < 1.0 ? t : 1.0) : 0.0;
    const double r = std::min(1.0, 3.0 * t), g = std::clamp(3.0 * t - 1.0, 0.0, 1.0),
                 b = std::clamp(3.0 * t - 2.0, 0.0, 1.0);
    return {to_byte(r), to_byte(g), to_byte(b)};
}

} // namespace

Picture grey_panel(const FloatPlane& ao, int factor) {
    Picture p;
    p.width = ao.width() / factor;
    p.height = ao.height() / factor;
    p.pixels.resize(size_t(p.width) * size_t(p.height));
    for (int y = 0; y < p.height; ++y)
        for (int x = 0; x < p.width; ++x) {
            const unsigned char v = to_byte(block_mean(
                ao.height(), x, y, factor, [&](int px, int py) { return double(ao.at(px, py)); }));
            p.at(x, y) = {v, v, v};
        }
    return p;
}

Picture heat_panel(const FloatPlane& a, const FloatPlane& b, int factor, float heat_max) {
    Picture p;
    p.width = a.width() / factor;
    p.height = a.height() / factor;
    p.pixels.resize(size_t(p.width) * size_t(p.height));
    for (int y = 0; y < p.height; ++y)
        for (int x = 0; x < p.width; ++x)
            p.at(x, y) =
                heat(block_mean(a.height(), x, y, factor,
                                [&](int px, int py) {
                                    return std::fabs(double(a.at(px, py)) - double(b.at(px, py)));
                                }) /
                     double(heat_max));
    return p;
}

Picture hstack(const std::vector<Picture>& panels, int gap) {
    Picture s;
    s.height = panels.empty() ? 0 : panels[0].height;
    for (const Picture& p : panels) s.width += p.width;
    s.width += gap * (int(panels.size()) - 1);
    s.pixels.assign(size_t(s.width) * size_t(s.height), Rgb8{255, 255, 255});
    int x0 = 0;
    for (const Picture& p : panels) {
        if (p.height != s.height) throw Error("hstack: panels of different heights");
        for (int y = 0; y < p.height; ++y)
            for (int x = 0; x < p.width; ++x) s.at(x0 + x, y) = p.pixels[size_t(y) * p.width + x];
        x0 += p.width + gap;
    }
    return s;
}

void write_png(const std::filesystem::path& path, const Picture& picture) {
    std::filesystem::create_directories(path.parent_path());
    std::filesystem::path tmp = path;
    tmp.replace_filename(path.stem().string() + ".tmp-" + std::to_string(::getpid()) + ".png");
    auto out = OIIO::ImageOutput::create(path.string());
    OIIO::ImageSpec spec(picture.width, picture.height, 3, OIIO::TypeDesc::UINT8);
    spec.attribute("png:compressionLevel", 9);
    if (!out || !out->open(tmp.string(), spec) ||
        !out->write_image(OIIO::TypeDesc::UINT8, picture.pixels.data()) || !out->close())
        throw Error("cannot write " + path.string() + ": " + OIIO::geterror());
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw Error("cannot rename " + tmp.string() + ": " + ec.message());
}

} // namespace ssao::report
