"""Boundaries as SVG: reading polylines from SVG drawings (with svgelements) and writing them.

Convention: SVG user units are the image's pixels, pixel (i, j) covering [i, i+1] x [j, j+1],
as when a drawing is made over the image; so SVG point (u, v) is sample point
(u - 0.5, v - 0.5). A drawing's canvas (its width x height, else its viewBox) is fitted to
the image, unless an explicit scale (image pixels per SVG pixel) is given.
"""

from __future__ import annotations

import math
import os
import re
import xml.parsers.expat
from typing import Sequence

import numpy as np

from ._core import BixelsError, BixelsFileError
from .atomic import atomic_write

# Largest distance between a curve and the chords that replace it, in image pixels.
CHORD_TOLERANCE = 0.02
# Points a drawing may flatten to; beyond this it is refused rather than exhausting memory
# and time (flattening costs a few microseconds a point: 2 million take seconds).
MAX_POINTS = 2_000_000

# Work bounds for svgelements, which takes about 0.1 ms a path command and 0.4 ms a shape:
# larger drawings are refused rather than left to run for minutes.
MAX_COMMANDS = 200_000
MAX_SHAPES = 40_000
MAX_DEPTH = 200

_GEOMETRY_TAGS = {"path", "polyline", "polygon", "line", "rect", "circle", "ellipse"}
_COMMAND = re.compile(r"[MmZzLlHhVvCcSsQqTtAa]")
_NOT_PATH_DATA = re.compile(r"[^MmZzLlHhVvCcSsQqTtAa0-9eE.,+\-\s]")
_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_TRANSFORM = re.compile(
    r"^[\s,]*(?:(?:matrix|translate|scale|rotate|skewX|skewY)\s*\(\s*"
    rf"(?:{_NUMBER}(?:[\s,]+{_NUMBER})*)?\s*\)[\s,]*)*$")
_LENGTH = re.compile(rf"^\s*{_NUMBER}\s*(?:px|pt|pc|mm|cm|in|em|ex|%)?\s*$")


class _Element:
    def __init__(self, tag: str, attrs: dict[str, str], line: int):
        self.tag, self.attrs, self.line = tag, attrs, line

    def name(self) -> str:
        ident = self.attrs.get("id")
        return f"line {self.line}: <{self.tag}{f' id={ident!r}' if ident else ''}>"


def _elements(path: str, data: bytes) -> list[_Element]:
    """Every element with its line, for messages that point at it."""
    found: list[_Element] = []
    depth = 0
    parser = xml.parsers.expat.ParserCreate(namespace_separator=" ")

    def start(tag, attrs):
        nonlocal depth
        depth += 1
        if depth > MAX_DEPTH:
            raise BixelsError(f"{path}: line {parser.CurrentLineNumber}: elements nested more than "
                              f"{MAX_DEPTH} deep")
        found.append(_Element(tag.rsplit(" ", 1)[-1], attrs, parser.CurrentLineNumber))

    def end(tag):
        nonlocal depth
        depth -= 1

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    try:
        parser.Parse(data, True)
    except xml.parsers.expat.ExpatError as e:
        raise BixelsError(f"{path}: malformed SVG: {e}") from None
    commands = sum(len(_COMMAND.findall(el.attrs.get("d", ""))) + el.attrs.get("points", "").count(",")
                   for el in found)
    shapes = sum(el.tag in _GEOMETRY_TAGS for el in found)
    if commands > MAX_COMMANDS or shapes > MAX_SHAPES:
        raise BixelsError(f"{path}: the drawing is too large to read here ({shapes} shapes, about "
                          f"{commands} path commands; at most {MAX_SHAPES} and {MAX_COMMANDS}): "
                          "simplify or split it")
    if not found or found[0].tag != "svg":
        raise BixelsError(f"{path}: not an SVG document (its root element is not <svg>)")
    return found


