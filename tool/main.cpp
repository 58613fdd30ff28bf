// ssao: deterministic CPU rasterizer + screen-space ambient occlusion.
#include "bench_command.h"
#include "commands.h"
#include "ssao/options/cli.h"

int main(int argc, char** argv) {
    return ssao::options::run_subcommands(
        "ssao",
        "usage: ssao <command> [options]\n\n"
        "commands:\n"
        "  render FILE   render a .view or .scene file to depth, normal and AO images\n"
        "  bench         the machine-comparison benchmark: fixed workload, validated score\n\n"
        "Run 'ssao render --help' for the options of a command.\n",
        {{"render", ssao::cli::render_command}, {"bench", ssao::cli::bench_command}}, argc, argv);
}
