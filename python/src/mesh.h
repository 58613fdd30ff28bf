// The object behind ssao.Mesh: a mesh, immutable once made (its arrays are read-only views), and
// its default AO radius, computed on the first render that needs it (it walks every triangle).
#pragma once

#include <optional>

#include "ssao/ao/pipeline.h"

namespace ssao::python {

struct PyMesh {
    Mesh mesh;
    std::optional<float> default_radius_cache;

    float default_radius() {
        if (!default_radius_cache) default_radius_cache = ssao::default_radius(mesh);
        return *default_radius_cache;
    }
};

} // namespace ssao::python
