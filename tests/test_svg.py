"""Reading SVG boundaries (bixels.svg.read_svg, the C++ reader cpp/src/boundaries/svg_*.cpp) against
expectations worked out by hand from the SVG specification: straight shapes exactly, through
transforms, viewBox fitting, nested viewports, <use> and units; curves by their analytic
forms, every vertex on the curve and the curve within CHORD_TOLERANCE of the chords. Then
the refusals: each bad drawing gives an error naming the file and the problem.
(test_rasterize.py covers the codes made from SVG files; test_bad_input.py hostile XML.)"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np
import pytest

import bixels
from bixels.svg import CHORD_TOLERANCE, read_svg

HEAD = '<svg xmlns="http://www.w3.org/2000/svg" {}>\n{}\n</svg>\n'


def read(tmp_path: Path, text: str, width: int = 24, height: int = 16, **kw) -> list[np.ndarray]:
    path = tmp_path / "drawing.svg"
    path.write_text(text)
    return read_svg(path, width, height, **kw)


def samples(points) -> np.ndarray:
    """SVG point (u, v), in image pixels, is sample point (u - 0.5, v - 0.5)."""
    return np.array(points, dtype=float) - 0.5


def closed(points) -> np.ndarray:
    return samples(list(points) + [points[0]])


def distance_to_polyline(points: np.ndarray, line: np.ndarray) -> np.ndarray:
    """Each point's distance to the nearest segment of line (in chunks of points, to bound memory)."""
    a, b = line[:-1][None], line[1:][None]
    ab = b - a
    chunk = max(1, 2_000_000 // len(ab[0]))
    out = []
    for start in range(0, len(points), chunk):
        p = points[start:start + chunk, None]
        t = np.clip(((p - a) * ab).sum(-1) / np.maximum((ab * ab).sum(-1), 1e-300), 0, 1)
        out.append(np.linalg.norm(p - (a + t[..., None] * ab), axis=-1).min(axis=1))
    return np.concatenate(out)


def assert_flattens(line: np.ndarray, curve: np.ndarray, on_curve) -> None:
    """line flattens curve (dense points along it, in samples): its vertices lie on the curve
    (on_curve(points) is their distance from it) and the curve within the tolerance of it.
    A closed curve's line closes; an open one's ends at the curve's ends."""
    assert np.abs(on_curve(line)).max() < 1e-9
    assert distance_to_polyline(curve, line).max() <= CHORD_TOLERANCE + 1e-9
    if np.allclose(curve[0], curve[-1], rtol=0, atol=1e-9):
        np.testing.assert_array_equal(line[0], line[-1])
    else:
        np.testing.assert_allclose(line[[0, -1]], curve[[0, -1]], rtol=0, atol=1e-9)


def ellipse(center, rx, ry, rotation_degrees=0.0, start=0.0, sweep=2 * math.pi, n=20001):
    """Dense points of an elliptical arc (SVG y-down: angles turn clockwise on screen), and its
    implicit form: each point's (normalised) distance from the ellipse."""
    phi = math.radians(rotation_degrees)
    rot = np.array([[math.cos(phi), -math.sin(phi)], [math.sin(phi), math.cos(phi)]])
    t = start + sweep * np.linspace(0, 1, n)
    curve = np.asarray(center) + np.column_stack([rx * np.cos(t), ry * np.sin(t)]) @ rot.T

    def on_curve(points):
        local = (points - np.asarray(center)) @ rot
        return np.hypot(local[:, 0] / rx, local[:, 1] / ry) - 1

    return curve, on_curve


def bezier(*control, n=20001):
    """Dense points of a Bezier curve by Bernstein's form."""
    t = np.linspace(0, 1, n)[:, None]
    degree = len(control) - 1
    return sum(math.comb(degree, k) * (1 - t) ** (degree - k) * t ** k * np.asarray(c, float)
               for k, c in enumerate(control))


def on_bezier(*control):
    dense = bezier(*control, n=200001)
    # A point on the curve lies within the fine polyline's chord error of it, far below one of
    # its steps (a 5e-6 fraction of the curve): distances up to a step count as on the curve.
    step = np.linalg.norm(np.diff(dense, axis=0), axis=1).max()
    return lambda points: np.maximum(distance_to_polyline(points, dense) - step, 0)


# -- straight shapes: exact ----------------------------------------------------------------

STRAIGHT = {
    "polygons and rects": (
        HEAD.format('width="24" height="16"', '<polygon points="2,2 20,3 12,14"/><rect x="14.5" y="4" width="5" height="6"/>'),
        # A rect is the path M x,y H x+w V y+h H x Z (SVG 1.1, 9.2).
        [closed([(2, 2), (20, 3), (12, 14)]), closed([(14.5, 4), (19.5, 4), (19.5, 10), (14.5, 10)])]),
    "relative path commands": (
        HEAD.format('width="24" height="16"', '<path d="m 2 2 h 10 v 5 l -3 4 z M 15 1 H 22 V 9 Z"/>'),
        [closed([(2, 2), (12, 2), (12, 7), (9, 11)]), closed([(15, 1), (22, 1), (22, 9)])]),
    "viewBox with another aspect": (
        # No width or height: the 12 x 4 viewBox meets the 24 x 16 image, centred (xMidYMid):
        # scale 2, then 4 pixels down. (u, v) -> (2u, 2v + 4).
        HEAD.format('viewBox="0 0 12 4"', '<polyline points="1,1 6,3 11,1"/><line x1="0" y1="2" x2="12" y2="2.5"/>'),
        [samples([(2, 6), (12, 10), (22, 6)]), samples([(0, 8), (24, 9)])]),
    "nested groups and matrices": (
        # translate(2, 1), then the matrix's skew: (x, y) -> (x + 0.2 y, y).
        HEAD.format('width="24" height="16"', '<g transform="matrix(1 0 0.2 1 0 0)"><g transform="translate(2,1)">'
                    '<polygon id="p" points="1 1 9 2 5 8"/></g></g>'),
        [closed([(3.4, 2), (11.6, 3), (8.8, 9)])]),
    "use, defs, hidden, a and switch": (
        HEAD.format('width="24" height="16" xmlns:xlink="http://www.w3.org/1999/xlink"',
                    '<defs><polygon id="t" points="1,1 6,2 3,5"/></defs><use href="#t" x="3"/>'
                    '<use xlink:href="#t" transform="rotate(90 12 8)" y="2"/><polygon display="none" points="1,1 9,9 1,9"/>'
                    '<g style="display:none"><polygon points="2,2 9,9 2,9"/></g><a><line x1="1" y1="14" x2="20" y2="15"/></a>'
                    '<switch><polyline points="20,1 22,8 20,14"/></switch>'),
        # The defs draw nothing themselves; each <use> is its transform, then translate(x, y).
        # The second: (x, y + 2) turned 90 degrees about (12, 8), (x, y) -> (20 - y, x - 4).
        [closed([(4, 1), (9, 2), (6, 5)]), closed([(17, -3), (16, 2), (13, -1)]),
         samples([(1, 14), (20, 15)]), samples([(20, 1), (22, 8), (20, 14)])]),
    "no namespace": ('<svg width="24" height="16"><polygon points="1,1 10,2 5,9"/></svg>',
                     [closed([(1, 1), (10, 2), (5, 9)])]),
    "units and a scaled canvas": (
        # A 12 x 8 inch canvas (1152 x 768 px) on a 24 x 16 viewBox, fitted to the 24 x 16 image:
        # a user unit is a pixel. 4pt is 4 * 96 / 72 user units; the group maps x -> 1 + 2x.
        HEAD.format('width="12in" height="8in" viewBox="0 0 24 16"',
                    '<g transform="translate(1 1) scale(2)"><rect x="1" y="1" width="4pt" height="3" /></g>'),
        [closed([(3, 3), (3 + 2 * 4 * 96 / 72, 3), (3 + 2 * 4 * 96 / 72, 9), (3, 9)])]),
    "millimetres and centimetres": (
        # CSS: 96 px an inch, 25.4 mm an inch.
        HEAD.format('width="24" height="16"', '<line x1="25.4mm" y1="2" x2="5" y2="0.254cm"/>'),
        [samples([(96, 2), (5, 96 / 10)])]),
    "percentages": (
        # width 100% and height 50% of the 24 x 16 image: a 24 x 8 canvas, stretched to the image
        # (y twice); the viewBox's 12 x 4 fills it at scale 2; x and width are of the viewBox's 12.
        HEAD.format('width="100%" height="50%" viewBox="0 0 12 4"', '<rect x="10%" y="1" width="50%" height="2"/>'),
        [closed([(2.4, 4), (14.4, 4), (14.4, 12), (2.4, 12)])]),
    "nested svg, slice": (
        # The outer 12 x 4 viewBox fills its 24 x 8 canvas at scale 2, the canvas stretched to the
        # image (y twice). The inner viewport, x 2 wide 5 high 4, meets its 10 x 10 viewBox at
        # scale 0.4, centred: (u, v) -> (2.5 + 0.4u, 0.4v). Together (u, v) -> (5 + 0.8u, 0.8 * 2v).
        HEAD.format('width="24" height="8" viewBox="0 0 12 4" preserveAspectRatio="xMinYMin slice"',
                    '<svg x="2" y="0" width="5" height="4" viewBox="0 0 10 10"><polygon points="1,1 9,2 5,9"/></svg>'),
        [closed([(5.8, 1.6), (12.2, 3.2), (9, 14.4)])]),
}


@pytest.mark.parametrize("name", STRAIGHT)
def test_straight_shapes_are_read_as_the_specification_places_them(tmp_path, name):
    text, expected = STRAIGHT[name]
    got = read(tmp_path, text)
    assert len(got) == len(expected)
    for a, b in zip(got, expected):
        assert a.dtype == np.float64 and a.shape == b.shape
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-12)


