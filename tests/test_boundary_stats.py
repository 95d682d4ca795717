"""BixelImage.boundary_stats: the counts `bixels info` prints, on hand-made graphs; and the
rasteriser's and the resizer's reports, which count the same graph."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import bixels
from support.strategies import bixel_arrays

H_CUT, V_CUT = 0xBF, 0x7F  # masks clearing the H and V bits


def stats(codes):
    return bixels.BixelImage(np.zeros(codes.shape), codes).boundary_stats()


def blank(n=7):
    return np.full((n, n), 0xC0, np.uint8)


def test_loop_around_one_sample():
    c = blank()
    c[3, 2] &= H_CUT; c[3, 3] &= H_CUT; c[2, 3] &= V_CUT; c[3, 3] &= V_CUT
    s = stats(c)
    assert (s["points"], s["segments"], s["closed_loops"], s["junctions"], s["dangling_ends"]) == (4, 4, 1, 0, 0)


def test_line_across_the_image():
    c = blank()
    c[:, 2] &= H_CUT  # a vertical boundary from the top edge to the bottom edge
    s = stats(c)
    assert (s["points"], s["segments"], s["edge_exits"], s["closed_loops"]) == (6, 7, 2, 0)
    assert s["tile_share"] == 6 / 36


def test_cross_is_a_junction_with_four_dangling_ends():
    c = blank()
    # Tile (3, 3) with all four sides cut, each leading one tile further and ending there.
    c[3, 3] &= H_CUT & V_CUT; c[4, 3] &= H_CUT; c[3, 4] &= V_CUT
    s = stats(c)
    assert (s["points"], s["junctions"], s["dangling_ends"], s["segments"]) == (5, 1, 4, 4)
    assert s["closed_loops"] == 0


def test_boundary_free():
    assert stats(blank())["points"] == 0


@settings(max_examples=40, deadline=None)
@given(st.integers(3, 24), st.integers(3, 24),
       st.lists(st.lists(st.tuples(st.floats(-2, 26), st.floats(-2, 26)), min_size=2, max_size=6),
                min_size=1, max_size=4))
def test_rasteriser_report_counts_what_boundary_stats_counts(w, h, lines):
    raster = bixels.rasterize([np.array(line) for line in lines], w, h)
    s = bixels.BixelImage(np.zeros((h, w)), raster.codes, point_bits=raster.point_bits).boundary_stats()
    r = raster.report
    assert (r.tiles_used, r.junctions, r.cut_edges) == (s["points"], s["junctions"], s["segments"])


@settings(max_examples=40, deadline=None)
@given(bixel_arrays(min_size=4, max_size=9), st.sampled_from([0.6, 1.3, 2.0]))
def test_resizer_report_counts_the_source_as_boundary_stats(arrays, scale):
    img = bixels.BixelImage(*arrays)
    _, report = bixels.resize(img, scale, return_report=True)
    s = img.boundary_stats()
    assert (report.source_points, report.source_junctions) == (s["points"], s["junctions"])
