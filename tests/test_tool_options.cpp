// The tools' command lines (tool/options/): the one table of the AO options held to SsaoParams and
// validate(); every tool's --help listing every option of the table with its default; a bad value
// refused by every tool with a message naming the option, and identically by `ssao render` and
// ssao_golden; and `ssao bench` needing no path of the build machine.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "hard_cases/process.h"
#include "ssao/ao/pipeline.h"
#include "ssao/options/ao_options.h"
#include "ssao/options/cli.h"
#include "ssao/scenes/scene.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using Catch::Contains;
using ssao::SsaoParams;
using ssao::options::AoOption;

// Every field, compared; the structured bindings stop compiling when a group gains or loses a
// field, so that the table below and this test are looked at again.
bool same_params(const SsaoParams& a, const SsaoParams& b) {
    const auto& [a_method, a_occlusion, a_sampling, a_horizon, a_blur] = a;
    const auto& [b_method, b_occlusion, b_sampling, b_horizon, b_blur] = b;
    const auto& [a_radius, a_bias, a_falloff] = a_occlusion;
    const auto& [b_radius, b_bias, b_falloff] = b_occlusion;
    const auto& [a_samples, a_noise, a_seed, a_hemisphere] = a_sampling;
    const auto& [b_samples, b_noise, b_seed, b_hemisphere] = b_sampling;
    const auto& [a_slices, a_steps, a_spacing, a_hseed, a_thickness, a_lod, a_res] = a_horizon;
    const auto& [b_slices, b_steps, b_spacing, b_hseed, b_thickness, b_lod, b_res] = b_horizon;
    const auto& [a_mode, a_size, a_tolerance, a_plane_tolerance] = a_blur;
    const auto& [b_mode, b_size, b_tolerance, b_plane_tolerance] = b_blur;
    return a_method == b_method && a_radius == b_radius && a_bias == b_bias &&
           a_falloff == b_falloff && a_samples == b_samples && a_noise == b_noise &&
           a_seed == b_seed && a_hemisphere == b_hemisphere && a_mode == b_mode &&
           a_size == b_size && a_tolerance == b_tolerance && a_slices == b_slices &&
           a_steps == b_steps && a_spacing == b_spacing && a_hseed == b_hseed &&
           a_plane_tolerance == b_plane_tolerance && a_thickness == b_thickness && a_lod == b_lod &&
           a_res == b_res;
}

// The 19 fields of SsaoParams, as validate() names them.
const std::set<std::string> kFields = {"method",
                                       "radius",
                                       "bias",
                                       "falloff_power",
                                       "samples",
                                       "noise_size",
                                       "seed",
                                       "hemisphere",
                                       "horizon_slices",
                                       "horizon_steps",
                                       "horizon_spacing_power",
                                       "horizon_seed",
                                       "horizon_thickness",
                                       "horizon_lod_pixels",
                                       "horizon_resolution",
                                       "blur",
                                       "blur_size",
                                       "blur_depth_tolerance",
                                       "blur_plane_tolerance"};

const AoOption& row_of(const std::string& flag) {
    for (const AoOption& r : ssao::options::ao_option_table())
        if (r.flag == flag) return r;
    FAIL("no row " << flag);
    throw 0;
}

std::string error_of(const SsaoParams& p) {
    try {
        ssao::validate(p);
    } catch (const ssao::Error& e) {
        return e.what();
    }
    return {};
}

// Parses `args` with the AO options alone, as a tool registers them.
ssao::options::AoOptions parse_ao(std::vector<std::string> args) {
    CLI::App app("test", "test");
    ssao::options::configure(app);
    ssao::options::AoOptions o;
    ssao::options::add_ao_options(app, o);
    args.insert(args.begin(), "test");
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    if (!ssao::options::parse(app, int(argv.size()), argv.data())) FAIL("--help was given");
    return o;
}

fs::path work_dir() {
    const fs::path dir = ssao::test::output_dir() / "tool_options";
    fs::create_directories(dir);
    return dir;
}

ssao::test::ProcessResult run(const fs::path& program, const std::vector<std::string>& args) {
    REQUIRE(fs::exists(program));
    // Output files per process: ctest runs this file's test cases in parallel.
    return ssao::test::run_process(program, args, work_dir(),
                                   work_dir() / ("log-" + std::to_string(getpid())), 120);
}

