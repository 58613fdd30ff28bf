# ssao_report: the speed-against-error report (bench/results/README.md). Needs the ray-traced
# reference, hence Embree.
if(NOT TARGET ssao_reference)
  message(STATUS "ssao_reference not built: skipping ssao_report")
  return()
endif()
add_executable(ssao_report report.cpp sweep.cpp studies.cpp methods.cpp images.cpp)
target_link_libraries(ssao_report PRIVATE ssao::reference ssao::ssao ssao::raster ssao::scenes
                                          PkgConfig::OIIO ssao_build_flags)
get_filename_component(SSAO_REPORT_SHARED_DIR ${PROJECT_SOURCE_DIR}/../shared ABSOLUTE)
target_compile_definitions(ssao_report PRIVATE SSAO_SHARED_DIR="${SSAO_REPORT_SHARED_DIR}"
                                               SSAO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               SSAO_REPORT_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
