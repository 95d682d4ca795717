"""The version-2 display (spec section 6) and making under it (section 7), against
independent derivations in spec_model.py: model "area" is the bixel image B filtered over
each output pixel's footprint (the bilinear part L exactly, the residue R = B - L from
q x q supersamples), model "paper" is L at the pixel centre plus the same filtered R; and
render(make(P), scale 1) gives P back under both models and both filters."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import bixels
from support import spec_model
from support.strategies import bixel_arrays, bixel_arrays_any_point_bits

FILTERS = ["box", "tent"]
MODELS = ["area", "paper"]


def value_range(a: np.ndarray) -> float:
    return float(a.max() - a.min()) or 1.0


# --- a. the boundary-free part: the exact filter integral of L -------------------------

@settings(max_examples=60)
@given(bixel_arrays(min_size=1, max_size=7, codes=st.just(0xC0)),
       st.sampled_from([1.0, 1.5, 3.0, 8.0, 0.5]), st.sampled_from(FILTERS))
def test_boundary_free_area_display_is_the_filtered_bilinear_interpolant(arrays, scale, filt):
    samples, codes = arrays
    img = bixels.BixelImage(samples, codes, model="paper")  # the model asked for wins
    out = bixels.render(img, scale, filter=filt, model="area")
    expected = spec_model.filtered_bilinear(samples, scale, filt)
    assert out.shape == expected.shape and out.dtype == np.float32
    np.testing.assert_allclose(out, expected, rtol=0, atol=1e-5)


@pytest.mark.parametrize("filt", FILTERS)
@pytest.mark.parametrize("scale", [1.0, 1.5, 3.0, 8.0, 0.5])
def test_filtered_bilinear_equals_adaptive_integration_at_edges_corners_and_inside(scale, filt):
    """scipy's adaptive quadrature of L(x, y) F(x) F(y) over the footprint, for the four
    corner pixels (whose footprints reach outside the samples, where L is clamped), an edge
    pixel and an inner one."""
    from scipy import integrate

    rng = np.random.default_rng(11)
    samples = rng.uniform(-1, 1, (4, 5, 1)).astype(np.float32)
    s = samples[:, :, 0].astype(np.float64).tolist()
    out = bixels.render(bixels.BixelImage(samples), scale, filter=filt, model="area")
    ho, wo = out.shape[:2]
    radius = (1.0 if filt == "tent" else 0.5) / scale

    def weight(d):  # the filter along one axis, integrating to 1
        a = abs(d) / radius
        return (max(0.0, 1 - a) if filt == "tent" else float(a <= 1) / 2) / radius

    pixels = {(0, 0), (wo - 1, 0), (0, ho - 1), (wo - 1, ho - 1), (wo // 2, 0), (wo // 2, ho // 2)}
    for u, v in sorted(pixels):
        cx, cy = (u + 0.5) / scale - 0.5, (v + 0.5) / scale - 0.5

        def integrand(x, y):  # L clamped to the edge, times the separable filter
            px, py = min(max(x, 0.0), 4.0), min(max(y, 0.0), 3.0)
            i, j = min(int(px), 3), min(int(py), 2)
            fx, fy = px - i, py - j
            value = ((s[j][i] * (1 - fx) + s[j][i + 1] * fx) * (1 - fy)
                     + (s[j + 1][i] * (1 - fx) + s[j + 1][i + 1] * fx) * fy)
            return value * weight(x - cx) * weight(y - cy)

        def kinks(c):  # the sample positions (L's kinks and the clamp) and the tent's peak
            return [k for k in range(-1, 6) if c - radius < k < c + radius] + ([c] if filt == "tent" else [])

        value, error = integrate.nquad(integrand, [[cx - radius, cx + radius], [cy - radius, cy + radius]],
                                       opts=[{"points": kinks(cx), "epsabs": 1e-10},
                                             {"points": kinks(cy), "epsabs": 1e-10}])
        assert error < 1e-7
        assert out[v, u, 0] == pytest.approx(value, abs=1e-5), (u, v)


def test_box_at_scale_one_is_the_one_eighth_three_quarters_stencil_clamped_at_the_edges():
    """Spec section 6: at s = 1 the box gives 1/8, 3/4, 1/8 along each axis; outside the
    samples L is the edge sample, so an edge pixel weighs its own sample 7/8."""
    rng = np.random.default_rng(12)
    samples = rng.uniform(-1, 1, (6, 7, 2)).astype(np.float32)

    def stencil(n):
        k = np.zeros((n, n))
        for i in range(n):
            for j, w in ((i - 1, 1 / 8), (i, 3 / 4), (i + 1, 1 / 8)):
                k[i, min(max(j, 0), n - 1)] += w
        return k

    expected = np.einsum("vj,jic,ui->vuc", stencil(6), samples.astype(np.float64), stencil(7))
    np.testing.assert_allclose(bixels.render(bixels.BixelImage(samples)), expected, rtol=0, atol=1e-6)


def test_the_image_model_is_the_default_and_area_is_the_images_default():
    rng = np.random.default_rng(13)
    samples = rng.uniform(0, 1, (5, 6, 1)).astype(np.float32)
    codes = rng.integers(0, 256, (5, 6)).astype(np.uint8)
    assert bixels.BixelImage(samples, codes).model == "area"
    for model in MODELS:
        img = bixels.BixelImage(samples, codes, model=model)
        assert img.model == model
        np.testing.assert_array_equal(bixels.render(img, 2.5), bixels.render(img, 2.5, model=model))
    assert not np.allclose(bixels.render(img, 2.5, model="area"), bixels.render(img, 2.5, model="paper"), atol=1e-3)


# --- b. with boundaries: against the spec model's bixel function ------------------------

# (scale, q) pairs whose supersamples never fall on a sample line (a tile side, which two
# tiles share) or on a boundary point (where every region of the tile meets); points exactly
# on a boundary segment belong to either side, which spec_model.display's spread allows.
SCALE_Q = [(1.0, 4), (2.5, 4), (8.0, 4), (1.0, 6), (2.5, 3), (2.5, 5), (8.0, 6)]


def test_the_supersample_grids_used_hold_no_ambiguous_point():
    from fractions import Fraction

    for scale, q in SCALE_Q:
        for j in range(4 * q * 8):  # supersample j at ((j + 0.5) / q) / s - 0.5, periodic in j
            p = Fraction(2 * j + 1, 2 * q) / Fraction(scale) - Fraction(1, 2)
            sixteenths = (p - math.floor(p)) * 16
            assert sixteenths != 0 and not (sixteenths.denominator == 1 and sixteenths.numerator % 2), (scale, q, j)


@settings(max_examples=40)
@given(bixel_arrays_any_point_bits(max_size=6), st.sampled_from(SCALE_Q), st.sampled_from(FILTERS),
       st.sampled_from(MODELS))
def test_display_is_exact_bilinear_part_plus_residue_from_the_supersamples(arrays, scale_q, filt, model):
    samples, codes, p = arrays
    scale, q = scale_q
    img = bixels.BixelImage(samples, codes, model=model, point_bits=p)
    kwargs = {} if q == 4 else {"supersample": q}  # 4: the default
    out = bixels.render(img, scale, filter=filt, **kwargs)  # the image's own model
    other = bixels.BixelImage(samples, codes, model="paper" if model == "area" else "area", point_bits=p)
    np.testing.assert_array_equal(bixels.render(other, scale, filter=filt, model=model, **kwargs), out)
    expected, spread = spec_model.display(samples, img.codes, scale, model, filt, q, with_spread=True,
                                          point_bits=p)
    assert out.shape == expected.shape
    excess = np.abs(out - expected) - spread
    assert excess.max() <= 1e-5, np.unravel_index(excess.argmax(), excess.shape)


def test_spec_model_many_points_equal_its_one_point_evaluation():
    """tile_values (vectorised, used for the display) against SpecModel.evaluate."""
    rng = np.random.default_rng(14)
    for _ in range(20):
        w, h = rng.integers(2, 7, 2)
        model = spec_model.SpecModel(rng.uniform(-1, 1, (h, w, 2)), rng.integers(0, 256, (h, w)))
        points = rng.uniform([-0.7, -0.7], [w - 0.3, h - 0.3], (400, 2))
        np.testing.assert_allclose(spec_model.bixel_values(model, points), model.evaluate_many(points),
                                   rtol=0, atol=1e-12)


# The dense estimate of the definition: the midpoint rule over m x m points of B per pixel.
# Where a boundary crosses a row of points, its jump J costs at most J / (2m) of the pixel,
# and the library's q x q residue points at most J / (2q): with q = 64, 0.8% of a jump. On
# seeded images like these the errors measured are at most 0.55% of the value range at
# s = 1 (mean 0.07%; footprints reaching outside the samples repeat their edge row, so those
# errors do not average out) and 0.1% at s = 2.5 and 8; the tolerances are about twice that.
# (Rendering with q = 4 instead errs by 1-14%, the paper model by up to 60%.)
DENSE = [(1.0, 200, None, 0.01, 0.0015), (2.5, 160, None, 0.002, 0.0002),
         (8.0, 160, (16, 8, 32, 24), 0.002, 0.0002)]


@pytest.mark.parametrize("filt", FILTERS)
@pytest.mark.parametrize("scale, per_pixel, roi, max_error, mean_error", DENSE)
def test_area_display_is_the_filter_integral_of_the_bixel_function(scale, per_pixel, roi, max_error,
                                                                    mean_error, filt):
    rng = np.random.default_rng(0)
    samples = rng.uniform(-1, 1, (5, 6, 1)).astype(np.float32)
    img = bixels.BixelImage(samples, rng.integers(0, 256, (5, 6)).astype(np.uint8))
    dense = spec_model.dense_display(samples, img.codes, scale, filt, per_pixel, roi)
    out = bixels.render(img, scale, filter=filt, supersample=64, roi=roi)
    error = np.abs(out - dense) / value_range(dense)
    assert error.max() <= max_error and error.mean() <= mean_error, (error.max(), error.mean())


# --- c. making bixels: render(make(P), 1) == P -------------------------------------------

def float_floor(pixels, samples) -> float:
    """What storing the samples as float32 may add to the relative residual: up to ~2e-7 of
    the largest sample. These test pixels are of order 1 and no solve of them needs samples
    1e4 times larger (D's smallest singular values are above 1e-4 wherever D is
    invertible), so larger samples earn no more allowance."""
    span = value_range(pixels)
    return 2e-7 * min(float(np.abs(samples).max()), 1e4 * max(float(np.abs(pixels).max()), span)) / span


def check_round_trip(pixels, img, report, model, filt, codes=None):
    pixels = np.asarray(pixels, np.float32)
    assert img.model == model
    if codes is not None:
        np.testing.assert_array_equal(img.codes, codes)
    shown = bixels.render(img, 1.0, filter=filt)  # the model the image carries
    np.testing.assert_array_equal(shown, bixels.render(img, 1.0, filter=filt, model=model))
    span = value_range(pixels)
    measured = float(np.abs(shown.astype(np.float64) - pixels).max()) / span
    floor = float_floor(pixels, img.samples)
    # The report's residual is the one the returned samples show, to the rounding of a float32
    # display of them.
    assert abs(measured - report.final_residual) <= 1.2e-7 * float(np.abs(shown).max()) / span + floor, \
        (measured, report.final_residual)
    if report.unseen_samples:
        # A sample no pixel's display weighs (area model, a region no supersample falls in):
        # D is singular, the pixels need not be reachable; the samples stay bounded, kept at
        # their pixel values, and the report says whether the pixels were reached.
        assert model == "area"
        assert np.isfinite(img.samples).all() and np.abs(img.samples).max() < 1e3 * (1 + np.abs(pixels).max())
        assert (measured <= 1e-6 + 2 * floor) if report.converged else (measured > 1e-6)
        return
    assert measured <= 1e-6 + floor, (measured, report)
    assert report.converged and report.final_residual <= 1e-6 + floor


@settings(max_examples=40)
@given(bixel_arrays_any_point_bits(min_size=3, max_size=10), st.sampled_from(MODELS), st.sampled_from(FILTERS))
def test_made_from_random_codes_displays_the_pixels(arrays, model, filt):
    pixels, codes, p = arrays
    img, report = bixels.make(pixels, codes, model=model, filter=filt, point_bits=p, return_report=True)
    assert img.point_bits == p
    check_round_trip(pixels, img, report, model, filt, codes)


@st.composite
def polylines(draw, width, height):
    """1-3 open or closed polylines of 2-6 points over the image and a sample beyond it."""
    lines = []
    for _ in range(draw(st.integers(1, 3))):
        n = draw(st.integers(2, 6))
        xs = draw(st.lists(st.floats(-1, width, allow_nan=False), min_size=n, max_size=n))
        ys = draw(st.lists(st.floats(-1, height, allow_nan=False), min_size=n, max_size=n))
        line = np.column_stack([xs, ys])
        if n > 2 and draw(st.booleans()):
            line = np.vstack([line, line[:1]])
        lines.append(line)
    return lines


@settings(max_examples=40)
@given(st.data(), st.sampled_from(MODELS), st.sampled_from(FILTERS))
def test_made_from_random_polylines_displays_the_pixels(data, model, filt):
    width, height = data.draw(st.integers(3, 12)), data.draw(st.integers(3, 12))
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    pixels = rng.uniform(0, 1, (height, width, 3)).astype(np.float32)
    lines = data.draw(polylines(width, height))
    img, report = bixels.make(pixels, boundaries=lines, model=model, filter=filt, return_report=True)
    check_round_trip(pixels, img, report, model, filt, bixels.rasterize(lines, width, height).codes)


@pytest.mark.parametrize("filt", FILTERS)
@pytest.mark.parametrize("model", MODELS)
def test_made_without_boundaries_displays_the_pixels(model, filt):
    """Spec section 7: with no boundaries make still solves: under "paper" D is the identity
    (the samples are the pixels), under "area" it deconvolves the filter's stencil."""
    pixels = np.random.default_rng(15).uniform(0, 1, (9, 13, 3)).astype(np.float32)
    img, report = bixels.make(pixels, model=model, filter=filt, return_report=True)
    check_round_trip(pixels, img, report, model, filt, np.full((9, 13), 0xC0, np.uint8))
    if model == "paper":
        np.testing.assert_array_equal(img.samples, pixels)
    else:
        assert np.abs(img.samples - pixels).max() > 0.05 and report.unknowns == 9 * 13


