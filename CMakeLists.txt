cmake_minimum_required(VERSION 3.25)
project(ssao VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Deterministic CPU rasterizer and screen-space ambient occlusion")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SSAO_BUILD_TESTS "Build the test suite" ON)
option(SSAO_BUILD_BENCH "Build the benchmarks" ON)
option(SSAO_BUILD_FUZZERS "Build libFuzzer targets (clang only)" OFF)
option(SSAO_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
set(SSAO_BUILD_PYTHON AUTO CACHE STRING
    "The Python module (python/): AUTO = when pybind11 and NumPy are found, ON, OFF")
set_property(CACHE SSAO_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)

# The target architecture picks the SIMD translation units of every module (x86-64: SSE4.1, AVX2,
# AVX-512; aarch64: NEON) and each module's one dispatch file; the other architecture's are not
# compiled. Cross builds set it through the toolchain file (cmake/toolchain-aarch64-linux-gnu.cmake).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(SSAO_ARCH x86_64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  set(SSAO_ARCH aarch64)
else()
  message(FATAL_ERROR "ssao builds for x86-64 and aarch64, not '${CMAKE_SYSTEM_PROCESSOR}'")
endif()
message(STATUS "ssao: target architecture ${SSAO_ARCH}")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
# ssao_add_golden_test(): installed for consumers (see the end), and used by tests/golden/.
include(cmake/ssaoGolden.cmake)

# Dependencies: all from Debian 12 packages (see README "Dependencies").
find_package(glm CONFIG REQUIRED)
find_package(OpenMesh CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)         # the tools' command lines (tool/options/)
find_package(nlohmann_json CONFIG REQUIRED) # the tools' JSON output (tool/json_values.h)
# OpenImageIO 2.4's CMake package names /usr/include/opencv4 as an include directory, which breaks
# the generate step when OpenCV's headers are absent; pkg-config describes the same library cleanly.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)

# Determinism: no contraction of a*b+c into FMA, no fast-math, no GLM SIMD.
add_library(ssao_build_flags INTERFACE)
target_compile_options(ssao_build_flags INTERFACE -ffp-contract=off -fno-fast-math -Wall -Wextra)
if(SSAO_SANITIZE)
  target_compile_options(ssao_build_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                    -fno-sanitize-recover=undefined)
  target_link_options(ssao_build_flags INTERFACE -fsanitize=address,undefined)
endif()
install(TARGETS ssao_build_flags EXPORT ssaoTargets)

# Catch2's runner (the whole framework in one translation unit) compiled once for every test
# binary, without optimisation: it is the slowest file of the build, most of all under the
# sanitizers, and none of the tests' run time.
if(SSAO_BUILD_TESTS)
  find_package(Catch2 REQUIRED)
  add_library(ssao_catch_main OBJECT tests/main.cpp)
  target_link_libraries(ssao_catch_main PUBLIC Catch2::Catch2 PRIVATE ssao_build_flags)
  target_compile_options(ssao_catch_main PRIVATE -O0)
endif()

add_subdirectory(core)
add_subdirectory(scenes)
add_subdirectory(raster)
add_subdirectory(ssao)
add_subdirectory(reference)
add_subdirectory(tool)
add_subdirectory(glsl_twin)

if(SSAO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(tests/hard_cases)
endif()
if(SSAO_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
if(SSAO_BUILD_BENCH)
  add_subdirectory(bench)
endif()
add_subdirectory(python) # after enable_testing(): it adds the pytest ctest

# Exported CMake package: find_package(ssao) gives ssao::core, ssao::scenes, ssao::raster, ssao::ssao.
install(EXPORT ssaoTargets NAMESPACE ssao:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ssao)
configure_package_config_file(cmake/ssaoConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/ssaoConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ssao)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ssaoConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ssaoConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/ssaoConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ssao)
install(FILES cmake/ssaoGolden.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ssao)
