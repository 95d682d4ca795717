"""bixels.rasterize on several threads gives exactly what it gives on one: the same codes
and the same report, max_distance included."""

from __future__ import annotations

import math

import numpy as np
import pytest

import bixels
from bixels import _core, scenes


def circle(cx, cy, r, n):
    t = np.linspace(0, 2 * math.pi, n)
    c = np.column_stack([cx + r * np.cos(t), cy + r * np.sin(t)])
    c[-1] = c[0]
    return c


def many_shapes(size: int, seed: int) -> list[np.ndarray]:
    """Circles, crossing strokes and loops leaving the image: every kind of tile, on many rows."""
    rng = np.random.default_rng(seed)
    lines = [circle(*rng.uniform(0, size, 2), rng.uniform(0.5, size / 6), int(rng.integers(6, 200)))
             for _ in range(size // 2)]
    lines += [rng.uniform(-3, size + 3, (int(rng.integers(2, 12)), 2)) for _ in range(size // 4)]
    return lines


def assert_same(a, b):
    np.testing.assert_array_equal(a.codes, b.codes)
    assert a.report.as_dict() == b.report.as_dict()


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_threads_do_not_change_polylines_rasterised(seed):
    lines = many_shapes(160, seed)
    one = _core.rasterize(lines, 160, 150, threads=1)
    assert one.report.tiles_used > 1000
    for threads in (2, 3, 0):
        assert_same(_core.rasterize(lines, 160, 150, threads=threads), one)


@pytest.mark.parametrize("scale", [2.0, 0.5])
def test_threads_do_not_change_resized_scene_boundaries(scale):
    scene = scenes.scene("shapes")
    lines = [(b + 0.5) * scale - 0.5 for b in scenes.boundaries(scene)]
    w, h = round(scene.width * scale), round(scene.height * scale)
    assert_same(_core.rasterize(lines, w, h, threads=2), _core.rasterize(lines, w, h, threads=1))


def test_threads_do_not_change_label_codes():
    rng = np.random.default_rng(5)
    labels = (rng.random((24, 24)) * 4).astype(np.int64).repeat(16, 0).repeat(16, 1)
    assert_same(_core.codes_from_labels(labels, 4, threads=2), _core.codes_from_labels(labels, 4, threads=1))


def test_negative_threads_are_refused():
    with pytest.raises(bixels.BixelsError, match="threads"):
        _core.rasterize([np.array([[0.0, 0.5], [3.0, 0.5]])], 4, 4, threads=-1)