def _path_fails(d: str) -> bool:
    from svgelements import Path

    try:
        Path(d)
    except Exception:  # svgelements fails on bad data with ValueError, AttributeError, ...
        return True
    return False


def _check(path: str, el: _Element, deep: bool = False) -> None:
    """Refuses geometry svgelements would silently drop or misread; deep also parses each
    path's data (slow: only to find the culprit once svgelements has refused the file)."""

    def fail(reason: str):
        raise BixelsError(f"{path}: {el.name()}: {reason}")

    a = el.attrs
    if el.tag == "text":
        fail("text is not a boundary; convert it to paths first (for example Inkscape's Object to Path)")
    if "transform" in a and not _TRANSFORM.match(a["transform"]):
        fail(f"cannot interpret transform {a['transform']!r}")
    if "viewBox" in a:
        box = re.split(r"[\s,]+", a["viewBox"].strip())
        if len(box) != 4 or not all(re.fullmatch(_NUMBER, v) for v in box) or \
                float(box[2]) < 0 or float(box[3]) < 0:
            fail(f"viewBox {a['viewBox']!r} is not four numbers (x, y, width, height)")
    if el.tag not in _GEOMETRY_TAGS:
        return
    if el.tag == "path":
        d = a.get("d", "")
        if _NOT_PATH_DATA.search(d) or (deep and _path_fails(d)):
            fail(f"cannot parse path data {d[:80]!r}")
    elif el.tag in ("polyline", "polygon"):
        tokens = re.split(r"[\s,]+", a.get("points", "").strip())
        tokens = [t for t in tokens if t]
        if any(not re.fullmatch(_NUMBER, t) for t in tokens):
            fail(f"points {a.get('points', '')[:80]!r} are not all numbers")
        if len(tokens) % 2:
            fail(f"points hold an odd number of coordinates ({len(tokens)})")
    else:
        names = {"line": ("x1", "y1", "x2", "y2"), "rect": ("x", "y", "width", "height", "rx", "ry"),
                 "circle": ("cx", "cy", "r"), "ellipse": ("cx", "cy", "rx", "ry")}[el.tag]
        for n in names:
            v = a.get(n)
            if v is None or (n in ("rx", "ry") and v.strip() == "auto"):
                continue
            if not _LENGTH.match(v):
                fail(f"attribute {n}={v!r} is not a length")
            if n in ("width", "height", "r", "rx", "ry") and v.strip().startswith("-"):
                fail(f"attribute {n}={v!r} is negative")


def _flatten_bezier(points: list[np.ndarray], tol: float, out: list) -> None:
    """Chords within tol of a Bezier curve, by halving it until flat."""
    control = np.array(points)
    if not np.all(np.isfinite(control)):
        raise BixelsError("curve control points are not finite numbers")
    # Uniform steps of 1/n would do with n^2 >= max|B''| / (8 tol); halving needs no more.
    degree = len(points) - 1
    bend = max(float(np.hypot(*(control[k] - 2 * control[k + 1] + control[k + 2])))
               for k in range(degree - 1))
    if math.sqrt(degree * (degree - 1) * bend / (8 * tol)) > MAX_POINTS:
        raise BixelsError(f"a curve needs more than {MAX_POINTS} points to flatten")
    _halve(points, tol, out, 0)


def _halve(points: list[np.ndarray], tol: float, out: list, depth: int) -> None:
    """The curve lies in its control points' hull, so once those lie within tol of the
    chord, so does the curve."""
    p0, pn = points[0], points[-1]
    chord = pn - p0
    length2 = float(chord @ chord)
    worst = 0.0
    for c in points[1:-1]:
        t = 0.0 if length2 == 0 else min(1.0, max(0.0, float((c - p0) @ chord) / length2))
        worst = max(worst, float(np.hypot(*(c - (p0 + t * chord)))))
    if worst <= tol or depth >= 40:
        out.append(pn)
        return
    # de Casteljau at t = 1/2
    left, right, level = [points[0]], [points[-1]], points
    while len(level) > 1:
        level = [(level[k] + level[k + 1]) / 2 for k in range(len(level) - 1)]
        left.append(level[0])
        right.append(level[-1])
    _halve(left, tol, out, depth + 1)
    _halve(right[::-1], tol, out, depth + 1)


