# ssao_add_golden_test(): golden-image tests for projects that use ssao. Installed with the package
# and included by ssaoConfig.cmake, so that after find_package(ssao) a project writes
#
#   enable_testing()
#   ssao_add_golden_test(NAME ball VIEW scenes/ball.view GOLDEN golden/ball
#                        ARGS --width 160 --height 90 --samples 16 --radius 0.1
#                        [TOLERANCE 1e-6] [EXECUTABLE path-to-ssao] [NO_UPDATE])
#
# and gets a ctest NAME that runs `ssao render VIEW ARGS --check GOLDEN [--tolerance T]`:
# * VIEW is a .view or .scene file; VIEW and GOLDEN are relative to the calling folder.
# * GOLDEN is a prefix: GOLDEN.depth.exr, GOLDEN.normal.exr, GOLDEN.ao_raw.exr and GOLDEN.ao.exr
#   are compared where they exist (commit those you care about); the test fails when none does.
# * Without TOLERANCE every float32 must be bit-identical, which the library guarantees for the
#   same scene, parameters and library version on any thread count, SIMD path and compiler. With
#   TOLERANCE t a value passes when |actual - golden| <= t (OpenImageIO's ImageBufAlgo::compare).
# * ARGS are the `ssao render` options. Pin every SSAO parameter there (--samples, --radius,
#   --bias, --falloff, --noise, --seed, --blur, --blur-size, and --width/--height): the tool's
#   defaults are not part of any golden and may change.
# * The render writes <build folder>/ssao_golden_out/NAME.*; each mismatching buffer leaves
#   NAME.<buffer>.diff.exr there (|actual - golden|), and the log names the first differing pixel
#   (x, y, top row first) and the largest difference.
#
# Updating goldens is deliberate, never a side effect of a test: the target ssao_golden_update
# (or ssao_golden_update_NAME, NAME as a C identifier, for the first test of each GOLDEN) renders
# with that test's ARGS and copies the buffers over GOLDEN.*.exr (only those that exist, or all
# four when none does). Review and commit them. NO_UPDATE: no update target for this test.
#
# EXECUTABLE defaults to SSAO_EXECUTABLE, the installed `ssao` that ssaoConfig.cmake sets; in the
# ssao build tree itself pass $<TARGET_FILE:ssao_cli>.
include_guard(GLOBAL)

set(_SSAO_GOLDEN_UPDATE_SCRIPT ${CMAKE_CURRENT_LIST_FILE})

