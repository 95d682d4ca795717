"""Vector boundaries to codes: bixels.rasterize on polylines and SVG files."""

from __future__ import annotations

import math
import textwrap

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

import bixels
from support.boundary_oracle import (boundary_points, canonical, cut_edges, directed_distance, hausdorff,
                             separated_edges, tile_cut_counts)


def assert_cuts_follow(polylines, result, w, h):
    """Every cut edge is separated by the input, and every separated edge is cut."""
    expected_v, expected_h = separated_edges(polylines, w, h)
    got_v, got_h = cut_edges(result)
    np.testing.assert_array_equal(got_v, expected_v)
    np.testing.assert_array_equal(got_h, expected_h)


def assert_report_counts(result):
    counts = tile_cut_counts(result)
    r = result.report
    assert r.tiles_used == np.count_nonzero(counts)
    assert r.junctions == np.count_nonzero(counts >= 3)
    v_cut, h_cut = cut_edges(result)
    assert r.cut_edges == np.count_nonzero(v_cut) + np.count_nonzero(h_cut)
    assert np.array_equal(canonical(result), result.codes)


def circle(cx, cy, r, tol=0.02):
    n = math.ceil(2 * math.pi / (2 * math.acos(1 - tol / r))) + 1
    t = np.linspace(0, 2 * math.pi, n)
    c = np.column_stack([cx + r * np.cos(t), cy + r * np.sin(t)])
    c[-1] = c[0]
    return c


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(textwrap.dedent(text).strip() + "\n")
    return p


def nearest_point_distance(r, p):
    return min(math.dist(p, q) for q in boundary_points(r).values())


# -- hand-made shapes -------------------------------------------------------------------

def test_square_with_subpixel_corners_keeps_its_corners():
    corners = [(2.3, 2.2), (9.7, 2.4), (9.6, 8.3), (2.1, 7.8)]
    square = np.array(corners + corners[:1])
    r = bixels.rasterize([square], 12, 11)
    assert_cuts_follow([square], r, 12, 11)
    assert_report_counts(r)
    # Each corner stays a boundary point, at the grid point nearest it (1/16 per axis).
    for c in corners:
        assert nearest_point_distance(r, c) <= math.hypot(1 / 16, 1 / 16) + 1e-12
    assert r.report.max_distance <= 0.15
    assert (r.report.junctions, r.report.merged_pieces, r.report.dropped_loops) == (0, 0, 0)
    # The reported distance, measured here independently on the stored polylines.
    stored = bixels.boundaries(bixels.BixelImage(np.zeros((11, 12), np.float32), r.codes, point_bits=r.point_bits))
    assert abs(hausdorff([square], stored) - r.report.max_distance) <= 0.01


def test_triangle_with_an_acute_corner():
    apex = (10.9, 5.95)
    tri = np.array([apex, (2.2, 4.4), (2.4, 7.3), apex])  # about 19 degrees at the apex
    r = bixels.rasterize([tri], 13, 11)
    assert_cuts_follow([tri], r, 13, 11)
    assert_report_counts(r)
    assert nearest_point_distance(r, apex) <= math.hypot(1 / 16, 1 / 16) + 1e-12
    assert r.report.max_distance <= 0.15


@pytest.mark.parametrize("radius", [2.0, 2.6, 5.3])
def test_circle_in_an_svg_file(tmp_path, radius):
    # SVG (u, v) is sample (u - 0.5, v - 0.5); no sample lies near the circle.
    cx, cy = 10.35, 9.35
    path = write(tmp_path, "circle.svg", f"""
        <svg xmlns="http://www.w3.org/2000/svg" width="21" height="20">
          <circle cx="{cx + 0.5}" cy="{cy + 0.5}" r="{radius}" fill="none" stroke="black"/>
        </svg>""")
    r = bixels.rasterize(path, 21, 20)
    ys, xs = np.mgrid[0:20, 0:21]
    d = np.hypot(xs - cx, ys - cy)
    assert np.min(np.abs(d - radius)) > 0.03
    ins = d < radius
    got_v, got_h = cut_edges(r)
    np.testing.assert_array_equal(got_v[:-1], ins[:-1] != ins[1:])
    np.testing.assert_array_equal(got_h[:, :-1], ins[:, :-1] != ins[:, 1:])
    assert_report_counts(r)
    assert 0 < r.report.max_distance <= 0.15
    stored = bixels.boundaries(bixels.BixelImage(np.zeros((20, 21), np.float32), r.codes, point_bits=r.point_bits))
    assert abs(hausdorff([circle(cx, cy, radius, 0.001)], stored) - r.report.max_distance) <= 0.01
    # The stored points lie on the circle as closely as the report says.
    for p in boundary_points(r).values():
        assert abs(math.dist(p, (cx, cy)) - radius) <= r.report.max_distance + 1e-9


