# ctest golden.reports_faults: the golden suite fails on any difference and says where.
# Arguments: GOLDEN (the ssao_golden program), WORK (a scratch folder).
include(${CMAKE_CURRENT_LIST_DIR}/test_helpers.cmake)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

# 1. One flipped bit in one raw AO value of the fast cell: found against the reference cell,
# named at its pixel (top row first), with the actual and difference images written.
run(EXPECT 1 COMMAND ${GOLDEN} --cases builtin_stairs --threads 2 --simd auto
                     --inject-fault 7,5 --output-dir ${WORK}/fault)
expect_text("MISMATCH builtin_stairs ao_raw" "1 of 62271 values differ"
            "first differing pixel (7, 5)" "largest difference" "at (7, 5)" "FAILED")
file(GLOB diffs ${WORK}/fault/builtin_stairs.*-t2.ao_raw.diff.exr)
file(GLOB actual ${WORK}/fault/builtin_stairs.*-t2.ao_raw.actual.exr)
file(GLOB pictures ${WORK}/fault/builtin_stairs.*-t2.ao_raw.actual.png)
if(NOT diffs OR NOT actual OR NOT pictures)
  message(FATAL_ERROR "no actual/difference images in ${WORK}/fault")
endif()
# The difference image (ImageBufAlgo::absdiff) is nonzero exactly there.
run(EXPECT 0 COMMAND ${GOLDEN} --pixel ${diffs} 7 5)
if(RUN_OUTPUT STREQUAL "0\n")
  message(FATAL_ERROR "difference image is 0 at the fault")
endif()
run(EXPECT 0 COMMAND ${GOLDEN} --pixel ${diffs} 8 5)
if(NOT RUN_OUTPUT STREQUAL "0\n")
  message(FATAL_ERROR "difference image is ${RUN_OUTPUT} next to the fault")
endif()

# 2. An expectation that differs in one hash (the output "changed"): a failure, with the actual
# image written and the preview comparison reported; the same for the primitive ids, which have
# no preview (the report must still finish: exit 1, not an error).
file(COPY ${CMAKE_CURRENT_LIST_DIR}/expected.txt ${CMAKE_CURRENT_LIST_DIR}/png
     DESTINATION ${WORK}/golden)
file(READ ${WORK}/golden/expected.txt text)
string(REGEX REPLACE "(case teapot[^\n]*\n([^\n]+\n)*  ao_box   )[0-9a-f]+" "\\10123456789abcdef"
       changed "${text}")
string(REGEX REPLACE "(case teapot[^\n]*\n([^\n]+\n)*  prim_id  )[0-9a-f]+" "\\1fedcba9876543210"
       changed "${changed}")
if(NOT changed MATCHES "0123456789abcdef" OR NOT changed MATCHES "fedcba9876543210")
  message(FATAL_ERROR "could not alter the teapot ao_box and prim_id hashes")
endif()
file(WRITE ${WORK}/golden/expected.txt "${changed}")
run(EXPECT 1 COMMAND ${GOLDEN} --cases teapot --golden-dir ${WORK}/golden
                     --output-dir ${WORK}/changed)
expect_text("MISMATCH teapot ao_box" "expected 0123456789abcdef" "no exact expected buffer"
            "preview" "MISMATCH teapot prim_id" "expected fedcba9876543210" "FAIL teapot")
file(GLOB actual ${WORK}/changed/teapot.*.ao_box.actual.exr)
file(GLOB actual_ids ${WORK}/changed/teapot.*.prim_id.actual.exr)
if(NOT actual OR NOT actual_ids)
  message(FATAL_ERROR "no actual images in ${WORK}/changed")
endif()

# 3. A pinned parameter that no longer matches the file: stale expectations fail.
string(REPLACE "seed=11 " "seed=12 " stale "${text}")
file(WRITE ${WORK}/golden/expected.txt "${stale}")
run(EXPECT 1 COMMAND ${GOLDEN} --cases teapot --golden-dir ${WORK}/golden)
expect_text("the pinned inputs changed")