# Every sample edge cut and the boundary point of tile (0, 0) at (1/16, 15/16): the region
# of sample (0, 1) is the sliver [0, 1/16] x [15/16, 17/16] (and, clamped, the footprint's
# part left of the image), which no supersample of the default 4 x 4 falls in, and no other
# patch reads that sample.
SLIVER_CODES = np.array([[7, 0, 0], [0, 0, 0], [0, 0, 0]], np.uint8)
SLIVER_PIXELS = np.array([[0, 1, 1], [1, 1, 1], [1, 1, 1]], np.float32)[:, :, None]


def test_area_box_sample_no_supersample_sees_is_kept_at_its_pixel():
    """The true display weighs sample (0, 1) by its region's area in pixel (0, 1) (9/16 x 1/8,
    see spec_model.dense_display), but the residue's q x q estimate misses the region: the
    sample drops out of D (spec section 6's estimate, not its integral), D is singular and
    no samples give these pixels back. make keeps that sample at its pixel value, solves
    the rest and says so."""
    img, report = bixels.make(SLIVER_PIXELS, SLIVER_CODES, return_report=True)
    assert report.unseen_samples == 1 and not report.converged
    assert img.samples[1, 0, 0] == SLIVER_PIXELS[1, 0, 0]
    assert np.abs(img.samples).max() < 10
    measured = float(np.abs(bixels.render(img).astype(np.float64) - SLIVER_PIXELS).max())
    assert report.final_residual == pytest.approx(measured, abs=1e-6)