fs::path view_file() {
    const fs::path view = work_dir() / "box.view";
    std::ofstream(view) << "mesh = builtin:box\neye = 1 2 3\ntarget = 0 0 0\nup = 0 1 0\n"
                           "fovy_deg = 50\nnear = 0.1\nfar = 20\nwidth = 8\nheight = 6\n";
    return view;
}

// The options of a help text: for each option line ("  --samples N  kernel ..."), the text of the
// option with its continuation lines, whitespace collapsed, under each of its names ("-h,--help":
// "-h" and "--help").
std::map<std::string, std::string> help_entries(const std::string& help) {
    std::map<std::string, std::string> entries;
    std::vector<std::string> names; // of the option being read
    std::istringstream lines(help);
    for (std::string line; std::getline(lines, line);) {
        const size_t start = line.find_first_not_of(' ');
        if (start == 2 && line[2] == '-') {
            names.clear();
            std::istringstream split(line.substr(2, line.find(' ', 2) - 2));
            for (std::string name; std::getline(split, name, ',');) names.push_back(name);
        } else if (start == std::string::npos || start <= 2) {
            names.clear();
            continue;
        }
        for (const std::string& name : names) {
            std::string& text = entries[name];
            for (const char c : " " + line.substr(start))
                if (c != ' ' || (!text.empty() && text.back() != ' ')) text += c;
        }
    }
    return entries;
}

struct Help {
    std::string tool;
    fs::path program;
    std::vector<std::string> args;
    bool ao; // takes the AO table
};

std::vector<Help> helps() {
    std::vector<Help> h = {{"ssao render", ssao::test::tool_path(), {"render", "--help"}, true},
                           {"ssao bench", ssao::test::tool_path(), {"bench", "--help"}, false},
                           {"ssao_golden", SSAO_GOLDEN_PATH, {"--help"}, false}};
#ifdef SSAO_GL_PATH
    h.push_back({"ssao_gl render", SSAO_GL_PATH, {"render", "--help"}, true});
    h.push_back({"ssao_gl compare", SSAO_GL_PATH, {"compare", "--help"}, true});
#endif
    return h;
}

// The text after "TOOL: error: " on stderr.
std::string message_of(const ssao::test::ProcessResult& r) {
    const size_t at = r.err.find("error: ");
    return at == std::string::npos ? "(no error: " + r.err + ")" : r.err.substr(at + 7);
}

} // namespace

TEST_CASE("options: the AO table has one row per SsaoParams field, named as validate() names it",
          "[options]") {
    std::set<std::string> params, flags;
    for (const AoOption& r : ssao::options::ao_option_table()) {
        INFO(r.flag);
        CHECK(params.insert(r.param).second);
        CHECK(flags.insert(r.flag).second);
        CHECK(r.flag.rfind("--", 0) == 0);
        CHECK_FALSE(r.section.empty());
        CHECK_FALSE(r.help.empty());
        CHECK_FALSE(r.default_text.empty());
    }
    CHECK(params == kFields);
    // The option names the tools have always had, and the ones that complete the table.
    for (const char* f : {"--method", "--radius", "--bias", "--falloff", "--samples", "--noise",
                          "--seed", "--no-hemisphere", "--blur", "--blur-size", "--blur-tolerance"})
        CHECK(flags.count(f));
}

TEST_CASE("options: every default is SsaoParams{}'s, the radius the scene's", "[options]") {
    const SsaoParams defaults;
    for (const AoOption& r : ssao::options::ao_option_table()) {
        INFO(r.flag << " default " << r.default_text);
        if (r.param == "radius") {
            CHECK(r.default_text == ssao::options::kSceneRadiusDefault);
            continue;
        }
        if (r.value_name.empty()) { // an option without a value: what it switches off is on
            CHECK(r.param == "hemisphere");
            CHECK(defaults.sampling.hemisphere);
            CHECK(r.default_text == "off");
            continue;
        }
        // The default's text is accepted, and sets the field to the value it already has.
        CHECK(r.check(r.default_text).empty());
        SsaoParams p;
        r.set(p, r.default_text);
        CHECK(same_params(p, defaults));
    }
    CHECK(row_of("--samples").default_text == std::to_string(defaults.sampling.samples));
    CHECK(row_of("--bias").default_text == "0.02");
}

