# ssao_options: the command line of every tool (ssao, ssao_gl, ssao_golden) on CLI11: the one table
# of the AO parameters (include/ssao/options/ao_options.h) and the options the tools share
# (include/ssao/options/cli.h).
add_library(ssao_options STATIC src/cli.cpp src/ao_options.cpp)
target_include_directories(ssao_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ssao_options PUBLIC ssao::ssao CLI11::CLI11 PRIVATE ssao_build_flags)