def test_two_crossing_lines_share_a_junction():
    a = np.array([[0.2, 4.3], [11.7, 5.1]])
    b = np.array([[6.7, 0.2], [6.1, 9.7]])
    r = bixels.rasterize([a, b], 12, 10)
    assert_cuts_follow([a, b], r, 12, 10)
    assert_report_counts(r)
    assert r.report.junctions == 1
    # Where they cross: the junction tile's point.
    d, e = a[1] - a[0], b[1] - b[0]
    cross = d[0] * e[1] - d[1] * e[0]
    t = ((b[0, 0] - a[0, 0]) * e[1] - (b[0, 1] - a[0, 1]) * e[0]) / cross
    x = a[0] + t * d
    counts = tile_cut_counts(r)
    ty, tx = np.argwhere(counts == 4)[0]
    assert (tx, ty) == (int(x[0]), int(x[1]))
    assert math.dist(boundary_points(r)[(tx, ty)], x) <= math.hypot(1 / 16, 1 / 16)
    assert r.report.max_distance <= 0.15


def test_a_spiral_denser_than_the_rules_merges():
    t = np.linspace(0, 8 * math.pi, 2000)
    rad = 0.2 + 0.05 * t  # 0.31 pixel between turns: several turns cross each edge
    spiral = np.column_stack([7.4 + rad * np.cos(t), 7.3 + rad * np.sin(t)])
    r = bixels.rasterize([spiral], 16, 16)
    assert_cuts_follow([spiral], r, 16, 16)
    assert_report_counts(r)
    assert r.report.merged_pieces >= 5
    assert r.report.max_distance > 0.15  # merging loses shape, and the report says so


def test_shapes_touching_and_leaving_the_image_edge():
    w, h = 10, 8
    leaving = np.array([[-3.0, 2.3], [4.2, 3.6], [12.5, 6.2]])
    poking = np.array([[3.3, -1.2], [7.6, -1.1], [7.4, 1.7], [3.2, 1.6], [3.3, -1.2]])  # a box half outside
    corner = np.array([[8.4, 6.3], [11, 6.2], [11, 9], [8.6, 9], [8.4, 6.3]])
    lines = [leaving, poking, corner]
    r = bixels.rasterize(lines, w, h)
    assert_cuts_follow(lines, r, w, h)
    assert_report_counts(r)
    assert r.report.max_distance <= 0.15
    img = bixels.BixelImage(np.zeros((h, w), np.float32), r.codes, point_bits=r.point_bits)
    ends = [p for line in bixels.boundaries(img) for p in (line[0], line[-1])]
    # Exits run to the image's outer edge, half a sample beyond the samples.
    assert any(p[0] == -0.5 for p in ends) and any(p[0] == w - 0.5 for p in ends)
    assert any(p[1] == -0.5 for p in ends) and any(p[1] == h - 0.5 for p in ends)


def test_tiny_loops_and_strokes_inside_one_tile_are_dropped_and_counted():
    loop = circle(3.5, 3.5, 0.3)  # encloses no sample
    over_edge = circle(3.5, 5.0, 0.3)  # crosses an edge twice, still encloses no sample
    stroke = np.array([[6.2, 6.2], [6.7, 6.6]])
    dot, empty = np.array([[2.2, 2.4]]), np.zeros((0, 2))
    r = bixels.rasterize([loop, over_edge, stroke, dot, empty], 9, 9)
    assert (r.report.dropped_loops, r.report.uncut_polylines, r.report.cut_edges) == (2, 3, 0)
    assert r.report.merged_pieces == 2  # the loop's two crossings of one edge
    assert np.all(r.codes == bixels.encode_codes(True, True, 0, 0, r.point_bits))


