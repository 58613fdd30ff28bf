# The project's own golden tests (tests/golden/README.md): the ssao_golden program, the ctests of
# the golden hashes, and the ctests of `ssao render --check` and ssao_add_golden_test().
# Added from tests/CMakeLists.txt.

add_executable(ssao_golden ssao_golden.cpp)
target_link_libraries(ssao_golden PRIVATE ssao_io ssao_options ssao::ssao ssao::scenes ssao_build_flags)
get_filename_component(SSAO_GOLDEN_SHARED_DIR ${PROJECT_SOURCE_DIR}/../shared ABSOLUTE)
target_compile_definitions(ssao_golden PRIVATE
  SSAO_SHARED_DIR="${SSAO_GOLDEN_SHARED_DIR}"
  SSAO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SSAO_GOLDEN_OUTPUT_DIR="${CMAKE_BINARY_DIR}/tests/output/golden")

# Every case once (auto kernel, all cores); every case in every cell of threads x kernels; and
# 100 renders in one process, into one reused frame, that must give the same bytes.
add_test(NAME golden.check COMMAND ssao_golden)
add_test(NAME golden.matrix COMMAND ssao_golden --matrix)
add_test(NAME golden.repeat COMMAND ssao_golden --repeat 100 --threads 3 --cases builtin_stairs)
# The suite can fail, and says where: a fault injected into one pixel must be found and named.
add_test(NAME golden.reports_faults
         COMMAND ${CMAKE_COMMAND} -DGOLDEN=$<TARGET_FILE:ssao_golden>
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/reports_faults
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/reports_faults_test.cmake)

# `ssao render --check` against a golden it generated itself, perturbed goldens, tolerances.
add_test(NAME tool.check
         COMMAND ${CMAKE_COMMAND} -DSSAO=$<TARGET_FILE:ssao_cli> -DGOLDEN=$<TARGET_FILE:ssao_golden>
                 -DVIEW=${CMAKE_CURRENT_SOURCE_DIR}/views/stairs.view
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/tool_check
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_test.cmake)

# ssao_add_golden_test() in the build tree (the consumer stage of scripts/test.sh uses it from the
# installed package): a fixture renders the golden, the function's test must then pass.
set(_golden_fn_dir ${CMAKE_CURRENT_BINARY_DIR}/golden_function)
file(MAKE_DIRECTORY ${_golden_fn_dir}) # the tool writes into existing folders only
set(_golden_fn_args --width 80 --height 48 --samples 8 --radius 0.15 --bias 0.02 --falloff 1
                    --noise 4 --seed 1 --blur depth --blur-size 4)
add_test(NAME tool.golden_function.setup
         COMMAND ssao_cli render ${CMAKE_CURRENT_SOURCE_DIR}/views/stairs.view ${_golden_fn_args}
                 --out ${_golden_fn_dir}/stairs)
set_tests_properties(tool.golden_function.setup PROPERTIES FIXTURES_SETUP golden_function)
ssao_add_golden_test(NAME tool.golden_function VIEW views/stairs.view
                     GOLDEN ${_golden_fn_dir}/stairs ARGS ${_golden_fn_args}
                     EXECUTABLE $<TARGET_FILE:ssao_cli> NO_UPDATE)
set_tests_properties(tool.golden_function PROPERTIES FIXTURES_REQUIRED golden_function)