def _flatten_arc(seg, tol: float, out: list) -> None:
    """Chords within tol of an elliptical arc: an ellipse is a circle of its larger radius
    squeezed, which can only bring a chord closer, so the circle's step bound holds."""
    r = max(abs(seg.rx), abs(seg.ry))
    if not (math.isfinite(r) and math.isfinite(seg.sweep)):
        raise BixelsError("an arc's radii or angles are not finite numbers")
    if r <= tol or seg.sweep == 0:
        out.append(np.array([seg.end.x, seg.end.y], dtype=float))
        return
    step = 2 * math.acos(max(-1.0, 1 - tol / r))
    n = max(1, math.ceil(abs(seg.sweep) / step))
    if n > MAX_POINTS:
        raise BixelsError(f"an arc of radius {r:g} needs more than {MAX_POINTS} points")
    for p in seg.npoint(np.linspace(0, 1, n + 1)[1:]):
        out.append(np.array([p[0], p[1]], dtype=float))


def _shape_polylines(shape, tol: float) -> list[list[np.ndarray]]:
    from svgelements import Arc, Close, CubicBezier, Line, Move, Path, QuadraticBezier

    lines: list[list[np.ndarray]] = []
    current: list[np.ndarray] = []
    start = None
    finished = 0  # points in lines

    def point(p):
        return np.array([p.x, p.y], dtype=float)

    def finish():
        nonlocal finished
        if len(current) > 1:
            lines.append(current)
            finished += len(current)

    for seg in Path(shape).segments():
        if finished + len(current) > MAX_POINTS:
            raise BixelsError(f"the shape flattens to more than {MAX_POINTS} points")
        if isinstance(seg, Move):
            finish()
            current = [point(seg.end)]
            start = current[0]
            continue
        if not current:  # drawing resumes after a close without a move
            current = [start if start is not None else point(seg.start)]
        if isinstance(seg, Close):
            if start is not None and not np.array_equal(current[-1], start):
                current.append(start)
            finish()
            current = []
        elif isinstance(seg, Line):
            current.append(point(seg.end))
        elif isinstance(seg, QuadraticBezier):
            _flatten_bezier([point(seg.start), point(seg.control), point(seg.end)], tol, current)
        elif isinstance(seg, CubicBezier):
            _flatten_bezier([point(seg.start), point(seg.control1), point(seg.control2), point(seg.end)],
                            tol, current)
        elif isinstance(seg, Arc):
            _flatten_arc(seg, tol, current)
        else:
            raise BixelsError(f"cannot interpret path segment {type(seg).__name__}")
    finish()
    return lines