def test_a_line_passing_near_a_tile_corner_goes_through_the_tile_it_crosses_first():
    # Just above-left of sample (2, 2): the line crosses y = 2 (at x = 1.976) before x = 2.
    line = np.array([[0.6, 0.55], [3.4, 3.5]])
    r = bixels.rasterize([line], 5, 5)
    counts = tile_cut_counts(r)
    assert counts[2, 1] == 2 and counts[1, 2] == 0  # through tile (1, 2), not (2, 1)
    v_cut, h_cut = cut_edges(r)
    assert h_cut[2, 1] and v_cut[2, 2] and not h_cut[2, 2] and not v_cut[1, 2]
    # Mirrored about the diagonal, it goes the other way.
    r = bixels.rasterize([line[:, ::-1]], 5, 5)
    counts = tile_cut_counts(r)
    assert counts[1, 2] == 2 and counts[2, 1] == 0


def test_a_boundary_exactly_through_a_sample_passes_just_below_right_of_it():
    # y = 3 exactly: counted as lying infinitesimally below row 3.
    line = np.array([[0.5, 3.0], [6.5, 3.0]])
    r = bixels.rasterize([line], 8, 8)
    v_cut, h_cut = cut_edges(r)
    assert np.array_equal(np.argwhere(v_cut), [[3, x] for x in range(1, 7)])
    assert not h_cut.any()


# -- round trips --------------------------------------------------------------------------

def test_round_trip_through_svg(tmp_path):
    lines = [np.array([[2.3, 2.2], [9.7, 2.4], [9.6, 8.3], [2.1, 7.8], [2.3, 2.2]]),
             np.array([[-1.0, 5.1], [12.0, 4.4]]), circle(6.1, 5.2, 2.2)]
    first = bixels.rasterize(lines, 12, 11)
    img = bixels.BixelImage(np.zeros((11, 12), np.float32), first.codes, point_bits=first.point_bits)
    out = tmp_path / "boundaries.svg"
    bixels.boundaries_to_svg(img, out)
    again = bixels.rasterize(out, 12, 11)
    np.testing.assert_array_equal(again.codes, first.codes)
    assert again.report.max_distance < 1e-12
    # The polylines themselves, too.
    np.testing.assert_array_equal(bixels.rasterize(bixels.boundaries(img), 12, 11).codes, first.codes)


@st.composite
def random_polylines(draw):
    w = draw(st.integers(2, 14))
    h = draw(st.integers(2, 14))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    lines = []
    for _ in range(draw(st.integers(1, 4))):
        n = int(rng.integers(2, 9))
        pts = rng.uniform(-2, max(w, h) + 1, (n, 2))
        if n >= 3 and rng.random() < 0.4:
            pts = np.vstack([pts, pts[:1]])
        lines.append(pts)
    return w, h, lines


@given(random_polylines())
def test_random_polylines_cut_exactly_the_separated_edges_and_round_trip(case):
    w, h, lines = case
    r = bixels.rasterize(lines, w, h)
    assert_cuts_follow(lines, r, w, h)
    assert_report_counts(r)
    assert r.report.merged_pieces >= 0 and math.isfinite(r.report.max_distance)
    img = bixels.BixelImage(np.zeros((h, w), np.float32), r.codes, point_bits=r.point_bits)
    np.testing.assert_array_equal(bixels.rasterize(bixels.boundaries(img), w, h).codes, r.codes)


@given(random_polylines(), st.integers(0, 2**32 - 1))
def test_a_boundary_given_again_is_one_boundary(case, seed):
    # An SVG shape drawn twice, or by <use>, or a loop written from another vertex or the
    # other way round: the copies must not meet each other as junctions.
    w, h, lines = case
    rng = np.random.default_rng(seed)
    copies = []
    for line in lines:
        again = line[::-1] if rng.random() < 0.5 else line
        if len(line) >= 4 and np.array_equal(line[0], line[-1]):
            start = int(rng.integers(len(line) - 1))
            again = np.vstack([np.roll(again[:-1], start, axis=0), np.roll(again[:-1], start, axis=0)[:1]])
        copies.append(again)
    once = bixels.rasterize(lines, w, h)
    twice = bixels.rasterize(lines + copies, w, h)
    np.testing.assert_array_equal(twice.codes, once.codes)
    assert twice.report.repeated_polylines == len(copies) + once.report.repeated_polylines


