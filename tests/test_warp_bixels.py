"""bixels._core.warp_bixels: a bixel image resampled through a transform into a new bixel
image (paper section 4.2, Figure 9). Checked against the spec model at the inverse-mapped
positions, against resize, through an affine warp and back, and with transforms given only
as their inverse (a callable, a displacement field), whose forward map is recovered
numerically."""

from __future__ import annotations

import math
import re
import threading

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import bixels
from bixels import _core, scenes
from support.spec_model import SpecModel
from support.strategies import bixel_arrays
from test_resize import canonical, cut_sides, scene_image

W = H = 64
SLOPE = 0.02  # the steepest plane in planar_regions


def planar_regions() -> bixels.BixelImage:
    """Two disks and the background, each region a plane of slope at most SLOPE."""
    loops = [scenes.disk(30.3, 28.6, 12.2), scenes.disk(46.1, 45.4, 8.7)]
    ys, xs = np.mgrid[0:H, 0:W].astype(np.float64)
    in1 = (xs - 30.3) ** 2 + (ys - 28.6) ** 2 < 12.2**2
    in2 = (xs - 46.1) ** 2 + (ys - 45.4) ** 2 < 8.7**2
    samples = np.where(in1, 0.2 + 0.01 * xs, np.where(in2, 0.9 - SLOPE * ys, 0.5 + 0.005 * (xs + ys)))
    r = bixels.rasterize(loops, W, H)
    return bixels.BixelImage(samples.astype(np.float32), r.codes, point_bits=r.point_bits)


def rotation_about_centre(angle: float, scale: float, size: int, source: tuple[int, int] = (W, H)) -> np.ndarray:
    """(2, 3) source -> destination: rotate by angle and scale about the centre of a source
    of `source` = (width, height) samples, which lands on the centre of a size x size
    destination."""
    c, s = math.cos(angle) * scale, math.sin(angle) * scale
    cx, cy, d = (source[0] - 1) / 2, (source[1] - 1) / 2, (size - 1) / 2
    return np.array([[c, -s, d - c * cx + s * cy], [s, c, d - s * cx - c * cy]])


def inverse_of(m: np.ndarray) -> np.ndarray:
    return np.linalg.inv(np.vstack([m, [0, 0, 1]]))[:2]


def affine_callable(m: np.ndarray):
    """The inverse map of affine m as a callable over destination coordinate arrays."""
    inv = inverse_of(m)
    return lambda x, y: (inv[0, 0] * x + inv[0, 1] * y + inv[0, 2], inv[1, 0] * x + inv[1, 1] * y + inv[1, 2])


@settings(max_examples=30)
@given(bixel_arrays(min_size=2, max_size=6), st.floats(-math.pi, math.pi), st.floats(1.0, 2.5))
def test_enlarging_warp_samples_are_the_source_at_the_inverse_positions(arrays, angle, scale):
    samples, codes = arrays
    img = bixels.BixelImage(samples, codes)
    m = rotation_about_centre(angle, scale, 12, (samples.shape[1], samples.shape[0]))
    out = _core.warp_bixels(img, m, (12, 12))
    inv = inverse_of(m)
    ys, xs = np.mgrid[0:12, 0:12].astype(np.float64)
    points = np.column_stack([(inv[0, 0] * xs + inv[0, 1] * ys + inv[0, 2]).ravel(),
                              (inv[1, 0] * xs + inv[1, 1] * ys + inv[1, 2]).ravel()])
    model = SpecModel(samples, codes)
    expected = model.evaluate_many(points).reshape(12, 12, -1)
    # A point on a boundary (x + y = 1.5 exactly, say) takes either side's value: there, the
    # value a hair away on some side.
    off = ~np.isclose(out.samples, expected, rtol=1e-5, atol=1e-5).all(axis=-1)
    for y, x in np.argwhere(off):
        p = points[y * 12 + x]
        near = model.evaluate_many(p + 1e-7 * np.array([[1, 1], [1, -1], [-1, 1], [-1, -1]]))
        assert np.isclose(near, out.samples[y, x], rtol=1e-5, atol=1e-5).all(axis=-1).any(), (x, y, p)


