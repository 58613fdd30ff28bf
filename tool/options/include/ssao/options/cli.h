// The command line of every tool, on CLI11: how an application is set up and parsed, how a number
// is read (the whole text, through std::from_chars, in range), and the options several tools share
// (--simd, --threads, --width/--height). The AO parameters are in ao_options.h.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <system_error>
#include <type_traits>
#include <vector>

#include <CLI/CLI.hpp>

#include "ssao/core/error.h"
#include "ssao/core/simd_path.h"

namespace ssao::options {

// --- numbers ------------------------------------------------------------------------------------

// The accepted values of a number: lo..hi; for floats either end may be excluded.
template <class T> struct Bounds {
    T lo, hi;
    bool lo_open = false, hi_open = false;
};

constexpr Bounds<int> kThreadBounds{1, 1024};
constexpr Bounds<int> kImageSizeBounds{1, 65536};

// A value as the help and the messages print it: integers in full, floats in the shortest form
// that reads back as the same float (std::to_chars: "0.02", "1e+30").
std::string number_text(int v);
std::string number_text(uint64_t v);
std::string number_text(float v);

// "1..4096" for integers; "0 < R <= 1e+30" (with `name` for the value) for floats.
std::string range_text(const Bounds<int>& b, const std::string& name);
std::string range_text(const Bounds<uint64_t>& b, const std::string& name);
std::string range_text(const Bounds<float>& b, const std::string& name);

// How a text reads as a number of type T.
enum class Reading { ok, not_a_number, out_of_type_range };

// Reads all of `text` as a T (std::from_chars: no sign or space that the type does not take, no
// trailing characters; floats correctly rounded, and finite). Does not look at any range.
template <class T> Reading read_number(const std::string& text, T& out) {
    const char* const end = text.data() + text.size();
    const auto r = std::from_chars(text.data(), end, out);
    const bool whole = !text.empty() && r.ptr == end;
    if (whole && r.ec == std::errc::result_out_of_range) return Reading::out_of_type_range;
    if constexpr (std::is_unsigned_v<T>) {
        long long negative = 0;
        const auto n = std::from_chars(text.data(), end, negative);
        if (!text.empty() && text[0] == '-' && n.ptr == end &&
            (n.ec == std::errc() || n.ec == std::errc::result_out_of_range))
            return Reading::out_of_type_range;
    }
    if (!whole || r.ec != std::errc()) return Reading::not_a_number;
    if constexpr (std::is_floating_point_v<T>)
        if (!std::isfinite(out)) return Reading::not_a_number;
    return Reading::ok;
}

// Why `text` is refused ("0 is out of range 1..4096", "'abc' is not an integer"), or empty when
// it reads as a T within `b`. `name` names the value in a float's range text.
template <class T>
std::string check_number(const std::string& text, const Bounds<T>& b, const std::string& name) {
    T v{};
    switch (read_number(text, v)) {
    case Reading::not_a_number:
        return "'" + text + "' is not " +
               (std::is_floating_point_v<T> ? "a finite number" : "an integer");
    case Reading::out_of_type_range:
        return text + " is out of range " + range_text(b, name);
    case Reading::ok:
        break;
    }
    const bool below = b.lo_open ? !(v > b.lo) : v < b.lo;
    const bool above = b.hi_open ? !(v < b.hi) : v > b.hi;
    if (below || above) return text + " is out of range " + range_text(b, name);
    return {};
}

// The value of `text`, or ssao::Error "WHAT: <why>" (for values that are not options, such as the
// positional arguments of a helper).
template <class T>
T parse_number(const std::string& what, const std::string& text, const Bounds<T>& b) {
    const std::string why = check_number(text, b, what);
    if (!why.empty()) throw Error(what + ": " + why);
    T v{};
    read_number(text, v);
    return v;
}

// --- the application ----------------------------------------------------------------------------

// Sets up `app` as every tool's is: -h/--help, the usage line first, descriptions wrapped to 100
// columns, and a repeated option's last value wins.
void configure(CLI::App& app);

// Parses argv[1..] (argv[0] is the program or subcommand). Returns false after printing the help
// for -h/--help; throws ssao::Error with CLI11's message, which names the option, for a bad
// command line.
bool parse(CLI::App& app, int argc, char** argv);

// The help text of an option: what it does, its accepted values and its default,
// "kernel vectors per pixel (1..4096; default 8)". Either of `range` and `default_text` may be
// empty.
std::string describe(const std::string& help, const std::string& range,
                     const std::string& default_text);

// The one way an option with a value is registered: `check` says why a text is refused (empty:
// accepted; CLI11 puts the option's name in front), `assign` takes an accepted text.
CLI::Option* add_value_option(CLI::App& app, const std::string& flag, const std::string& value_name,
                              std::function<std::string(const std::string&)> check,
                              std::function<void(const std::string&)> assign,
                              const std::string& description);

// A number option bound to `target`. The help shows `help`, the range and `default_text`.
template <class T>
CLI::Option* add_number(CLI::App& app, const std::string& flag, T& target, const Bounds<T>& b,
                        const std::string& value_name, const std::string& help,
                        const std::string& default_text) {
    return add_value_option(
        app, flag, value_name,
        [b, value_name](const std::string& s) { return check_number(s, b, value_name); },
        [&target](const std::string& s) { read_number(s, target); },
        describe(help, range_text(b, value_name), default_text));
}

// An option whose value is one of `names`, turned into a value by `parse` (which throws
// ssao::Error naming the accepted values for any other text).
template <class E>
CLI::Option* add_choice(CLI::App& app, const std::string& flag, E& target,
                        const std::vector<std::string>& names, E (*parse)(const std::string&),
                        const std::string& value_name, const std::string& help,
                        const std::string& default_text) {
    std::string range;
    for (const std::string& n : names) range += (range.empty() ? "" : "|") + n;
    return add_value_option(
        app, flag, value_name,
        [parse](const std::string& s) -> std::string {
            try {
                parse(s);
                return {};
            } catch (const Error& e) {
                return e.what();
            }
        },
        [&target, parse](const std::string& s) { target = parse(s); },
        describe(help, range, default_text));
}

// --- the options several tools share
// --------------------------------------------------------------

// Every SimdPath value, in the order the help lists them.
const std::vector<SimdPath>& simd_paths();

// --simd auto|scalar|sse4.1|avx2|avx512|neon: the SIMD path of the AO and blur kernels (the same
// spelling on every architecture; a path of another one is refused when it is resolved); the
// default shown is `path`'s value.
CLI::Option*
add_simd_option(CLI::App& app, SimdPath& path,
                const std::string& help =
                    "SIMD path of the AO and blur kernels, auto = the widest this CPU runs");

// --threads N (1..1024); `threads` keeps its value (0: all cores) when the option is not given.
CLI::Option* add_threads_option(CLI::App& app, int& threads, const std::string& help,
                                const std::string& default_text);

// --width W and --height H (1..65536 each); 0 is kept when not given (the file's size).
void add_size_options(CLI::App& app, int& width, int& height);

// The top level of a tool with subcommands (ssao, ssao_gl): usage on --help (exit 0) or without a
// command (exit 2); otherwise the subcommand's status with argv[1] as its argv[0], 2 for an
// unknown command, 1 for an ssao::Error ("TOOL: error: ..."), 3 for any other exception.
struct Subcommand {
    const char* name;
    int (*run)(int argc, char** argv);
};
int run_subcommands(const char* tool, const char* usage, const std::vector<Subcommand>& commands,
                    int argc, char** argv);

} // namespace ssao::options