TEST_CASE("options: the ranges are validate()'s, to the last value of the type", "[options]") {
    for (const AoOption& r : ssao::options::ao_option_table()) {
        if (r.value_name.empty()) continue;
        INFO(r.flag << " range " << r.range);
        CHECK_FALSE(r.edges.empty());
        for (const std::string& v : r.edges) {
            INFO("accepted " << v);
            CHECK(r.check(v).empty());
            SsaoParams p;
            r.set(p, v);
            CHECK(error_of(p).empty());
        }
        for (const std::string& v : r.beyond) {
            INFO("refused " << v);
            CHECK_THAT(r.check(v), Contains(v + " is out of range " + r.range));
            SsaoParams p;
            r.set(p, v);
            CHECK_THAT(error_of(p), Contains("parameter " + r.param + " = "));
        }
        CHECK_FALSE(r.check("").empty());
        CHECK_FALSE(r.check("x").empty());
    }
    // Numbers have both ends checked, except the seed, whose range is all of uint64_t.
    for (const char* f : {"--radius", "--bias", "--falloff", "--samples", "--noise", "--blur-size",
                          "--blur-tolerance"})
        CHECK(row_of(f).beyond.size() == 2);
    CHECK(row_of("--seed").range == "0..18446744073709551615");
    // Readable texts, not std::to_string's.
    CHECK(row_of("--radius").range == "0 < R <= 1e+30");
    CHECK(row_of("--bias").range == "0 <= B < 1");
    CHECK(row_of("--samples").range == "1..4096");
    CHECK(row_of("--blur").range == "none|box|depth|plane");
    // Not numbers of the type, or not finite.
    for (const char* v : {"nan", "inf", "-inf", "1e39", "0x1p-3", " 0.5", "0.5 ", "+0.5"})
        CHECK_FALSE(row_of("--bias").check(v).empty());
    for (const char* v : {"1.5", "1e3", "12px", "-", "+8", "0x10", "99999999999"})
        CHECK_FALSE(row_of("--samples").check(v).empty());
    CHECK_THAT(row_of("--seed").check("-1"), Contains("-1 is out of range"));
    CHECK_THAT(row_of("--seed").check("18446744073709551616"), Contains("out of range"));
}

TEST_CASE("options: a command line sets every field, and only the fields it names", "[options]") {
    ssao::options::AoOptions o = parse_ao({"--method",
                                           "seed",
                                           "--radius",
                                           "0.25",
                                           "--bias",
                                           "0.125",
                                           "--falloff",
                                           "3",
                                           "--samples",
                                           "24",
                                           "--noise",
                                           "5",
                                           "--seed",
                                           "18446744073709551615",
                                           "--no-hemisphere",
                                           "--horizon-slices",
                                           "3",
                                           "--horizon-steps",
                                           "12",
                                           "--horizon-spacing",
                                           "1",
                                           "--horizon-seed",
                                           "7",
                                           "--horizon-thickness",
                                           "0.5",
                                           "--horizon-lod",
                                           "6",
                                           "--horizon-resolution",
                                           "2",
                                           "--blur",
                                           "depth",
                                           "--blur-size",
                                           "6",
                                           "--blur-tolerance",
                                           "0.1",
                                           "--blur-plane-tolerance",
                                           "0.004"});
    SsaoParams expected;
    expected.method = ssao::AoMethod::seed;
    expected.occlusion = {0.25f, 0.125f, 3};
    expected.sampling = {24, 5, 18446744073709551615u, false};
    expected.horizon = {3, 12, 1, 7, 0.5f, 6.0f, 2};
    expected.blur = {ssao::BlurMode::depth, 6, 0.1f, 0.004f};
    CHECK(same_params(o.params, expected));
    CHECK(o.given == kFields);
    ssao::Mesh mesh = ssao::builtin_mesh("box");
    CHECK(o.for_scene(mesh).occlusion.radius == 0.25f);

    // Nothing given: SsaoParams{}, and the scene's radius.
    o = parse_ao({});
    CHECK(same_params(o.params, SsaoParams{}));
    CHECK(o.given.empty());
    SsaoParams scene = SsaoParams{};
    scene.occlusion.radius = ssao::default_radius(mesh);
    CHECK(same_params(o.for_scene(mesh), scene));

    // The last value of a repeated option wins; "--option=value" works too.
    o = parse_ao({"--samples", "4", "--samples=16"});
    CHECK(o.params.sampling.samples == 16);
    CHECK(o.given == std::set<std::string>{"samples"});
    // Negative numbers are values, not options.
    CHECK_THROWS_WITH(parse_ao({"--bias", "-0.5"}), Contains("--bias: -0.5 is out of range"));
}

