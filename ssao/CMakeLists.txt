add_library(ssao_ssao
  src/params.cpp
  src/sampling.cpp
  src/ssao.cpp
  src/seed_method.cpp
  src/seed_reference.cpp
  src/horizon_method.cpp
  src/horizon_reference.cpp
  src/spread_reference.cpp
  src/blur_reference.cpp
  src/path_scalar.cpp
  src/pipeline.cpp)
add_library(ssao::ssao ALIAS ssao_ssao)
set_target_properties(ssao_ssao PROPERTIES EXPORT_NAME ssao)
# One twin per method, one translation unit per ISA of the target architecture (SSAO_ARCH), chosen
# at run time by the one dispatch file of that architecture (src/dispatch.h). No -mfma: the scalar
# reference has no fused multiply-add, so neither may the SIMD twins.
if(SSAO_ARCH STREQUAL "x86_64")
  target_sources(ssao_ssao PRIVATE src/dispatch_x86_64.cpp
                                   src/path_sse41.cpp src/path_avx2.cpp src/path_avx512.cpp)
  set_source_files_properties(src/path_sse41.cpp PROPERTIES COMPILE_OPTIONS "-msse4.1")
  set_source_files_properties(src/path_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mno-fma")
  # AVX-512F implies FMA in LLVM (clang turns AVX-512F off under -mno-fma); -ffp-contract=off
  # already forbids fusing, and the intrinsics used are plain multiplies and adds.
  set_source_files_properties(src/path_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f")
else()
  # NEON is part of the AArch64 base architecture: no flags. AArch64 has fused multiply-add in its
  # base set, and GCC contracts a * b + c into it unless told not to: -ffp-contract=off
  # (ssao_build_flags) keeps every product rounded, here and in the scalar reference.
  target_sources(ssao_ssao PRIVATE src/dispatch_aarch64.cpp src/path_neon.cpp)
endif()
target_include_directories(ssao_ssao PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ssao_ssao PUBLIC ssao::raster ssao::scenes PRIVATE TBB::tbb ssao_build_flags)
install(TARGETS ssao_ssao EXPORT ssaoTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY glsl/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ssao/glsl OPTIONAL)