def test_resize_is_the_affine_warp():
    img = scene_image("shapes")
    for scale in (2.0, 0.5):
        m = np.array([[scale, 0, 0.5 * scale - 0.5], [0, scale, 0.5 * scale - 0.5]])
        size = (round(img.width * scale), round(img.height * scale))
        warped = _core.warp_bixels(img, m, size)
        resized = bixels.resize(img, scale)
        np.testing.assert_array_equal(warped.samples, resized.samples)
        np.testing.assert_array_equal(warped.codes, resized.codes)


def test_affine_warp_and_back_returns_the_image():
    """Enlarge 2x with a 20 degree turn, then apply the inverse (a reduction, averaged).
    Tolerances: the regions are planes, which bixel patches reproduce exactly and which a
    symmetric footprint averages to their centre value, so samples 2 samples clear of
    boundaries and 3 of the edges come back to float precision. Nearer a boundary the
    region-limited footprint is one-sided: its centroid moves by under a sample, so the
    value by under SLOPE. The cut sides come back in every tile; the points (1/8-sample
    steps) wherever the enlarged boundary still marks them (see test_resize)."""
    img = planar_regions()
    size = math.ceil(W * 2 * (math.cos(0.35) + math.sin(0.35))) + 4  # holds the turned image
    m = rotation_about_centre(0.35, 2.0, size)
    there = _core.warp_bixels(img, m, (size, size))
    back, report = _core.warp_bixels(there, inverse_of(m), (W, H), return_report=True)
    assert report.averaged_samples == W * H
    err = np.abs(back.samples - img.samples)[..., 0]
    boundary = np.zeros((H, W), bool)
    boundary[:-1, :-1] = cut_sides(img) > 0
    near = boundary.copy()
    for _ in range(2):
        near[1:] |= near[:-1]
        near[:-1] |= near[1:]
        near[:, 1:] |= near[:, :-1]
        near[:, :-1] |= near[:, 1:]
    clear = ~near
    clear[:3] = clear[-3:] = False
    clear[:, :3] = clear[:, -3:] = False
    assert err[clear].max() < 1e-5
    assert err.max() < SLOPE
    s0, s1 = cut_sides(img), cut_sides(back)
    np.testing.assert_array_equal(s0, s1)
    assert np.mean(canonical(back) == canonical(img)) >= 0.98


def test_inverse_only_callable_matches_the_affine_matrix():
    img = planar_regions()
    m = rotation_about_centre(0.6, 1.7, 120)
    calls, threads = [], set()
    inverse = affine_callable(m)

    def recording(x, y):
        calls.append(x.size)
        threads.add(threading.get_ident())
        return inverse(x, y)

    by_matrix = _core.warp_bixels(img, m, (120, 120))
    by_callable, report = _core.warp_bixels(img, recording, (120, 120), threads=2, return_report=True)
    np.testing.assert_allclose(by_callable.samples, by_matrix.samples, atol=1e-5)
    assert report.max_inverse_residual < 1e-8 and report.unmapped_points == 0
    # The densified, numerically mapped boundaries cut the same sides.
    np.testing.assert_array_equal(cut_sides(by_callable), cut_sides(by_matrix))
    assert threads == {threading.get_ident()}  # not thread-safe: called from this thread only
    assert len(calls) <= 60 and max(calls) >= 120 * 120  # in large batches


def test_callable_zooming_into_part_of_the_source_matches_the_matrix():
    # Most source boundary points lie outside the view: their forward positions are found
    # from the edge of the view onwards, and boundaries crossing its edge still cut it.
    img = scene_image("shapes")
    m = np.array([[8.0, 0, -8.0 * 20], [0, 8.0, -8.0 * 12]])  # 8x, looking at (20, 12) onwards
    by_matrix = _core.warp_bixels(img, m, (256, 256))
    by_callable, report = _core.warp_bixels(img, affine_callable(m), (256, 256), return_report=True)
    assert report.max_inverse_residual < 1e-8
    np.testing.assert_allclose(by_callable.samples, by_matrix.samples, atol=1e-5)
    sides_matrix, sides_callable = cut_sides(by_matrix), cut_sides(by_callable)
    assert np.count_nonzero(sides_matrix) > 200
    assert np.mean(sides_callable == sides_matrix) >= 0.99


def test_displacement_field_shift():
    img = planar_regions()
    field = np.zeros((H, W, 2))
    field[..., 0], field[..., 1] = 3.0, -2.0  # destination p shows source p + (3, -2)
    out = _core.warp_bixels(img, field)
    assert (out.width, out.height) == (W, H)
    np.testing.assert_allclose(out.samples[2:, :-3], img.samples[:-2, 3:], atol=1e-6)
    inner = (slice(4, -1), slice(1, -5))
    shifted = cut_sides(img)[:-2, 3:]
    np.testing.assert_array_equal(cut_sides(out)[2:, :-3][inner], shifted[inner])


