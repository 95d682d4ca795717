"""Procedural vector scenes with exact ground truth, for measuring enlargement quality.

A scene is a smooth background plus non-overlapping filled shapes; each shape is a list of
closed polylines in sample coordinates (spec section 1: sample (x, y) at the point (x, y)),
filled even-odd, with a linear colour gradient. Its boundaries are exactly the shapes'
outlines, so the SVG written from them is the truth a rasteriser should be given.

render_truth area-samples a scene (a box filter over each output pixel): output pixel
(u, v) at scale s covers [u/s - 0.5, (u+1)/s - 0.5] x [v/s - 0.5, (v+1)/s - 0.5].
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

# Sub-samples per sample and axis that render_truth uses by default at every scale, so that
# renders at different scales sample the same points and box-downsample into each other.
TRUTH_DENSITY = 64
# Largest distance between a curve (disk, glyph) and the polyline that replaces it, in samples.
FLATTEN_TOLERANCE = 0.002
# Output pixels whose square a boundary touches have centres within half a diagonal of it.
_TOUCH_RADIUS = math.sqrt(0.5) + 1e-9
# Sub-samples evaluated at once, to bound memory on large renders.
_CHUNK = 1 << 21


@dataclass(frozen=True)
class Gradient:
    """Colour varying linearly from `start` at point p0 to `end` at point p1, constant across."""

    p0: tuple[float, float]
    p1: tuple[float, float]
    start: tuple[float, float, float]
    end: tuple[float, float, float]

    def __call__(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        d = np.subtract(self.p1, self.p0)
        t = ((x - self.p0[0]) * d[0] + (y - self.p0[1]) * d[1]) / float(d @ d)
        return np.asarray(self.start) + t[..., None] * (np.subtract(self.end, self.start))


@dataclass(frozen=True, eq=False)  # arrays have no single truth value to compare by
class Shape:
    loops: tuple[np.ndarray, ...]  # closed (N, 2) polylines, first point repeated
    colour: Gradient


@dataclass(frozen=True, eq=False)
class Scene:
    name: str
    width: int
    height: int
    background: Gradient
    shapes: tuple[Shape, ...]


# ---------------------------------------------------------------- geometry helpers

def _closed(points: np.ndarray) -> np.ndarray:
    points = np.asarray(points, dtype=float)
    return points if np.array_equal(points[0], points[-1]) else np.vstack([points, points[:1]])


def polygon(*points: tuple[float, float]) -> np.ndarray:
    return _closed(np.array(points, dtype=float))


def _arc_steps(radius: float, sweep: float) -> int:
    """Chords within FLATTEN_TOLERANCE of an arc of this radius and sweep (radians)."""
    step = 2 * math.acos(max(-1.0, 1 - FLATTEN_TOLERANCE / radius))
    return max(8, math.ceil(abs(sweep) / step))


def disk(cx: float, cy: float, r: float) -> np.ndarray:
    t = np.linspace(0, 2 * np.pi, _arc_steps(r, 2 * np.pi) + 1)
    return _closed(np.column_stack([cx + r * np.cos(t), cy + r * np.sin(t)]))


def wedge(tip: tuple[float, float], direction: float, length: float, opening: float) -> np.ndarray:
    """A thin isosceles triangle: tip angle `opening`, pointing back along `direction` (radians)."""
    half = opening / 2
    return polygon(tip, *[(tip[0] + length * math.cos(direction + a), tip[1] + length * math.sin(direction + a))
                          for a in (-half, half)])


def sector(cx: float, cy: float, r_in: float, r_out: float, a0: float, a1: float) -> np.ndarray:
    """The part of the annulus r_in..r_out between angles a0 and a1 (radians)."""
    outer = np.linspace(a0, a1, _arc_steps(r_out, a1 - a0) + 1)
    inner = np.linspace(a1, a0, _arc_steps(r_in, a1 - a0) + 1)
    pts = np.vstack([np.column_stack([cx + r_out * np.cos(outer), cy + r_out * np.sin(outer)]),
                     np.column_stack([cx + r_in * np.cos(inner), cy + r_in * np.sin(inner)])])
    return _closed(pts)


def text(word: str, x: float, y: float, width: float, bold: bool = False) -> tuple[np.ndarray, ...]:
    """The outlines of `word` in DejaVu Sans (shipped with matplotlib), scaled to `width`
    samples, its baseline's left end at (x, y)."""
    try:
        import matplotlib
        from matplotlib.font_manager import FontProperties
        from matplotlib.textpath import TextPath
        from matplotlib.transforms import Affine2D
    except ImportError:
        from ._core import BixelsError
        raise BixelsError("the text of bixels' demo scenes needs matplotlib: pip install 'bixels[demo]'") from None

    font = os.path.join(matplotlib.get_data_path(), "fonts", "ttf",
                        "DejaVuSans-Bold.ttf" if bold else "DejaVuSans.ttf")
    path = TextPath((0, 0), word, size=1.0, prop=FontProperties(fname=font))
    extent = path.get_extents()
    k = width / extent.width
    # matplotlib flattens curves to about a unit of the transformed space: flatten at a
    # magnified size, then scale down, to meet FLATTEN_TOLERANCE. y flips: fonts are y-up.
    magnify = 1.0 / FLATTEN_TOLERANCE
    to_samples = Affine2D().translate(-extent.x0, 0).scale(k * magnify, -k * magnify)
    return tuple(_closed(p / magnify + (x, y)) for p in path.to_polygons(to_samples, closed_only=True))


