# Ray-traced AO reference (Embree 3) and the error statistics the benchmark report uses. Optional:
# without Embree the rest of the project builds as before.
find_package(embree 3 CONFIG QUIET)
if(NOT embree_FOUND)
  message(STATUS "Embree 3 not found: the ray-traced reference (ssao_reference) is not built")
  return()
endif()

add_library(ssao_reference
  src/raytraced_ao.cpp
  src/cache.cpp
  src/compare.cpp)
add_library(ssao::reference ALIAS ssao_reference)
set_target_properties(ssao_reference PROPERTIES EXPORT_NAME reference)
target_include_directories(ssao_reference PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ssao_reference PUBLIC ssao::ssao ssao::raster ssao::scenes
                                     PRIVATE embree TBB::tbb PkgConfig::OIIO ssao_build_flags)