def test_swirl_boundaries_follow_the_exact_forward_map():
    """A swirl given as its inverse only: the boundaries, placed by Newton's method and
    subdivided, cut the sides that rasterising the source boundaries pushed through the
    exact forward map (the swirl the other way) cuts."""
    img = scene_image("shapes")
    cx, cy = (img.width - 1) / 2, (img.height - 1) / 2

    def turned(x, y, sign):
        dx, dy = x - cx, y - cy
        a = sign * 0.8 * np.exp(-(dx * dx + dy * dy) / 900.0)
        return cx + np.cos(a) * dx - np.sin(a) * dy, cy + np.sin(a) * dx + np.cos(a) * dy

    out, report = _core.warp_bixels(img, lambda x, y: turned(x, y, 1), (img.width, img.height),
                                    return_report=True)
    assert report.unmapped_points == 0 and report.max_inverse_residual < 1e-6
    exact = []
    for line in bixels.boundaries(img):
        t = np.linspace(0, 1, 17)[:-1]
        dense = np.vstack([a + (b - a) * t[:, None] for a, b in zip(line[:-1], line[1:])] + [line[-1:]])
        exact.append(np.column_stack(turned(dense[:, 0], dense[:, 1], -1)))
    reference = bixels.rasterize(exact, img.width, img.height)
    mine, theirs = cut_sides(out), cut_sides(reference)
    boundary = (mine > 0) | (theirs > 0)
    assert np.mean(mine[boundary] == theirs[boundary]) >= 0.97
    assert abs(report.raster.max_distance - reference.report.max_distance) < 0.25


def test_warping_with_the_identity_keeps_the_image():
    img = scene_image("text")
    out = _core.warp_bixels(img, np.array([[1.0, 0, 0], [0, 1.0, 0]]))
    assert out.model == img.model
    np.testing.assert_array_equal(out.samples, img.samples)
    np.testing.assert_array_equal(canonical(out), canonical(img))


@pytest.mark.parametrize("transform, size, message", [
    (np.zeros((3, 3)), (8, 8), "transform must be a (2, 3) affine matrix"),
    (np.array([[1.0, 0, 0], [2.0, 0, 0]]), (8, 8), "singular"),
    (np.array([[1.0, 0, np.nan], [0, 1.0, 0]]), (8, 8), "non-finite"),
    (np.zeros((8, 8, 2)), (9, 8), "size must be (8, 8)"),
    (np.array([[1.0, 0, 0], [0, 1.0, 0]]), (1, 8), "an output of at least 2 x 2 samples"),
    (np.array([[1.0, 0, 0], [0, 1.0, 0]]), "8x8", "size must be (width, height)"),
    (lambda x, y: (x,), (8, 8), "the callable must return two arrays"),
    (lambda x, y: (x * np.nan, y * np.nan), (8, 8), "no finite source position"),
])
def test_bad_arguments(transform, size, message):
    img = bixels.BixelImage(np.zeros((8, 8), np.float32))
    with pytest.raises(bixels.BixelsError, match=re.escape(message)):
        _core.warp_bixels(img, transform, size)


def test_bad_image():
    with pytest.raises(bixels.BixelsError, match="img must be a BixelImage, got list"):
        _core.warp_bixels([[0.0]], np.array([[1.0, 0, 0], [0, 1.0, 0]]), (4, 4))


def test_callable_errors_propagate():
    def broken(x, y):
        raise KeyError("inside the transform")

    with pytest.raises(KeyError, match="inside the transform"):
        _core.warp_bixels(bixels.BixelImage(np.zeros((8, 8), np.float32)), broken, (8, 8))


def test_sizes_are_read_as_for_pixel_warps():
    # One size rule for both outputs: whole numbers, floats included.
    img = planar_regions()
    m = np.array([[1.0, 0, 0], [0, 1.0, 0]])
    out = bixels.warp_bixels(img, m, size=(20.0, 16.0))
    assert (out.width, out.height) == (20, 16)
    assert bixels.warp(img, m, size=(20.0, 16.0)).shape[:2] == (16, 20)
