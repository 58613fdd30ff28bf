// The scalar path: the references themselves.
#include "path_abi.h"

namespace ssao::detail {
extern const PathFunctions kScalarFunctions = {seed_rows_reference,  horizon_rows_reference,
                                               blur_h_reference,     blur_v_reference,
                                               blur_plane_reference, spread_rows_reference};
} // namespace ssao::detail
