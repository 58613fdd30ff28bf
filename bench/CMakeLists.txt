# Benchmarks: separate programs that print figures (never timed unit tests).
get_filename_component(SSAO_SHARED_DIR ${PROJECT_SOURCE_DIR}/../shared ABSOLUTE)
foreach(b raster_bench ssao_bench seed_floor_bench scaling_bench)
  add_executable(${b} ${b}.cpp)
  target_link_libraries(${b} PRIVATE ssao::ssao ssao::raster ssao::scenes ssao_build_flags)
  target_compile_definitions(${b} PRIVATE SSAO_SHARED_DIR="${SSAO_SHARED_DIR}")
endforeach()
add_subdirectory(report)

# The race against llvmpipe (the GLSL twin's pipeline): only where the twin is built.
if(TARGET ssao_glsl_twin)
  add_executable(race_llvmpipe race_llvmpipe.cpp)
  target_link_libraries(race_llvmpipe PRIVATE ssao_glsl_twin ssao::ssao ssao::scenes ssao_build_flags)
  target_compile_definitions(race_llvmpipe PRIVATE SSAO_SHARED_DIR="${SSAO_SHARED_DIR}")
endif()
