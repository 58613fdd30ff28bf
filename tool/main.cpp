// ssao: deterministic CPU rasterizer + screen-space ambient occlusion.
#include <cstdio>
#include <cstring>
#include <exception>

#include "bench_command.h"
#include "commands.h"
#include "ssao/scenes/mesh.h"

namespace {
void usage() {
    std::printf("usage: ssao <command> [options]\n\n"
                "commands:\n"
                "  render FILE   render a .view or .scene file to depth, normal and AO images\n"
                "  bench         the machine-comparison benchmark: fixed workload, validated score\n\n"
                "Run 'ssao render --help' for the options of a command.\n");
}
} // namespace

int main(int argc, char** argv) {
    if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
        usage();
        return argc < 2 ? 2 : 0;
    }
    try {
        if (!std::strcmp(argv[1], "render")) return ssao::cli::render_command(argc - 1, argv + 1);
        if (!std::strcmp(argv[1], "bench")) return ssao::cli::bench_command(argc - 1, argv + 1);
        std::fprintf(stderr, "ssao: unknown command '%s' (try ssao --help)\n", argv[1]);
        return 2;
    } catch (const ssao::Error& e) {
        std::fprintf(stderr, "ssao: error: %s\n", e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ssao: internal error: %s\n", e.what());
        return 3;
    }
}
