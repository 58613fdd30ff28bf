// The SIMD twin of spread_reference.cpp, written once against `Lanes` (simd.h) and included by
// one translation unit per ISA: L::kWidth pixels of a row at a time, the four grid pixels of each
// lane fetched by index. Where the reference skips a grid pixel or a comparison fails, the lane
// keeps its value (a select, never an added 0), so every lane's arithmetic is the reference's.
#include "path_abi.h"
#include "simd.h"

namespace ssao::detail {
namespace {

void spread_rows(const SpreadJob& j, int y0, int y1) {
    using L = Lanes;
    using F = L::F;
    using M = L::M;
    const F zero = L::zero(), one = L::set1(1.0f), half = L::set1(0.5f), two = L::set1(2.0f);
    const F last_column = L::set1(float(j.grid_width - 1));
    // Groups start at even columns, so a lane's parity is its index's: the grid centre to the
    // left of an even pixel lies 3/4 of a grid pixel away (weight 1/4), of an odd one 1/4 (weight
    // 3/4), the reference's (x & 1) ? 0.75 : 0.25.
    const F iota = L::iota();
    const M odd = L::gt(L::sub(iota, L::mul(L::floor(L::mul(iota, half)), two)), zero);
    const F wx0 = L::select(odd, L::set1(0.75f), L::set1(0.25f));
    const F wx[2] = {wx0, L::sub(one, wx0)};
    const int h = j.grid_height;
    for (int y = y0; y < y1; ++y) {
        const float* r = j.rd + size_t(y) * j.stride;
        float* o = j.out + size_t(y) * j.stride;
        const int gy0 = (y - 1) >> 1;
        const float wy0 = (y & 1) ? 0.75f : 0.25f;
        const int rows[2] = {gy0 > 0 ? gy0 : 0, gy0 + 1 < h - 1 ? gy0 + 1 : h - 1};
        const float oy[2] = {(float(y) - float(2 * rows[0]) - 0.5f) * 0.5f,
                             (float(y) - float(2 * rows[1]) - 0.5f) * 0.5f};
        const float wy[2] = {wy0, 1.0f - wy0};
        const float* surface_row[2] = {j.grid_surface + size_t(rows[0]) * j.grid_surface_stride,
                                       j.grid_surface + size_t(rows[1]) * j.grid_surface_stride};
        const float* ao_row[2] = {j.grid_ao + size_t(rows[0]) * j.grid_ao_stride,
                                  j.grid_ao + size_t(rows[1]) * j.grid_ao_stride};
        int x = 0;
        // Whole groups: the row padding holds rd 0 (background), so lanes past the width give 1,
        // as the reference writes there.
        for (; x < j.width; x += L::kWidth) {
            const F centre = L::load(r + x);
            const M foreground = L::gt(centre, zero);
            if (!L::any(foreground)) {
                L::store(o + x, one);
                continue;
            }
            const F xs = L::add(L::set1(float(x)), iota);
            const F gx0 = L::floor(L::mul(L::sub(xs, one), half)); // exact: small integers
            // max(gx0, 0) and min(gx0 + 1, w - 1) as the reference; the first also kept below w
            // for the padding lanes (for pixels inside the width it already is).
            F c0 = L::select(L::lt(gx0, zero), zero, gx0);
            c0 = L::select(L::gt(c0, last_column), last_column, c0);
            const F g1 = L::add(gx0, one);
            const F c1 = L::select(L::gt(g1, last_column), last_column, g1);
            const F cols[2] = {c0, c1};
            const F ox[2] = {L::mul(L::sub(L::sub(xs, L::mul(two, c0)), half), half),
                             L::mul(L::sub(L::sub(xs, L::mul(two, c1)), half), half)};
            const F limit = L::mul(L::set1(j.tolerance), centre);
            F sum = zero, weight = zero, best_error = zero, best_ao = one;
            M have_best = L::lt(zero, zero); // none
            for (int jy = 0; jy < 2; ++jy)
                for (int ix = 0; ix < 2; ++ix) {
                    const L::I index = L::to_int(cols[ix]);
                    F t0, t1, t2;
                    L::gather_texel3(surface_row[jy], index, t0, t1, t2);
                    const M valid = L::gt(t0, zero);
                    const F predicted =
                        L::add(L::add(t0, L::mul(t1, ox[ix])), L::mul(t2, L::set1(oy[jy])));
                    const F error = L::abs(L::sub(predicted, centre));
                    const F ao = L::gather(ao_row[jy], index, valid, one);
                    const F w = L::mul(wx[ix], L::set1(wy[jy]));
                    const M mixed = L::mand(valid, L::le(error, limit));
                    sum = L::select(mixed, L::add(sum, L::mul(w, ao)), sum);
                    weight = L::select(mixed, L::add(weight, w), weight);
                    const M better =
                        L::mand(valid, L::mor(L::mnot(have_best), L::lt(error, best_error)));
                    best_error = L::select(better, error, best_error);
                    best_ao = L::select(better, ao, best_ao);
                    have_best = L::mor(have_best, valid);
                }
            const F mixed_ao = L::select(L::gt(weight, zero), L::div(sum, weight), best_ao);
            L::store(o + x, L::select(foreground, mixed_ao, one));
        }
        for (size_t p = size_t(x); p < j.stride; ++p) o[p] = 1.0f;
    }
}

} // namespace
} // namespace ssao::detail
