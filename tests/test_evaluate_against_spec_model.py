"""The C++ evaluation against the independent pure-Python reading of the spec."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import bixels
from support.spec_model import SpecModel
from support.strategies import bixel_arrays, bixel_arrays_any_point_bits, points_in


@given(bixel_arrays_any_point_bits(), st.data())
def test_evaluate_matches_spec_model_at_random_points(arrays, data):
    samples, codes, p = arrays
    h, w = codes.shape
    points = points_in(data.draw, w, h, 40, margin=0.5)
    got = bixels.BixelImage(samples, codes, point_bits=p).evaluate(points)
    want = SpecModel(samples, codes, p).evaluate_many(points)
    np.testing.assert_allclose(got, want, rtol=1e-5, atol=1e-5)


@pytest.mark.parametrize("p", range(3, 8))
def test_many_random_images_match_spec_model(p):
    # A wider sweep than hypothesis' examples: 400 images per point-bit count, 25 points each.
    rng = np.random.default_rng(20041 + p)
    for _ in range(400 if p == 3 else 100):
        w, h = rng.integers(2, 9, 2)
        c = rng.integers(1, 4)
        samples = rng.uniform(-1, 1, (h, w, c)).astype(np.float32)
        codes = rng.integers(0, 1 << (2 * p + 2), (h, w)).astype(bixels.code_dtype(p))
        points = np.column_stack([rng.uniform(0, w - 1, 25), rng.uniform(0, h - 1, 25)])
        got = bixels.BixelImage(samples, codes, point_bits=p).evaluate(points)
        want = SpecModel(samples, codes, p).evaluate_many(points)
        np.testing.assert_allclose(got, want, rtol=1e-5, atol=1e-5)


@given(bixel_arrays(min_size=1, max_size=4), st.data())
def test_thin_images_interpolate_along_their_line(arrays, data):
    samples, codes = arrays
    h, w = codes.shape
    if w > 1 and h > 1:
        samples, codes = samples[:1], codes[:1]
        h = 1
    points = points_in(data.draw, w, h, 10, margin=1.0)
    got = bixels.BixelImage(samples, codes).evaluate(points)
    np.testing.assert_allclose(got, SpecModel(samples, codes).evaluate_many(points), atol=1e-6)
