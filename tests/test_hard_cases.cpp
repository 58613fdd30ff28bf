// The hard-case suite (tests/hard_cases/*.h): each case measures its figures and every figure
// must stay within the bound that docs/hard-cases.md reports (that page is written by
// tests/hard_cases/main.cpp from the same measuring code). Tag [hard]; the 8K case is also
// [heavy] (about a minute and 1.3 GB, more under AddressSanitizer).
#include <catch2/catch.hpp>

#include "hard_cases/hard_cases.h"

namespace {

void check_case(ssao::hard::Case (*measure)()) {
    const ssao::hard::Case c = measure();
    INFO(c.title);
    for (const ssao::hard::Check& k : c.checks) {
        INFO(k.what << ": measured " << ssao::hard::fmt(k.value) << ", bound " << k.op << " "
                    << ssao::hard::fmt(k.bound));
        CHECK(k.ok());
    }
}

} // namespace

using namespace ssao::hard;

TEST_CASE("hard: triangles crossing the near plane", "[hard][raster]") {
    check_case(near_plane);
}
TEST_CASE("hard: vertices at w near 0 and behind the eye", "[hard][raster]") {
    check_case(w_near_zero);
}
TEST_CASE("hard: huge triangles", "[hard][raster]") {
    check_case(huge_triangles);
}
TEST_CASE("hard: coordinates up to 1e6 from the origin", "[hard][raster]") {
    check_case(far_from_origin);
}
TEST_CASE("hard: sliver triangles", "[hard][raster]") {
    check_case(slivers);
}
TEST_CASE("hard: a million sub-pixel triangles", "[hard][raster]") {
    check_case(million_subpixel);
}
TEST_CASE("hard: zero-area and repeated-vertex triangles", "[hard][raster]") {
    check_case(degenerate);
}
TEST_CASE("hard: watertight under 1000 random rotations", "[hard][raster]") {
    check_case(watertight);
}
TEST_CASE("hard: per-corner normals that disagree", "[hard][raster]") {
    check_case(corner_normals);
}
TEST_CASE("hard: depth reconstruction for far/near 1e2 .. 1e7", "[hard][depth]") {
    check_case(depth_reconstruction);
}
TEST_CASE("hard: depth precision and AO", "[hard][depth]") {
    check_case(depth_precision_ao);
}
TEST_CASE("hard: geometry near the far plane vanishes", "[hard][depth]") {
    check_case(far_plane_vanish);
}
TEST_CASE("hard: GL depth against reversed-Z", "[hard][depth]") {
    check_case(reversed_z);
}
TEST_CASE("hard: SSAO at grazing angles 0..89", "[hard][ssao]") {
    check_case(grazing);
}
TEST_CASE("hard: SSAO halo at depth discontinuities", "[hard][ssao]") {
    check_case(halo);
}
TEST_CASE("hard: SSAO at screen edges", "[hard][ssao]") {
    check_case(screen_edges);
}
TEST_CASE("hard: SSAO background pixels", "[hard][ssao]") {
    check_case(background);
}
TEST_CASE("hard: SSAO thin occluders", "[hard][ssao]") {
    check_case(thin_occluders);
}
TEST_CASE("hard: SSAO samples with w near 0", "[hard][ssao]") {
    check_case(samples_near_eye);
}
TEST_CASE("hard: horizon method with every step on the tangent plane at bias 0", "[hard][ssao]") {
    check_case(horizon_ties);
}
TEST_CASE("hard: 1x1, 1xN, Nx1 and odd widths", "[hard][sizes]") {
    check_case(odd_sizes);
}
TEST_CASE("hard: 7680x4320 memory budget", "[hard][sizes][heavy]") {
    check_case(size_8k);
}
