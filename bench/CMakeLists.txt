# Benchmarks: separate programs that print figures (never timed unit tests).
get_filename_component(SSAO_SHARED_DIR ${PROJECT_SOURCE_DIR}/../shared ABSOLUTE)
foreach(b raster_bench ssao_bench)
  add_executable(${b} ${b}.cpp)
  target_link_libraries(${b} PRIVATE ssao::ssao ssao::raster ssao::scenes ssao_build_flags)
  target_compile_definitions(${b} PRIVATE SSAO_SHARED_DIR="${SSAO_SHARED_DIR}")
endforeach()
