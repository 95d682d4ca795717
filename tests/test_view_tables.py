"""The viewer's GPU tables (_core.view_tables): at random points of random images of every
point-bit count, the residue polynomial of the region slot the documented rule picks
equals evaluate() minus the boundary-free bilinear value. The rule is written here from
view_tables.hpp's description, independently of the page's shader, which the browser
tests check against render."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import bixels
from bixels import _core
from support.strategies import bixel_arrays_any_point_bits, points_in


def exit_parameter(bx: float, by: float, dx: float, dy: float) -> float:
    """Where the ray from the boundary point through (dx, dy) leaves the tile, as a
    perimeter parameter (AB: dx, BC: 1 + dy, CD: 2 + 1 - dx, DA: 3 + 1 - dy)."""
    ux, uy = dx - bx, dy - by
    to_x = (1 - bx) / ux if ux > 0 else -bx / ux if ux < 0 else math.inf
    to_y = (1 - by) / uy if uy > 0 else -by / uy if uy < 0 else math.inf
    if to_x < to_y:  # out through BC or DA
        y = by + to_x * uy
        return 1 + y if ux > 0 else 4 - y
    x = bx + to_y * ux
    return 3 - x if uy > 0 else x


def slot(record: np.ndarray, dx: float, dy: float) -> int:
    bx, by, cuts, count = record[0]
    cuts, count = int(cuts), int(count)
    s = exit_parameter(bx, by, dx, dy)
    crossings = [(side, record[1, side]) for side in range(4) if cuts >> side & 1]
    if count == 1:
        side, c = crossings[0]
        near = (dy < by, dx > bx, dy > by, dx < bx)[side]
        if not near:
            return -1
        # Measured from the side's first corner, going round through it.
        rel = lambda p: (p - side + 1) % 4 - 1  # noqa: E731
        return 0 if rel(s) < rel(c) else 1
    k = len(crossings) - 1
    for i, (_, c) in enumerate(crossings):
        if c <= s:
            k = i
    return k


@given(bixel_arrays_any_point_bits(min_size=2, max_size=9), st.data())
def test_the_slot_polynomial_is_the_residue(arrays, data):
    samples, codes, p = arrays
    img = bixels.BixelImage(samples, codes, point_bits=p)
    channels = min(img.channels, 3)
    tiles, records = _core.view_tables(img, channels)
    assert tiles.shape == (img.height - 1, img.width - 1)
    assert records.shape == (int((tiles >= 0).sum()), _core.VIEW_HEADER_TEXELS + _core.VIEW_MAX_REGIONS * channels, 4)
    # Records in row-major tile order.
    assert np.array_equal(tiles[tiles >= 0], np.arange(records.shape[0]))
    points = points_in(data.draw, img.width, img.height, 60)
    residue = img.evaluate(points)[:, :channels] - img.evaluate_bilinear(points)[:, :channels]
    for (x, y), want in zip(points, residue):
        tx, ty = min(int(x), img.width - 2), min(int(y), img.height - 2)
        dx, dy = x - tx, y - ty
        r = tiles[ty, tx]
        if r < 0:
            assert np.allclose(want, 0, atol=1e-6)
            continue
        k = slot(records[r], dx, dy)
        got = np.zeros(channels) if k < 0 else np.array(
            [records[r, _core.VIEW_HEADER_TEXELS + k * channels + c] @ [1, dx, dy, dx * dy] for c in range(channels)])
        assert np.allclose(got, want, atol=2e-5), (x, y, k)


def test_records_hold_the_tile_geometry():
    # One cut: H of sample (1, 1) cut, so tile (1, 1)'s side AB and tile (1, 0)'s side CD.
    codes = np.full((4, 4), 0xC0 | 3 << 3 | 5, np.uint8)
    codes[1, 1] &= 0xFF ^ 0x40
    img = bixels.BixelImage(np.zeros((4, 4), np.float32), codes)
    tiles, records = _core.view_tables(img, 1)
    assert (tiles >= 0).sum() == 2 and tiles[1, 1] >= 0 and tiles[0, 1] >= 0
    head = records[tiles[1, 1], 0]
    assert tuple(head) == (pytest.approx((3 + 0.5) / 8), pytest.approx((5 + 0.5) / 8), 1, 1)


def test_channels_out_of_range_are_refused():
    img = bixels.BixelImage(np.zeros((3, 3, 2), np.float32))
    with pytest.raises(bixels.BixelsError, match="channels must lie in 1-2 for an image of 2 channels, got 3"):
        _core.view_tables(img, 3)


def test_threads_give_the_same_tables():
    rng = np.random.default_rng(2)
    img = bixels.BixelImage(rng.random((120, 150, 3)).astype(np.float32),
                            rng.integers(0, 256, (120, 150)).astype(np.uint8))
    one, two = _core.view_tables(img, 3, threads=1), _core.view_tables(img, 3, threads=2)
    assert one[1].shape[0] > 1000  # enough records to be split over the threads
    assert np.array_equal(one[0], two[0]) and np.array_equal(one[1], two[1])