TEST_CASE("options: keywords outside a command line set what the options set", "[options]") {
    using ssao::options::ValueKind;
    std::set<std::string> keywords;
    ssao::options::AoOptions by_keyword;
    std::vector<std::string> args;
    for (const AoOption& r : ssao::options::ao_option_table()) {
        const std::string k = ssao::options::keyword_of(r);
        CHECK(keywords.insert(k).second);
        CHECK(ssao::options::find_ao_option(k) == &r);
        CHECK(k.find('-') == std::string::npos);
        std::string flag = k;
        std::replace(flag.begin(), flag.end(), '_', '-');
        CHECK(r.flag == "--" + flag);
        // Its kind is what its check accepts: an edge value, or any text for a flag.
        CHECK((r.kind == ValueKind::flag) == r.value_name.empty());
        const std::string value = r.kind == ValueKind::flag ? "" : r.edges.back();
        ssao::options::set_ao_option(by_keyword, r, value);
        args.push_back(r.flag);
        if (r.kind != ValueKind::flag) args.push_back(value);
    }
    CHECK(keywords.count("blur_tolerance"));
    CHECK(keywords.count("no_hemisphere"));
    CHECK(row_of("--radius").kind == ValueKind::real);
    CHECK(row_of("--samples").kind == ValueKind::integer);
    CHECK(row_of("--seed").kind == ValueKind::integer);
    CHECK(row_of("--blur").kind == ValueKind::choice);
    const ssao::options::AoOptions by_flag = parse_ao(args);
    CHECK(same_params(by_keyword.params, by_flag.params));
    CHECK(by_keyword.given == kFields);
    CHECK(ssao::options::find_ao_option("sample") == nullptr);
    ssao::options::AoOptions o;
    CHECK_THROWS_WITH(ssao::options::set_ao_option(o, row_of("--samples"), "0"),
                      "samples: 0 is out of range 1..4096");
    CHECK_THROWS_WITH(ssao::options::set_ao_option(o, row_of("--blur-tolerance"), "nan"),
                      "blur_tolerance: 'nan' is not a finite number");
    CHECK(o.given.empty());
}

TEST_CASE("tools: --help lists every option of the table with its range and default",
          "[options][tool]") {
    for (const Help& h : helps()) {
        INFO(h.tool);
        const ssao::test::ProcessResult r = run(h.program, h.args);
        INFO(r.describe());
        CHECK(r.exit_code == 0);
        CHECK_THAT(r.out, Contains("usage: " + h.tool));
        const std::map<std::string, std::string> e = help_entries(r.out);
        CHECK(e.count("--help"));
        // The shared options.
        if (h.tool != "ssao_gl render") {
            REQUIRE(e.count("--threads"));
            CHECK_THAT(e.at("--threads"), Contains("1..1024"));
        }
        if (h.tool.rfind("ssao_gl", 0) != 0) {
            REQUIRE(e.count("--simd"));
            CHECK_THAT(e.at("--simd"),
                       Contains("auto|scalar|sse4.1|avx2|avx512") && Contains("default auto"));
            CHECK_FALSE(e.count("--kernel"));
        }
        for (const AoOption& row : ssao::options::ao_option_table()) {
            INFO(row.flag);
            if (!h.ao) {
                CHECK_FALSE(e.count(row.flag));
                continue;
            }
            REQUIRE(e.count(row.flag));
            const std::string& text = e.at(row.flag);
            CHECK_THAT(text,
                       Contains(row.flag + (row.value_name.empty() ? "" : " " + row.value_name)));
            CHECK_THAT(text, Contains(row.range));
            CHECK_THAT(text, Contains("default " + row.default_text));
        }
        if (h.ao) {
            // The library's default, whatever the table says.
            CHECK_THAT(e.at("--samples"),
                       Contains("default " + std::to_string(SsaoParams{}.sampling.samples) + ")"));
            CHECK_THAT(e.at("--width"), Contains("1..65536"));
        }
    }
}

