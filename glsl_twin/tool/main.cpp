// ssao_gl: the shaders of ssao/glsl on Mesa's llvmpipe (headless EGL), and their comparison with
// the CPU pipeline of `ssao render`.
#include "commands.h"
#include "ssao/options/cli.h"

int main(int argc, char** argv) {
    return ssao::options::run_subcommands(
        "ssao_gl",
        "usage: ssao_gl <command> [options]\n\n"
        "commands:\n"
        "  render FILE      render a .view or .scene file with the GLSL shaders\n"
        "  compare FILE...  render each file on both sides and print how far apart they are\n\n"
        "Run 'ssao_gl <command> --help' for the options of a command.\n",
        {{"render", ssao::glsl::cli::render_command},
         {"compare", ssao::glsl::cli::compare_command}},
        argc, argv);
}
