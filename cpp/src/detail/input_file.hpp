// The input and output files' shared words for what a path is when not a regular file.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "bixels/input_file.hpp"

namespace bixels::detail {

using bixels::input_file_problem;  // the public check (bixels/input_file.hpp)

// What a file of this st_mode is when not a regular file, as above ("it is a folder", ...);
// outputs are refused the same way (AtomicFile).
std::string not_a_regular_file(unsigned mode);

}  // namespace bixels::detail