def read_svg(path: str | os.PathLike, width: int, height: int,
             scale: float | None = None) -> list[np.ndarray]:
    """The boundaries drawn in an SVG file as (N, 2) float64 arrays of sample coordinates,
    for a width x height image. Paths (lines, arcs, quadratic and cubic curves), polylines,
    polygons, lines, rects, circles and ellipses count, through nested groups and
    transforms; curves are flattened to within CHORD_TOLERANCE pixel. Closed shapes repeat
    their first point. Embedded images are skipped; text is refused.

    scale: image pixels per SVG pixel; by default the drawing's canvas fits the image."""
    import svgelements

    name = os.fspath(path)
    try:
        with open(name, "rb") as f:
            data = f.read()
    except OSError as e:
        raise BixelsFileError(f"{name}: cannot read: {e.strerror or e}") from None
    elements = _elements(name, data)
    for el in elements:
        _check(name, el)
    try:
        svg = svgelements.SVG.parse(name, reify=True, width=width, height=height, on_error="raise")
    except Exception as e:  # svgelements reports bad data as bare ValueErrors: find where
        for el in elements:
            _check(name, el, deep=True)
        raise BixelsError(f"{name}: cannot interpret the SVG: {e or type(e).__name__}") from None

    if not isinstance(svg, svgelements.SVG):  # for example an <svg> in another namespace
        raise BixelsError(f"{name}: not an SVG drawing: the root element, {elements[0].name()}, "
                          "is not an SVG <svg> (check its xmlns)")
    root = elements[0].attrs
    if scale is not None:
        if not (math.isfinite(scale) and scale > 0):
            raise BixelsError(f"scale must be a positive number, got {scale!r}")
        sx = sy = float(scale)
    elif "width" in root and "height" in root and svg.width and svg.height:
        sx, sy = width / svg.width, height / svg.height
    else:  # the viewBox, if any, was fitted to the image already
        sx = sy = 1.0
    tol = CHORD_TOLERANCE / max(sx, sy)

    out: list[np.ndarray] = []
    total = 0
    for shape in svg.elements():
        if not isinstance(shape, svgelements.Shape) or isinstance(shape, svgelements.Image):
            continue
        tag = shape.values.get("tag", type(shape).__name__.lower())
        label = f"<{tag}{f' id={shape.id!r}' if shape.id else ''}>"
        try:
            lines = _shape_polylines(shape, tol)
        except BixelsError as e:
            raise BixelsError(f"{name}: {label}: {e}") from None
        except Exception as e:  # svgelements' own failures on attributes it cannot read
            raise BixelsError(f"{name}: {label}: cannot interpret it ({type(e).__name__}: "
                              f"{e or 'bad attribute data'})") from None
        for line in lines:
            a = np.array(line, dtype=float)
            if not np.all(np.isfinite(a)):
                raise BixelsError(f"{name}: {label}: coordinates are not finite numbers")
            total += len(a)
            if total > MAX_POINTS:
                raise BixelsError(f"{name}: the drawing flattens to more than {MAX_POINTS} points")
            a[:, 0] = a[:, 0] * sx - 0.5
            a[:, 1] = a[:, 1] * sy - 0.5
            if not np.all(np.abs(a) <= 1e12):
                raise BixelsError(f"{name}: {label}: coordinates lie more than 1e12 pixels from the image")
            out.append(a)
    if not out:
        raise BixelsError(f"{name}: no boundaries found: the SVG has no path, polyline, polygon, "
                          "line, rect, circle or ellipse with any length")
    return out


def _number(v: float) -> str:
    return repr(float(v))


def write_svg(path: str | os.PathLike, polylines: Sequence[np.ndarray], width: int, height: int) -> None:
    """Writes polylines (sample coordinates) as an SVG of width x height pixels, in the
    convention read_svg reads, atomically (bixels.atomic). Closed
    polylines (last point repeating the first) become closed paths."""
    name = os.fspath(path)
    body = []
    for k, line in enumerate(polylines):
        a = np.asarray(line, dtype=float)
        if a.ndim != 2 or a.shape[1] != 2:
            raise BixelsError(f"boundary polyline {k} must have shape (N, 2), got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise BixelsError(f"boundary polyline {k} has coordinates that are not finite numbers")
        if len(a) < 2:
            continue
        closed = len(a) >= 3 and np.array_equal(a[0], a[-1])
        pts = a[:-1] if closed else a
        d = " L ".join(f"{_number(x + 0.5)},{_number(y + 0.5)}" for x, y in pts)
        body.append(f'  <path d="M {d}{" Z" if closed else ""}"/>')
    text = (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
        f'viewBox="0 0 {width} {height}">\n'
        '<g fill="none" stroke="#ff0000" stroke-width="0.1">\n' + "\n".join(body) + "\n</g>\n</svg>\n")
    def put(tmp: str) -> None:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)

    atomic_write(name, put, "SVG")
