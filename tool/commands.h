#pragma once

namespace ssao::cli {
int render_command(int argc, char** argv); // argv[0] is "render"
} // namespace ssao::cli