# ---------------------------------------------------------------- sampling

def _inside(loops: Sequence[np.ndarray], rows_y: np.ndarray, q_row: np.ndarray, q_x: np.ndarray) -> np.ndarray:
    """Even-odd inside test of points (x = q_x, y = rows_y[q_row]) against closed loops: the
    parity of the loops' crossings left of each point on its horizontal line (rows_y sorted)."""
    p0 = np.concatenate([a[:-1] for a in loops])
    p1 = np.concatenate([a[1:] for a in loops])
    # An edge crosses the rows with min(y) <= y < max(y): vertices count once, flat edges never.
    lo = np.searchsorted(rows_y, np.minimum(p0[:, 1], p1[:, 1]), "left")
    n = np.searchsorted(rows_y, np.maximum(p0[:, 1], p1[:, 1]), "left") - lo
    edge = np.repeat(np.arange(len(n)), n)
    row = np.arange(int(n.sum())) - np.repeat(np.cumsum(n) - n, n) + lo[edge]
    t = (rows_y[row] - p0[edge, 1]) / (p1[edge, 1] - p0[edge, 1])
    xc = p0[edge, 0] + t * (p1[edge, 0] - p0[edge, 0])
    # One sorted key per crossing, row + x mapped into [0, 1): a point's count of crossings
    # left of it in its row is then two binary searches.
    x_lo = min(xc.min(initial=np.inf), q_x.min(initial=np.inf)) - 1
    span = max(xc.max(initial=-np.inf), q_x.max(initial=-np.inf)) - x_lo + 1
    keys = np.sort(row + (xc - x_lo) / span)
    left = np.searchsorted(keys, q_row + (q_x - x_lo) / span) - np.searchsorted(keys, q_row)
    return (left & 1).astype(bool)


def _colours(scene: Scene, rows_y: np.ndarray, q_row: np.ndarray, q_x: np.ndarray) -> np.ndarray:
    """The scene's colour at points (q_x, rows_y[q_row]): the shape's holding it, else the background's."""
    q_y = rows_y[q_row]
    out = scene.background(q_x, q_y)
    for shape in scene.shapes:
        pts = np.concatenate(shape.loops)
        near = ((q_x >= pts[:, 0].min()) & (q_x <= pts[:, 0].max())
                & (q_y >= pts[:, 1].min()) & (q_y <= pts[:, 1].max()))
        idx = np.flatnonzero(near)
        idx = idx[_inside(shape.loops, rows_y, q_row[idx], q_x[idx])]
        out[idx] = shape.colour(q_x[idx], q_y[idx])
    return out