@pytest.mark.parametrize("method", ["gmres", "cg", "paper"])
def test_report_says_converged_only_when_the_returned_samples_reach_the_tolerance(method):
    """MakeReport.converged: the solve reached the tolerance; final_residual: max |D(S) - P| /
    range of the returned samples. Whatever the solve does, both must describe the samples."""
    img, report = bixels.make(SLIVER_PIXELS, SLIVER_CODES, method=method, return_report=True)
    shown = bixels.render(img, 1.0)
    measured = float(np.abs(shown.astype(np.float64) - SLIVER_PIXELS).max())  # the range is 1
    assert report.converged == (report.final_residual <= 1e-6 + float_floor(SLIVER_PIXELS, img.samples)), report
    assert report.final_residual == pytest.approx(measured, abs=1e-6), (report, measured)


@pytest.fixture(scope="module")
def demo_scene(tmp_path_factory):
    """The bundled example as `bixels demo` makes it: area-sampled pixels, boundaries as SVG."""
    from bixels import scenes

    scene = scenes.scene("demo")
    svg = tmp_path_factory.mktemp("demo") / "demo-boundaries.svg"
    scenes.write_svg(scene, svg)
    return scenes.render_truth(scene), str(svg)


@pytest.mark.parametrize("filt", FILTERS)
@pytest.mark.parametrize("model", MODELS)
def test_made_from_the_bundled_example_displays_its_pixels(demo_scene, model, filt):
    pixels, svg = demo_scene
    img, report = bixels.make(pixels, boundaries=svg, model=model, filter=filt, return_report=True)
    raster = bixels.rasterize(svg, pixels.shape[1], pixels.shape[0])
    assert raster.report.tiles_used > 100
    check_round_trip(pixels, img, report, model, filt, raster.codes)
    if model == "area":  # every sample is an unknown
        assert report.unknowns == pixels.shape[0] * pixels.shape[1]
    else:  # only samples whose display reads a boundary tile
        assert 0 < report.unknowns < pixels.shape[0] * pixels.shape[1] // 2
