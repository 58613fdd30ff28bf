// `ssao bench`: the machine-comparison benchmark (docs/bench-score.md).
#pragma once

namespace ssao::cli {
int bench_command(int argc, char** argv); // argv[0] is "bench"
} // namespace ssao::cli
