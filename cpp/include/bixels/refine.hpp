// Refining boundary positions against the pixels (the problem the paper's section 6 left
// open): for fixed boundaries make solves the samples exactly, D(S) = P, so a misplaced
// boundary costs nothing at scale 1 and shows only when enlarged (the samples ring to make
// up for it). Refinement therefore measures the boundaries by how well a piecewise-flat
// scene with them explains the pixels: near each boundary point, the pixels are area
// averages of two colours on either side of the local boundary (the point and its
// neighbours along the polyline), and the point moves along the boundary's normal to where
// that two-colour fit is best, under a robust (Huber) loss so that JPEG blocks and ringing
// do not pull edges; a move must gain more than the compression's errors could alone
// (pixel_error::compression_error), which neighbouring pixels share, so that no fit
// follows them, and must leave a misfit the pixels' errors explain (where two flat
// colours do not hold, at a corner the chain rounds or a junction, points stay; so do
// points whose pixels show one of the colours only in mixtures, as in small print, where
// the boundary and that colour move together unseen). Sweeps
// repeat while the pooled misfit falls. Junctions and ends follow
// the arms meeting there; polylines leaving the image keep their ends on its edge.
// The image form then rasterises the refined polylines (so the tiles they cross may
// change, not only the points inside them) and solves the samples again with make.
#pragma once

#include <optional>
#include <vector>

#include "bixels/image.hpp"
#include "bixels/make.hpp"
#include "bixels/polyline.hpp"
#include "bixels/rasterize.hpp"

namespace bixels {

struct RefineOptions {
    // No boundary point moves farther than this from where it was, in samples.
    double max_shift = 0.5;
    // Sweeps over all points at most; they stop early once the misfit no longer falls.
    int iterations = 6;
    int threads = 0;  // 0: all cores
};

struct RefineReport {
    // The pooled misfit of the local two-colour fits (a root mean square of the robust
    // loss, in pixel value units: equal to the RMS residual where no residual is an
    // outlier), at the given boundaries and at the refined ones; after <= before.
    double error_before = 0;
    double error_after = 0;
    double noise = 0;       // the pixels' estimated noise, which scales the robust loss
    int points = 0;         // boundary points near the image, fitted or moved with their neighbours
    int moved = 0;          // of those, points that moved
    double mean_shift = 0;  // over the fitted points, in samples
    double largest_shift = 0;
    int sweeps = 0;         // sweeps that lowered the misfit and were kept
    // The image form's solve (with the rasteriser's report of the refined boundaries).
    std::optional<MakeReport> make;
    // The image form: false when make could not solve the samples of the refined
    // boundaries (MakeReport::converged) and they showed the pixels at scale 1 worse than
    // the image's own; the image is then returned as it was.
    bool kept = true;
};

// Polylines in sample coordinates (as rasterize takes them) refined against area-sampled
// pixels (row-major height x width x channels floats), returned with points about a sample
// apart near the image (corners kept) and split at junctions (where one ends on another's
// vertex, or several share one), so that every junction ends its arms. Write-into and result-returning forms; throws bixels::Error for sizes or options
// out of range and for non-finite pixels.
void refine_boundaries(std::vector<Polyline>& out, const std::vector<Polyline>& boundaries, const float* pixels,
                       int width, int height, int channels, const RefineOptions& options = {},
                       RefineReport* report = nullptr);
std::vector<Polyline> refine_boundaries(const std::vector<Polyline>& boundaries, const float* pixels, int width,
                                        int height, int channels, const RefineOptions& options = {},
                                        RefineReport* report = nullptr);

// A bixel image's boundaries refined against the pixels it was made from (of its size and
// channels): its boundary graph refined, rasterised with its point bits, and the samples
// made again (make_options.model is taken from the image); never showing the pixels worse
// than the image did (RefineReport::kept). Write-into and result-returning forms.
void refine(Image& dst, const Image& img, const Image& pixels, const RefineOptions& options = {},
            MakeOptions make_options = {}, RefineReport* report = nullptr);
Image refine(const Image& img, const Image& pixels, const RefineOptions& options = {},
             const MakeOptions& make_options = {}, RefineReport* report = nullptr);

}  // namespace bixels
