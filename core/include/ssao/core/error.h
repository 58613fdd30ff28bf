// The one exception type of the project.
#pragma once

#include <stdexcept>

namespace ssao {

// Every error a user can cause (bad file, bad parameter) is reported as this, with a message that
// names the file, line or parameter at fault.
struct Error : std::runtime_error {
    using std::runtime_error::runtime_error;
};

} // namespace ssao