def test_an_explicit_scale_replaces_canvas_fitting(tmp_path):
    text = HEAD.format('width="240" height="160"', '<polyline points="10,20 30,40 50,20"/>')
    np.testing.assert_array_equal(read(tmp_path, text)[0], samples([(1, 2), (3, 4), (5, 2)]))
    np.testing.assert_array_equal(read(tmp_path, text, scale=0.5)[0], samples([(5, 10), (15, 20), (25, 10)]))


def test_the_seed_drawing_under_a_rotation(tmp_path):
    """tests/fuzz/seeds/svg/shapes.svg: every shape turned 10 degrees about (12, 8)."""
    path = Path(__file__).parent / "fuzz" / "seeds" / "svg" / "shapes.svg"
    got = read_svg(path, 24, 16)
    a = math.radians(10)
    turn = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])

    def turned(points):
        return (np.array(points, float) - (12, 8)) @ turn.T + (12, 8) - 0.5

    path_loop, circle, rect, polyline, ellipse_loop, line, arc = got
    np.testing.assert_allclose(rect, turned([(14, 4), (19, 4), (19, 10), (14, 10), (14, 4)]), atol=1e-12)
    np.testing.assert_allclose(polyline, turned([(1, 15), (5, 12), (9, 15)]), atol=1e-12)
    np.testing.assert_allclose(line, turned([(0, 0), (24, 16)]), atol=1e-12)
    assert_flattens(circle, *ellipse(turned([(8, 8)])[0], 3, 3))
    assert_flattens(ellipse_loop, *ellipse(turned([(18, 12)])[0], 3, 1.5, rotation_degrees=10))
    np.testing.assert_array_equal(path_loop[0], path_loop[-1])
    np.testing.assert_allclose(path_loop[0], turned([(2, 2)])[0], atol=1e-12)
    np.testing.assert_allclose(arc[[0, -1]], turned([(3, 3), (10, 6)]), atol=1e-12)