@given(st.lists(st.floats(-0.4, 0.4), min_size=8, max_size=8), st.floats(0.25, 0.75), st.floats(0.25, 0.75))
def test_a_side_two_shapes_share_is_one_boundary(jitter, t, u):
    # Two shapes side by side give their shared side twice, either way round; only where it
    # ends do three boundaries meet. The codes are those of the outline and the side once
    # (the copies used to meet as junctions in every tile along the side).
    p0, p1, p2, p3 = (np.array(c) + jitter[2 * k:2 * k + 2] for k, c in
                      enumerate([(2.3, 2.2), (12.6, 2.7), (12.2, 9.4), (2.7, 9.1)]))
    a, b = p0 + t * (p1 - p0), p3 + u * (p2 - p3)
    # A junction exactly on a tile's side belongs to either tile: the two forms may differ.
    assume(np.abs(np.concatenate([a, b]) - np.round(np.concatenate([a, b]))).min() > 1e-9)
    left, right = np.array([p0, a, b, p3, p0]), np.array([a, p1, p2, b, a])
    outline, side = np.array([p0, a, p1, p2, b, p3, p0]), np.array([a, b])
    shared = bixels.rasterize([left, right[::-1]], 15, 12)
    single = bixels.rasterize([outline, side], 15, 12)
    np.testing.assert_array_equal(shared.codes, single.codes)


@given(st.floats(0, math.pi), st.floats(2.0, 6.0), st.floats(4.0, 8.0), st.floats(4.0, 8.0))
def test_straight_lines_and_circles_stay_within_the_target(angle, radius, x, y):
    d = np.array([math.cos(angle), math.sin(angle)])
    line = np.array([np.array([x, y]) - 20 * d, np.array([x, y]) + 20 * d])
    assert bixels.rasterize([line], 13, 13).report.max_distance <= 0.15
    report = bixels.rasterize([circle(x + 5, y + 5, radius)], 23, 23).report
    # Where a circle bulges over a tile side and back (its crossings there merge), the
    # stored boundary stays inside, and points keep 1/16 off the sides: a little more.
    assert report.max_distance <= (0.15 if report.merged_pieces == 0 else 0.2)


# -- SVG input ------------------------------------------------------------------------------

def test_svg_elements_groups_transforms_and_viewbox(tmp_path):
    # A 20 x 10 canvas drawn on a 40 x 20 viewBox: every user unit is half a pixel.
    svg = write(tmp_path, "shapes.svg", """
        <svg xmlns="http://www.w3.org/2000/svg" width="20" height="10" viewBox="0 0 40 20">
          <g transform="translate(2, 0)">
            <g transform="scale(1)">
              <rect x="2" y="2" width="6" height="4"/>
            </g>
            <polygon points="20,2 26,2 26,8"/>
            <polyline points="1,15 5,17 9,15"/>
            <line x1="12" y1="12" x2="18" y2="18"/>
            <ellipse cx="30" cy="14" rx="4" ry="2.5"/>
            <path d="M 2 19 Q 6 11 10 19 C 12 11 14 19 16 13 A 2 2 0 0 1 20 13"/>
          </g>
          <image href="picture.png" width="40" height="20"/>
        </svg>""")
    r = bixels.rasterize(svg, 20, 10)  # the picture drawn over is no boundary: skipped
    # The same shapes in pixels, worked out by hand and sampled densely here.
    t = np.linspace(0, 1, 400)[:, None]
    q0, q1, q2 = np.array([2, 9.5]), np.array([4, 5.5]), np.array([6, 9.5])
    c0, c1, c2, c3 = np.array([6, 9.5]), np.array([7, 5.5]), np.array([8, 9.5]), np.array([9, 6.5])
    theta = np.linspace(math.pi, 2 * math.pi, 400)
    ell = np.linspace(0, 2 * math.pi, 800)
    exact = {
        "rect": np.array([[2, 1], [5, 1], [5, 3], [2, 3], [2, 1]]),
        "polygon": np.array([[11, 1], [14, 1], [14, 4], [11, 1]]),
        "polyline": np.array([[1.5, 7.5], [3.5, 8.5], [5.5, 7.5]]),
        "line": np.array([[7, 6], [10, 9]]),
    }
    curves = [
        np.column_stack([16 + 2 * np.cos(ell), 7 + 1.25 * np.sin(ell)]),
        (1 - t) ** 2 * q0 + 2 * (1 - t) * t * q1 + t ** 2 * q2,
        (1 - t) ** 3 * c0 + 3 * (1 - t) ** 2 * t * c1 + 3 * (1 - t) * t ** 2 * c2 + t ** 3 * c3,
        np.column_stack([10 + np.cos(theta), 6.5 + np.sin(theta)]),
    ]
    shapes = [s - 0.5 for s in exact.values()]
    # Exact shapes: their cuts match the oracle in the part of the image they have alone.
    v_exp, h_exp = separated_edges(shapes, 20, 10)
    v_got, h_got = cut_edges(r)
    np.testing.assert_array_equal(v_got[:5, :15], v_exp[:5, :15])
    np.testing.assert_array_equal(h_got[:5, :15], h_exp[:5, :15])
    # Every stored point lies on one of the shapes, within the 0.1 sample a free point may
    # move off its curve (as flattened by the SVG reader, a little off these).
    outlines = shapes + [c - 0.5 for c in curves]
    for p in boundary_points(r).values():
        assert directed_distance(np.array([p]), outlines) <= 0.11


