// The one size rule of every output (spec section 6): an axis of `size` samples shown or
// resampled at `scale` gets round(size * scale) pixels or samples, halves rounded up.
// render_size, warp_size and resize_size all take it from here; so do the bindings, the
// command line and the plugin, through them.
#pragma once

#include <limits>
#include <string>

namespace bixels {

// The longest output axis: every supersample index of it (at most 64 per pixel) fits an int.
inline constexpr int kMaxOutputSide = std::numeric_limits<int>::max() / 64;

// round(size * scale), halves up. Throws bixels::Error naming `operation` (and `axis`, "x"
// or "y", when not empty) for a scale that is not positive and finite, an output with no
// pixels or one longer than kMaxOutputSide.
int scaled_size(int size, double scale, const std::string& operation, const std::string& axis = "");

}  // namespace bixels
