"""NaN and infinite sample values: kept, and contained.

A non-finite sample reaches only the evaluation points whose patch reads it, and only the
render pixels whose filter footprint meets a tile that reads it (the tiles it is a corner
of, and those extrapolating from it across an intact sample edge); everything else equals
what the same image gives with a finite value there. make refuses non-finite pixels.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import bixels
from support.display_model import footprint, output_size, pixel_centres
from support.strategies import bixel_arrays, points_in

BAD = st.sampled_from([math.nan, math.inf, -math.inf])


def with_bad_sample(samples, x, y, c, value):
    bad = samples.copy()
    bad[y, x, c] = value
    return bad


def same_bits(a, b) -> np.ndarray:
    """Elementwise bit equality (NaN equal to itself)."""
    def bits(v):
        return np.ascontiguousarray(v, np.float32).view(np.uint32)
    return bits(a) == bits(b)


@given(bixel_arrays(), st.data())
def test_a_bad_sample_reaches_only_the_points_whose_patch_reads_it(arrays, data):
    samples, codes = arrays
    h, w, channels = samples.shape
    x, y = data.draw(st.integers(0, w - 1)), data.draw(st.integers(0, h - 1))
    c, value = data.draw(st.integers(0, channels - 1)), data.draw(BAD)
    # Random points, every sample position (where zero weights meet the bad value), and
    # points beyond the edge, which clamp onto it.
    grid = np.mgrid[0:w, 0:h].reshape(2, -1).T.astype(float)
    points = np.vstack([points_in(data.draw, w, h, 60, margin=0.7), grid, grid * 1.3 - 0.4])
    good_img = bixels.BixelImage(samples, codes)
    bad_img = bixels.BixelImage(with_bad_sample(samples, x, y, c, value), codes)
    good, bad = good_img.evaluate(points), bad_img.evaluate(points)

    others = [k for k in range(channels) if k != c]
    assert same_bits(bad[:, others], good[:, others]).all()
    assert np.isfinite(good).all()
    for p, g, b in zip(points, good[:, c], bad[:, c]):
        patch = bad_img.patch_at(*p)
        tx, ty = patch["tile"]
        ox, oy = x - tx, y - ty
        row = patch["coefficients"][oy + 1, ox + 1] if -1 <= ox <= 2 and -1 <= oy <= 2 else np.zeros(4)
        dx, dy = patch["local"]
        weight = row[0] + row[1] * dx + row[2] * dy + row[3] * (dx * dy)
        if not row.any():
            assert same_bits(b, g), (p, b, g)
        elif abs(weight) > 1e-9:  # clearly read (rounding may leave a zero weight at 1e-17)
            assert not np.isfinite(b), (p, b)


def tiles_reading(codes: np.ndarray, x: int, y: int) -> set[tuple[int, int]]:
    """Tiles whose patches may read sample (x, y): those it is a corner of, and those with a
    corner one step away along an intact sample edge (the backward-difference
    extrapolations of spec section 5)."""
    h, w = codes.shape

    def intact(p, q):  # 4-neighbours p, q, both in the image
        (x0, y0), (x1, y1) = sorted([p, q])
        return bool(codes[y0, x0] & (0x40 if y0 == y1 else 0x80))

    tiles = set()
    for tx in range(w - 1):
        for ty in range(h - 1):
            for kx, ky in ((tx, ty), (tx + 1, ty), (tx + 1, ty + 1), (tx, ty + 1)):
                if (kx, ky) == (x, y):
                    tiles.add((tx, ty))
                out_x = kx - 1 if kx == tx else kx + 1  # away from the x-partner
                out_y = ky - 1 if ky == ty else ky + 1
                if (out_x, ky) == (x, y) and intact((kx, ky), (out_x, ky)):
                    tiles.add((tx, ty))
                if (kx, out_y) == (x, y) and intact((kx, ky), (kx, out_y)):
                    tiles.add((tx, ty))
    return tiles


def footprint_cells(n_out: int, size: int, scale: float, q: int, filt: str) -> list[set[int]]:
    """The tile columns (or rows) each output pixel's supersamples and centre fall in, and
    those its whole footprint meets (the area display filters the bilinear part over it)."""
    positions, _ = footprint(n_out, scale, q, filt)
    centres = pixel_centres(n_out, scale)
    radius = (1.0 if filt == "tent" else 0.5) / scale
    positions = np.hstack([positions, centres[:, None]])
    cells = np.minimum(np.floor(np.clip(positions, 0, size - 1)), size - 2).astype(int)
    spans = [range(int(np.floor(np.clip(c - radius, 0, size - 1))), int(np.floor(np.clip(c + radius, 0, size - 1))) + 1)
             for c in centres]
    return [set(row) | {min(t, size - 2) for t in span} for row, span in zip(cells, spans)]


@settings(max_examples=60)
@given(bixel_arrays(min_size=3, max_size=7), st.data())
def test_a_bad_sample_reaches_only_the_render_pixels_around_tiles_reading_it(arrays, data):
    samples, codes = arrays
    h, w, channels = samples.shape
    x, y = data.draw(st.integers(0, w - 1)), data.draw(st.integers(0, h - 1))
    c, value = data.draw(st.integers(0, channels - 1)), data.draw(BAD)
    scale = data.draw(st.sampled_from([1.0, 2.0, 2.5, 4.0]))
    q = data.draw(st.sampled_from([1, 2, 3, 4]))
    filt = data.draw(st.sampled_from(["tent", "box"]))
    options = dict(scale=scale, supersample=q, filter=filt)
    good = bixels.render(bixels.BixelImage(samples, codes), **options)
    bad = bixels.render(bixels.BixelImage(with_bad_sample(samples, x, y, c, value), codes), **options)

    others = [k for k in range(channels) if k != c]
    assert same_bits(bad[..., others], good[..., others]).all()
    assert np.isfinite(good).all()
    reading = tiles_reading(codes, x, y)
    wo, ho = output_size(w, h, scale)
    columns = footprint_cells(wo, w, scale, q, filt)
    rows = footprint_cells(ho, h, scale, q, filt)
    reached = np.array([[any((tx, ty) in reading for tx in columns[u] for ty in rows[v]) for u in range(wo)]
                        for v in range(ho)])
    np.testing.assert_array_equal(same_bits(bad[..., c], good[..., c])[~reached], True)
    # The pixel holding the bad sample shows it.
    assert not np.isfinite(bad[math.floor((y + 0.5) * scale), math.floor((x + 0.5) * scale), c])


def test_without_boundaries_samples_and_the_render_at_scale_1_keep_their_neighbours_out():
    """Weights of zero are not read: evaluated at the samples, and displayed at scale 1 by
    the paper's model, a boundary-free image is exactly its samples, non-finite ones included."""
    samples = np.random.default_rng(5).random((5, 6, 2), dtype=np.float32)
    samples[1, 2, 0], samples[4, 0, 1], samples[2, 5, 0] = np.nan, -np.inf, np.inf
    img = bixels.BixelImage(samples, model="paper")
    grid = np.mgrid[0:6, 0:5].reshape(2, -1).T.astype(float)
    assert same_bits(img.evaluate(grid), samples[grid[:, 1].astype(int), grid[:, 0].astype(int)]).all()
    assert same_bits(bixels.render(img, 1), samples).all()


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_make_refuses_a_non_finite_pixel_naming_where_it_is(value):
    pixels = np.zeros((4, 5, 3), np.float32)
    pixels[1, 3, 2] = value
    codes = np.full((4, 5), 0xC0, np.uint8)
    codes[1, 1] = 0x80
    with pytest.raises(bixels.BixelsError, match=r"finite pixels.*column 3, row 1, channel 2"):
        bixels.make(pixels, codes)
