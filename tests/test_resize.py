"""bixels.resize: bixel images on a new sample grid (paper section 4.2), checked against
independent derivations: the spec model evaluated at the new sample positions, hat-function
integrals for the area average of a boundary-free image, a brute-force region-aware
average built on the spec model and a breadth-first labelling of regions, and renders."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import bixels
from bixels import quality, scenes
from support.boundary_oracle import cut_edges
from support.spec_model import SpecModel
from support.strategies import bixel_arrays

SCENES = ("shapes", "text", "wedges", "spokes")


def new_positions(n_in: int, n_out: int, scale: float) -> np.ndarray:
    """Spec section 1: new sample X sits at source (X + 0.5) / s - 0.5."""
    return (np.arange(n_out) + 0.5) / scale - 0.5


def canonical(img: bixels.BixelImage) -> np.ndarray:
    p = img.point_bits
    v_bit, h_bit = 1 << (2 * p + 1), 1 << (2 * p)
    c = img.codes.astype(np.int64)
    c[-1, :] |= v_bit
    c[:, -1] |= h_bit
    keep_point = np.zeros(c.shape, bool)
    keep_point[:-1, :-1] = cut_sides(img) > 0
    return np.where(keep_point, c, c & (v_bit | h_bit))


def cut_sides(img) -> np.ndarray:
    """Per tile, a 4-bit mask of its cut sides (AB, CD, DA, BC)."""
    v, h = cut_edges(img)
    return h[:-1, :-1] | h[1:, :-1] << 1 | v[:-1, :-1] << 2 | v[:-1, 1:] << 3


def regions_bfs(img) -> np.ndarray:
    """Connected components of samples over intact sample edges, by breadth-first search."""
    v_cut, h_cut = cut_edges(img)
    h, w = v_cut.shape
    label = -np.ones((h, w), np.int64)
    n = 0
    for y0 in range(h):
        for x0 in range(w):
            if label[y0, x0] >= 0:
                continue
            label[y0, x0] = n
            queue = [(x0, y0)]
            while queue:
                x, y = queue.pop()
                steps = []
                if x + 1 < w and not h_cut[y, x]:
                    steps.append((x + 1, y))
                if x > 0 and not h_cut[y, x - 1]:
                    steps.append((x - 1, y))
                if y + 1 < h and not v_cut[y, x]:
                    steps.append((x, y + 1))
                if y > 0 and not v_cut[y - 1, x]:
                    steps.append((x, y - 1))
                for q in steps:
                    if label[q[1], q[0]] < 0:
                        label[q[1], q[0]] = n
                        queue.append(q)
            n += 1
    return label


def scene_image(name: str) -> bixels.BixelImage:
    """A scene's area-sampled pixels as samples, with its exact boundaries rasterised."""
    scene = scenes.scene(name)
    r = bixels.rasterize(scenes.boundaries(scene), scene.width, scene.height)
    return bixels.BixelImage(scenes.render_truth(scene), r.codes, point_bits=r.point_bits)


# --- enlarging ----------------------------------------------------------------------------

@settings(max_examples=40)
@given(bixel_arrays(min_size=2, max_size=6), st.floats(1.0, 3.5), st.floats(1.0, 3.5))
def test_enlarged_samples_are_the_source_at_the_new_positions(arrays, sx, sy):
    samples, codes = arrays
    img = bixels.BixelImage(samples, codes)
    out = bixels.resize(img, (sx, sy))
    h, w = samples.shape[:2]
    assert (out.width, out.height) == (math.floor(w * sx + 0.5), math.floor(h * sy + 0.5))
    xs = new_positions(w, out.width, sx)
    ys = new_positions(h, out.height, sy)
    points = np.array([(x, y) for y in ys for x in xs])
    expected = SpecModel(samples, codes).evaluate_many(points).reshape(out.height, out.width, -1)
    np.testing.assert_allclose(out.samples, expected, rtol=1e-5, atol=1e-5)


def test_scale_and_size_forms_agree():
    img = scene_image("shapes")
    by_scale = bixels.resize(img, 1.5)
    by_size = bixels.resize(img, size=(192, 192))
    np.testing.assert_array_equal(by_scale.samples, by_size.samples)
    np.testing.assert_array_equal(by_scale.codes, by_size.codes)
    assert by_scale.channel_names == img.channel_names


def test_identity_keeps_image():
    img = scene_image("wedges")
    for model in ("area", "paper"):
        img.model = model
        out = bixels.resize(img, 1)
        assert out.model == model
        np.testing.assert_array_equal(out.samples, img.samples)
        np.testing.assert_array_equal(canonical(out), canonical(img))