TEST_CASE("tools: each refuses a bad value with a message that names the option",
          "[options][tool]") {
    const std::string view = view_file().string();
    struct Bad {
        std::string tool;
        fs::path program;
        std::vector<std::string> args;
        int exit_code;
        std::string message;
    };
    std::vector<Bad> cases = {
        {"ssao render",
         ssao::test::tool_path(),
         {"render", view, "--samples", "0"},
         1,
         "--samples: 0 is out of range 1..4096"},
        {"ssao render",
         ssao::test::tool_path(),
         {"render", view, "--blur-tolerance", "0"},
         1,
         "--blur-tolerance: 0 is out of range 0 < T <= 1e+06"},
        {"ssao bench",
         ssao::test::tool_path(),
         {"bench", "--threads", "0"},
         1,
         "--threads: 0 is out of range 1..1024"},
        {"ssao bench",
         ssao::test::tool_path(),
         {"bench", "--simd", "sse"},
         1,
         "--simd: unknown SIMD path 'sse' (expected auto, scalar, sse4.1, avx2, avx512 or "
         "neon)"},
        {"ssao_golden",
         SSAO_GOLDEN_PATH,
         {"--threads", "0"},
         2,
         "--threads: 0 is out of range 1..1024"},
    };
#ifdef SSAO_GL_PATH
    cases.push_back({"ssao_gl render",
                     SSAO_GL_PATH,
                     {"render", view, "--samples", "0"},
                     1,
                     "--samples: 0 is out of range 1..4096"});
    cases.push_back({"ssao_gl compare",
                     SSAO_GL_PATH,
                     {"compare", view, "--radius", "nan"},
                     1,
                     "--radius: 'nan' is not a finite number"});
#endif
    for (const Bad& b : cases) {
        const ssao::test::ProcessResult r = run(b.program, b.args);
        INFO(b.tool << "\n" << r.describe());
        CHECK(r.exit_code == b.exit_code);
        CHECK(message_of(r) == b.message + "\n");
    }
}

TEST_CASE("tools: ssao render and ssao_golden refuse the same bad value identically",
          "[options][tool]") {
    const std::string view = view_file().string();
    for (const std::vector<std::string>& bad :
         std::vector<std::vector<std::string>>{{"--simd", "altivec"},
                                               {"--threads", "0"},
                                               {"--threads", "1.5"},
                                               {"--threads", "2000"},
                                               {"--threads"}}) {
        std::vector<std::string> render = {"render", view};
        render.insert(render.end(), bad.begin(), bad.end());
        const ssao::test::ProcessResult a = run(ssao::test::tool_path(), render);
        const ssao::test::ProcessResult b = run(SSAO_GOLDEN_PATH, bad);
        INFO(a.describe() << "\n" << b.describe());
        CHECK(a.exit_code == 1);
        CHECK(b.exit_code == 2);
        CHECK_THAT(a.err, Contains("ssao: error: " + bad[0]));
        CHECK_THAT(b.err, Contains("ssao_golden: error: " + bad[0]));
        CHECK(message_of(a) == message_of(b));
    }
}

TEST_CASE("ssao bench: no path of the build machine; the shared meshes only where named",
          "[options][tool][bench]") {
    // The binary holds neither the source tree's path nor the shared meshes'.
    std::ifstream in(ssao::test::tool_path(), std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    REQUIRE(bytes.size() > 100000);
    CHECK(bytes.find(SSAO_SOURCE_DIR) == std::string::npos);
    CHECK(bytes.find(fs::path(SSAO_SHARED_DIR).lexically_normal().string()) == std::string::npos);

    // --extended without a folder is refused and says how to name one.
    std::optional<std::string> env;
    if (const char* v = std::getenv("SSAO_SHARED_DIR")) env = v;
    ::unsetenv("SSAO_SHARED_DIR");
    const ssao::test::ProcessResult r = run(ssao::test::tool_path(), {"bench", "--extended"});
    if (env) ::setenv("SSAO_SHARED_DIR", env->c_str(), 1);
    INFO(r.describe());
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Contains("--meshes DIR") && Contains("SSAO_SHARED_DIR"));
    // --meshes DIR implies --extended, and a folder without the meshes is named.
    const ssao::test::ProcessResult m =
        run(ssao::test::tool_path(), {"bench", "--meshes", (work_dir() / "nothing").string()});
    INFO(m.describe());
    CHECK(m.exit_code == 1);
    CHECK_THAT(m.err, Contains("nothing/sponza.obj") && Contains("is missing"));
}
