#include "ssao/tool/check_command.h"

#include <cstdio>
#include <system_error>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "ssao/scenes/mesh.h"
#include "ssao/tool/golden_check.h"
#include "ssao/tool/image_io.h"

namespace ssao::golden {

namespace {

// Planes (row 0 at the bottom) to an OpenImageIO buffer (top row first, channels interleaved),
// so that OIIO's coordinates are the image coordinates of our messages.
OIIO::ImageBuf to_imagebuf(const FloatPlane* const* channels, int count) {
    const int w = channels[0]->width(), h = channels[0]->height();
    std::vector<float> pixels(size_t(w) * size_t(h) * size_t(count));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < count; ++c)
                pixels[(size_t(h - 1 - y) * w + x) * count + c] = channels[c]->at(x, y);
    OIIO::ImageBuf buf(OIIO::ImageSpec(w, h, count, OIIO::TypeDesc::FLOAT));
    if (!buf.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, pixels.data()))
        throw Error("OpenImageIO: " + buf.geterror());
    return buf;
}

std::string shape(const FloatPlane* const* channels, int count) {
    return std::to_string(channels[0]->width()) + "x" + std::to_string(channels[0]->height()) +
           ", " + std::to_string(count) + " channel" + (count == 1 ? "" : "s");
}

void remove_stale(const std::filesystem::path& diff) {
    std::error_code ec;
    std::filesystem::remove(diff, ec); // absent is fine: only a leftover of an earlier run
}

// "<what> tolerance T; largest difference D at (x, y)" from OIIO's compare result.
std::string tolerance_text(const char* what, float tolerance, const ToleranceResult& t) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s tolerance %g; largest difference %.9g at (%d, %d)", what,
                  double(tolerance), t.max_error, t.max_x, t.max_y);
    return buf;
}

} // namespace

std::vector<NamedBuffer> frame_buffers(const Frame& f) {
    std::vector<NamedBuffer> b(4);
    b[0].name = "depth", b[0].channels[0] = &f.gbuffer.depth, b[0].count = 1;
    b[1].name = "normal", b[1].count = 3;
    b[1].channels[0] = &f.gbuffer.nx, b[1].channels[1] = &f.gbuffer.ny;
    b[1].channels[2] = &f.gbuffer.nz;
    b[2].name = "ao_raw", b[2].channels[0] = &f.ao_raw, b[2].count = 1;
    b[3].name = "ao", b[3].channels[0] = &f.ao, b[3].count = 1;
    return b;
}

ToleranceResult compare_with_tolerance(const FloatPlane* const* actual,
                                       const FloatPlane* const* expected, int channels,
                                       float threshold) {
    const OIIO::ImageBuf a = to_imagebuf(actual, channels), e = to_imagebuf(expected, channels);
    // nthreads = 1: the result (which of equal maxima is reported) must not depend on timing.
    const OIIO::ImageBufAlgo::CompareResults r =
        OIIO::ImageBufAlgo::compare(a, e, threshold, threshold, OIIO::ROI(), 1);
    // `error` is also set when values fail the threshold; only without failures is it an error.
    if (r.error && r.nfail == 0) throw Error("OpenImageIO compare: " + OIIO::geterror());
    ToleranceResult t;
    t.max_error = r.maxerror;
    t.max_x = r.maxx, t.max_y = r.maxy, t.max_channel = r.maxc;
    t.failing_pixels = size_t(r.nfail);
    return t;
}

void write_difference_exr(const std::filesystem::path& path, const FloatPlane* const* actual,
                          const FloatPlane* const* expected, int channels) {
    const OIIO::ImageBuf d =
        OIIO::ImageBufAlgo::absdiff(to_imagebuf(actual, channels), to_imagebuf(expected, channels));
    if (d.has_error()) throw Error("OpenImageIO absdiff: " + d.geterror());
    const int w = actual[0]->width(), h = actual[0]->height();
    std::vector<float> pixels(size_t(w) * size_t(h) * size_t(channels));
    if (!d.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, pixels.data()))
        throw Error("OpenImageIO: " + d.geterror());
    // Back to planes so the file goes through io::write_exr: same format, written atomically.
    FloatPlane planes[3];
    const FloatPlane* out[3];
    for (int c = 0; c < channels; ++c) {
        planes[c] = FloatPlane(w, h, 0.0f);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                planes[c].at(x, y) = pixels[(size_t(h - 1 - y) * w + x) * channels + c];
        out[c] = &planes[c];
    }
    io::write_exr(path, out, channels);
}

