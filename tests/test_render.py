"""bixels.render (spec section 6): display at any scale against independent derivations."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import bixels
from support import display_model
from support.strategies import bilinear, bixel_arrays

scales = st.sampled_from([1.0, 2.0, 8.0, 0.5, 0.37, 1.5, 2.7, 3.3])
filters = st.sampled_from(["tent", "box"])


def vertical_boundary(height=24, width=24, column=10, i=2, left=0.0, right=1.0):
    """Two flat colours split between columns `column` and `column + 1` by cutting the H edges
    there; every tile of that column gets boundary point xp = (i + 0.5) / 8 (spec section 2),
    so the boundary is the straight line x = column + (i + 0.5) / 8."""
    samples = np.full((height, width), left, np.float32)
    samples[:, column + 1:] = right
    codes = np.full((height, width), bixels.encode_codes(True, True, 0, 0), np.uint8)
    codes[:, column] = bixels.encode_codes(True, False, i, 4)
    return bixels.BixelImage(samples, codes)


@given(bixel_arrays(codes=st.just(0xC0)), scales, filters, st.integers(1, 5))
def test_boundary_free_paper_display_is_bilinear_resize(arrays, scale, filt, q):
    samples, codes = arrays
    img = bixels.BixelImage(samples, codes, model="paper")
    out = bixels.render(img, scale, supersample=q, filter=filt)
    wo, ho = display_model.output_size(img.width, img.height, scale)
    assert out.shape == (ho, wo, img.channels) and out.dtype == np.float32
    cx, cy = np.meshgrid(display_model.pixel_centres(wo, scale), display_model.pixel_centres(ho, scale))
    expected = bilinear(samples, np.column_stack([cx.ravel(), cy.ravel()])).reshape(out.shape)
    np.testing.assert_allclose(out, expected, atol=2e-6)


@given(bixel_arrays(codes=st.just(0xC0), max_size=12))
def test_paper_display_at_scale_one_without_boundaries_gives_the_samples_exactly(arrays):
    samples, codes = arrays
    np.testing.assert_array_equal(bixels.render(bixels.BixelImage(samples, codes), model="paper"), samples)


@settings(max_examples=60)
@given(bixel_arrays(max_size=6), scales, filters, st.integers(1, 4))
def test_paper_display_matches_the_spec_model(arrays, scale, filt, q):
    img = bixels.BixelImage(*arrays)
    out = bixels.render(img, scale, supersample=q, filter=filt, model="paper")
    np.testing.assert_allclose(out, display_model.display(img, scale, q, filt), atol=2e-5)


def test_many_channels_match_the_spec_model():
    rng = np.random.default_rng(9)
    img = bixels.BixelImage(rng.uniform(-1, 1, (5, 6, 20)).astype(np.float32),
                            rng.integers(0, 256, (5, 6)).astype(np.uint8), model="paper")
    np.testing.assert_allclose(bixels.render(img, 2.5, filter="tent"), display_model.display(img, 2.5, 4, "tent"),
                               atol=2e-5)


@given(bixel_arrays(max_size=8), scales, filters, st.floats(-3, 3), st.floats(-3, 3))
def test_display_is_linear_in_the_samples(arrays, scale, filt, a, b):
    samples, codes = arrays
    other = np.random.default_rng(int(codes.sum())).uniform(-1, 1, samples.shape).astype(np.float32)
    def show(s):
        return bixels.render(bixels.BixelImage(s, codes), scale, filter=filt).astype(np.float64)
    combined = show((a * samples.astype(np.float64) + b * other).astype(np.float32))
    np.testing.assert_allclose(combined, a * show(samples) + b * show(other), atol=1e-5 * (1 + abs(a) + abs(b)))


def crossing(profile, level=0.5):
    """Where a rising profile sampled at output pixel centres u + 0.5 crosses `level` of its
    step, by linear interpolation between the centres."""
    lo, hi = profile.min(), profile.max()
    t = lo + level * (hi - lo)
    k = int(np.argmax(profile >= t))
    return k - 1 + (t - profile[k - 1]) / (profile[k] - profile[k - 1]) + 0.5


def rise(profile):
    """The 10-90% rise in output pixels, as the count of pixels strictly between 10% and
    90% of the step. (Interpolating the 10% and 90% crossings linearly between pixel
    centres cannot measure a rise under about 1.6 pixels: an edge filtered by the
    one-pixel tent and sampled on a pixel centre reads 0, 0.5, 1.)"""
    lo, hi = profile.min(), profile.max()
    return int(np.count_nonzero((profile > lo + 0.1 * (hi - lo)) & (profile < lo + 0.9 * (hi - lo))))


@pytest.mark.parametrize("filt", ["tent", "box"])
def test_straight_boundary_is_sharp_and_in_place(filt):
    img = vertical_boundary()
    out = bixels.render(img, 8.0, filter=filt)[:, :, 0].astype(np.float64)
    for row in (0, 40, 96, 150, 191):
        profile = out[row, 60:110]
        assert abs(60 + crossing(profile) - 8 * (10.3 + 0.5)) <= 0.15
        assert rise(profile) <= 1.5
    # Away from the boundary the flat colours stay flat to the bilinear kink's few percent.
    assert np.abs(out[:, :70]).max() < 0.02 and np.abs(out[:, 104:] - 1).max() < 0.02
    # The same samples without the boundary: the bilinear ramp over a whole sample.
    plain = bixels.render(bixels.BixelImage(img.samples), 8.0)[96, 60:110, 0].astype(np.float64)
    assert rise(plain) >= 6


@pytest.mark.parametrize("i", range(8))
def test_boundary_point_moves_the_edge_by_its_eighths(i):
    out = bixels.render(vertical_boundary(i=i), 8.0)[96, 60:110, 0].astype(np.float64)
    assert 60 + crossing(out) == pytest.approx(8 * (10 + (i + 0.5) / 8 + 0.5), abs=0.05)


@pytest.mark.parametrize("filt, expected", [
    # Edge at output x = 6 * (10.3125 + 0.5) = 64.875. The box's pixel 64 covers [64, 65]:
    # 1/8 of it lies right of the edge. The tent's pixels 64 and 65 (centres 64.5 and 65.5)
    # see the edge at +0.375 and -0.625: right of it lie (1 - 0.375)^2 / 2 and
    # 1 - (1 - 0.625)^2 / 2 of their weight.
    ("box", [0.0, 0.125, 1.0]),
    ("tent", [0.0, 0.1953125, 0.9296875]),
])
def test_filters_weigh_the_edge_as_their_footprints_do(filt, expected):
    out = bixels.render(vertical_boundary(), 6.0, supersample=16, filter=filt)[40, 63:66, 0]
    np.testing.assert_allclose(out, expected, atol=0.03)


def test_point_sampled_display_is_evaluate_at_pixel_centres():
    img = vertical_boundary(height=6, width=14, column=5)
    out = bixels.render(img, 3.5, antialias=False)
    wo, ho = display_model.output_size(img.width, img.height, 3.5)
    cx, cy = np.meshgrid(display_model.pixel_centres(wo, 3.5), display_model.pixel_centres(ho, 3.5))
    expected = img.evaluate(np.column_stack([cx.ravel(), cy.ravel()])).reshape(out.shape)
    np.testing.assert_array_equal(out, expected)
    assert set(np.unique(out[:, :, 0])) <= {0.0, 1.0}  # sharp and aliased


@given(bixel_arrays(max_size=9), scales, filters, st.data())
def test_roi_equals_the_crop_of_the_whole_render(arrays, scale, filt, data):
    img = bixels.BixelImage(*arrays)
    whole = bixels.render(img, scale, filter=filt)
    ho, wo = whole.shape[:2]
    x0 = data.draw(st.integers(0, wo - 1))
    x1 = data.draw(st.integers(x0 + 1, wo))
    y0 = data.draw(st.integers(0, ho - 1))
    y1 = data.draw(st.integers(y0 + 1, ho))
    part = bixels.render(img, scale, filter=filt, roi=(x0, y0, x1, y1))
    np.testing.assert_array_equal(part, whole[y0:y1, x0:x1])


@pytest.mark.parametrize("strip_rows", [1, 7, 64, 1000])
def test_strips_put_together_equal_the_whole_render(strip_rows):
    rng = np.random.default_rng(7)
    img = bixels.BixelImage(rng.uniform(0, 1, (9, 11, 3)).astype(np.float32),
                            rng.integers(0, 256, (9, 11)).astype(np.uint8))
    whole = bixels.render(img, 5.5)
    strips = []
    bixels.render_strips(img, lambda y0, strip: strips.append((y0, strip)), strip_rows=strip_rows, scale=5.5)
    assert [y0 for y0, _ in strips] == list(range(0, whole.shape[0], strip_rows))
    assert all(s.shape[0] <= strip_rows for _, s in strips)
    np.testing.assert_array_equal(np.concatenate([s for _, s in strips]), whole)


def test_threads_do_not_change_the_result():
    rng = np.random.default_rng(8)
    img = bixels.BixelImage(rng.uniform(0, 1, (40, 30, 2)).astype(np.float32),
                            rng.integers(0, 256, (40, 30)).astype(np.uint8))
    np.testing.assert_array_equal(bixels.render(img, 3.0, threads=1), bixels.render(img, 3.0, threads=2))


@pytest.mark.parametrize("width, height, scale, expected", [
    (10, 7, 2.5, (25, 18)),  # 17.5 rounds up
    (3, 3, 0.5, (2, 2)),
    (1, 5, 3.0, (3, 15)),
    (100, 1, 0.013, (1, 0)),
])
def test_output_size_is_rounded_scale_times_input(width, height, scale, expected):
    img = bixels.BixelImage(np.zeros((height, width), np.float32))
    if expected[1] == 0:
        with pytest.raises(bixels.BixelsError, match="no output pixels"):
            bixels.render(img, scale)
        return
    assert bixels.render(img, scale).shape[:2] == (expected[1], expected[0])


def test_single_row_and_column_images_render_as_lines():
    line = bixels.BixelImage(np.array([[0.0, 1.0, 3.0]], np.float32))
    out = bixels.render(line, 2.0)[:, :, 0]
    x = display_model.pixel_centres(6, 2.0)
    np.testing.assert_allclose(out[0], np.interp(x, [0, 1, 2], [0, 1, 3]), atol=1e-6)
    np.testing.assert_array_equal(out[0], out[1])


@pytest.mark.parametrize("kwargs, message", [
    ({"scale": 0.0}, "scale must be positive"),
    ({"scale": -2.0}, "scale must be positive"),
    ({"scale": math.nan}, "scale must be positive"),
    ({"scale": math.inf}, "scale must be positive"),
    ({"supersample": 0}, "supersample must lie in 1-64"),
    ({"supersample": 65}, "supersample must lie in 1-64"),
    ({"threads": -1}, "threads must be 0"),
    ({"filter": "gauss"}, 'filter must be "box" or "tent"'),
    ({"model": "display"}, 'model must be "area" or "paper"'),
    ({"roi": (0, 0, 5, 4)}, "roi"),
    ({"roi": (2, 0, 2, 3)}, "non-empty window"),
    ({"roi": (-1, 0, 2, 3)}, "inside the output of 4 x 3"),
    ({"roi": (0, 0, 1)}, r"roi must be \(x0, y0, x1, y1\)"),
    ({"roi": "abcd"}, r"roi must be \(x0, y0, x1, y1\) integers"),
])
def test_bad_arguments_raise_clear_errors(kwargs, message):
    img = bixels.BixelImage(np.zeros((3, 4), np.float32))
    with pytest.raises(bixels.BixelsError, match=message):
        bixels.render(img, **kwargs)


def test_bad_strip_rows_raise():
    img = bixels.BixelImage(np.zeros((3, 4), np.float32))
    with pytest.raises(bixels.BixelsError, match="strip rows must be at least 1"):
        bixels.render_strips(img, lambda y0, s: None, strip_rows=0)
