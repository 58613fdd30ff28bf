// The bit-exact image comparison behind every golden test (tool/include/ssao/tool/golden_check.h):
// what counts as a difference, where the first one is (image coordinates, top row first) and how
// large the largest is. The golden suite itself is tests/golden/ (ssao_golden, run by ctest as
// golden.*).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>

#include "ssao/ao/pipeline.h"
#include "ssao/scenes/scene.h"
#include "ssao/tool/golden_check.h"

using namespace ssao;
using golden::compare_images;
using golden::ImageDiff;

namespace {

FloatPlane ramp(int w, int h) {
    FloatPlane p(w, h, 0.0f);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) p.at(x, y) = 0.25f * float(x) + float(y);
    return p;
}

FloatPlane copy(const FloatPlane& p) {
    FloatPlane c(p.width(), p.height(), 0.0f);
    for (int y = 0; y < p.height(); ++y)
        for (int x = 0; x < p.width(); ++x) c.at(x, y) = p.at(x, y);
    return c;
}

void flip_last_bit(float& v) {
    uint32_t b;
    std::memcpy(&b, &v, 4);
    b ^= 1u;
    std::memcpy(&v, &b, 4);
}

} // namespace

TEST_CASE("golden compare: identical images", "[golden]") {
    const FloatPlane a = ramp(7, 5), b = copy(a);
    const ImageDiff d = compare_images(a, b);
    CHECK(d.equal());
    CHECK(d.values == 35);
    CHECK(d.differing == 0);
    CHECK(golden::describe(d) == "identical (35 values)");
}

TEST_CASE("golden compare: one flipped bit is found at its top-row-first pixel", "[golden]") {
    const FloatPlane a = ramp(7, 5);
    FloatPlane b = copy(a);
    flip_last_bit(b.at(3, 1)); // plane row 1 from the bottom = image row 3 of 5
    const ImageDiff d = compare_images(b, a);
    REQUIRE_FALSE(d.equal());
    CHECK(d.differing == 1);
    CHECK(d.first_x == 3);
    CHECK(d.first_y == 3);
    CHECK(d.first_actual == double(b.at(3, 1)));
    CHECK(d.first_expected == double(a.at(3, 1)));
    CHECK(d.max_difference == std::fabs(double(b.at(3, 1)) - double(a.at(3, 1))));
    CHECK(d.max_difference > 0);
    CHECK(d.max_x == 3);
    CHECK(d.max_y == 3);
    // The helper and the project hash see the same thing.
    CHECK(hash_plane(a) != hash_plane(b));
    CHECK(golden::describe(d).find("first differing pixel (3, 3)") != std::string::npos);
}

TEST_CASE("golden compare: zero signs and NaN payloads are differences of size 0", "[golden]") {
    FloatPlane a(2, 1, 0.0f), b(2, 1, 0.0f);
    b.at(0, 0) = -0.0f;
    const uint32_t quiet = 0x7fc00000u, other = 0x7fc00001u;
    std::memcpy(&a.at(1, 0), &quiet, 4);
    std::memcpy(&b.at(1, 0), &other, 4);
    const ImageDiff d = compare_images(b, a);
    CHECK(d.differing == 2);
    CHECK(d.first_x == 0);
    CHECK(d.max_difference == 0.0);
    // NaN against a number, and opposite infinities, are infinitely far apart.
    b.at(0, 0) = std::numeric_limits<float>::infinity();
    a.at(0, 0) = -std::numeric_limits<float>::infinity();
    b.at(1, 0) = 1.0f;
    const ImageDiff e = compare_images(b, a);
    CHECK(e.differing == 2);
    CHECK(std::isinf(e.max_difference));
    CHECK(e.max_x == 0); // ties keep the first in hash order
}

TEST_CASE("golden compare: hash order is rows top first, then x, then channels", "[golden]") {
    FloatPlane ax = ramp(4, 3), ay = ramp(4, 3), az = ramp(4, 3);
    FloatPlane bx = copy(ax), by = copy(ay), bz = copy(az);
    bz.at(0, 2) += 1.0f; // image (0, 0), channel z: first in hash order
    bx.at(3, 2) += 4.0f; // image (3, 0), channel x: later in the row, but the largest
    by.at(0, 0) += 2.0f; // image (0, 2): bottom row, last
    const FloatPlane* a[3] = {&ax, &ay, &az};
    const FloatPlane* b[3] = {&bx, &by, &bz};
    const ImageDiff d = compare_images(b, a, 3);
    CHECK(d.values == 36);
    CHECK(d.differing == 3);
    CHECK(d.first_x == 0);
    CHECK(d.first_y == 0);
    CHECK(d.first_channel == 2);
    CHECK(d.max_x == 3);
    CHECK(d.max_y == 0);
    CHECK(d.max_channel == 0);
    CHECK(d.max_difference == 4.0);
    CHECK(golden::describe(d).find("(0, 0) channel z") != std::string::npos);
}

TEST_CASE("golden compare: a different size never compares equal", "[golden]") {
    const FloatPlane a = ramp(4, 3), b = ramp(3, 4);
    const ImageDiff d = compare_images(a, b);
    CHECK_FALSE(d.same_shape);
    CHECK_FALSE(d.equal());
}

TEST_CASE("golden compare: primitive ids", "[golden]") {
    Plane<uint32_t> a(5, 2, 7u), b(5, 2, 7u);
    CHECK(compare_images(a, b).equal());
    b.at(4, 0) = kNoPrimitive;
    const ImageDiff d = compare_images(b, a);
    CHECK(d.differing == 1);
    CHECK(d.first_x == 4);
    CHECK(d.first_y == 1);
    CHECK(d.max_difference == double(kNoPrimitive) - 7.0);
}

TEST_CASE("golden compare: the in-memory API renders the same bits twice", "[golden]") {
    // What a user's own golden test does: render_frame, then compare (or hash_frame) every buffer.
    Scene s = default_scene();
    s.camera.width = 96;
    s.camera.height = 54;
    SsaoParams p;
    p.occlusion.radius = 1.0f;
    const Frame f1 = render_frame(s.mesh, s.camera, p, SimdPath::automatic, 3);
    Frame f2 = render_frame(s.mesh, s.camera, p, SimdPath::scalar, 1);
    CHECK(compare_images(f1.gbuffer.depth, f2.gbuffer.depth).equal());
    CHECK(compare_images(f1.gbuffer.prim_id, f2.gbuffer.prim_id).equal());
    CHECK(compare_images(f1.ao_raw, f2.ao_raw).equal());
    CHECK(compare_images(f1.ao, f2.ao).equal());
    CHECK(hash_frame(f1) == hash_frame(f2));
    flip_last_bit(f2.ao.at(10, 50));
    const ImageDiff d = compare_images(f2.ao, f1.ao);
    CHECK(d.differing == 1);
    CHECK(d.first_x == 10);
    CHECK(d.first_y == 3);
    CHECK(hash_frame(f1) != hash_frame(f2));
}
