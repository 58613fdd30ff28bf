// Golden comparisons against image files, through OpenImageIO: `ssao render --check`, and the
// difference images of the golden suite (tests/golden/).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ssao/ao/pipeline.h"

namespace ssao::golden {

// Exit status of `ssao render --check` when a buffer mismatches or no golden file exists;
// distinct from 1 (error), 2 (usage) and 3 (internal error) of the tool.
constexpr int kCheckFailed = 4;

// One buffer of a frame as the tool writes it: PREFIX.<name>.exr with these channel planes.
struct NamedBuffer {
    std::string name;
    const FloatPlane* channels[3] = {nullptr, nullptr, nullptr};
    int count = 0;
};
std::vector<NamedBuffer> frame_buffers(const Frame& frame); // depth, normal, ao_raw, ao

// ImageBufAlgo::compare with an absolute per-value threshold (a value fails when
// |actual - expected| > threshold; NaN == NaN and inf == inf pass, NaN against a number fails).
struct ToleranceResult {
    double max_error = 0;
    int max_x = 0, max_y = 0, max_channel = 0; // image coordinates, top row first
    size_t failing_pixels = 0;
};
ToleranceResult compare_with_tolerance(const FloatPlane* const* actual,
                                       const FloatPlane* const* expected, int channels,
                                       float threshold);

// Writes |actual - expected| (ImageBufAlgo::absdiff) as a float EXR, top row first.
void write_difference_exr(const std::filesystem::path& path, const FloatPlane* const* actual,
                          const FloatPlane* const* expected, int channels);

struct FileCheck {
    bool matched = false;
    std::string message; // one line, for the report
};

// Compares `actual` with the EXR file `golden`: every float32 bit when `tolerance` is empty,
// otherwise compare_with_tolerance. On a mismatch of same-shaped images writes the difference
// image to `diff`; on a match removes a stale `diff` of an earlier run.
FileCheck check_against_file(const FloatPlane* const* actual, int channels,
                             const std::filesystem::path& golden,
                             const std::optional<float>& tolerance,
                             const std::filesystem::path& diff);

// `ssao render --check GOLDEN_PREFIX`: throws ssao::Error when GOLDEN_PREFIX.<buffer>.exr is the
// file the render is about to write (PREFIX.<buffer>.exr), which would overwrite the golden.
void refuse_golden_overwrite(const std::string& golden_prefix, const std::string& out_prefix);
// Compares every buffer of `frame` with GOLDEN_PREFIX.<buffer>.exr where that file exists, writes
// PREFIX.<buffer>.diff.exr for each mismatch and reports on stderr. Returns 0, or kCheckFailed
// on any mismatch or when no golden file exists at all.
int check_frame(const Frame& frame, const std::string& golden_prefix, const std::string& out_prefix,
                const std::optional<float>& tolerance);

} // namespace ssao::golden
