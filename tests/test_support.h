// Helpers shared by the test files: where the shared meshes are, and where tests may write.
#pragma once

#include <filesystem>
#include <string>

namespace ssao::test {

// ../shared beside the checkout (CI lays it there). SSAO_SHARED_DIR in the environment overrides.
std::filesystem::path shared_dir();
std::filesystem::path shared_mesh(const std::string& file); // shared_dir() / "meshes" / file
std::filesystem::path output_dir();                         // created on first use

} // namespace ssao::test
