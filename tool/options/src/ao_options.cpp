#include "ssao/options/ao_options.h"

#include <cmath>
#include <limits>
#include <utility>

#include "ssao/ao/pipeline.h"
#include "ssao/options/cli.h"

namespace ssao::options {

const char* const kSceneRadiusDefault = "3% of the scene's bounding-box diagonal";

namespace {

// The help sections: what every method shares, each method's own group, the blur.
const char* const kOcclusion = "Occlusion (every method)";
const char* const kSeed = "Seed method (--method seed)";
const char* const kHorizon = "Horizon method (--method horizon)";
const char* const kBlur = "Blur";

// The values of --method, in the order the help lists them.
const AoMethod kMethods[] = {AoMethod::seed, AoMethod::horizon};
const BlurMode kBlurModes[] = {BlurMode::none, BlurMode::box, BlurMode::depth, BlurMode::plane};

template <class T> std::pair<std::vector<T>, std::vector<T>> edges_of(const Bounds<T>& b) {
    std::vector<T> in, out;
    if constexpr (std::is_floating_point_v<T>) {
        const T inf = std::numeric_limits<T>::infinity();
        in = {b.lo_open ? std::nextafter(b.lo, inf) : b.lo,
              b.hi_open ? std::nextafter(b.hi, -inf) : b.hi};
        for (const T v : {b.lo_open ? b.lo : std::nextafter(b.lo, -inf),
                          b.hi_open ? b.hi : std::nextafter(b.hi, inf)})
            if (std::isfinite(v)) out.push_back(v);
    } else {
        in = {b.lo, b.hi};
        if (b.lo > std::numeric_limits<T>::lowest()) out.push_back(T(b.lo - 1));
        if (b.hi < std::numeric_limits<T>::max()) out.push_back(T(b.hi + 1));
    }
    return {in, out};
}

// A number field. `field` gives the field of an SsaoParams; `default_text` empty: the field's
// value in SsaoParams{}.
template <class T, class Field>
AoOption number_row(const char* flag, const char* param, const char* section,
                    const char* value_name, const char* help, const Bounds<T>& b, Field field,
                    std::string default_text = {}) {
    SsaoParams defaults;
    AoOption row;
    row.flag = flag;
    row.param = param;
    row.section = section;
    row.value_name = value_name;
    row.kind = std::is_floating_point_v<T> ? ValueKind::real : ValueKind::integer;
    row.help = help;
    row.range = range_text(b, value_name);
    row.default_text = default_text.empty() ? number_text(field(defaults)) : default_text;
    row.check = [b, name = row.value_name](const std::string& s) {
        return check_number(s, b, name);
    };
    row.set = [field](SsaoParams& p, const std::string& s) {
        T v{};
        if (read_number(s, v) != Reading::ok) throw Error("not a number of the field's type: " + s);
        field(p) = v;
    };
    const auto [in, out] = edges_of(b);
    for (const T v : in) row.edges.push_back(number_text(v));
    for (const T v : out) row.beyond.push_back(number_text(v));
    return row;
}

// An enumeration field: one of `values`, spelled by to_string, read by `parse`.
template <class E, size_t N, class Field>
AoOption choice_row(const char* flag, const char* param, const char* section,
                    const char* value_name, const char* help, const E (&values)[N],
                    E (*parse)(const std::string&), Field field) {
    SsaoParams defaults;
    AoOption row;
    row.flag = flag;
    row.param = param;
    row.section = section;
    row.value_name = value_name;
    row.kind = ValueKind::choice;
    row.help = help;
    for (const E v : values) {
        row.range += (row.range.empty() ? "" : "|") + std::string(to_string(v));
        row.edges.push_back(to_string(v));
    }
    row.default_text = to_string(field(defaults));
    row.check = [parse](const std::string& s) -> std::string {
        try {
            parse(s);
            return {};
        } catch (const Error& e) {
            return e.what();
        }
    };
    row.set = [field, parse](SsaoParams& p, const std::string& s) { field(p) = parse(s); };
    return row;
}

// A boolean field that the option turns off.
template <class Field>
AoOption off_switch_row(const char* flag, const char* param, const char* section, const char* help,
                        Field field) {
    SsaoParams defaults;
    AoOption row;
    row.flag = flag;
    row.param = param;
    row.section = section;
    row.help = help;
    row.default_text = field(defaults) ? "off" : "on";
    row.check = [](const std::string&) { return std::string(); };
    row.set = [field](SsaoParams& p, const std::string&) { field(p) = false; };
    return row;
}

std::vector<AoOption> make_table() {
    using P = SsaoParams;
    std::vector<AoOption> t;
    // Every method.
    t.push_back(choice_row("--method", "method", kOcclusion, "NAME", "the AO estimator", kMethods,
                           &parse_ao_method, [](P& p) -> AoMethod& { return p.method; }));
    t.push_back(number_row(
        "--radius", "radius", kOcclusion, "R", "eye-space sampling radius in scene units",
        Bounds<float>{0.0f, 1e30f, true, false}, [](P& p) -> float& { return p.occlusion.radius; },
        kSceneRadiusDefault));
    t.push_back(number_row(
        "--bias", "bias", kOcclusion, "B", "depth bias of the occlusion test, a fraction of R",
        Bounds<float>{0.0f, 1.0f, false, true}, [](P& p) -> float& { return p.occlusion.bias; }));
    t.push_back(number_row("--falloff", "falloff_power", kOcclusion, "P",
                           "occluder weight (1 - d/R)^P, 0 = binary", Bounds<int>{0, 8},
                           [](P& p) -> int& { return p.occlusion.falloff_power; }));
    // The seed method.
    t.push_back(number_row("--samples", "samples", kSeed, "N", "kernel vectors per pixel",
                           Bounds<int>{1, 4096}, [](P& p) -> int& { return p.sampling.samples; }));
    t.push_back(number_row("--noise", "noise_size", kSeed, "N",
                           "side of the tiled random-vector texture", Bounds<int>{1, 64},
                           [](P& p) -> int& { return p.sampling.noise_size; }));
    t.push_back(number_row("--seed", "seed", kSeed, "S", "seed of the kernel and the noise",
                           Bounds<uint64_t>{0, std::numeric_limits<uint64_t>::max()},
                           [](P& p) -> uint64_t& { return p.sampling.seed; }));
    t.push_back(off_switch_row("--no-hemisphere", "hemisphere", kSeed,
                               "a ball kernel reflected by the noise vectors instead of the "
                               "normal's hemisphere; reads no normals",
                               [](P& p) -> bool& { return p.sampling.hemisphere; }));
    // The horizon method.
    t.push_back(number_row("--horizon-slices", "horizon_slices", kHorizon, "N",
                           "slices about the view vector per pixel", Bounds<int>{1, 64},
                           [](P& p) -> int& { return p.horizon.slices; }));
    t.push_back(number_row("--horizon-steps", "horizon_steps", kHorizon, "N",
                           "depth steps along each side of a slice, out to the radius",
                           Bounds<int>{1, 64}, [](P& p) -> int& { return p.horizon.steps; }));
    t.push_back(number_row("--horizon-spacing", "horizon_spacing_power", kHorizon, "P",
                           "step k of K at R ((k + jitter) / K)^P: 1 uniform, 2 denser near F",
                           Bounds<int>{1, 2},
                           [](P& p) -> int& { return p.horizon.spacing_power; }));
    t.push_back(number_row("--horizon-seed", "horizon_seed", kHorizon, "S",
                           "seed of the per-pixel slice rotation and step jitter",
                           Bounds<uint64_t>{0, std::numeric_limits<uint64_t>::max()},
                           [](P& p) -> uint64_t& { return p.horizon.seed; }));
    t.push_back(number_row("--horizon-thickness", "horizon_thickness", kHorizon, "T",
                           "thickness of surfaces as a fraction of the radius: rays pass behind "
                           "them beyond it, 0 = solid",
                           Bounds<float>{0.0f, 100.0f},
                           [](P& p) -> float& { return p.horizon.thickness; }));
    t.push_back(number_row("--horizon-lod", "horizon_lod_pixels", kHorizon, "P",
                           "steps P pixels or more out fetch a coarser level of the surface "
                           "(level l from P 2^(l-1), up to 32x32 pixels), 0 = full resolution",
                           Bounds<float>{0.0f, 4096.0f},
                           [](P& p) -> float& { return p.horizon.lod_pixels; }));
    t.push_back(number_row("--horizon-resolution", "horizon_resolution", kHorizon, "N",
                           "slices marched once per N x N pixels: 1 every pixel, 2 once per 2x2 "
                           "block, spread to its pixels by their planes",
                           Bounds<int>{1, 2}, [](P& p) -> int& { return p.horizon.resolution; }));
    // The blur.
    t.push_back(choice_row("--blur", "blur", kBlur, "MODE", "blur after AO", kBlurModes,
                           &parse_blur_mode, [](P& p) -> BlurMode& { return p.blur.mode; }));
    t.push_back(number_row("--blur-size", "blur_size", kBlur, "N",
                           "footprint side of both blurs, 0 = the method's noise period",
                           Bounds<int>{0, 64}, [](P& p) -> int& { return p.blur.size; }));
    t.push_back(number_row("--blur-tolerance", "blur_depth_tolerance", kBlur, "T",
                           "depth-aware blur: mixes taps whose eye distance is within T times "
                           "the centre's",
                           Bounds<float>{0.0f, 1e6f, true, false},
                           [](P& p) -> float& { return p.blur.depth_tolerance; }));
    t.push_back(number_row("--blur-plane-tolerance", "blur_plane_tolerance", kBlur, "T",
                           "plane-aware blur: mixes taps whose inverse eye distance is within T "
                           "times the centre's of the centre's plane extended to them",
                           Bounds<float>{0.0f, 1e6f, true, false},
                           [](P& p) -> float& { return p.blur.plane_tolerance; }));
    return t;
}

} // namespace

const std::vector<AoOption>& ao_option_table() {
    static const std::vector<AoOption> table = make_table();
    return table;
}

SsaoParams AoOptions::for_scene(const Mesh& mesh) const {
    SsaoParams p = params;
    if (!given.count("radius")) p.occlusion.radius = default_radius(mesh);
    validate(p);
    return p;
}

void add_ao_options(CLI::App& app, AoOptions& options) {
    for (const AoOption& row : ao_option_table()) {
        CLI::Option* opt = nullptr;
        if (row.value_name.empty())
            opt = app.add_flag_callback(
                row.flag,
                [&options, &row] {
                    row.set(options.params, "");
                    options.given.insert(row.param);
                },
                describe(row.help, "", row.default_text));
        else
            opt = add_value_option(
                app, row.flag, row.value_name, row.check,
                [&options, &row](const std::string& s) {
                    row.set(options.params, s);
                    options.given.insert(row.param);
                },
                describe(row.help, row.range, row.default_text));
        opt->group(row.section);
    }
}

std::string keyword_of(const AoOption& row) {
    std::string k = row.flag.substr(row.flag.find_first_not_of('-'));
    for (char& c : k)
        if (c == '-') c = '_';
    return k;
}

const AoOption* find_ao_option(const std::string& keyword) {
    for (const AoOption& row : ao_option_table())
        if (keyword_of(row) == keyword) return &row;
    return nullptr;
}

void set_ao_option(AoOptions& options, const AoOption& row, const std::string& text) {
    const std::string why = row.check(text);
    if (!why.empty()) throw Error(keyword_of(row) + ": " + why);
    row.set(options.params, text);
    options.given.insert(row.param);
}

} // namespace ssao::options
