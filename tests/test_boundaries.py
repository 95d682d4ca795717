"""Codes to boundaries: bixels.boundaries, boundaries_to_svg and the overlay picture."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings

import bixels
from support.boundary_oracle import boundary_points, cut_edges, tile_cut_counts
from support.strategies import bixel_arrays, bixel_arrays_any_point_bits


def image_with_cuts(w, h, v_cuts=(), h_cuts=(), points=None):
    """A bixel image whose listed V edges (x, y)-(x, y+1) and H edges (x, y)-(x+1, y) are cut,
    with boundary points (tile -> (i, j)), by default the grid point (3, 4) everywhere."""
    v = np.ones((h, w), bool)
    hh = np.ones((h, w), bool)
    for x, y in v_cuts:
        v[y, x] = False
    for x, y in h_cuts:
        hh[y, x] = False
    i = np.full((h, w), 3)
    j = np.full((h, w), 4)
    for (tx, ty), (pi, pj) in (points or {}).items():
        i[ty, tx], j[ty, tx] = pi, pj
    img = bixels.BixelImage(np.zeros((h, w), np.float32), bixels.encode_codes(v, hh, i, j))
    img.canonicalize_codes()
    return img


def bp(tx, ty, i=3, j=4):
    return (tx + (i + 0.5) / 8, ty + (j + 0.5) / 8)


def test_a_loop_around_one_sample_comes_back_closed():
    # Sample (2, 2) cut off from its four neighbours: the tiles around it form a loop.
    img = image_with_cuts(5, 5, v_cuts=[(2, 1), (2, 2)], h_cuts=[(1, 2), (2, 2)])
    lines = bixels.boundaries(img)
    assert len(lines) == 1
    loop = lines[0]
    assert loop.shape == (5, 2) and np.array_equal(loop[0], loop[-1])
    assert {tuple(p) for p in loop} == {bp(1, 1), bp(2, 1), bp(2, 2), bp(1, 2)}


def test_a_junction_splits_chains_and_exits_reach_the_image_edge():
    # A plus through tile (2, 2) of a 6 x 6 image, each arm running out of the image.
    w = h = 6
    v_cuts = [(x, 2) for x in (0, 1, 2, 3, 4, 5)]
    h_cuts = [(2, y) for y in (0, 1, 2, 3, 4, 5)]
    img = image_with_cuts(w, h, v_cuts=v_cuts, h_cuts=h_cuts)
    lines = bixels.boundaries(img)
    assert len(lines) == 4
    centre = bp(2, 2)
    ends = set()
    for line in lines:
        assert tuple(line[0]) == centre  # chains start at the junction
        ends.add(tuple(line[-1]))
    # Perpendicular exits, drawn on to the outer edge half a sample beyond the samples.
    assert ends == {(centre[0], -0.5), (centre[0], h - 0.5), (-0.5, centre[1]), (w - 0.5, centre[1])}


def test_dangling_ends_end_chains_at_their_point():
    img = image_with_cuts(6, 4, v_cuts=[(2, 1), (3, 1)], points={(1, 1): (6, 1), (3, 1): (2, 7)})
    lines = bixels.boundaries(img)
    assert len(lines) == 1
    assert {tuple(lines[0][0]), tuple(lines[0][-1])} == {bp(1, 1, 6, 1), bp(3, 1, 2, 7)}
    assert len(lines[0]) == 3


def test_no_boundaries_and_tiny_images():
    assert bixels.boundaries(bixels.BixelImage(np.zeros((4, 4), np.float32))) == []
    assert bixels.boundaries(bixels.BixelImage(np.zeros((1, 7), np.float32))) == []


def graph_facts(img):
    """Segments and vertices of the extracted polylines against the codes."""
    lines = bixels.boundaries(img)
    segments = sum(len(line) - 1 for line in lines)
    v_cut, h_cut = cut_edges(img)
    points = set(boundary_points(img).values())
    w, h = img.width, img.height
    for line in lines:
        for p in map(tuple, line):
            on_edge = p[0] in (-0.5, w - 0.5) or p[1] in (-0.5, h - 0.5)
            assert p in points or on_edge
    return lines, segments, np.count_nonzero(v_cut) + np.count_nonzero(h_cut)


@given(bixel_arrays_any_point_bits(min_size=2, max_size=9, max_channels=1))
def test_any_code_image_round_trips_through_its_boundaries(arrays):
    samples, codes, p = arrays
    img = bixels.BixelImage(samples, codes, point_bits=p)
    img.canonicalize_codes()
    h, w = codes.shape
    lines, segments, cuts = graph_facts(img)
    assert segments == cuts  # one polyline segment per cut side
    for line in lines:
        assert line.dtype == np.float64 and line.ndim == 2 and line.shape[1] == 2
    again = bixels.rasterize(lines, w, h, point_bits=p)
    np.testing.assert_array_equal(again.codes, img.codes)
    assert again.report.max_distance < 1e-12
    assert again.report.merged_pieces == 0


@settings(max_examples=25)
@given(bixel_arrays_any_point_bits(min_size=2, max_size=9, max_channels=1))
def test_any_code_image_round_trips_through_an_svg_file(tmp_path_factory, arrays):
    samples, codes, p = arrays
    img = bixels.BixelImage(samples, codes, point_bits=p)
    img.canonicalize_codes()
    if not img.has_boundaries():
        return
    path = tmp_path_factory.mktemp("svg") / "b.svg"
    bixels.boundaries_to_svg(img, path)
    np.testing.assert_array_equal(bixels.rasterize(path, img.width, img.height, point_bits=p).codes, img.codes)


def test_svg_output_is_plain_pixel_units(tmp_path):
    img = image_with_cuts(5, 5, v_cuts=[(2, 1), (2, 2)], h_cuts=[(1, 2), (2, 2)])
    path = tmp_path / "loop.svg"
    bixels.boundaries_to_svg(img, path)
    text = path.read_text()
    assert 'width="5" height="5" viewBox="0 0 5 5"' in text
    x, y = bp(1, 1)
    assert f"M {x + 0.5},{y + 0.5}" in text and " Z" in text
    assert [p.name for p in tmp_path.iterdir()] == ["loop.svg"]  # no temporary left behind


def test_svg_output_errors(tmp_path):
    line = [np.array([[0.2, 0.3], [2.6, 2.1]])]
    with pytest.raises(bixels.BixelsError, match="width and height"):
        bixels.boundaries_to_svg(line, tmp_path / "a.svg")
    with pytest.raises(bixels.BixelsFileError, match="no-such-dir"):
        bixels.boundaries_to_svg(line, tmp_path / "no-such-dir" / "a.svg", 4, 4)
    with pytest.raises(bixels.BixelsError, match="not finite"):
        bixels.boundaries_to_svg([np.array([[0.0, np.nan], [1, 1]])], tmp_path / "a.svg", 4, 4)


def test_overlay_draws_segments_and_points(tmp_path):
    PIL = pytest.importorskip("PIL.Image")
    samples = np.zeros((6, 7, 3), np.float32)
    samples[:, 4:] = 0.2
    r = bixels.rasterize([np.array([[3.6, -1.0], [3.6, 7.0]])], 7, 6)
    img = bixels.BixelImage(samples, r.codes, point_bits=r.point_bits)
    path = tmp_path / "overlay.png"
    pixels = bixels.overlay(img, path, scale=8)
    assert pixels.shape == (48, 56, 3) and pixels.dtype == np.uint8
    with PIL.open(path) as f:
        assert f.size == (56, 48)
        np.testing.assert_array_equal(np.asarray(f.convert("RGB")), pixels)
    red = (pixels[..., 0] == 255) & (pixels[..., 1] == 0)
    yellow = (pixels[..., 0] == 255) & (pixels[..., 1] == 255) & (pixels[..., 2] == 0)
    # The boundary sits near sample x = 3.6, output column (3.6 + 0.5) * 8 - 0.5 = 32.3.
    columns = np.nonzero(red.any(axis=0) | yellow.any(axis=0))[0]
    assert columns.min() >= 29 and columns.max() <= 35
    assert red.sum() > 20 and yellow.any()
    # Away from the boundary: the samples, enlarged.
    assert pixels[24, 4].tolist() == [0, 0, 0] and pixels[24, 52].tolist() == [51, 51, 51]
    assert tile_cut_counts(img).any()


def test_overlay_errors():
    img = bixels.BixelImage(np.zeros((3, 3), np.float32))
    with pytest.raises(bixels.BixelsError, match="scale"):
        bixels.overlay(img, scale=0)
    with pytest.raises(bixels.BixelsError, match="interpolation"):
        bixels.overlay(img, interpolation="cubic")
    assert bixels.overlay(img, scale=2, interpolation="nearest").shape == (6, 6, 3)

