# An example project that uses an INSTALLED ssao package, as a user's would:
#
#   cmake --install build --prefix /tmp/ssao
#   cmake -S tests/consumer -B build-consumer -DCMAKE_PREFIX_PATH=/tmp/ssao
#   cmake --build build-consumer && ctest --test-dir build-consumer
#
# It links a small program against the in-memory API (ssao::ssao) and adds golden-image tests of
# the installed `ssao render --check` through ssao_add_golden_test() (cmake/ssaoGolden.cmake).
# scripts/test.sh runs exactly this. Update the goldens deliberately with
#   cmake --build build-consumer --target ssao_golden_update
# (scripts/update-golden.sh does it together with the project's own goldens).
cmake_minimum_required(VERSION 3.21)
project(ssao_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(ssao 0.1 REQUIRED)
message(STATUS "ssao ${ssao_VERSION}: ${ssao_DIR}, tool ${SSAO_EXECUTABLE}")

# The in-memory API: render, hash, compare with the goldens the tool wrote. OpenImageIO (which
# the package already requires) reads the EXR files.
add_executable(consumer_render render.cpp)
target_compile_options(consumer_render PRIVATE -Wall -Wextra)
target_link_libraries(consumer_render PRIVATE ssao::ssao ssao::scenes PkgConfig::OIIO)

enable_testing()

# Every SSAO parameter pinned (render.cpp pins the same values): the tool's defaults may change.
set(ball_args --width 128 --height 72 --samples 16 --radius 0.3 --bias 0.02 --falloff 1
              --noise 4 --seed 1 --blur box --blur-size 4)

# Bit-exact: depth, normal, raw AO and blurred AO must equal golden/ball.*.exr in every bit.
ssao_add_golden_test(NAME consumer.ball VIEW scenes/ball.scene GOLDEN golden/ball
                     ARGS ${ball_args})
# The same with a tolerance (ImageBufAlgo::compare), and on another SIMD path and thread count.
ssao_add_golden_test(NAME consumer.ball_tolerance VIEW scenes/ball.scene GOLDEN golden/ball
                     TOLERANCE 1e-6 ARGS ${ball_args} --simd scalar --threads 3)

add_test(NAME consumer.api
         COMMAND consumer_render ${CMAKE_CURRENT_SOURCE_DIR}/scenes/ball.scene
                 ${CMAKE_CURRENT_SOURCE_DIR}/golden/ball)
# The bundled data is installed too: render the default scene with the installed tool.
add_test(NAME consumer.default_scene
         COMMAND ${SSAO_EXECUTABLE} render ${SSAO_DATA_DIR}/default.scene --width 64 --height 36
                 --samples 4 --out ${CMAKE_CURRENT_BINARY_DIR}/default)
# The installed `ssao bench` runs its standard workload with nothing but what the package installs:
# its scenes are built into the tool (no source tree, no shared meshes).
add_test(NAME consumer.bench COMMAND ${SSAO_EXECUTABLE} bench --quick
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(consumer.bench PROPERTIES ENVIRONMENT "SSAO_SHARED_DIR=")
