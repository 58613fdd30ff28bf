# Helpers of the golden suite's ctest scripts (cmake -P): run a command, require its exit status
# and the text its output must contain.

# run(EXPECT rc COMMAND ...): runs the command, fails the test unless it exits with `rc` (or any
# non-zero status for EXPECT nonzero); the combined output is left in RUN_OUTPUT.
function(run)
  cmake_parse_arguments(PARSE_ARGV 0 R "" "EXPECT" "COMMAND")
  execute_process(COMMAND ${R_COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(all "${out}${err}")
  string(REPLACE ";" " " shown "${R_COMMAND}")
  if((R_EXPECT STREQUAL "nonzero" AND rc EQUAL 0) OR
     (NOT R_EXPECT STREQUAL "nonzero" AND NOT rc EQUAL R_EXPECT))
    message(FATAL_ERROR "expected exit status ${R_EXPECT}, got ${rc}: ${shown}\n${all}")
  endif()
  message(STATUS "ok (exit ${rc}): ${shown}")
  set(RUN_OUTPUT "${all}" PARENT_SCOPE)
endfunction()

# expect_text(text...): every text must occur in RUN_OUTPUT.
macro(expect_text)
  foreach(_want ${ARGN})
    string(FIND "${RUN_OUTPUT}" "${_want}" _at)
    if(_at EQUAL -1)
      message(FATAL_ERROR "output lacks '${_want}':\n${RUN_OUTPUT}")
    endif()
  endforeach()
endmacro()

macro(expect_file path)
  if(NOT EXISTS "${path}")
    message(FATAL_ERROR "missing ${path}")
  endif()
endmacro()
