find_package(Catch2 REQUIRED)
include(Catch)

# One Catch2 binary for the whole suite; each test_*.cpp is one area (scenes, raster, ssao, ...).
file(GLOB SSAO_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
# det_math_lanes_*.cpp: the deterministic math's lane templates in each ISA's flags (test_core.cpp),
# those of the target architecture.
if(SSAO_ARCH STREQUAL "x86_64")
  set(SSAO_LANE_SOURCES det_math_lanes_sse41.cpp det_math_lanes_avx2.cpp det_math_lanes_avx512.cpp)
  set_source_files_properties(det_math_lanes_sse41.cpp PROPERTIES COMPILE_OPTIONS "-msse4.1")
  set_source_files_properties(det_math_lanes_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mno-fma")
  set_source_files_properties(det_math_lanes_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f")
else()
  set(SSAO_LANE_SOURCES det_math_lanes_neon.cpp)
endif()
add_executable(ssao_tests test_support.cpp ${SSAO_TEST_SOURCES} ${SSAO_LANE_SOURCES})
target_include_directories(ssao_tests PRIVATE ${PROJECT_SOURCE_DIR}/ssao/src)
target_link_libraries(ssao_tests PRIVATE ssao::ssao ssao::raster ssao::scenes ssao_io ssao_catch_main
                                         ssao_build_flags)
get_filename_component(SSAO_SHARED_DIR ${PROJECT_SOURCE_DIR}/../shared ABSOLUTE)
target_compile_definitions(ssao_tests PRIVATE
  SSAO_SHARED_DIR="${SSAO_SHARED_DIR}"
  SSAO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SSAO_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
# The tools' command lines are tested on every tool (test_tool_options.cpp).
target_link_libraries(ssao_tests PRIVATE ssao_options)
target_compile_definitions(ssao_tests PRIVATE SSAO_GOLDEN_PATH="$<TARGET_FILE:ssao_golden>")
add_dependencies(ssao_tests ssao_golden)
if(TARGET ssao_gl)
  target_compile_definitions(ssao_tests PRIVATE SSAO_GL_PATH="$<TARGET_FILE:ssao_gl>")
  add_dependencies(ssao_tests ssao_gl)
endif()
catch_discover_tests(ssao_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
if(TARGET ssao_reference)
  target_link_libraries(ssao_tests PRIVATE ssao_reference)
endif()

# test_core.cpp alone (the deterministic math, its SIMD lanes, the path spellings), built only on
# request: the aarch64 stage (scripts/test-arm64.sh) runs it under emulation without building and
# running the whole suite there.
add_executable(ssao_core_tests EXCLUDE_FROM_ALL test_core.cpp ${SSAO_LANE_SOURCES})
target_include_directories(ssao_core_tests PRIVATE ${PROJECT_SOURCE_DIR}/ssao/src)
target_link_libraries(ssao_core_tests PRIVATE ssao::core ssao_catch_main ssao_build_flags)

# The project's own golden tests (tests/golden/README.md): ssao_golden and the golden.* and tool.*
# ctests.
add_subdirectory(golden)