# -- curves: within the chord tolerance of the analytic curve -------------------------------

def rounded_rect(x, y, w, h, r, n=5001):
    """Dense points of a rounded rect's outline from (x + r, y), clockwise on screen, and its
    signed distance (the rounded box's)."""
    corners = [(x + w - r, y + r, -math.pi / 2), (x + w - r, y + h - r, 0), (x + r, y + h - r, math.pi / 2),
               (x + r, y + r, math.pi)]
    arcs = []
    for cx, cy, start in corners:
        t = start + np.linspace(0, math.pi / 2, n)
        arcs.append(np.column_stack([cx + r * np.cos(t), cy + r * np.sin(t)]))
    s = np.linspace(0, 1, n)[:, None]
    # sides[k] runs from arc k to arc k + 1; sides[3] is the top side, from (x + r, y).
    sides = [arc[-1] + s * (following[0] - arc[-1]) for arc, following in zip(arcs, arcs[1:] + arcs[:1])]
    dense = np.vstack([sides[3]] + [piece for pair in zip(arcs, sides[:3]) for piece in pair] + [arcs[3]])

    def on_curve(points):
        c, half = np.array([x + w / 2, y + h / 2]), np.array([w / 2 - r, h / 2 - r])
        q = np.abs(points - c) - half
        return np.linalg.norm(np.maximum(q, 0), axis=1) + np.minimum(q.max(axis=1), 0) - r

    return dense, on_curve


