// The subcommands of ssao_gl; argv[0] is the subcommand's name.
#pragma once

namespace ssao::glsl::cli {
int render_command(int argc, char** argv);
int compare_command(int argc, char** argv);
} // namespace ssao::glsl::cli
