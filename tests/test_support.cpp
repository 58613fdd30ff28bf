#include "test_support.h"

#include <cstdlib>

namespace ssao::test {

std::filesystem::path shared_dir() {
    if (const char* env = std::getenv("SSAO_SHARED_DIR")) return env;
    return SSAO_SHARED_DIR;
}

std::filesystem::path shared_mesh(const std::string& file) {
    return shared_dir() / "meshes" / file;
}

std::filesystem::path output_dir() {
    std::filesystem::path dir = SSAO_TEST_OUTPUT_DIR;
    std::filesystem::create_directories(dir);
    return dir;
}

} // namespace ssao::test
