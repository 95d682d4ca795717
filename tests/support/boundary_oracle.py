"""Independent geometry for the boundary tests: which sample edges a set of polylines
separates, found by plain segment intersection and point-in-polygon tests rather than the
library's lattice walk."""

from __future__ import annotations

import numpy as np

import bixels


def _orient(ax, ay, bx, by, cx, cy):
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


def _edges(w: int, h: int):
    """Endpoints of every V edge (x,y)-(x,y+1) and H edge (x,y)-(x+1,y) of a w x h image."""
    vy, vx = np.mgrid[0:h - 1, 0:w]
    hy, hx = np.mgrid[0:h, 0:w - 1]
    return (vx, vy, vx, vy + 1), (hx, hy, hx + 1, hy)


def _crossings(line: np.ndarray, edge) -> np.ndarray:
    """How many segments of the polyline properly cross each edge."""
    ax, ay, bx, by = (np.asarray(e, dtype=float) for e in edge)
    count = np.zeros(ax.shape, dtype=int)
    for (px, py), (qx, qy) in zip(line[:-1], line[1:]):
        o1 = _orient(px, py, qx, qy, ax, ay)
        o2 = _orient(px, py, qx, qy, bx, by)
        o3 = _orient(ax, ay, bx, by, px, py)
        o4 = _orient(ax, ay, bx, by, qx, qy)
        count += (o1 * o2 < 0) & (o3 * o4 < 0)
    return count


def inside(loop: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Even-odd point-in-polygon by casting rays towards +x."""
    result = np.zeros(np.shape(x), dtype=bool)
    for (ax, ay), (bx, by) in zip(loop[:-1], loop[1:]):
        if ay == by:
            continue
        straddles = (ay > y) != (by > y)
        x_at = ax + (y - ay) * (bx - ax) / (by - ay)
        result ^= straddles & (x < x_at)
    return result


def is_closed(line: np.ndarray) -> bool:
    return len(line) >= 3 and np.array_equal(line[0], line[-1])


def separated_edges(polylines, w: int, h: int):
    """(v_cut, h_cut) bool (h, w) arrays: the edges the boundaries separate. An open
    polyline separates every edge it crosses; a closed loop the edges whose two samples lie
    on different sides of it."""
    v_edge, h_edge = _edges(w, h)
    v_cut = np.zeros((h, w), dtype=bool)
    h_cut = np.zeros((h, w), dtype=bool)
    ys, xs = np.mgrid[0:h, 0:w]
    for line in polylines:
        line = np.asarray(line, dtype=float)
        if is_closed(line):
            ins = inside(line, xs.astype(float), ys.astype(float))
            v_cut[:-1, :] |= ins[:-1, :] != ins[1:, :]
            h_cut[:, :-1] |= ins[:, :-1] != ins[:, 1:]
        else:
            v_cut[:-1, :] |= _crossings(line, v_edge) > 0
            h_cut[:, :-1] |= _crossings(line, h_edge) > 0
    return v_cut, h_cut


def codes_of(codes, point_bits: int | None = None) -> tuple[np.ndarray, int]:
    """(codes, p) of a BixelImage or Rasterized (its own point bits), or of a code array
    (point_bits, else the paper's 3)."""
    if hasattr(codes, "point_bits"):
        return np.asarray(codes.codes), codes.point_bits
    return np.asarray(codes), 3 if point_bits is None else point_bits


def cut_edges(codes, point_bits: int | None = None):
    """(v_cut, h_cut) from codes (see codes_of), leaving out edges that would leave the image."""
    codes, point_bits = codes_of(codes, point_bits)
    f = bixels.decode_codes(codes, point_bits)
    v_cut = ~f["v_intact"]
    h_cut = ~f["h_intact"]
    v_cut[-1, :] = False
    h_cut[:, -1] = False
    return v_cut, h_cut


def tile_cut_counts(codes, point_bits: int | None = None) -> np.ndarray:
    """Cut sides of each tile, (h - 1, w - 1)."""
    v_cut, h_cut = cut_edges(codes, point_bits)
    return (h_cut[:-1, :-1].astype(int) + h_cut[1:, :-1] + v_cut[:-1, :-1] + v_cut[:-1, 1:])


def boundary_points(codes, point_bits: int | None = None) -> dict[tuple[int, int], tuple[float, float]]:
    """Tile (tx, ty) -> its boundary point in sample coordinates, for tiles with a cut side."""
    codes, point_bits = codes_of(codes, point_bits)
    f = bixels.decode_codes(codes, point_bits)
    counts = tile_cut_counts(codes, point_bits)
    return {(tx, ty): (tx + f["xp"][ty, tx], ty + f["yp"][ty, tx])
            for ty, tx in zip(*np.nonzero(counts))}


def stored_segments(codes, point_bits: int | None = None) -> list[np.ndarray]:
    """The stored boundary inside the tile grid, from the spec's rules alone (section 3):
    for each cut sample edge between two tiles, the segment joining their points; a cut
    edge on the grid's rim, the segment from its tile's point straight out to the rim."""
    codes, point_bits = codes_of(codes, point_bits)
    h, w = codes.shape
    v_cut, h_cut = cut_edges(codes, point_bits)
    points = boundary_points(codes, point_bits)
    segments = []
    # H edge (x, y)-(x+1, y) is side AB of tile (x, y) and CD of tile (x, y-1).
    for y, x in zip(*np.nonzero(h_cut)):
        ends = [points[t] for t in ((x, y - 1), (x, y)) if t in points and 0 <= t[1] < h - 1]
        if len(ends) == 2:
            segments.append(np.array(ends))
        else:
            (px, py), = ends
            segments.append(np.array([(px, py), (px, 0.0 if y == 0 else float(h - 1))]))
    # V edge (x, y)-(x, y+1) is side DA of tile (x, y) and BC of tile (x-1, y).
    for y, x in zip(*np.nonzero(v_cut)):
        ends = [points[t] for t in ((x - 1, y), (x, y)) if t in points and 0 <= t[0] < w - 1]
        if len(ends) == 2:
            segments.append(np.array(ends))
        else:
            (px, py), = ends
            segments.append(np.array([(px, py), (0.0 if x == 0 else float(w - 1), py)]))
    return segments


def canonical(codes, point_bits: int | None = None) -> np.ndarray:
    codes, point_bits = codes_of(codes, point_bits)
    img = bixels.BixelImage(np.zeros(codes.shape, dtype=np.float32), codes, point_bits=point_bits)
    img.canonicalize_codes()
    return img.codes.copy()


def dense_points(lines, step):
    out = []
    for line in lines:
        for p, q in zip(line[:-1], line[1:]):
            n = max(1, int(np.ceil(np.hypot(*(q - p)) / step)))
            out.append(p + (q - p) * np.linspace(0, 1, n + 1)[:, None])
    return np.vstack(out)


def directed_distance(points, lines):
    """Largest distance from the points to the nearest segment of the polylines."""
    best = np.full(len(points), np.inf)
    for line in lines:
        for p, q in zip(line[:-1], line[1:]):
            d = q - p
            t = np.clip(((points - p) @ d) / max(d @ d, 1e-300), 0, 1)
            best = np.minimum(best, np.hypot(*(points - (p + t[:, None] * d)).T))
    return best.max()


def hausdorff(a_lines, b_lines, step=0.004):
    """Symmetric distance between two sets of polylines, by brute force on dense points."""
    return max(directed_distance(dense_points(a_lines, step), b_lines),
               directed_distance(dense_points(b_lines, step), a_lines))
