"""The ready-made transforms of bixels.transforms, checked by geometry, not by formula."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, strategies as st

import bixels
from bixels import transforms

angles = st.floats(-360, 360, allow_nan=False)
coords = st.floats(-50, 50, allow_nan=False)


@given(angles, coords, coords, coords, coords)
def test_rotation_keeps_distances_to_the_centre_and_turns_by_the_angle(degrees, cx, cy, px, py):
    m = transforms.rotation(degrees, (cx, cy))
    qx, qy = m @ [px, py, 1.0]
    assert np.hypot(qx - cx, qy - cy) == pytest.approx(np.hypot(px - cx, py - cy), abs=1e-9)
    if np.hypot(px - cx, py - cy) > 1e-3:
        turned = np.degrees(np.arctan2(qy - cy, qx - cx) - np.arctan2(py - cy, px - cx))
        assert (turned - degrees + 180) % 360 - 180 == pytest.approx(0, abs=1e-6)


def test_a_quarter_turn_is_clockwise_on_screen():
    # y grows downward: the point right of the centre goes below it.
    qx, qy = transforms.rotation(90, (0, 0)) @ [1.0, 0.0, 1.0]
    assert (qx, qy) == pytest.approx((0, 1))


@given(coords, coords, st.floats(-180, 180, allow_nan=False))
def test_swirl_turns_about_the_centre_and_leaves_the_outside(px, py, degrees):
    inverse = transforms.swirl((3.0, -2.0), 20.0, degrees)
    sx, sy = inverse(np.array([px]), np.array([py]))
    r = np.hypot(px - 3, py + 2)
    assert np.hypot(sx[0] - 3, sy[0] + 2) == pytest.approx(r, abs=1e-9)
    if r >= 20:
        assert (sx[0], sy[0]) == pytest.approx((px, py))
    elif r > 1e-3:
        back = np.degrees(np.arctan2(sy[0] + 2, sx[0] - 3) - np.arctan2(py + 2, px - 3))
        assert (back + degrees * (1 - r / 20) ** 2 + 180) % 360 - 180 == pytest.approx(0, abs=1e-6)


def test_homography_inverse_undoes_the_matrix():
    m = np.array([[1.1, 0.2, 3.0], [-0.1, 0.9, 1.0], [0.002, 0.001, 1.0]])
    rng = np.random.default_rng(1)
    x, y = rng.uniform(0, 64, (2, 100))
    w = m[2, 0] * x + m[2, 1] * y + m[2, 2]
    dx, dy = (m[0, 0] * x + m[0, 1] * y + m[0, 2]) / w, (m[1, 0] * x + m[1, 1] * y + m[1, 2]) / w
    sx, sy = transforms.homography(m)(dx, dy)
    np.testing.assert_allclose(sx, x, atol=1e-9)
    np.testing.assert_allclose(sy, y, atol=1e-9)


def test_displacement_field_samples_the_inverse_map():
    inverse = transforms.swirl((10, 8), 9, 60)
    field = transforms.displacement_field(inverse, 21, 17)
    assert field.shape == (17, 21, 2)
    sx, sy = inverse(np.array([4.0]), np.array([11.0]))
    assert (4 + field[11, 4, 0], 11 + field[11, 4, 1]) == pytest.approx((sx[0], sy[0]))


@pytest.mark.parametrize("call, message", [
    (lambda: transforms.swirl((0, 0), 0, 10), "radius must be positive"),
    (lambda: transforms.homography(np.eye(2)), r"\(3, 3\) matrix"),
])
def test_bad_parameters_are_named(call, message):
    with pytest.raises(bixels.BixelsError, match=message):
        call()