def colour_at(scene: Scene, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The scene's colour (..., 3) at the points (x, y) in sample coordinates: point samples."""
    x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
    rows_y, q_row = np.unique(y.ravel(), return_inverse=True)
    return _colours(scene, rows_y, q_row.ravel(), x.ravel()).reshape(x.shape + (3,))


def pixels_near(polylines: Sequence[np.ndarray], shape: tuple[int, int], scale: float,
                radius: float) -> np.ndarray:
    """Bool mask of shape (height, width) of output pixels at this scale whose centres lie
    within `radius` output pixels of a polyline given in sample coordinates."""
    height, width = shape
    mask = np.zeros(shape, bool)
    pieces = []
    for a in polylines:
        p = (np.asarray(a, dtype=float) + 0.5) * scale - 0.5  # output pixel centres at integers
        seg = p[1:] - p[:-1]
        # Cut segments into pieces at most one pixel long, so that a small window round each
        # piece holds every pixel near it.
        n = np.maximum(1, np.ceil(np.hypot(seg[:, 0], seg[:, 1]))).astype(int)
        k = np.repeat(np.arange(len(n)), n)
        t = (np.arange(int(n.sum())) - np.repeat(np.cumsum(n) - n, n)) / n[k]
        start = p[k] + t[:, None] * seg[k]
        pieces.append(np.stack([start, start + seg[k] / n[k][:, None]], 1))
    if not pieces:
        return mask
    pieces = np.concatenate(pieces)
    reach = math.ceil(radius + 1)
    off = np.arange(-reach, reach + 1)
    window = np.stack(np.meshgrid(off, off, indexing="ij"), -1).reshape(-1, 2)[:, ::-1]  # (dx, dy)
    step = max(1, _CHUNK // len(window))
    for c in range(0, len(pieces), step):
        a, b = pieces[c:c + step, 0], pieces[c:c + step, 1]
        centre = np.rint((a + b) / 2).astype(int)
        pix = centre[:, None, :] + window[None]  # (P, K, 2)
        ab = b - a
        denom = np.maximum((ab * ab).sum(-1), 1e-300)[:, None]
        t = np.clip(((pix - a[:, None]) * ab[:, None]).sum(-1) / denom, 0, 1)
        d = pix - (a[:, None] + t[..., None] * ab[:, None])
        hit = ((d * d).sum(-1) <= radius * radius) & (pix[..., 0] >= 0) & (pix[..., 0] < width) \
            & (pix[..., 1] >= 0) & (pix[..., 1] < height)
        mask[pix[hit][:, 1], pix[hit][:, 0]] = True
    return mask


def output_shape(width: int, height: int, scale: float) -> tuple[int, int]:
    """(height, width) of an image of width x height samples enlarged by `scale`, by the
    library's size rule (bixels.render's)."""
    from . import _core

    return _core.scaled_size(height, scale), _core.scaled_size(width, scale)


def boundaries(scene: Scene) -> list[np.ndarray]:
    """The scene's exact boundaries: every shape's loops, closed (N, 2) sample-coordinate polylines."""
    return [loop for shape in scene.shapes for loop in shape.loops]


def render_truth(scene: Scene, width: int | None = None, height: int | None = None, scale: float = 1,
                 supersample: int | None = None) -> np.ndarray:
    """The scene area-sampled on a width x height sample grid (default the scene's) enlarged
    by `scale`: float32 (*output_shape(width, height, scale), 3), each output pixel the
    mean of supersample x supersample colours at the centres of its sub-squares (default
    TRUTH_DENSITY sub-samples per sample). Colours are linear within shapes, so a pixel no
    boundary touches is evaluated at its centre alone, which is its exact mean."""
    width = scene.width if width is None else width
    height = scene.height if height is None else height
    oh, ow = output_shape(width, height, scale)
    q = supersample or max(1, math.ceil(TRUTH_DENSITY / scale))
    centres_y = (np.arange(oh) + 0.5) / scale - 0.5
    centres_x = (np.arange(ow) + 0.5) / scale - 0.5
    image = _colours(scene, centres_y, np.repeat(np.arange(oh), ow), np.tile(centres_x, oh)).reshape(oh, ow, 3)
    if q > 1:
        vs, us = np.nonzero(pixels_near(boundaries(scene), (oh, ow), scale, _TOUCH_RADIUS))
        rows_y = (np.arange(oh * q) + 0.5) / (q * scale) - 0.5
        sub = np.arange(q)
        step = max(1, _CHUNK // (q * q))
        for c in range(0, len(vs), step):
            v, u = vs[c:c + step], us[c:c + step]
            q_row = np.broadcast_to((v[:, None, None] * q + sub[None, :, None]), (len(v), q, q)).ravel()
            q_x = ((np.broadcast_to((u[:, None, None] * q + sub[None, None, :]), (len(v), q, q)).ravel() + 0.5)
                   / (q * scale) - 0.5)
            image[v, u] = _colours(scene, rows_y, q_row, q_x).reshape(len(v), q * q, 3).mean(1)
    return image.astype(np.float32)


def write_svg(scene: Scene, path: str | os.PathLike) -> None:
    """Writes the scene's boundaries as an SVG in bixels' pixel-unit convention (SVG point
    (u, v) is sample point (u - 0.5, v - 0.5)), atomically."""
    from .svg import write_svg as write_polylines

    write_polylines(path, boundaries(scene), scene.width, scene.height)


# ---------------------------------------------------------------- the named scenes

def _shapes() -> Scene:
    return Scene("shapes", 128, 128, Gradient((0, 0), (127, 127), (0.85, 0.80, 0.70), (0.55, 0.65, 0.85)), (
        Shape((disk(34.3, 36.7, 22.4),), Gradient((14, 16), (54, 58), (0.90, 0.25, 0.20), (0.55, 0.10, 0.35))),
        Shape((disk(97.6, 98.2, 17.1),), Gradient((80, 80), (115, 115), (0.15, 0.55, 0.30), (0.75, 0.85, 0.25))),
        Shape((polygon((68.2, 8.4), (121.5, 21.3), (88.7, 62.9)),),
              Gradient((68, 8), (120, 60), (0.10, 0.20, 0.60), (0.30, 0.70, 0.90))),
        Shape((polygon((10.6, 78.3), (52.1, 69.8), (60.4, 112.2), (19.2, 121.7)),),
              Gradient((10, 70), (60, 120), (0.95, 0.75, 0.15), (0.65, 0.30, 0.05))),
        Shape((polygon((66.4, 72.5), (73.1, 88.0), (66.0, 103.1), (77.0, 92.0), (76.0, 72.0)),),
              Gradient((66, 72), (77, 103), (0.20, 0.10, 0.10), (0.45, 0.35, 0.30))),
    ))


def _text() -> Scene:
    return Scene("text", 128, 128, Gradient((0, 0), (0, 127), (0.92, 0.90, 0.82), (0.70, 0.78, 0.88)), (
        Shape(text("Bixels", 6.3, 52.6, 115.0, bold=True), Gradient((6, 20), (121, 52), (0.10, 0.15, 0.45), (0.55, 0.10, 0.15))),
        Shape(text("sharp edges", 8.1, 84.4, 110.0), Gradient((8, 70), (118, 84), (0.05, 0.30, 0.10), (0.10, 0.10, 0.10))),
        Shape(text("at any scale", 20.7, 108.2, 80.0), Gradient((20, 100), (100, 108), (0.35, 0.10, 0.40), (0.15, 0.25, 0.55))),
    ))


def _wedges() -> Scene:
    deg = math.pi / 180
    colours = [((0.80, 0.15, 0.10), (0.40, 0.05, 0.05)), ((0.10, 0.35, 0.75), (0.05, 0.10, 0.35)),
               ((0.15, 0.55, 0.20), (0.05, 0.25, 0.05)), ((0.65, 0.45, 0.05), (0.35, 0.20, 0.02)),
               ((0.45, 0.15, 0.55), (0.20, 0.05, 0.30)), ((0.10, 0.10, 0.10), (0.40, 0.40, 0.40))]
    # Tips alternate between the left and right edges; openings from 2 to 18 degrees.
    specs = [((6.2, 8.3), 2.0), ((121.4, 20.7), 4.0), ((6.6, 36.1), 6.0), ((121.8, 54.6), 9.0),
             ((6.9, 76.4), 13.0), ((121.1, 103.2), 18.0)]
    shapes = []
    for k, ((tip, opening), (c0, c1)) in enumerate(zip(specs, colours)):
        direction = (0.0 if tip[0] < 64 else math.pi) + (2.0 if k % 2 else -1.5) * deg
        loop = wedge(tip, direction, 112.0, opening * deg)
        far = tuple(loop[1:3].mean(0))
        shapes.append(Shape((loop,), Gradient(tip, far, c0, c1)))
    return Scene("wedges", 128, 128, Gradient((0, 0), (127, 0), (0.90, 0.88, 0.80), (0.75, 0.80, 0.90)),
                 tuple(shapes))


def _spokes() -> Scene:
    count = 24  # dark spokes, each 7.5 degrees wide, alternating with gaps as wide
    c, step = (63.7, 64.2), 2 * math.pi / count
    loops = tuple(sector(*c, 1.5, 58.0, k * step, k * step + step / 2) for k in range(count))
    return Scene("spokes", 128, 128, Gradient((0, 0), (127, 127), (0.95, 0.92, 0.85), (0.80, 0.85, 0.92)), (
        Shape(loops, Gradient((6, 6), (122, 122), (0.05, 0.10, 0.30), (0.30, 0.05, 0.10))),
    ))


def _icon() -> Scene:
    # A 14 x 14 icon for large enlargements (40x): a curve, slanted straight sides and
    # corners, all off the sample grid and more than a sample apart, so that each tile
    # holds at most one of them.
    return Scene("icon", 14, 14, Gradient((0, 0), (13, 13), (0.92, 0.90, 0.84), (0.70, 0.76, 0.88)), (
        Shape((disk(4.23, 4.37, 2.91),), Gradient((1, 1), (7, 7), (0.88, 0.28, 0.16), (0.55, 0.10, 0.28))),
        Shape((polygon((9.61, 1.37), (12.68, 2.44), (11.62, 5.53), (8.54, 4.46)),),
              Gradient((8, 1), (12, 6), (0.12, 0.28, 0.62), (0.30, 0.62, 0.88))),
        Shape((polygon((3.12, 9.61), (11.37, 8.13), (8.84, 12.42)),),
              Gradient((3, 10), (11, 10), (0.10, 0.42, 0.16), (0.52, 0.76, 0.20))),
    ))


def _demo() -> Scene:
    deg = math.pi / 180
    return Scene("demo", 96, 64, Gradient((0, 0), (95, 63), (0.90, 0.86, 0.76), (0.62, 0.72, 0.88)), (
        Shape((disk(17.4, 17.8, 12.6),), Gradient((6, 6), (30, 30), (0.92, 0.30, 0.18), (0.55, 0.08, 0.30))),
        Shape((polygon((38.3, 4.6), (58.9, 9.2), (44.1, 29.5)),), Gradient((38, 4), (58, 30), (0.12, 0.25, 0.62), (0.35, 0.72, 0.90))),
        Shape((wedge((92.0, 6.3), 180 * deg - 22 * deg, 32.0, 9 * deg),),
              Gradient((92, 6), (62, 18), (0.10, 0.45, 0.15), (0.60, 0.80, 0.20))),
        Shape(text("Bixels", 5.6, 55.4, 84.0, bold=True), Gradient((5, 38), (90, 56), (0.10, 0.12, 0.35), (0.50, 0.08, 0.15))),
    ))


_BUILDERS: dict[str, Callable[[], Scene]] = {
    "shapes": _shapes, "text": _text, "wedges": _wedges, "spokes": _spokes, "icon": _icon, "demo": _demo}
NAMES = tuple(_BUILDERS)


def scene(name: str) -> Scene:
    """The named scene: "shapes", "text", "wedges", "spokes", "icon" (14 x 14, for 40x) or
    "demo" (the `bixels demo` one)."""
    try:
        return _BUILDERS[name]()
    except KeyError:
        raise ValueError(f"no scene named {name!r}; the scenes are {', '.join(NAMES)}") from None
