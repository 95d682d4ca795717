// Making bixels from pixels and boundaries (spec section 7, paper section 6): given pixels
// P and boundaries as codes, find samples S whose display at scale 1 reproduces P,
// D(S) = P, under the model and filter that formed the pixels, so that
// render(make(P), scale 1) = P to the solver's tolerance. D is linear and sparse for fixed
// codes (bixels/display_operator.hpp). Under the model Area every sample is an unknown (the
// boundary-free part deconvolves the filter's stencil); under Paper D(S) = S wherever a
// pixel's filter footprint meets no boundary tile, so S = P there and only the samples
// near boundaries are unknowns.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "bixels/display_operator.hpp"
#include "bixels/image.hpp"
#include "bixels/rasterize.hpp"
#include "bixels/render.hpp"

namespace bixels {

enum class MakeMethod {
    Gmres,              // restarted GMRES: the default, fewest products with D
    ConjugateGradient,  // CG on the normal equations (CGLS): two products per iteration
    Paper,              // the paper's S <- S - step * (D(S) - P) from S = P
};

struct MakeOptions {
    MakeMethod method = MakeMethod::Gmres;
    RenderFilter filter = RenderOptions().filter;  // the filter that formed the pixels
    int supersample = RenderOptions().supersample;
    DisplayModel model = DisplayModel::Area;   // what D is; the made image carries it
    // Stop once max |D(S) - P| <= tolerance * (max P - min P), over all channels.
    double tolerance = 1e-6;
    int max_iterations = 0;  // 0: the method's default (see default_max_iterations)
    double step = 1.0;       // the paper's lambda, in (0, 2)
    int threads = 0;         // 0: all cores
    // Called after each iteration with its number (1, 2, ...) and relative residual.
    std::function<void(int iteration, double residual)> progress;
};

// What the solver did. Residuals are max |D(S) - P| relative to the value range.
struct MakeReport {
    MakeMethod method = MakeMethod::Gmres;
    std::vector<double> residuals;          // [0] at the start, then after each iteration
    std::size_t operator_applications = 0;  // products with D or its transpose, in the solve
    std::size_t unknowns = 0;               // samples solved for (per channel)
    // Model Area: samples no pixel's display weighs (their region a sliver no supersample
    // falls in), and samples a solve short of the pixels sent far beyond them (a direction
    // D hardly sees), kept at their pixel values; D is singular there and the pixels
    // around them may not all be reproduced.
    std::size_t unseen_samples = 0;
    double seconds = 0;                     // assembling D and solving
    // Of the returned samples: float32 rounding can leave it above the tolerance when the
    // value range is small next to the values.
    double final_residual = 0;
    // The returned samples show the pixels to the tolerance (or to the float rounding of
    // a display of such samples). Not always possible under the model Area: a sample no
    // supersample sees (unseen_samples) leaves D singular, and regions small next to the
    // supersample spacing leave it near singular; the Krylov solves then stop once 60
    // iterations have not halved the residual (under the default max_iterations), and a
    // GMRES result whose display overflowed is solved again by least squares (method
    // becomes ConjugateGradient).
    bool converged = false;
    // The rasteriser's report, where the caller made the codes from boundaries first (the
    // Python make); make itself leaves it empty.
    std::optional<RasterReport> raster;
};

int default_max_iterations(MakeMethod method);
std::string method_name(MakeMethod method);
// The method named "gmres", "cg" or "paper"; throws bixels::Error naming the others.
MakeMethod parse_method(const std::string& name);

// Write-into form: dst becomes the bixel image (pixels' codes and channel names, solved
// samples). `pixels` holds P as samples and the boundaries as codes.
void make(Image& dst, const Image& pixels, const MakeOptions& opt = {}, MakeReport* report = nullptr);

// Result-returning form.
Image make(const Image& pixels, const MakeOptions& opt = {}, MakeReport* report = nullptr);

}  // namespace bixels
