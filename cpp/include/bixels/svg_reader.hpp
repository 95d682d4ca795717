// Reading boundaries from SVG drawings: the one SVG reader, behind bixels.svg.read_svg in
// Python and bixel:boundaries in the OpenImageIO plugin. Convention: SVG user units are
// the image's pixels, pixel (i, j) covering [i, i+1] x [j, j+1], so SVG point (u, v) is
// sample point (u - 0.5, v - 0.5); the drawing's canvas (width x height, else its viewBox)
// is fitted to the image unless an explicit scale is given. Curves are flattened within
// kSvgChordTolerance pixel; drawings over the work limits are refused.
//
// Built when SVG++ (Debian libsvgpp-dev) and libxml2 are found, defining BIXELS_HAS_SVG_READER;
// required for the Python module, optional for C++-only builds.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "bixels/polyline.hpp"

namespace bixels {

// Largest distance between a curve and the chords that replace it, in image pixels.
inline constexpr double kSvgChordTolerance = 0.02;
// Work limits: larger drawings are refused with an error saying so, rather than exhausting
// memory and time.
inline constexpr std::size_t kSvgMaxPoints = 2'000'000;
inline constexpr std::size_t kSvgMaxCommands = 200'000;
inline constexpr std::size_t kSvgMaxShapes = 40'000;
inline constexpr int kSvgMaxDepth = 200;
inline constexpr std::size_t kSvgMaxBytes = 256u << 20;  // refused before reading

// The boundaries drawn in the SVG file at `path`, in sample coordinates of a width x height
// image. Closed shapes repeat their first point. scale: image pixels per SVG pixel; by
// default the canvas fits the image. Throws FileError when the file cannot be read, Error
// (naming the file, and the element and its line where there is one) when it is not an
// SVG this can read or has no boundaries.
std::vector<Polyline> read_svg(const std::string& path, int width, int height,
                               std::optional<double> scale = std::nullopt);

}  // namespace bixels