function(ssao_add_golden_test)
  cmake_parse_arguments(PARSE_ARGV 0 G "NO_UPDATE" "NAME;VIEW;GOLDEN;TOLERANCE;EXECUTABLE" "ARGS")
  if(G_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "ssao_add_golden_test: unknown arguments ${G_UNPARSED_ARGUMENTS}")
  endif()
  foreach(required NAME VIEW GOLDEN)
    if(NOT G_${required})
      message(FATAL_ERROR "ssao_add_golden_test: ${required} is required")
    endif()
  endforeach()
  if(NOT G_EXECUTABLE)
    if(NOT SSAO_EXECUTABLE)
      message(FATAL_ERROR "ssao_add_golden_test(${G_NAME}): no EXECUTABLE and no "
                          "SSAO_EXECUTABLE (find_package(ssao) sets it)")
    endif()
    set(G_EXECUTABLE ${SSAO_EXECUTABLE})
  endif()
  get_filename_component(view ${G_VIEW} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
  get_filename_component(golden ${G_GOLDEN} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/ssao_golden_out/${G_NAME})
  set(tolerance)
  if(DEFINED G_TOLERANCE AND NOT G_TOLERANCE STREQUAL "")
    set(tolerance --tolerance ${G_TOLERANCE})
  endif()
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/ssao_golden_out)
  add_test(NAME ${G_NAME}
           COMMAND ${G_EXECUTABLE} render ${view} ${G_ARGS} --out ${out} --check ${golden}
                   ${tolerance})
  set_property(TEST ${G_NAME} APPEND PROPERTY LABELS ssao_golden)

  # The deliberate update: render into the build folder, then copy over the golden files. One
  # update per golden prefix, so that two tests of one golden never write it at the same time.
  get_property(updated GLOBAL PROPERTY SSAO_GOLDEN_UPDATED_PREFIXES)
  if(G_NO_UPDATE OR golden IN_LIST updated)
    return()
  endif()
  set_property(GLOBAL APPEND PROPERTY SSAO_GOLDEN_UPDATED_PREFIXES ${golden})
  string(MAKE_C_IDENTIFIER "ssao_golden_update_${G_NAME}" target)
  # The render command goes to a generated script (file(GENERATE) evaluates an EXECUTABLE given
  # as a generator expression); each argument as a bracket argument, so nothing is re-split.
  set(command "[==[${G_EXECUTABLE}]==] render [==[${view}]==]")
  foreach(arg IN LISTS G_ARGS)
    string(APPEND command " [==[${arg}]==]")
  endforeach()
  file(GENERATE OUTPUT ${out}.update.cmake CONTENT
"set(SSAO_GOLDEN_RENDER ${command})
set(SSAO_GOLDEN_OUT [==[${out}.update]==])
set(SSAO_GOLDEN_TO [==[${golden}]==])
include([==[${_SSAO_GOLDEN_UPDATE_SCRIPT}]==])
")
  add_custom_target(${target}
    COMMAND ${CMAKE_COMMAND} -P ${out}.update.cmake
    COMMENT "Updating golden ${G_GOLDEN} of test ${G_NAME}"
    VERBATIM)
  if(NOT TARGET ssao_golden_update)
    add_custom_target(ssao_golden_update)
  endif()
  add_dependencies(ssao_golden_update ${target})
endfunction()

# Run as a script (cmake -P, through the generated NAME.update.cmake) by the update targets:
# render, check against the goldens, and copy only the buffers that differ, so that an update
# which changes no value leaves the files (whose headers carry a date) untouched.
if(CMAKE_SCRIPT_MODE_FILE AND DEFINED SSAO_GOLDEN_RENDER)
  set(_buffers depth normal ao_raw ao)
  set(_existing)
  foreach(b IN LISTS _buffers)
    if(EXISTS ${SSAO_GOLDEN_TO}.${b}.exr)
      list(APPEND _existing ${b})
    endif()
  endforeach()
  set(_check)
  if(_existing)
    set(_check --check ${SSAO_GOLDEN_TO})
  endif()
  execute_process(COMMAND ${SSAO_GOLDEN_RENDER} --out ${SSAO_GOLDEN_OUT} ${_check}
                  RESULT_VARIABLE _rc OUTPUT_QUIET)
  if(NOT _rc EQUAL 0 AND NOT (_existing AND _rc EQUAL 4))
    message(FATAL_ERROR "ssao render failed (exit ${_rc})")
  endif()
  set(_copy)
  if(NOT _existing)
    set(_copy ${_buffers}) # a new golden: all four buffers
  else()
    foreach(b IN LISTS _existing)
      if(EXISTS ${SSAO_GOLDEN_OUT}.${b}.diff.exr) # --check wrote it: this buffer changed
        list(APPEND _copy ${b})
      endif()
    endforeach()
  endif()
  get_filename_component(_dir ${SSAO_GOLDEN_TO} DIRECTORY)
  file(MAKE_DIRECTORY ${_dir})
  foreach(b IN LISTS _copy)
    file(COPY_FILE ${SSAO_GOLDEN_OUT}.${b}.exr ${SSAO_GOLDEN_TO}.${b}.exr)
    message(STATUS "updated ${SSAO_GOLDEN_TO}.${b}.exr")
  endforeach()
  if(NOT _copy)
    message(STATUS "${SSAO_GOLDEN_TO}.*.exr: unchanged")
  endif()
endif()