@pytest.mark.parametrize("name", SCENES)
def test_render_of_enlarged_matches_render_at_double_scale(name):
    img = scene_image(name)
    enlarged = bixels.resize(img, 2)
    assert quality.psnr(bixels.render(enlarged, 4), bixels.render(img, 8)) >= 35


def test_small_enlargement_reports_its_deviation():
    img = scene_image("text")
    out, report = bixels.resize(img, 1.1, return_report=True)
    assert (out.width, out.height) == (141, 141)
    assert report.raster.tiles_used > report.source_points  # new points in new tiles
    assert 0 < report.raster.max_distance < 2.0  # the point grid only approximates 1.1x
    assert report.averaged_samples == 0  # enlarging: point evaluation


# --- reducing -----------------------------------------------------------------------------

def hat_average_weights(n_in: int, factor: int) -> np.ndarray:
    """Row X: the average over new sample X's footprint [k X - 0.5, k X + k - 0.5] of each
    source sample's hat function (the bilinear interpolant's basis, clamped at the ends),
    integrated exactly: each hat is linear between sample positions."""
    n_out = n_in // factor
    weights = np.zeros((n_out, n_in))
    for X in range(n_out):
        lo, hi = factor * X - 0.5, factor * X + factor - 0.5
        # The interpolant is linear on [j, j+1] and constant beyond the ends; split there.
        cuts = np.unique(np.clip(np.concatenate([[lo, hi], np.arange(n_in)]), lo, hi))
        for a, b in zip(cuts[:-1], cuts[1:]):
            for t, wq in ((a, 0.5), (b, 0.5)):  # trapezoid: exact for linear pieces
                p = min(max(t, 0.0), n_in - 1.0)
                j = min(int(p), n_in - 2)
                f = p - j
                weights[X, j] += wq * (b - a) * (1 - f)
                weights[X, j + 1] += wq * (b - a) * f
        weights[X] /= hi - lo
    return weights


@pytest.mark.parametrize("factor", [2, 3, 4])
def test_reducing_boundary_free_image_is_its_area_average(factor):
    rng = np.random.default_rng(factor)
    samples = rng.uniform(-1, 1, (6 * factor, 5 * factor, 2)).astype(np.float32)
    img = bixels.BixelImage(samples)
    out, report = bixels.resize(img, 1 / factor, return_report=True)
    wx = hat_average_weights(samples.shape[1], factor)
    wy = hat_average_weights(samples.shape[0], factor)
    expected = np.einsum("Yy,yxc,Xx->YXc", wy, samples.astype(np.float64), wx)
    np.testing.assert_allclose(out.samples, expected, atol=2e-6)
    assert not out.has_boundaries()
    assert report.averaged_samples == out.width * out.height and report.region_limited_samples == 0
    # The same as area-averaging the image rendered with the box filter: 4 factor x 4 factor
    # pixels at scale 4 cover each new sample's footprint.
    rendered = bixels.render(img, 4, filter="box").astype(np.float64)
    k = 4 * factor
    blocks = rendered.reshape(out.height, k, out.width, k, 2).mean(axis=(1, 3))
    np.testing.assert_allclose(out.samples, blocks, atol=2e-5)


@settings(max_examples=25)
@given(bixel_arrays(min_size=4, max_size=8, max_channels=2), st.sampled_from([0.4517, 0.6123, 0.7931]))
def test_region_aware_average_matches_brute_force(arrays, scale):
    # Scales without short fractions keep supersamples off the boundary segments (between
    # points on the 1/8 grid), where the region would be a tie of rounding.
    samples, codes = arrays
    img = bixels.BixelImage(samples, codes)
    out = bixels.resize(img, scale)
    model = SpecModel(samples, codes)
    label = regions_bfs(img)
    h, w = samples.shape[:2]

    def region(px, py):
        e = model.evaluate(px, py)
        tx, ty = e.tile
        corner = e.region[0]
        ox, oy = {"A": (0, 0), "B": (1, 0), "C": (1, 1), "D": (0, 1)}[corner]
        return label[ty + oy, tx + ox], e.value

    span = 1 / scale  # source samples per new sample: the footprint's side
    n = math.ceil(2 * span)  # ResampleOptions.footprint_density = 2 per source sample
    offsets = ((np.arange(n) + 0.5) / n - 0.5) * span
    xs, ys = new_positions(w, out.width, scale), new_positions(h, out.height, scale)
    for Y, py in enumerate(ys):
        for X, px in enumerate(xs):
            own, centre = region(min(max(px, 0), w - 1), min(max(py, 0), h - 1))
            kept = []
            for oy in offsets:
                for ox in offsets:
                    qx = min(max(px + ox, 0.0), w - 1.0)
                    qy = min(max(py + oy, 0.0), h - 1.0)
                    lab, value = region(qx, qy)
                    if lab == own:
                        kept.append(value)
            expected = np.mean(kept, axis=0) if kept else centre
            np.testing.assert_allclose(out.samples[Y, X], expected, rtol=1e-4, atol=1e-4)


