# The command-line tool `ssao`: subcommands on top of the three libraries. Image files are written
# here, at the edge, through OpenImageIO.
add_subdirectory(options)

# ssao_io: the tool's reusable pieces (include/ssao/tool/): image files, golden comparisons and
# `render --check`, and the bench workload; linked by ssao, ssao_gl, ssao_golden and the tests.
add_library(ssao_io STATIC image_io.cpp check_command.cpp)
target_include_directories(ssao_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ssao_io PUBLIC ssao::ssao PkgConfig::OIIO PRIVATE ssao_build_flags)

add_executable(ssao_cli main.cpp render_command.cpp bench_command.cpp)
set_target_properties(ssao_cli PROPERTIES OUTPUT_NAME ssao)
target_link_libraries(ssao_cli PRIVATE ssao_io ssao_options ssao::ssao nlohmann_json::nlohmann_json
                               ssao_build_flags)
install(TARGETS ssao_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# `ssao bench` reports how it was built (docs/bench-score.md): compiler, build type, and the flags
# every project source gets (global + build type + ssao_build_flags).
get_target_property(_ssao_bench_det ssao_build_flags INTERFACE_COMPILE_OPTIONS)
list(JOIN _ssao_bench_det " " _ssao_bench_det)
set(_ssao_bench_flags "${CMAKE_CXX_FLAGS}")
foreach(_cfg Debug Release RelWithDebInfo MinSizeRel)
  string(TOUPPER ${_cfg} _CFG)
  string(APPEND _ssao_bench_flags "$<$<CONFIG:${_cfg}>: ${CMAKE_CXX_FLAGS_${_CFG}}>")
endforeach()
string(APPEND _ssao_bench_flags " ${_ssao_bench_det}")
string(STRIP "${_ssao_bench_flags}" _ssao_bench_flags)
set_property(SOURCE bench_command.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  SSAO_VERSION="${PROJECT_VERSION}"
  SSAO_BENCH_COMPILER_ID="${CMAKE_CXX_COMPILER_ID}"
  SSAO_BENCH_COMPILER_VERSION="${CMAKE_CXX_COMPILER_VERSION}"
  SSAO_BENCH_BUILD_TYPE="$<CONFIG>"
  SSAO_BENCH_CXX_FLAGS="${_ssao_bench_flags}")
