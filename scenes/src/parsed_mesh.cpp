#include <algorithm>
#include <unordered_set>

#include "mesh_parsers.h"

namespace ssao::detail {

namespace {
// Polygons up to this size use the quadratic scan; longer ones (rare, but a hostile file can have
// millions of corners in one face) a hash set, so that the time stays linear.
constexpr size_t kSmallPolygon = 32;
} // namespace

bool has_repeated(const uint32_t* indices, size_t n) {
    if (n <= kSmallPolygon) {
        for (size_t i = 0; i < n; ++i)
            for (size_t j = i + 1; j < n; ++j)
                if (indices[i] == indices[j]) return true;
        return false;
    }
    std::unordered_set<uint32_t> seen;
    seen.reserve(n);
    for (size_t i = 0; i < n; ++i)
        if (!seen.insert(indices[i]).second) return true;
    return false;
}

void remove_repeated(std::vector<uint32_t>& v, size_t first, std::vector<uint32_t>* parallel) {
    const size_t n = v.size() - first;
    if (!has_repeated(v.data() + first, n)) return;
    std::unordered_set<uint32_t> seen;
    seen.reserve(n);
    size_t out = first;
    for (size_t i = first; i < v.size(); ++i)
        if (seen.insert(v[i]).second) {
            if (parallel) (*parallel)[out] = (*parallel)[i];
            v[out++] = v[i];
        }
    v.resize(out);
    if (parallel) parallel->resize(out);
}

} // namespace ssao::detail
