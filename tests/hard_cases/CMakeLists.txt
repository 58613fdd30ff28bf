# The hard-case suite's report: a program that runs the measurements of tests/hard_cases/*.h (the
# same ones tests/test_hard_cases.cpp asserts) and writes docs/hard-cases.md.
#   cmake --build build --target hard_cases_doc
add_executable(ssao_hard_cases main.cpp)
target_link_libraries(ssao_hard_cases PRIVATE ssao::ssao ssao::raster ssao::scenes ssao_build_flags)
target_compile_definitions(ssao_hard_cases PRIVATE SSAO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                   SSAO_TOOL_PATH="$<TARGET_FILE:ssao_cli>")
add_dependencies(ssao_hard_cases ssao_cli)
# The test suite runs the tool too (tests/test_bad_input.cpp, the 8K case): build it with them.
add_dependencies(ssao_tests ssao_cli)
add_custom_target(hard_cases_doc
  COMMAND ssao_hard_cases ${PROJECT_SOURCE_DIR}/docs/hard-cases.md
  DEPENDS ssao_hard_cases
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  COMMENT "Running the hard-case suite, writing docs/hard-cases.md"
  VERBATIM)
