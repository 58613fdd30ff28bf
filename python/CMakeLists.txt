# The Python module `ssao` (pybind11 over the in-memory API; README, "Python"). Built into
# build/python/ssao/ next to its pure-Python files, so that PYTHONPATH=build/python imports it;
# installed to <prefix>/lib/python3.X/dist-packages/ssao, where Debian's python3 looks under
# /usr/local.
#
# SSAO_BUILD_PYTHON: AUTO (the default) builds it when pybind11, the Python headers and NumPy are
# found, ON requires them, OFF skips it. The interpreter is Debian's /usr/bin/python3 when it exists
# (its python3-numpy and python3-pybind11 packages), so that another python3 first on PATH
# (pyenv, a venv) does not decide the ABI; -DPython3_EXECUTABLE=... picks another.

if(SSAO_BUILD_PYTHON STREQUAL "OFF")
  return()
endif()
set(_ssao_py_required)
if(SSAO_BUILD_PYTHON STREQUAL "ON")
  set(_ssao_py_required REQUIRED)
endif()

if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The interpreter the ssao module is for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module ${_ssao_py_required})
if(Python3_FOUND)
  find_package(pybind11 2.10 CONFIG ${_ssao_py_required})
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy"
                  RESULT_VARIABLE _ssao_numpy_rc OUTPUT_QUIET ERROR_QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND OR NOT _ssao_numpy_rc EQUAL 0)
  if(_ssao_py_required)
    message(FATAL_ERROR "SSAO_BUILD_PYTHON=ON: NumPy not importable by ${Python3_EXECUTABLE}")
  endif()
  message(STATUS "Python module ssao: skipped (needs pybind11-dev, python3-dev, python3-numpy)")
  return()
endif()
message(STATUS "Python module ssao: for ${Python3_EXECUTABLE} (${Python3_VERSION})")

# For scripts/sanitize.sh: whether the module is configured, and for which interpreter.
set(SSAO_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "the module's interpreter")
# Python's own layout (not the multiarch libdir): /usr/local/lib/python3.11/dist-packages is on
# Debian's sys.path.
set(SSAO_PYTHON_INSTALL_DIR lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages
    CACHE STRING "Where cmake --install puts the ssao package (relative: under the prefix)")

# NO_EXTRAS: no LTO or stripping; the module is compiled with the project's flags like the rest.
pybind11_add_module(ssao_python MODULE NO_EXTRAS src/module.cpp src/arrays.cpp src/mesh.cpp
                    src/camera.cpp src/frame.cpp src/golden.cpp src/bench_hooks.cpp)
set_target_properties(ssao_python PROPERTIES OUTPUT_NAME _ssao
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/ssao)
target_link_libraries(ssao_python PRIVATE ssao_io ssao_options ssao::ssao ssao::scenes
                                          ssao_build_flags)
if(SSAO_SANITIZE)
  # The sanitizer build (scripts/sanitize.sh): at its -O2 -g, ASan + UBSan on pybind11's templates
  # take two minutes per file here, at -O1 -g1 under one. The glue stays instrumented and its
  # reports keep file:line; the library it calls keeps the build's flags.
  target_compile_options(ssao_python PRIVATE -O1 -g1)
endif()

# The pure-Python parts, copied next to the extension (configure_file re-copies on change).
set(_ssao_py_files __init__.py testing.py)
foreach(_f ${_ssao_py_files})
  configure_file(ssao/${_f} ${CMAKE_CURRENT_BINARY_DIR}/ssao/${_f} COPYONLY)
endforeach()

install(TARGETS ssao_python LIBRARY DESTINATION ${SSAO_PYTHON_INSTALL_DIR}/ssao)
list(TRANSFORM _ssao_py_files PREPEND ssao/)
install(FILES ${_ssao_py_files} DESTINATION ${SSAO_PYTHON_INSTALL_DIR}/ssao)

if(SSAO_BUILD_TESTS)
  # pytest over the built module: bit equality with the tool, arrays, errors, threads, goldens.
  add_test(NAME python.pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.pytest PROPERTIES ENVIRONMENT
    "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};SSAO_CLI=$<TARGET_FILE:ssao_cli>;SSAO_TEST_OUTPUT_DIR=${CMAKE_BINARY_DIR}/tests/output/python;PYTHONDONTWRITEBYTECODE=1")
endif()
