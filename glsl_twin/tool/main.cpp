// ssao_gl: the shaders of ssao/glsl on Mesa's llvmpipe (headless EGL), and their comparison with
// the CPU pipeline of `ssao render`.
#include <cstdio>
#include <cstring>
#include <exception>

#include "commands.h"
#include "ssao/scenes/mesh.h"

namespace {
void usage() {
    std::printf(
        "usage: ssao_gl <command> [options]\n\n"
        "commands:\n"
        "  render FILE      render a .view or .scene file with the GLSL shaders\n"
        "  compare FILE...  render each file on both sides and print how far apart they are\n\n"
        "Run 'ssao_gl <command> --help' for the options of a command.\n");
}
} // namespace

int main(int argc, char** argv) {
    if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
        usage();
        return argc < 2 ? 2 : 0;
    }
    try {
        if (!std::strcmp(argv[1], "render"))
            return ssao::glsl::cli::render_command(argc - 1, argv + 1);
        if (!std::strcmp(argv[1], "compare"))
            return ssao::glsl::cli::compare_command(argc - 1, argv + 1);
        std::fprintf(stderr, "ssao_gl: unknown command '%s' (try ssao_gl --help)\n", argv[1]);
        return 2;
    } catch (const ssao::Error& e) {
        std::fprintf(stderr, "ssao_gl: error: %s\n", e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ssao_gl: internal error: %s\n", e.what());
        return 3;
    }
}
