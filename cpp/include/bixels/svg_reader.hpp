// Reading boundaries from SVG drawings: the one SVG reader, behind bixels.svg.read_svg in
// Python and bixel:boundaries in the OpenImageIO plugin. Convention: SVG user units are
// the image's pixels, pixel (i, j) covering [i, i+1] x [j, j+1], so SVG point (u, v) is
// sample point (u - 0.5, v - 0.5); the drawing's canvas (width x height, else its viewBox)
// is fitted to the image unless an explicit scale is given. Curves are flattened within
// kSvgChordTolerance pixel; drawings over the work limits (SvgLimits) are refused.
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
// Work limits: drawings beyond them are refused with an error naming the limit that was
// exceeded, rather than left to exhaust memory and time. The defaults take drawings of
// tens of thousands of shapes; raise them to read larger ones (a point costs a few hundred
// bytes on its way to codes).
struct SvgLimits {
    // Points as written, counted before SVG++ reads the drawing: each path command's
    // points (one for a move, line, H, V or arc, two for Q and S, three for C), repeats
    // after one command letter included, a closepath as one, and each pair in a points
    // list; <use> copies count again. Then the points the shapes flatten to.
    std::size_t max_points = 2'000'000;
    // Shape elements (path, polyline, polygon, line, rect, circle, ellipse), <use> copies
    // included; elements of any kind may number ten times this.
    std::size_t max_shapes = 40'000;
};
inline constexpr int kSvgMaxDepth = 200;  // elements nested deeper are refused
inline constexpr std::size_t kSvgMaxBytes = 256u << 20;  // larger files are refused before reading

// The boundaries drawn in the SVG file at `path`, in sample coordinates of a width x height
// image. Closed shapes repeat their first point. scale: image pixels per SVG pixel; by
// default the canvas fits the image. Throws FileError when the file cannot be read (or is
// not a regular file), Error (naming the file, and the element and its line where there is
// one) when it is not an SVG this can read, has no boundaries, or exceeds a limit.
std::vector<Polyline> read_svg(const std::string& path, int width, int height,
                               std::optional<double> scale = std::nullopt, const SvgLimits& limits = {});

}  // namespace bixels
