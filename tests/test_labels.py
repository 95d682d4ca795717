"""Label maps and soft masks to codes: bixels.codes_from_labels and codes_from_mask."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import bixels
from support.boundary_oracle import boundary_points, canonical, cut_edges, tile_cut_counts


def label_edges(labels):
    """(v_cut, h_cut): the sample edges joining different labels."""
    v = np.zeros(labels.shape, bool)
    h = np.zeros(labels.shape, bool)
    v[:-1] = labels[:-1] != labels[1:]
    h[:, :-1] = labels[:, :-1] != labels[:, 1:]
    return v, h


def assert_cuts_are_label_changes(result, labels):
    v_exp, h_exp = label_edges(labels)
    v_got, h_got = cut_edges(result)
    np.testing.assert_array_equal(v_got, v_exp)
    np.testing.assert_array_equal(h_got, h_exp)
    np.testing.assert_array_equal(canonical(result), result.codes)


def label_maps(max_labels):
    return st.integers(2, 10).flatmap(lambda h: st.integers(2, 10).flatmap(
        lambda w: hnp.arrays(np.int32, (h, w), elements=st.integers(0, max_labels - 1))))


@given(label_maps(2))
def test_two_labels_cut_every_edge_between_them_and_no_other(labels):
    assert_cuts_are_label_changes(bixels.codes_from_labels(labels), labels)


@given(label_maps(5))
def test_many_labels_cut_every_edge_between_them_and_no_other(labels):
    r = bixels.codes_from_labels(labels)
    assert_cuts_are_label_changes(r, labels)
    # Three or four labels around a tile meet at one point: a junction.
    counts = tile_cut_counts(r)
    assert r.report.junctions == np.count_nonzero(counts >= 3)


def test_points_sit_between_the_labels():
    # A vertical step between columns 3 and 4: the boundary runs midway, x = 3.5.
    labels = np.zeros((6, 8), np.int64)
    labels[:, 4:] = 7
    r = bixels.codes_from_labels(labels)
    assert_cuts_are_label_changes(r, labels)
    for (tx, ty), (x, y) in boundary_points(r).items():
        assert tx == 3 and abs(x - 3.5) <= 1 / 16
    # A diagonal corner between labels: the point cuts the corner, not the tile centre.
    labels = np.zeros((4, 4), np.int64)
    labels[0, 0] = 1
    (tile, (x, y)), = boundary_points(bixels.codes_from_labels(labels)).items()
    assert tile == (0, 0) and x + y < 0.7


@pytest.mark.parametrize("factor", [1, 3, 5])
def test_a_finer_label_map_places_a_disc_accurately(factor):
    # A disc at factor times the sample resolution; at odd factors samples sit on map
    # pixel centres, so the cuts are exactly the label changes between samples.
    w, h, cx, cy, radius = 20, 18, 9.4, 8.3, 5.6
    j, i = np.mgrid[0:h * factor, 0:w * factor]
    x, y = (i + 0.5) / factor - 0.5, (j + 0.5) / factor - 0.5
    fine = (np.hypot(x - cx, y - cy) < radius).astype(np.int64)
    r = bixels.codes_from_labels(fine, factor=factor)
    samples = fine[factor // 2::factor, factor // 2::factor]
    assert_cuts_are_label_changes(r, samples)
    worst = max(abs(math.dist(p, (cx, cy)) - radius) for p in boundary_points(r).values())
    # The finer the map, the nearer the points come to the true circle.
    assert worst <= {1: 0.6, 3: 0.2, 5: 0.15}[factor]


@given(st.integers(2, 10).flatmap(lambda h: st.integers(2, 10).flatmap(
    lambda w: hnp.arrays(np.float64, (h, w), elements=st.sampled_from([0.0, 0.1, 0.3, 0.45, 0.55, 0.8, 1.0])))))
def test_a_random_mask_cuts_exactly_where_it_crosses_its_level(alpha):
    assert_cuts_are_label_changes(bixels.codes_from_mask(alpha), (alpha >= 0.5).astype(int))


def test_a_soft_mask_follows_its_half_level_contour():
    w, h, cx, cy, radius = 24, 20, 11.3, 9.6, 6.2
    y, x = np.mgrid[0:h, 0:w]
    alpha = np.clip(radius - np.hypot(x - cx, y - cy) + 0.5, 0, 1)  # an anti-aliased disc
    r = bixels.codes_from_mask(alpha)
    assert_cuts_are_label_changes(r, (alpha >= 0.5).astype(int))
    for p in boundary_points(r).values():
        assert abs(math.dist(p, (cx, cy)) - radius) <= 0.15
    assert r.report.max_distance <= 0.15
    # The contours themselves are closed and lie on the circle.
    (loop,) = bixels._core.mask_contours(alpha)
    assert np.array_equal(loop[0], loop[-1])
    assert np.max(np.abs(np.hypot(loop[:, 0] - cx, loop[:, 1] - cy) - radius)) < 0.1


def test_a_mask_at_higher_resolution_and_its_level():
    factor, w, h = 4, 10, 8
    j, i = np.mgrid[0:h * factor, 0:w * factor]
    x = (i + 0.5) / factor - 0.5
    alpha = np.clip((x - 4.3) * 0.5 + 0.5, 0, 1)  # crosses 0.5 at x = 4.3, 0.8 at x = 4.9
    for level, edge in [(0.5, 4.3), (0.8, 4.9)]:
        r = bixels.codes_from_mask(alpha, factor=factor, level=level)
        points = boundary_points(r)
        assert {t[0] for t in points} == {4}
        assert all(abs(px - edge) <= 0.07 for px, _ in points.values())


def test_a_contour_leaving_the_map_cuts_its_edge_edges():
    labels = np.zeros((5, 6), np.int64)
    labels[:, :2] = 1  # boundary from top to bottom between columns 1 and 2
    r = bixels.codes_from_labels(labels)
    assert_cuts_are_label_changes(r, labels)
    img = bixels.BixelImage(np.zeros((5, 6), np.float32), r.codes, point_bits=r.point_bits)
    (line,) = bixels.boundaries(img)
    assert sorted([line[0][1], line[-1][1]]) == [-0.5, 4.5]


@pytest.mark.parametrize("call, message", [
    (lambda: bixels.codes_from_labels(np.zeros((4, 4, 2), np.int32)), "2-D"),
    (lambda: bixels.codes_from_labels(np.zeros((4, 4), np.float32)), "integers"),
    (lambda: bixels.codes_from_labels(np.zeros((7, 8), np.int32), factor=2), "whole number of 2 x 2"),
    (lambda: bixels.codes_from_labels(np.zeros((2, 3), np.int32), factor=2), "whole number"),
    (lambda: bixels.codes_from_labels(np.zeros((4, 4), np.int32), factor=4), "fewer than 2 x 2"),
    (lambda: bixels.codes_from_labels(np.zeros((4, 4), np.int32), factor=0), "at least 1"),
    (lambda: bixels.codes_from_mask(np.array([[0, 1], [np.nan, 0]])), "row 1, column 0"),
    (lambda: bixels.codes_from_mask(np.zeros((4, 4)), level=math.inf), "level"),
    (lambda: bixels.codes_from_mask(np.zeros(4)), "2-D"),
])
def test_wrong_maps_are_refused_clearly(call, message):
    with pytest.raises(bixels.BixelsError, match=message):
        call()