FileCheck check_against_file(const FloatPlane* const* actual, int channels,
                             const std::filesystem::path& golden,
                             const std::optional<float>& tolerance,
                             const std::filesystem::path& diff) {
    FloatPlane planes[3];
    const int n = io::read_exr(golden, planes, 3);
    const FloatPlane* expected[3] = {&planes[0], &planes[1], &planes[2]};
    FileCheck r;
    if (n != channels || planes[0].width() != actual[0]->width() ||
        planes[0].height() != actual[0]->height()) {
        remove_stale(diff);
        r.message = "golden is " + shape(expected, n) + ", the render is " +
                    shape(actual, channels) + " (no difference image)";
        return r;
    }
    const ImageDiff bits = compare_images(actual, expected, channels);
    if (!tolerance) {
        r.matched = bits.equal();
        r.message = r.matched ? "bit-identical" : describe(bits);
    } else {
        const ToleranceResult t = compare_with_tolerance(actual, expected, channels, *tolerance);
        r.matched = t.failing_pixels == 0;
        if (bits.equal())
            r.message = "bit-identical";
        else if (r.matched)
            r.message = tolerance_text("within", *tolerance, t);
        else
            r.message = std::to_string(t.failing_pixels) + " pixel(s) " +
                        tolerance_text("beyond", *tolerance, t) + "; first differing pixel (" +
                        std::to_string(bits.first_x) + ", " + std::to_string(bits.first_y) + ")";
    }
    if (r.matched) {
        remove_stale(diff);
    } else {
        write_difference_exr(diff, actual, expected, channels);
        r.message += "; wrote " + diff.string();
    }
    return r;
}

void refuse_golden_overwrite(const std::string& golden_prefix, const std::string& out_prefix) {
    const char* const names[4] = {"depth", "normal", "ao_raw", "ao"};
    for (const char* g : names) {
        const auto golden = std::filesystem::weakly_canonical(golden_prefix + "." + g + ".exr");
        for (const char* o : names)
            for (const char* suffix : {".exr", ".diff.exr"}) {
                const std::string out = out_prefix + "." + o + suffix;
                if (std::filesystem::weakly_canonical(out) == golden)
                    throw Error("--check " + golden_prefix + ": the render would overwrite " + out +
                                "; give a different --out PREFIX");
            }
    }
}

int check_frame(const Frame& frame, const std::string& golden_prefix, const std::string& out_prefix,
                const std::optional<float>& tolerance) {
    int compared = 0, mismatched = 0;
    for (const NamedBuffer& b : frame_buffers(frame)) {
        const std::filesystem::path golden = golden_prefix + "." + b.name + ".exr";
        const std::filesystem::path diff = out_prefix + "." + b.name + ".diff.exr";
        if (!std::filesystem::exists(golden)) {
            remove_stale(diff);
            std::fprintf(stderr, "check %s: no %s, not compared\n", b.name.c_str(), golden.c_str());
            continue;
        }
        const FileCheck r = check_against_file(b.channels, b.count, golden, tolerance, diff);
        ++compared;
        if (!r.matched) ++mismatched;
        std::fprintf(stderr, "check %s: %s %s: %s\n", b.name.c_str(),
                     r.matched ? "matches" : "MISMATCH with", golden.c_str(), r.message.c_str());
    }
    if (compared == 0) {
        std::fprintf(stderr,
                     "check: FAILED, no golden file %s.{depth,normal,ao_raw,ao}.exr exists\n",
                     golden_prefix.c_str());
        return kCheckFailed;
    }
    if (mismatched)
        std::fprintf(stderr, "check: FAILED, %d of %d compared buffers differ\n", mismatched,
                     compared);
    else
        std::fprintf(stderr, "check: passed, %d of 4 buffers compared, all match\n", compared);
    return mismatched ? kCheckFailed : 0;
}

} // namespace ssao::golden
