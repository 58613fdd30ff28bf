add_library(ssao_raster
  src/rasterizer.cpp
  src/setup.cpp
  src/binning.cpp)
# One tile kernel per instruction set of the target architecture (SSAO_ARCH), and the one file
# that picks among them (tile_kernels.h).
if(SSAO_ARCH STREQUAL "x86_64")
  target_sources(ssao_raster PRIVATE src/tile_kernels_x86_64.cpp
                                     src/band_sse41.cpp src/band_avx2.cpp src/band_avx512.cpp)
  # The baseline kernels use SSE4.1 (blendv, round); wider kernels are chosen at run time.
  # Only the band_* files may use wider instructions: nothing they define is shared with other
  # files.
  set_source_files_properties(src/rasterizer.cpp src/setup.cpp src/binning.cpp src/band_sse41.cpp
    PROPERTIES COMPILE_OPTIONS "-msse4.1")
  set_source_files_properties(src/band_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2")
  set_source_files_properties(src/band_avx512.cpp PROPERTIES COMPILE_OPTIONS
    "-mavx512f;-mavx512vl;-mavx512bw;-mavx512dq")
else()
  # NEON is part of the AArch64 base architecture: no flags.
  target_sources(ssao_raster PRIVATE src/tile_kernels_aarch64.cpp src/band_neon.cpp)
endif()
add_library(ssao::raster ALIAS ssao_raster)
set_target_properties(ssao_raster PROPERTIES EXPORT_NAME raster)
target_include_directories(ssao_raster PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ssao_raster PUBLIC ssao::scenes PRIVATE TBB::tbb ssao_build_flags)
install(TARGETS ssao_raster EXPORT ssaoTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