def test_a_rounded_rect_is_four_quarter_circles_and_four_sides(tmp_path):
    (line,) = read(tmp_path, HEAD.format('width="24" height="16"', '<rect x="3" y="3" width="16" height="9" rx="3"/>'))
    dense, on_curve = rounded_rect(3 - 0.5, 3 - 0.5, 16, 9, 3)
    assert_flattens(line, dense, on_curve)


def test_a_flipped_ellipse(tmp_path):
    # scale(-1 1) translate(-24 0) maps x to 24 - x: the ellipse centred at (15, 8).
    (line,) = read(tmp_path, HEAD.format('width="24" height="16"', '<ellipse transform="scale(-1 1) translate(-24 0)" '
                                         'cx="9" cy="8" rx="6" ry="3"/>'))
    assert_flattens(line, *ellipse((15 - 0.5, 8 - 0.5), 6, 3))


def test_arcs_and_smooth_curves_as_the_specification_defines_them(tmp_path):
    # A 48 x 32 canvas on a 24 x 16 viewBox, fitted to the 24 x 16 image: a user unit is a pixel.
    text = HEAD.format('width="48" height="32" viewBox="0 0 24 16"',
                       '<path d="M 2 8 A 5 3 20 0 1 12 8 T 20 8 C 22 2 20 2 18 3 S 10 1 2 8"/>')
    (line,) = read(tmp_path, text)
    # The arc: radii 5 and 3 are too small to span (2, 8) to (12, 8) at 20 degrees, so they
    # grow by sqrt(lambda) until they do (SVG 1.1 F.6.6): the arc is half an ellipse about the
    # chord's midpoint, from the start's angle on, angles increasing (sweep-flag 1).
    phi = math.radians(20)
    x1, y1 = -5 * math.cos(phi), 5 * math.sin(phi)  # (2, 8) - (7, 8), turned by -20 degrees
    grow = math.sqrt(x1 ** 2 / 25 + y1 ** 2 / 9)
    start = math.atan2(y1 / (3 * grow), x1 / (5 * grow))
    arc, on_arc = ellipse((7 - 0.5, 8 - 0.5), 5 * grow, 3 * grow, 20, start, math.pi)
    # T after an arc: its control point is the current point, so a straight line to (20, 8).
    # S after C: its first control point reflects C's second, (20, 2), about (18, 3): (16, 4).
    first = samples([(20, 8), (22, 2), (20, 2), (18, 3)])
    second = samples([(18, 3), (16, 4), (10, 1), (2, 8)])
    ends = [np.flatnonzero((np.abs(line - p) < 1e-9).all(axis=1)) for p in samples([(12, 8), (20, 8), (18, 3)])]
    i, j, k = (e[0] for e in ends)
    assert i < j == i + 1 < k  # the T is one straight segment
    assert_flattens(line[:i + 1], arc, on_arc)
    assert_flattens(line[j:k + 1], bezier(*first), on_bezier(*first))
    assert_flattens(line[k:], bezier(*second), on_bezier(*second))


# Where svgelements, the reader before this one, departed from the specification: these
# follow SVG 1.1 / SVG 2, as the C++ reader does.

def test_s_after_a_quadratic_starts_with_the_current_point(tmp_path):
    # SVG 1.1 8.3.6: S reflects the previous command's second control point only after C or S;
    # after anything else (here Q) its first control point is the current point.
    (line,) = read(tmp_path, HEAD.format('width="24" height="16"', '<path d="M 2 2 Q 6 10 10 2 S 18 10 22 2"/>'))
    k = np.flatnonzero((line == samples([(10, 2)])).all(axis=1))[0]
    quad, cubic = samples([(2, 2), (6, 10), (10, 2)]), samples([(10, 2), (10, 2), (18, 10), (22, 2)])
    assert_flattens(line[:k + 1], bezier(*quad), on_bezier(*quad))
    assert_flattens(line[k:], bezier(*cubic), on_bezier(*cubic))


