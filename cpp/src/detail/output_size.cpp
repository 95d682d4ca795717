#include "bixels/output_size.hpp"

#include <cmath>

#include "bixels/error.hpp"

namespace bixels {

int scaled_size(int size, double scale, const std::string& operation, const std::string& axis) {
    const std::string name = operation + " scale" + (axis.empty() ? "" : " " + axis);
    if (!(scale > 0.0) || !std::isfinite(scale))
        throw Error(name + " must be positive and finite, got " + std::to_string(scale));
    const double n = std::floor(double(size) * scale + 0.5);
    if (n < 1)
        throw Error(name + " " + std::to_string(scale) + " leaves no output pixels for " + std::to_string(size) +
                    " samples" + (axis.empty() ? "" : " along " + axis));
    if (n > kMaxOutputSide)
        throw Error(name + " " + std::to_string(scale) + " gives an output too large to address (" +
                    std::to_string(n) + " along " + (axis.empty() ? "an axis" : axis) + ")");
    return int(n);
}

}  // namespace bixels
