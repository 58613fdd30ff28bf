// libFuzzer target: the mesh loaders (OBJ, PLY, OFF, STL) and the .view/.scene readers on fuzzed
// files. Byte 0 picks the format (harness.h); tests/fuzz/corpus/loaders holds the seeds.
#include <cstdio>
#include <cstdlib>

#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string problem = ssao::fuzz::loader_one_input(data, size);
    if (!problem.empty()) {
        std::fprintf(stderr, "fuzz_loaders: %s\n", problem.c_str());
        std::abort();
    }
    return 0;
}
