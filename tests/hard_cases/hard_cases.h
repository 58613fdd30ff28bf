// The hard-case suite: every case, in the order docs/hard-cases.md lists them. The measuring code
// is shared by the test suite (tests/test_hard_cases.cpp asserts each Check) and by the program
// that writes docs/hard-cases.md (tests/hard_cases/main.cpp).
#pragma once

#include "common.h"
#include "depth.h"
#include "geometry.h"
#include "normals.h"
#include "sizes.h"
#include "ssao_cases.h"

namespace ssao::hard {

struct Entry {
    const char* id;
    Case (*measure)();
};

inline const std::vector<Entry>& all_cases() {
    static const std::vector<Entry> cases = {
        {"near-plane", near_plane},
        {"w-near-zero", w_near_zero},
        {"huge-triangles", huge_triangles},
        {"far-from-origin", far_from_origin},
        {"slivers", slivers},
        {"million-subpixel", million_subpixel},
        {"degenerate", degenerate},
        {"watertight", watertight},
        {"corner-normals", corner_normals},
        {"depth-reconstruction", depth_reconstruction},
        {"depth-precision-ao", depth_precision_ao},
        {"far-plane-vanish", far_plane_vanish},
        {"reversed-z", reversed_z},
        {"ssao-grazing", grazing},
        {"ssao-halo", halo},
        {"ssao-screen-edges", screen_edges},
        {"ssao-background", background},
        {"ssao-thin-occluders", thin_occluders},
        {"ssao-w-near-zero", samples_near_eye},
        {"ssao-horizon-ties", horizon_ties},
        {"sizes-odd", odd_sizes},
        {"sizes-8k", size_8k},
    };
    return cases;
}

inline Case run_case(const Entry& e) {
    const auto t0 = std::chrono::steady_clock::now();
    Case c = e.measure();
    c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return c;
}

} // namespace ssao::hard
