#include "ssao/options/cli.h"

#include <cstdio>
#include <exception>
#include <iostream>
#include <memory>
#include <sstream>
#include <utility>

namespace ssao::options {

namespace {

template <class T> std::string integer_text(T v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

// `text` with its words filled into lines of at most `width` characters.
std::string wrap(const std::string& text, size_t width) {
    std::istringstream words(text);
    std::string out, word;
    size_t line = 0;
    while (words >> word) {
        if (line > 0 && line + 1 + word.size() > width) {
            out += '\n';
            line = 0;
        } else if (line > 0) {
            out += ' ';
            ++line;
        }
        out += word;
        line += word.size();
    }
    return out;
}

// CLI11's formatter with the usage line first, one blank line between sections, and the texts
// wrapped to 100 columns, so that every tool's help has one layout.
class HelpFormatter : public CLI::Formatter {
  public:
    HelpFormatter() {
        label("Usage", "usage");
        label("OPTIONS", "options");
        column_width(kColumn);
    }

    std::string make_help(const CLI::App* app, std::string name,
                          CLI::AppFormatMode mode) const override {
        if (mode == CLI::AppFormatMode::Sub) return make_expanded(app);
        std::string out = make_usage(app, name) + "\n";
        if (!app->get_description().empty()) out += wrap(app->get_description(), kWidth) + "\n\n";
        const std::string positionals = make_positionals(app);
        if (!positionals.empty()) out += positionals + "\n";
        out += make_groups(app, mode) + make_footer(app);
        return out;
    }

    std::string make_group(std::string group, bool is_positional,
                           std::vector<const CLI::Option*> opts) const override {
        std::string out = group + ":\n";
        for (const CLI::Option* opt : opts) out += make_option(opt, is_positional);
        return out;
    }

    std::string make_option_desc(const CLI::Option* opt) const override {
        return wrap(opt->get_description(), kWidth - kColumn);
    }

  private:
    static constexpr size_t kColumn = 28, kWidth = 100;
};

} // namespace

std::string number_text(int v) {
    return integer_text(v);
}
std::string number_text(uint64_t v) {
    return integer_text(v);
}
std::string number_text(float v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

std::string range_text(const Bounds<int>& b, const std::string&) {
    return number_text(b.lo) + ".." + number_text(b.hi);
}
std::string range_text(const Bounds<uint64_t>& b, const std::string&) {
    return number_text(b.lo) + ".." + number_text(b.hi);
}
std::string range_text(const Bounds<float>& b, const std::string& name) {
    return number_text(b.lo) + (b.lo_open ? " < " : " <= ") + name + (b.hi_open ? " < " : " <= ") +
           number_text(b.hi);
}

void configure(CLI::App& app) {
    app.formatter(std::make_shared<HelpFormatter>());
    app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    app.set_help_flag("-h,--help", "print this help and exit");
}

bool parse(CLI::App& app, int argc, char** argv) {
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp&) {
        std::cout << app.help();
        return false;
    } catch (const CLI::ExtrasError& e) {
        throw Error(std::string(e.what()) + " (try " + app.get_name() + " --help)");
    } catch (const CLI::ParseError& e) {
        throw Error(e.what());
    }
    return true;
}

std::string describe(const std::string& help, const std::string& range,
                     const std::string& default_text) {
    std::string extra = range;
    if (!default_text.empty()) extra += (extra.empty() ? "default " : "; default ") + default_text;
    return extra.empty() ? help : help + " (" + extra + ")";
}

CLI::Option* add_value_option(CLI::App& app, const std::string& flag, const std::string& value_name,
                              std::function<std::string(const std::string&)> check,
                              std::function<void(const std::string&)> assign,
                              const std::string& description) {
    CLI::Option* opt = app.add_option_function<std::string>(flag, std::move(assign), description);
    opt->type_name(value_name);
    // No validator description: the range is in the option's description already.
    opt->check(CLI::Validator([check = std::move(check)](std::string& s) { return check(s); }, ""));
    return opt;
}

const std::vector<SimdPath>& simd_paths() {
    static const std::vector<SimdPath> paths = {SimdPath::automatic, SimdPath::scalar,
                                                SimdPath::sse41,     SimdPath::avx2,
                                                SimdPath::avx512,    SimdPath::neon};
    return paths;
}

CLI::Option* add_simd_option(CLI::App& app, SimdPath& path, const std::string& help) {
    std::vector<std::string> names;
    for (SimdPath p : simd_paths()) names.push_back(to_string(p));
    return add_choice(app, "--simd", path, names, &parse_simd_path, "PATH", help, to_string(path));
}

CLI::Option* add_threads_option(CLI::App& app, int& threads, const std::string& help,
                                const std::string& default_text) {
    return add_number(app, "--threads", threads, kThreadBounds, "N", help, default_text);
}

void add_size_options(CLI::App& app, int& width, int& height) {
    add_number(app, "--width", width, kImageSizeBounds, "W", "image width", "the file's");
    add_number(app, "--height", height, kImageSizeBounds, "H", "image height", "the file's");
}

int run_subcommands(const char* tool, const char* usage, const std::vector<Subcommand>& commands,
                    int argc, char** argv) {
    const std::string first = argc < 2 ? "" : argv[1];
    if (argc < 2 || first == "--help" || first == "-h") {
        std::fputs(usage, stdout);
        return argc < 2 ? 2 : 0;
    }
    try {
        for (const Subcommand& c : commands)
            if (first == c.name) return c.run(argc - 1, argv + 1);
        std::fprintf(stderr, "%s: unknown command '%s' (try %s --help)\n", tool, first.c_str(),
                     tool);
        return 2;
    } catch (const Error& e) {
        std::fprintf(stderr, "%s: error: %s\n", tool, e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: internal error: %s\n", tool, e.what());
        return 3;
    }
}

} // namespace ssao::options
