# The overhead benchmark of the Python module (python/bench/overhead.py): a second extension
# module that times the C++ render_frame on the same Mesh and Camera objects, in the same process.
pybind11_add_module(ssao_bench_native MODULE NO_EXTRAS native_timer.cpp)
set_target_properties(ssao_bench_native PROPERTIES OUTPUT_NAME _ssao_bench
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(ssao_bench_native PRIVATE ssao_options ssao::ssao ssao::scenes
                                                ssao_build_flags)