def test_a_percentage_radius_is_of_the_normalised_diagonal(tmp_path):
    # SVG 1.1 7.10: r="20%" of sqrt((24^2 + 16^2) / 2), a circle (svgelements made an ellipse).
    (line,) = read(tmp_path, HEAD.format('width="24" height="16"', '<circle cx="12" cy="8" r="20%"/>'))
    assert_flattens(line, *ellipse((11.5, 7.5), *[0.2 * math.sqrt((24 ** 2 + 16 ** 2) / 2)] * 2))


def test_an_arc_under_a_skew_is_the_skewed_arc(tmp_path):
    # The half circle about (14, 8) of radius 4, then skewX(30): (x, y) -> (x + y tan 30, y).
    # Undoing the skew puts every vertex back on the circle.
    (line,) = read(tmp_path, HEAD.format('width="24" height="16"',
                                         '<path transform="skewX(30)" d="M 10 8 A 4 4 0 0 1 18 8"/>'))
    shear = math.tan(math.radians(30))
    circle, on_circle = ellipse((14, 8), 4, 4, start=math.pi, sweep=math.pi)
    skewed = circle + np.column_stack([shear * circle[:, 1], 0 * circle[:, 1]]) - 0.5

    def on_skewed(points):
        p = points + 0.5
        return on_circle(np.column_stack([p[:, 0] - shear * p[:, 1], p[:, 1]]))

    assert_flattens(line, skewed, on_skewed)


# -- refusals -------------------------------------------------------------------------------

BAD = {
    "empty": ("", "malformed SVG"),
    "not SVG": ("<html><path d='M 1 1 L 3 3'/></html>", "not an SVG document"),
    "wrong namespace": ('<svg xmlns="http://example.com/svg"><path d="M 1 1 L 3 3"/></svg>', "xmlns"),
    "no shapes": (HEAD.format('width="8" height="8"', ""), "no boundaries found"),
    "text": (HEAD.format('width="8" height="8"', "<text>hello</text>"), "line 2: <text>"),
    "bad path data": (HEAD.format('width="8" height="8"', '<path id="a" d="M NaN 1 L 3 3"/>'),
                      "line 2: <path id='a'>: cannot parse path data"),
    "unparsable path data": (HEAD.format('width="8" height="8"', '<path d="M 1 1 L 3"/>'), "line 2: <path>"),
    "bad transform": (HEAD.format('width="8" height="8"', '<g transform="spin(3)"><path d="M 1 1 L 3 3"/></g>'),
                      "cannot interpret transform"),
    "odd points": (HEAD.format('width="8" height="8"', '<polyline points="1,1 2"/>'), "odd number"),
    "negative radius": (HEAD.format('width="8" height="8"', '<circle cx="1" cy="1" r="-2"/>'), "negative"),
    "overflowing number": (HEAD.format('width="8" height="8"', '<polyline points="1,1 1e999,3"/>'),
                           "line 2: <polyline>: attribute points holds a number that is not finite (1e999)"),
    "huge coordinates": (HEAD.format('width="8" height="8"', '<path id="far" d="M 1 1 L 1e20 3"/>'), "1e12"),
    "enormous circle": (HEAD.format('width="8" height="8"', '<circle cx="4" cy="4" r="1e12"/>'), "points"),
    "deep nesting": (HEAD.format('width="8" height="8"', "<g>" * 220 + '<path d="M 1 1 L 3 3"/>' + "</g>" * 220),
                     "nested more than 200 deep"),
    # Deeper than libxml2's own limit (256): the same message, with the line libxml2 stopped at.
    "very deep nesting": (HEAD.format('width="8" height="8"', "<g>" * 10_000 + "</g>" * 10_000),
                          "line 2: elements nested more than 200 deep"),
    # Every entity declaration is refused: entities could expand without bound or read files.
    "external entity": ('<?xml version="1.0"?><!DOCTYPE svg [<!ENTITY x SYSTEM "file:///etc/hostname">]>'
                        + HEAD.format('width="8" height="8"', '<path d="&x;"/>'), "entity"),
    "internal entity": ('<?xml version="1.0"?><!DOCTYPE svg [<!ENTITY d "M 1 1 L 3 3">]>'
                        + HEAD.format('width="8" height="8"', '<path d="&d;"/>'), "entity declarations"),
    # A <symbol> or nested <svg> used needs a viewport of its own, which <use> does not make here:
    # refused rather than drawn elsewhere.
    "use of a symbol": (HEAD.format('width="8" height="8"', '<symbol id="s"><path d="M 1 1 L 3 3"/></symbol>'
                                    '<use href="#s"/>'), "line 2: <use>: a <use> of an <symbol>"),
    "transform on svg": ('<svg xmlns="http://www.w3.org/2000/svg" width="8" height="8" transform="scale(2)">'
                         '<path d="M 1 1 L 3 3"/></svg>', 'line 1: <svg>: cannot interpret it (Unexpected attribute'),
}


