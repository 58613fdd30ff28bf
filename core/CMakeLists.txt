# What every layer uses and no layer owns: the error type, planar images and the project hash, the
# thread helper, the PRNGs, the deterministic math and the one CPUID probe.
add_library(ssao_core
  src/plane.cpp
  src/parallel.cpp
  src/random.cpp
  src/det_math.cpp
  src/simd_path.cpp
  src/tiles.cpp)
add_library(ssao::core ALIAS ssao_core)
set_target_properties(ssao_core PROPERTIES EXPORT_NAME core)
target_include_directories(ssao_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ssao_core PRIVATE TBB::tbb ssao_build_flags)
install(TARGETS ssao_core EXPORT ssaoTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
