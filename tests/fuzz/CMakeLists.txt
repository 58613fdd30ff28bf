# libFuzzer targets (clang only): configure with scripts/fuzz.sh, which builds the whole project
# with -fsanitize=fuzzer-no-link,address,undefined so that our libraries carry coverage
# instrumentation, and links these two with -fsanitize=fuzzer.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SSAO_BUILD_FUZZERS needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
if(NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
  message(WARNING "CMAKE_CXX_FLAGS lacks -fsanitize=fuzzer-no-link: the libraries will have no "
                  "coverage feedback (use scripts/fuzz.sh)")
endif()
foreach(target fuzz_loaders fuzz_raster)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE ssao::ssao ssao::raster ssao::scenes ssao_build_flags)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
