"""The properties every implementation must show (spec section 5, end), over random code
images and samples, with every number of point bits (spec section 2a)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import bixels
from support.spec_model import SpecModel
from support.strategies import POINT_BITS, bilinear, bixel_arrays_any_point_bits, points_in

CORNER_OFFSETS = [(0, 0), (1, 0), (1, 1), (0, 1)]  # A, B, C, D
NUDGE = 1e-9


def region_samples(img: bixels.BixelImage, x: float, y: float) -> set[tuple[int, int]]:
    """The samples at the true corners of the region holding (x, y)."""
    p = img.patch_at(x, y)
    tx, ty = p["tile"]
    return {(tx + ox, ty + oy) for k, (ox, oy) in enumerate(CORNER_OFFSETS) if p["corners"] >> k & 1}


# (1) Each patch takes the sample value at each true corner.
@given(bixel_arrays_any_point_bits())
def test_patches_interpolate_the_samples(arrays):
    samples, codes, p = arrays
    h, w = codes.shape
    img = bixels.BixelImage(samples, codes, point_bits=p)
    for y in range(h):
        for x in range(w):
            np.testing.assert_allclose(img.evaluate([[x, y]])[0], samples[y, x], atol=1e-6)
            # Approached from inside every tile that has this sample as a corner.
            for tx in (x - 1, x):
                for ty in (y - 1, y):
                    if 0 <= tx < w - 1 and 0 <= ty < h - 1:
                        px = x + (NUDGE if tx == x else -NUDGE)
                        py = y + (NUDGE if ty == y else -NUDGE)
                        np.testing.assert_allclose(img.evaluate([[px, py]])[0], samples[y, x],
                                                   atol=1e-6)


# (2) Across every uncut tile side the image is continuous.
@given(bixel_arrays_any_point_bits(), st.data())
def test_continuous_across_uncut_tile_sides(arrays, data):
    samples, codes, p = arrays
    h, w = codes.shape
    img = bixels.BixelImage(samples, codes, point_bits=p)
    model = SpecModel(samples, codes, p)
    t = points_in(data.draw, 2, 2, 6)[:, 0]  # positions along a side, in [0, 1]
    for y in range(h - 1):
        for x in range(w - 1):
            # Vertical side between tiles (x-1, y) and (x, y), and horizontal side between
            # tiles (x, y-1) and (x, y).
            if x > 0 and model.edge_intact((x, y), (x, y + 1)):
                left = img.evaluate(np.column_stack([np.full_like(t, x - NUDGE), y + t]))
                right = img.evaluate(np.column_stack([np.full_like(t, x + NUDGE), y + t]))
                np.testing.assert_allclose(left, right, atol=1e-5)
            if y > 0 and model.edge_intact((x, y), (x + 1, y)):
                above = img.evaluate(np.column_stack([x + t, np.full_like(t, y - NUDGE)]))
                below = img.evaluate(np.column_stack([x + t, np.full_like(t, y + NUDGE)]))
                np.testing.assert_allclose(above, below, atol=1e-5)


# (3) With no cut sides the image is the bilinear interpolation of the samples, whatever
# the point bits hold.
@given(bixel_arrays_any_point_bits(boundary_free=True), st.data())
def test_boundary_free_images_are_bilinear(arrays, data):
    samples, codes, p = arrays
    h, w = codes.shape
    points = points_in(data.draw, w, h, 50, margin=0.5)
    img = bixels.BixelImage(samples, codes, point_bits=p)
    assert not img.has_boundaries()
    np.testing.assert_allclose(img.evaluate(points), bilinear(samples, points), atol=1e-6)


# (4) A patch reproduces a plane exactly when every sample it reads lies on the plane and
# every path bit it reads is intact; three-corner patches always do.
@given(bixel_arrays_any_point_bits(max_channels=1), st.floats(-2, 2), st.floats(-2, 2), st.floats(-2, 2),
       st.data())
def test_patches_reproduce_planes(arrays, a, b, c, data):
    _, codes, p = arrays
    h, w = codes.shape
    ys, xs = np.mgrid[0:h, 0:w]
    samples = (a + b * xs + c * ys).astype(np.float64)[:, :, None]
    img = bixels.BixelImage(samples.astype(np.float32), codes, point_bits=p)
    model = SpecModel(samples.astype(np.float32), codes, p)
    for x, y in points_in(data.draw, w, h, 40):
        e = model.evaluate(x, y)
        if all(e.paths_read):
            assert img.evaluate([[x, y]])[0, 0] == pytest.approx(a + b * x + c * y, abs=1e-4)


def loop_codes(w: int, h: int, inside: set[tuple[int, int]], rng, p: int) -> np.ndarray:
    """Random codes with p point bits, then every edge from an inside sample to an outside
    one cut and every edge between inside samples intact."""
    codes = rng.integers(0, 1 << (2 * p + 2), (h, w)).astype(np.int64)
    v_bit, h_bit = 1 << (2 * p + 1), 1 << (2 * p)
    for y in range(h):
        for x in range(w):
            for nx, ny, bit, ex, ey in ((x + 1, y, h_bit, x, y), (x, y + 1, v_bit, x, y)):
                if nx >= w or ny >= h:
                    continue
                a, b = (x, y) in inside, (nx, ny) in inside
                if a != b:
                    codes[ey, ex] &= ~bit
                elif a and b:
                    codes[ey, ex] |= bit
    return codes.astype(bixels.code_dtype(p))


LOOPS = {
    "one sample": {(3, 3)},
    "two samples": {(3, 3), (4, 3)},
    "three samples": {(3, 3), (4, 3), (3, 4)},
}


# (5) A region closed around one sample is constant, around two or three samples linear;
# and a closed region reads only its own samples.
@pytest.mark.parametrize("loop", LOOPS.values(), ids=LOOPS.keys())
@given(seed=st.integers(0, 2**32 - 1), p=POINT_BITS)
def test_small_closed_loops(loop, seed, p):
    rng = np.random.default_rng(seed)
    w = h = 8
    codes = loop_codes(w, h, loop, rng, p)
    samples = rng.uniform(-1, 1, (h, w, 1)).astype(np.float32)
    img = bixels.BixelImage(samples, codes, point_bits=p)
    other = samples.copy()
    outside = np.ones((h, w), bool)
    for x, y in loop:
        outside[y, x] = False
    other[outside] = rng.uniform(-1, 1, (int(outside.sum()), 1))
    img_other = bixels.BixelImage(other, codes, point_bits=p)
    v = {p: float(samples[p[1], p[0], 0]) for p in loop}
    checked = 0
    # Random points, and the loop's own samples (a loop's region may be too thin for any
    # random point to fall in, but always holds its samples).
    points = np.vstack([rng.uniform(1.0, 6.0, (600, 2)), np.array(sorted(loop), float)])
    for x, y in points:
        if not region_samples(img, x, y) <= loop:
            continue
        checked += 1
        value = img.evaluate([[x, y]])[0, 0]
        assert img_other.evaluate([[x, y]])[0, 0] == pytest.approx(value, abs=1e-5)
        if len(loop) == 1:
            assert value == pytest.approx(v[(3, 3)], abs=1e-5)
        elif len(loop) == 2:
            assert value == pytest.approx(v[(3, 3)] + (v[(4, 3)] - v[(3, 3)]) * (x - 3), abs=1e-5)
        elif 3 <= x <= 4 and 3 <= y <= 4:  # the tile holding all three: their plane
            plane = v[(3, 3)] + (v[(4, 3)] - v[(3, 3)]) * (x - 3) + (v[(3, 4)] - v[(3, 3)]) * (y - 3)
            assert value == pytest.approx(plane, abs=1e-5)
    assert checked > 0


def split_codes(codes: np.ndarray, p: int):
    """Codes as geometry: H-edge cuts (H, W-1), V-edge cuts (H-1, W), tile point indices."""
    c = codes.astype(np.int64)
    hcut = (c[:, :-1] >> (2 * p) & 1) == 0
    vcut = (c[:-1, :] >> (2 * p + 1) & 1) == 0
    i = (c[:-1, :-1] >> p) % (1 << p)
    j = c[:-1, :-1] % (1 << p)
    return hcut, vcut, i, j


def join_codes(hcut, vcut, i, j, p: int) -> np.ndarray:
    h, w = vcut.shape[0] + 1, hcut.shape[1] + 1
    codes = np.full((h, w), 3 << (2 * p), np.int64)
    codes[:, :-1] &= np.where(hcut, ~(1 << (2 * p)), -1)
    codes[:-1, :] &= np.where(vcut, ~(1 << (2 * p + 1)), -1)
    codes[:-1, :-1] |= (i << p) | j
    return codes.astype(bixels.code_dtype(p))


def mirror_x(samples, codes, points, p):
    hcut, vcut, i, j = split_codes(codes, p)
    w = codes.shape[1]
    out = join_codes(hcut[:, ::-1], vcut[:, ::-1], (1 << p) - 1 - i[:, ::-1], j[:, ::-1], p)
    return samples[:, ::-1], out, np.column_stack([w - 1 - points[:, 0], points[:, 1]]), p


def mirror_y(samples, codes, points, p):
    hcut, vcut, i, j = split_codes(codes, p)
    h = codes.shape[0]
    out = join_codes(hcut[::-1], vcut[::-1], i[::-1], (1 << p) - 1 - j[::-1], p)
    return samples[::-1], out, np.column_stack([points[:, 0], h - 1 - points[:, 1]]), p


def transpose(samples, codes, points, p):
    hcut, vcut, i, j = split_codes(codes, p)
    out = join_codes(vcut.T, hcut.T, j.T, i.T, p)
    return samples.transpose(1, 0, 2), out, points[:, ::-1], p


def rotate90(samples, codes, points, p):
    return mirror_x(*transpose(samples, codes, points, p))


SYMMETRIES = {
    "mirror x": [mirror_x],
    "mirror y": [mirror_y],
    "transpose": [transpose],
    "rotate 90": [rotate90],
    "rotate 180": [rotate90, rotate90],
    "rotate 270": [rotate90, rotate90, rotate90],
    "anti-transpose": [transpose, rotate90, rotate90],
}


# (6) The ten patch kinds map onto each other under the tile's rotations and mirrors:
# evaluating a rotated or mirrored image at the moved point gives the same value.
@pytest.mark.parametrize("steps", SYMMETRIES.values(), ids=SYMMETRIES.keys())
@given(bixel_arrays_any_point_bits(), st.data())
def test_rotations_and_mirrors(steps, arrays, data):
    samples, codes, p = arrays
    h, w = codes.shape
    points = points_in(data.draw, w, h, 40)
    want = bixels.BixelImage(samples, codes, point_bits=p).evaluate(points)
    s, c, q = samples, codes, points
    for step in steps:
        s, c, q, _ = step(s, c, q, p)
    got = bixels.BixelImage(np.ascontiguousarray(s), c, point_bits=p).evaluate(q)
    np.testing.assert_allclose(got, want, atol=1e-5)
