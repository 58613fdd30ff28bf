// The one table of the AO parameters on the command line: a row per field of ssao::SsaoParams,
// with its option, its accepted values (those validate() accepts) and its default (that of a
// default-constructed SsaoParams). `ssao render`, `ssao_gl render` and `ssao_gl compare` register
// it with add_ao_options, so the three cannot differ; the tests walk it.
//
// A new AO method is one place, ao_options.cpp: its value in the --method list and a row per
// field of its parameter group, in a help section of its own.
#pragma once

#include <functional>
#include <set>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "ssao/ao/params.h"
#include "ssao/scenes/mesh.h"

namespace ssao::options {

// What a row's value is, for callers that hold typed values instead of command-line text (the
// Python module): an integer, a float, one of the names in `range`, or a switch without a value.
enum class ValueKind { integer, real, choice, flag };

struct AoOption {
    std::string flag;       // "--samples"
    std::string param;      // the field as validate() names it: "samples"
    std::string section;    // the help section: "Occlusion", "Seed method", "Blur"
    std::string value_name; // "N", "R", ...; empty for an option that takes no value
    ValueKind kind = ValueKind::flag;
    std::string help;         // what the field does
    std::string range;        // the accepted values, as the help and the messages print them
    std::string default_text; // the default, as the help prints it
    // Why a text is refused, or empty when it is accepted (always empty without a value).
    std::function<std::string(const std::string&)> check;
    // Sets the field from a text of its type, without the range check (for a flag, the text is
    // not read).
    std::function<void(SsaoParams&, const std::string&)> set;
    // Numbers: the accepted values at the ends of the range, and the nearest values of the type
    // beyond them (where the type has one), for the tests that hold the table to validate().
    std::vector<std::string> edges, beyond;
};

// Every row, in the order the help lists them.
const std::vector<AoOption>& ao_option_table();

// The default of --radius in every tool that takes the table: the scene's, not SsaoParams{}'s.
extern const char* const kSceneRadiusDefault;

// What the AO options of a command line set.
struct AoOptions {
    SsaoParams params;           // SsaoParams{} with the options given
    std::set<std::string> given; // AoOption::param of each option given
    // `params` with the radius ssao::default_radius(mesh) unless --radius was given; validated
    // (throws ssao::Error naming the parameter).
    SsaoParams for_scene(const Mesh& mesh) const;
};

// Registers every row of the table on `app`, each in its help section, setting `options`.
void add_ao_options(CLI::App& app, AoOptions& options);

// The table outside a command line (the Python module's keyword arguments): a row's keyword is
// its flag without the dashes, '-' spelt '_' ("blur_tolerance", "no_hemisphere").
std::string keyword_of(const AoOption& row);
// The row of `keyword`, or nullptr.
const AoOption* find_ao_option(const std::string& keyword);
// What the option with the value `text` does on a command line: the same check, the same field
// set, recorded in `options.given`. A flag's text is ignored. Throws ssao::Error
// "KEYWORD: <why>" for a refused text ("samples: 0 is out of range 1..4096").
void set_ao_option(AoOptions& options, const AoOption& row, const std::string& text);

} // namespace ssao::options