@pytest.mark.parametrize("name", BAD)
def test_bad_svgs_are_errors_naming_the_file_and_problem(tmp_path, name):
    text, words = BAD[name]
    path = tmp_path / "bad.svg"
    path.write_text(text)
    with pytest.raises(bixels.BixelsError) as e:
        read_svg(path, 8, 8)
    assert not isinstance(e.value, bixels.BixelsFileError)
    assert str(path) in str(e.value) and words in str(e.value), str(e.value)


def test_use_copies_are_bounded(tmp_path):
    """Ten <use> of ten <use> of ... copy 10^9 elements unless the reader counts them."""
    levels = ['<g id="u0">' + "<g/>" * 10 + "</g>"] + [
        f'<g id="u{k}">' + f'<use href="#u{k - 1}"/>' * 10 + "</g>" for k in range(1, 10)]
    start = time.monotonic()
    with pytest.raises(bixels.BixelsError, match=r"more than its limit of \d+ elements .*raise SvgLimits::max_shapes"):
        read(tmp_path, HEAD.format('width="8" height="8"', "<defs>" + "".join(levels) + '</defs><use href="#u9"/>'))
    assert time.monotonic() - start < 10


def test_a_missing_svg_is_a_file_error(tmp_path):
    with pytest.raises(bixels.BixelsFileError, match="none.svg: cannot read"):
        read_svg(tmp_path / "none.svg", 8, 8)


@pytest.mark.parametrize("scale", [0.0, -1.0, math.nan, math.inf])
def test_a_scale_must_be_a_positive_number(tmp_path, scale):
    with pytest.raises(bixels.BixelsError, match="scale must be a positive number"):
        read(tmp_path, HEAD.format('width="8" height="8"', '<path d="M 1 1 L 3 3"/>'), 8, 8, scale=scale)


@pytest.mark.parametrize("name, data, words", [
    # libxml2 quotes the bad URI byte for byte.
    ("not UTF-8", b'<svg xmlns="http://www.w3.or\x89/2000/svg"><path d="M 1 1 L 3 3"/></svg>', ["\\x89"]),
    # The excerpt of the path data ends in the middle of the two bytes of an e-acute.
    ("a character cut in two", ('<svg xmlns="http://www.w3.org/2000/svg"><path d="M' + " " * 78 + 'é"/></svg>').encode(),
     ["cannot parse path data 'M", "\\xc3'"]),
])
def test_messages_are_text_whatever_bytes_the_drawing_holds(tmp_path, name, data, words):
    """Found by fuzzing: a message quoting bytes that are not UTF-8 cannot become a Python string."""
    path = tmp_path / "bytes.svg"
    path.write_bytes(data)
    with pytest.raises(bixels.BixelsError) as e:
        read_svg(path, 8, 8)
    for w in words:
        assert w in str(e.value), str(e.value)


def test_a_huge_file_is_refused_before_it_is_read(tmp_path):
    path = tmp_path / "huge.svg"
    with open(path, "wb") as f:
        f.truncate(300 << 20)  # sparse: takes no space, would take long to parse
    with pytest.raises(bixels.BixelsError, match=r"huge\.svg: the SVG is 300 MiB; .* at most 256 MiB"):
        bixels.rasterize(str(path), 8, 8)