def test_region_aware_average_does_not_mix_across_a_boundary():
    # Two constant halves: every reduced sample keeps its own half's value exactly.
    samples = np.zeros((32, 32), np.float32)
    samples[:, 15:] = 1
    r = bixels.rasterize([np.array([[14.3, -1.0], [14.6, 33.0]])], 32, 32)
    img = bixels.BixelImage(samples, r.codes, point_bits=r.point_bits)
    out, report = bixels.resize(img, 0.25, return_report=True)
    assert set(np.unique(out.samples)) == {0.0, 1.0}
    assert report.region_limited_samples > 0
    assert out.has_boundaries()


def test_islands_too_small_for_the_new_grid_are_dropped():
    scene_loops = [scenes.disk(10.3, 10.6, 1.2), scenes.disk(40.2, 40.4, 14.0)]
    r = bixels.rasterize(scene_loops, 64, 64)
    img = bixels.BixelImage(np.zeros((64, 64), np.float32), r.codes, point_bits=r.point_bits)
    out, report = bixels.resize(img, 0.125, return_report=True)
    assert report.vanished_regions == 1 and report.dropped_regions == 1
    assert report.dropped_segments > 0
    assert report.merged_points > 0
    tiles = cut_sides(out) > 0
    assert not tiles[:3, :3].any()  # the small disk is gone
    assert tiles[3:, 3:].any()  # the large one stays


@pytest.mark.parametrize("name", SCENES)
def test_enlarging_then_reducing_returns_the_codes(name):
    img = scene_image(name)
    back = bixels.resize(bixels.resize(img, 2), 0.5)
    assert (back.width, back.height) == (img.width, img.height)
    assert np.mean(canonical(back) == canonical(img)) >= 0.95
    # Boundary tiles alone: the cut sides come back; the points of most of them too.
    s0, s1 = cut_sides(img), cut_sides(back)
    boundary = (s0 > 0) | (s1 > 0)
    assert np.mean(s0[boundary] == s1[boundary]) >= 0.98
    same_point = canonical(back)[:-1, :-1] == canonical(img)[:-1, :-1]
    assert np.mean(same_point[boundary]) >= 0.75


# --- threads and inputs -------------------------------------------------------------------

def test_threads_give_the_same_result():
    img = scene_image("spokes")
    for scale in (2.0, 0.4):
        one = bixels.resize(img, scale, threads=1)
        two = bixels.resize(img, scale, threads=2)
        np.testing.assert_array_equal(one.samples, two.samples)
        np.testing.assert_array_equal(one.codes, two.codes)


def test_report_fields():
    _, report = bixels.resize(scene_image("shapes"), 0.5, return_report=True)
    assert isinstance(report, bixels.ResizeReport)
    d = report.as_dict()
    assert d["raster"]["tiles_used"] == report.raster.tiles_used
    assert d["merged_points"] == report.merged_points > 0
    assert 0 < report.raster.max_distance < 1
    assert "ResizeReport" in repr(report)


@pytest.mark.parametrize("kwargs, message", [
    ({"scale": 0}, "scale x must be positive and finite, got 0"),
    ({"scale": -2}, "scale x must be positive and finite, got -2"),
    ({"scale": float("nan")}, "scale x must be positive and finite, got nan"),
    ({"scale": float("inf")}, "must be positive and finite, got inf"),
    ({"scale": (2, 0)}, "scale y must be positive and finite"),
    ({"scale": (1, 2, 3)}, "scale must be a number or (sx, sy)"),
    ({"scale": "2"}, "scale must be a number, got str"),
    ({"scale": 0.1}, "at least 2 x 2"),
    ({"scale": 1e12}, "too large"),
    ({}, "give either scale or size"),
    ({"scale": 2, "size": (8, 8)}, "not both"),
    ({"size": (1, 5)}, "an output of at least 2 x 2 samples, got 1 x 5"),
    ({"size": (2.5, 4)}, "size must hold whole numbers of samples"),
    ({"size": 8}, "size must be (width, height)"),
])
def test_bad_arguments(kwargs, message):
    img = bixels.BixelImage(np.zeros((8, 8), np.float32))
    with pytest.raises(bixels.BixelsError, match=re.escape(message)):
        bixels.resize(img, **kwargs)


def test_bad_images():
    with pytest.raises(bixels.BixelsError, match="img must be a BixelImage, got ndarray"):
        bixels.resize(np.zeros((8, 8)), 2)
    with pytest.raises(bixels.BixelsError, match="source of at least 2 x 2"):
        bixels.resize(bixels.BixelImage(np.zeros((1, 8), np.float32)), 2)
