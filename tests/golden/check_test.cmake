# ctest tool.check: `ssao render --check` against a golden it generated itself, then against
# perturbed goldens, bit-exact and with a tolerance. Arguments: SSAO (the tool), GOLDEN
# (ssao_golden, for its --perturb and --pixel helpers), VIEW, WORK (a scratch folder).
include(${CMAKE_CURRENT_LIST_DIR}/test_helpers.cmake)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(render ${SSAO} render ${VIEW} --width 96 --height 64 --samples 8 --radius 0.2 --bias 0.02
           --falloff 1 --noise 4 --seed 1 --blur box --blur-size 4)

# The golden, then the same render checked against it: every buffer bit-identical.
run(EXPECT 0 COMMAND ${render} --out ${WORK}/gen)
run(EXPECT 0 COMMAND ${render} --out ${WORK}/same --check ${WORK}/gen --threads 3 --simd scalar)
expect_text("check depth: matches" "check normal: matches" "check ao_raw: matches"
            "check ao: matches" "check: passed, 4 of 4")

# No golden file at all: a failure, not a silent pass.
run(EXPECT 4 COMMAND ${render} --out ${WORK}/none --check ${WORK}/missing)
expect_text("no golden file")
# The golden would be overwritten by the render: refused before anything is written.
run(EXPECT 1 COMMAND ${render} --out ${WORK}/gen --check ${WORK}/gen)
expect_text("the render would overwrite")
run(EXPECT 1 COMMAND ${render} --out ${WORK}/x --tolerance 0.1)
expect_text("--tolerance needs --check")

# One AO value perturbed by 0.001 at image pixel (7, 5): only that golden exists, so only the
# AO is compared; the mismatch names the pixel and the difference, and leaves a diff image.
run(EXPECT 0 COMMAND ${GOLDEN} --perturb ${WORK}/gen.ao.exr ${WORK}/bad.ao.exr 7 5 0.001)
run(EXPECT 4 COMMAND ${render} --out ${WORK}/b --check ${WORK}/bad)
expect_text("check ao: MISMATCH" "1 of 6144 values differ" "first differing pixel (7, 5)"
            "largest difference 0.00100" "at (7, 5)" "b.ao.diff.exr" "check depth: no"
            "FAILED, 1 of 1 compared")
expect_file(${WORK}/b.ao.diff.exr)
run(EXPECT 0 COMMAND ${GOLDEN} --pixel ${WORK}/b.ao.diff.exr 7 5)
if(NOT RUN_OUTPUT MATCHES "^0\\.00099[0-9]*\n$|^0\\.00100[0-9]*\n$")
  message(FATAL_ERROR "difference image at (7, 5) is ${RUN_OUTPUT}, not 0.001")
endif()
run(EXPECT 0 COMMAND ${GOLDEN} --pixel ${WORK}/b.ao.diff.exr 6 5)
if(NOT RUN_OUTPUT STREQUAL "0\n")
  message(FATAL_ERROR "difference image at (6, 5) is ${RUN_OUTPUT}, not 0")
endif()

# With a tolerance (ImageBufAlgo::compare): above the perturbation passes and removes the stale
# difference image; below it fails.
run(EXPECT 0 COMMAND ${render} --out ${WORK}/b --check ${WORK}/bad --tolerance 0.002)
expect_text("check ao: matches" "within tolerance 0.002" "at (7, 5)")
if(EXISTS ${WORK}/b.ao.diff.exr)
  message(FATAL_ERROR "a stale b.ao.diff.exr survived a passing check")
endif()
run(EXPECT 4 COMMAND ${render} --out ${WORK}/b --check ${WORK}/bad --tolerance 0.0005)
expect_text("1 pixel(s) beyond tolerance 0.0005" "at (7, 5)")
expect_file(${WORK}/b.ao.diff.exr)

# A golden of another size: a mismatch that says so.
run(EXPECT 4 COMMAND ${SSAO} render ${VIEW} --width 97 --height 64 --samples 8 --radius 0.2
                     --out ${WORK}/wide --check ${WORK}/gen)
expect_text("golden is 96x64, 1 channel, the render is 97x64")

# A normal golden perturbed in its first channel: the channel is named.
run(EXPECT 0 COMMAND ${GOLDEN} --perturb ${WORK}/gen.normal.exr ${WORK}/badn.normal.exr 40 30 0.5)
run(EXPECT 4 COMMAND ${render} --out ${WORK}/n --check ${WORK}/badn)
expect_text("first differing pixel (40, 30) channel x")