def test_svg_curves_are_flattened_within_the_chord_tolerance(tmp_path):
    svg = write(tmp_path, "curves.svg", """
        <svg xmlns="http://www.w3.org/2000/svg" width="200" height="200">
          <circle cx="100.5" cy="100.5" r="80"/>
          <path d="M 10 190 C 60 100 140 290 190 150"/>
          <path d="M 10 10 Q 100 120 190 10"/>
        </svg>""")
    circle_line, cubic, quad = bixels.svg.read_svg(svg, 200, 200)
    t = np.linspace(0, 1, 4001)[:, None]
    p = [np.array(v, float) - 0.5 for v in ([10, 190], [60, 100], [140, 290], [190, 150])]
    true_cubic = (1 - t) ** 3 * p[0] + 3 * (1 - t) ** 2 * t * p[1] + 3 * (1 - t) * t ** 2 * p[2] + t ** 3 * p[3]
    q = [np.array(v, float) - 0.5 for v in ([10, 10], [100, 120], [190, 10])]
    true_quad = (1 - t) ** 2 * q[0] + 2 * (1 - t) * t * q[1] + t ** 2 * q[2]
    angle = np.linspace(0, 2 * math.pi, 40001)
    true_circle = np.column_stack([100 + 80 * np.cos(angle), 100 + 80 * np.sin(angle)])
    for flat, true in [(circle_line, true_circle), (cubic, true_cubic), (quad, true_quad)]:
        # Its vertices lie on the curve, so the curve's distance from the chords is the error.
        err = directed_distance(true, [flat])
        assert err <= bixels.svg.CHORD_TOLERANCE + 1e-3
        assert len(flat) < 4 * len(circle(100, 100, 80))  # adaptive, not needlessly dense
    assert np.array_equal(circle_line[0], circle_line[-1])


def test_svg_explicit_scale_and_canvas_fitting(tmp_path):
    # Drawn at twice the image's resolution: fitted by the canvas, or by an explicit scale.
    big = write(tmp_path, "big.svg", """
        <svg xmlns="http://www.w3.org/2000/svg" width="24" height="24">
          <rect x="4.6" y="5.4" width="11" height="9"/>
        </svg>""")
    bare = write(tmp_path, "bare.svg", """
        <svg xmlns="http://www.w3.org/2000/svg"><rect x="4.6" y="5.4" width="11" height="9"/></svg>""")
    small = np.array([[2.3, 2.7], [7.8, 2.7], [7.8, 7.2], [2.3, 7.2], [2.3, 2.7]]) - 0.5
    expected = bixels.rasterize([small], 12, 12).codes
    np.testing.assert_array_equal(bixels.rasterize(big, 12, 12).codes, expected)
    np.testing.assert_array_equal(bixels.rasterize(bare, 12, 12, scale=0.5).codes, expected)


