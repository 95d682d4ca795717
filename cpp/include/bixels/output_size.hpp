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

// A size in bytes as people read it: "512 bytes", "3.2 MiB", "147.0 GiB".
std::string bytes_text(double bytes);

// The memory an output may take: the machine's physical memory, or the process's
// address-space limit (RLIMIT_AS) where that is lower.
double memory_limit_bytes();
// Throws bixels::Error, before anything is allocated, when `bytes` for `what` ("render output
// 40000 x 40000 x 3") exceed memory_limit_bytes(): one line saying both sizes.
void check_fits_in_memory(double bytes, const std::string& what);
// check_fits_in_memory for an operation's width x height x channels float output:
// "<operation> output W x H x C needs ...".
void check_output_fits(int width, int height, int channels, const std::string& operation);
// Throws bixels::FileError when the file system holding `path` (its folder) has fewer than
// `bytes` free for `what`.
void check_fits_on_disk(const std::string& path, double bytes, const std::string& what);

}  // namespace bixels
