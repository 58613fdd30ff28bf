# The GLSL twin: the shaders in ssao/glsl run on Mesa's llvmpipe through a headless EGL context,
# read back into our buffers and compared with the CPU pipeline. Needs EGL and libepoxy; without
# them configuring fails, unless the twin is switched off explicitly, so that CI can never skip
# its tests silently.
option(SSAO_GLSL "Build the GLSL twin (ssao/glsl shaders on llvmpipe; needs EGL and libepoxy)" ON)
if(NOT SSAO_GLSL)
  message(STATUS "GLSL twin: off (-DSSAO_GLSL=OFF)")
  return()
endif()
pkg_check_modules(SSAO_EGL IMPORTED_TARGET egl)
pkg_check_modules(SSAO_EPOXY IMPORTED_TARGET epoxy)
if(NOT SSAO_EGL_FOUND OR NOT SSAO_EPOXY_FOUND)
  message(FATAL_ERROR "GLSL twin: pkg-config found no 'egl' and/or 'epoxy'. Install libegl-dev, "
                      "libepoxy-dev, libegl-mesa0 and libgl1-mesa-dri (scripts/setup-debian.sh), or "
                      "configure with -DSSAO_GLSL=OFF to build without the twin and its tests.")
endif()

# The shipped shader files, embedded at build time: what the harness and its tests run is exactly
# what ssao/glsl holds, and the binaries need no path to the source tree.
set(SSAO_GLSL_DIR ${PROJECT_SOURCE_DIR}/ssao/glsl)
set(SSAO_GLSL_FILES gbuffer.vert gbuffer_flat.geom gbuffer.frag fullscreen.vert ssao.frag
                     horizon_surface.frag horizon_pyramid.frag horizon.frag blur.frag
                     blur_plane.frag)
list(TRANSFORM SSAO_GLSL_FILES PREPEND ${SSAO_GLSL_DIR}/ OUTPUT_VARIABLE SSAO_GLSL_PATHS)
set(SSAO_GLSL_EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp)
add_custom_command(
  OUTPUT ${SSAO_GLSL_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DOUT=${SSAO_GLSL_EMBEDDED} "-DFILES=${SSAO_GLSL_PATHS}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  DEPENDS ${SSAO_GLSL_PATHS} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  COMMENT "Embedding ssao/glsl shaders"
  VERBATIM)

add_library(ssao_glsl_twin STATIC
  src/context.cpp
  src/gl_objects.cpp
  src/gl_renderer.cpp
  src/compare.cpp
  src/measure.cpp
  ${SSAO_GLSL_EMBEDDED})
target_include_directories(ssao_glsl_twin PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ssao_glsl_twin PUBLIC ssao::ssao ssao::raster ssao::scenes
                                     PRIVATE PkgConfig::SSAO_EGL PkgConfig::SSAO_EPOXY ssao_build_flags)

# ssao_gl: render a .view/.scene file with the shaders, or measure the twin against our pipeline.
add_executable(ssao_gl tool/main.cpp tool/gl_options.cpp tool/render_gl.cpp tool/compare_cmd.cpp)
target_link_libraries(ssao_gl PRIVATE ssao_glsl_twin ssao_io ssao_options ssao::scenes ssao_build_flags)

if(SSAO_BUILD_TESTS)
  find_package(Catch2 REQUIRED)
  include(Catch)
  enable_testing()
  add_executable(glsl_twin_tests tests/test_glsl_twin.cpp tests/test_glsl_equivalence.cpp)
  target_link_libraries(glsl_twin_tests PRIVATE ssao_glsl_twin ssao::scenes ssao_catch_main
                                                ssao_build_flags)
  get_filename_component(SSAO_SHARED_DIR ${PROJECT_SOURCE_DIR}/../shared ABSOLUTE)
  target_compile_definitions(glsl_twin_tests PRIVATE SSAO_SHARED_DIR="${SSAO_SHARED_DIR}")
  catch_discover_tests(glsl_twin_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()