def test_svg_written_by_matplotlib(tmp_path):
    mpl = pytest.importorskip("matplotlib")
    mpl.use("Agg", force=True)
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle

    w, h = 24, 18
    fig = plt.figure(figsize=(w / 72, h / 72), dpi=72)  # one point per pixel
    fig.patch.set_visible(False)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_axis_off()
    ax.set_xlim(0, w)
    ax.set_ylim(h, 0)
    ax.add_patch(Circle((11.87, 8.26), 5.1, fill=False))
    ax.plot([1.3, 22.6], [15.8, 2.1])
    path = tmp_path / "matplotlib.svg"
    fig.savefig(path, format="svg")
    plt.close(fig)

    r = bixels.rasterize(path, w, h)
    centre, radius = (11.87 - 0.5, 8.26 - 0.5), 5.1
    line = np.array([[1.3, 15.8], [22.6, 2.1]]) - 0.5
    ys, xs = np.mgrid[0:h, 0:w]
    ins = np.hypot(xs - centre[0], ys - centre[1]) < radius
    v_exp, h_exp = separated_edges([line], w, h)
    v_exp[:-1] |= ins[:-1] != ins[1:]
    h_exp[:, :-1] |= ins[:, :-1] != ins[:, 1:]
    v_got, h_got = cut_edges(r)
    np.testing.assert_array_equal(v_got, v_exp)
    np.testing.assert_array_equal(h_got, h_exp)
    assert r.report.junctions >= 2  # the line crosses the circle twice
    assert r.report.max_distance <= 0.15


# -- errors ---------------------------------------------------------------------------------

@pytest.mark.parametrize("body, words", [
    ('<path d="M 1 1 L 2 2"', ["malformed SVG"]),
    ('<path id="p7" d="M 10 abc L 3"/>', ["line 2", "<path id='p7'>", "path data"]),
    ('<polygon points="1,2 3"/>', ["<polygon>", "odd number"]),
    ('<circle cx="3" cy="3" r="-1"/>', ["<circle>", "negative"]),
    ('<rect x="1" y="1" width="2" height="2" transform="wobble(1)"/>', ["<rect>", "transform"]),
    ('<text x="1" y="1">A</text>', ["<text>", "convert it to paths"]),
    ('<path d="M 1 1 L 1e999 2"/>', ["<path>", "not finite"]),
    ('<path id="q" d="M 1 1 C 2 2 1e999 3 4 4"/>', ["<path id='q'>", "not finite"]),
    ('<g><desc>nothing here</desc></g>', ["no boundaries found"]),
])
def test_bad_svg_files_say_what_and_where(tmp_path, body, words):
    path = tmp_path / "bad.svg"
    path.write_text('<svg xmlns="http://www.w3.org/2000/svg" width="8" height="8">\n' + body + "\n</svg>\n")
    with pytest.raises(bixels.BixelsError) as e:
        bixels.rasterize(path, 8, 8)
    assert "bad.svg" in str(e.value)
    for w in words:
        assert w in str(e.value)


def test_missing_svg_file_is_a_file_error(tmp_path):
    with pytest.raises(bixels.BixelsFileError, match="nothing.svg"):
        bixels.rasterize(tmp_path / "nothing.svg", 8, 8)


def test_bad_polylines_are_refused_clearly():
    with pytest.raises(bixels.BixelsError, match="polyline 1: point 2 .*not a finite"):
        bixels.rasterize([np.array([[0, 0], [1, 1.0]]), np.array([[0, 0], [1, 1], [np.nan, 2]])], 4, 4)
    with pytest.raises(bixels.BixelsError, match="list of .* not one array"):
        bixels.rasterize(np.array([[0, 0], [1, 1.0]]), 4, 4)
    with pytest.raises(bixels.BixelsError, match="scale applies to SVG files only"):
        bixels.rasterize([np.array([[0, 0], [1, 1.0]])], 4, 4, scale=2)
    with pytest.raises(bixels.BixelsError, match=r"polyline 0 must have shape \(N, 2\)"):
        bixels.rasterize([np.zeros((3, 3))], 4, 4)
    with pytest.raises(bixels.BixelsError, match="at least 2 x 2"):
        bixels.rasterize([np.array([[0, 0], [1, 1.0]])], 1, 4)
    with pytest.raises(bixels.BixelsError, match="polyline 0: point 1 lies more than 1e12"):
        bixels.rasterize([np.array([[0, 0], [-1e300, 1.0]])], 4, 4)
    with pytest.raises(bixels.BixelsError, match=r"more than the limit of \d+ tile sides"):
        bixels.rasterize([np.array([[0.5, 0.5], [60000.5, 60000.7]] * 2000)], 60001, 60001)
