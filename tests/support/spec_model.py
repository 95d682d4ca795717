"""An independent, slow, pure-Python reading of the spec (sections 1-6), written from the
text and not from the C++ code: regions by angles around the boundary point, patches from
corner values, and the display as the filter's integral of the bixel function (exact for
the bilinear part by quadrature, from supersamples for the residue). Tests compare the C++
core against it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

CORNERS = "ABCD"
OFFSET = {"A": (0, 0), "B": (1, 0), "C": (1, 1), "D": (0, 1)}
X_PARTNER = {"A": "B", "B": "A", "C": "D", "D": "C"}
Y_PARTNER = {"A": "D", "D": "A", "B": "C", "C": "B"}
OPPOSITE = {"A": "C", "C": "A", "B": "D", "D": "B"}
SIDES = ("AB", "BC", "CD", "DA")


@dataclass
class Evaluation:
    value: np.ndarray
    tile: tuple[int, int] | None = None
    region: str = "ABCD"  # corners held; for a dangling end's near half, e.g. "C" with side
    side: str | None = None
    paths_read: list[bool] = field(default_factory=list)  # every path bit the patch used


class SpecModel:
    def __init__(self, samples: np.ndarray, codes: np.ndarray, point_bits: int = 3):
        s = np.asarray(samples, dtype=np.float64)
        self.s = s[:, :, None] if s.ndim == 2 else s
        self.codes = np.asarray(codes, dtype=np.int64)
        self.H, self.W = self.codes.shape
        # Section 2a: code = V 2^(2p+1) + H 2^(2p) + i 2^p + j; p = 3 is the paper's byte.
        self.p = point_bits
        self.v_bit = 1 << (2 * point_bits + 1)
        self.h_bit = 1 << (2 * point_bits)

    # --- code byte -------------------------------------------------------------------
    def inside(self, x: int, y: int) -> bool:
        return 0 <= x < self.W and 0 <= y < self.H

    def edge_intact(self, p: tuple[int, int], q: tuple[int, int]) -> bool:
        """The sample edge between 4-neighbours p and q (both in the image)."""
        (x0, y0), (x1, y1) = sorted([p, q])
        if y0 == y1:  # horizontal edge: H bit of the left sample; last column reads 1
            return x0 + 1 >= self.W or bool(self.codes[y0, x0] & self.h_bit)
        return y0 + 1 >= self.H or bool(self.codes[y0, x0] & self.v_bit)

    def point(self, tx: int, ty: int) -> tuple[float, float]:
        c, steps = int(self.codes[ty, tx]), 1 << self.p
        return tx + (((c >> self.p) % steps) + 0.5) / steps, ty + ((c % steps) + 0.5) / steps

    def is_tile(self, tx: int, ty: int) -> bool:
        return 0 <= tx < self.W - 1 and 0 <= ty < self.H - 1

    # --- tile geometry -------------------------------------------------------------------
    def corner_pos(self, tx: int, ty: int, k: str) -> tuple[int, int]:
        ox, oy = OFFSET[k]
        return tx + ox, ty + oy

    def cut_sides(self, tx: int, ty: int) -> list[str]:
        out = []
        for side in SIDES:
            p, q = self.corner_pos(tx, ty, side[0]), self.corner_pos(tx, ty, side[1])
            if not self.edge_intact(p, q):
                out.append(side)
        return out

    def crossing(self, tx: int, ty: int, side: str) -> tuple[float, float]:
        """Where the segment on a cut side crosses it (global coordinates)."""
        bx, by = self.point(tx, ty)
        step = {"AB": (0, -1), "BC": (1, 0), "CD": (0, 1), "DA": (-1, 0)}[side]
        nx, ny = tx + step[0], ty + step[1]
        if side in ("AB", "CD"):
            line = ty if side == "AB" else ty + 1
            if not self.is_tile(nx, ny):
                return bx, float(line)
            qx, qy = self.point(nx, ny)
            t = (line - by) / (qy - by)
            return bx + t * (qx - bx), float(line)
        line = tx + 1 if side == "BC" else tx
        if not self.is_tile(nx, ny):
            return float(line), by
        qx, qy = self.point(nx, ny)
        t = (line - bx) / (qx - bx)
        return float(line), by + t * (qy - by)

    # --- patches ---------------------------------------------------------------------------
    def value(self, pos: tuple[int, int]) -> np.ndarray:
        return self.s[pos[1], pos[0]]

    def ext(self, tx, ty, k: str, axis: str, read: list[bool]) -> np.ndarray:
        """ext_x(K) or ext_y(K): backward difference from the sample beyond K."""
        kx, ky = self.corner_pos(tx, ty, k)
        ox, oy = OFFSET[k]
        out = (kx + (1 if ox else -1), ky) if axis == "x" else (kx, ky + (1 if oy else -1))
        p = self.inside(*out) and self.edge_intact((kx, ky), out)
        read.append(p)
        K = self.value((kx, ky))
        return K + (K - self.value(out)) if p else K.copy()

    def corner_values(self, tx, ty, region: str, read: list[bool]) -> dict[str, np.ndarray]:
        val = {k: self.value(self.corner_pos(tx, ty, k)) for k in region}
        if len(region) == 4:
            return val
        if len(region) == 1:
            (k,) = region
            ex, ey = self.ext(tx, ty, k, "x", read), self.ext(tx, ty, k, "y", read)
            val[X_PARTNER[k]] = ex
            val[Y_PARTNER[k]] = ey
            val[OPPOSITE[k]] = ex + ey - val[k]
            return val
        if len(region) == 2:
            a, b = region
            axis = "y" if X_PARTNER[a] == b else "x"
            for k in (a, b):
                partner = Y_PARTNER[k] if axis == "y" else X_PARTNER[k]
                val[partner] = self.ext(tx, ty, k, axis, read)
            return val
        (m,) = [k for k in CORNERS if k not in region]
        K = OPPOSITE[m]
        L1, L2 = X_PARTNER[K], Y_PARTNER[K]

        def beyond(corner: str, axis: str):
            cx, cy = self.corner_pos(tx, ty, corner)
            ox, oy = OFFSET[corner]
            out = (cx + (1 if ox else -1), cy) if axis == "x" else (cx, cy + (1 if oy else -1))
            p = self.inside(*out) and self.edge_intact((cx, cy), out)
            read.append(True)  # three-corner patches reproduce planes whatever the bits
            return p, out

        p2, o2 = beyond(L2, "x")
        e1 = val[L2] + (val[L2] - self.value(o2) if p2 else val[L1] - val[K])
        p1, o1 = beyond(L1, "y")
        e2 = val[L1] + (val[L1] - self.value(o1) if p1 else val[L2] - val[K])
        val[m] = (e1 + e2) / 2
        return val

    @staticmethod
    def bilinear(val: dict[str, np.ndarray], dx: float, dy: float) -> np.ndarray:
        return (
            val["A"] * (1 - dx) * (1 - dy)
            + val["B"] * dx * (1 - dy)
            + val["C"] * dx * dy
            + val["D"] * (1 - dx) * dy
        )

    # --- evaluation --------------------------------------------------------------------
    def evaluate(self, x: float, y: float) -> Evaluation:
        x = min(max(x, 0.0), self.W - 1.0)
        y = min(max(y, 0.0), self.H - 1.0)
        if self.W < 2 or self.H < 2:
            x0, y0 = int(x), int(y)
            x1, y1 = min(x0 + 1, self.W - 1), min(y0 + 1, self.H - 1)
            fx, fy = x - x0, y - y0
            val = {"A": self.value((x0, y0)), "B": self.value((x1, y0)),
                   "C": self.value((x1, y1)), "D": self.value((x0, y1))}
            return Evaluation(self.bilinear(val, fx, fy))
        tx, ty = min(int(math.floor(x)), self.W - 2), min(int(math.floor(y)), self.H - 2)
        dx, dy = x - tx, y - ty
        cuts = self.cut_sides(tx, ty)
        whole = {k: self.value(self.corner_pos(tx, ty, k)) for k in CORNERS}
        if not cuts:
            return Evaluation(self.bilinear(whole, dx, dy), (tx, ty))
        bx, by = self.point(tx, ty)
        read: list[bool] = []
        if len(cuts) == 1:
            return self.dangling(tx, ty, cuts[0], x, y, dx, dy, bx, by, whole)

        def angle(px, py):
            return math.atan2(py - by, px - bx)

        # Sectors: sort the crossings by angle; a point (and a corner) belongs to the
        # interval of angles between consecutive crossings it falls in.
        cross = sorted(angle(*self.crossing(tx, ty, s)) for s in cuts)

        def sector(a: float) -> int:
            for i in range(len(cross) - 1):
                if cross[i] <= a < cross[i + 1]:
                    return i
            return len(cross) - 1

        here = sector(angle(x, y))
        region = "".join(
            k for k in CORNERS if sector(angle(*self.corner_pos(tx, ty, k))) == here
        )
        val = self.corner_values(tx, ty, region, read)
        return Evaluation(self.bilinear(val, dx, dy), (tx, ty), region, None, read)

    def dangling(self, tx, ty, side, x, y, dx, dy, bx, by, whole) -> Evaluation:
        xp, yp = bx - tx, by - ty
        near_side = {"AB": dy < yp, "CD": dy > yp, "DA": dx < xp, "BC": dx > xp}[side]
        if not near_side:
            return Evaluation(self.bilinear(whole, dx, dy), (tx, ty), "ABCD")
        cx, cy = self.crossing(tx, ty, side)

        def orient(px, py):
            return (cx - bx) * (py - by) - (cy - by) * (px - bx)

        first, second = side[0], side[1]
        fx, fy = self.corner_pos(tx, ty, first)
        k = first if (orient(x, y) > 0) == (orient(fx, fy) > 0) else second
        L = second if k == first else first
        read: list[bool] = []
        e = self.ext(tx, ty, k, "x" if side in ("AB", "CD") else "y", read)
        # t: 0 on the joint line, 1 on the side; w_L: L's weight along the side.
        t = {"AB": (yp - dy) / yp, "CD": (dy - yp) / (1 - yp),
             "DA": (xp - dx) / xp, "BC": (dx - xp) / (1 - xp)}[side]
        lx, ly = OFFSET[L]
        along = dx if side in ("AB", "CD") else dy
        own = lx if side in ("AB", "CD") else ly
        w_l = along if own else 1 - along
        value = self.bilinear(whole, dx, dy) + (e - whole[L]) * t * w_l
        return Evaluation(value, (tx, ty), k, side, read)

    def evaluate_many(self, points: np.ndarray) -> np.ndarray:
        return np.array([self.evaluate(float(px), float(py)).value for px, py in points])


# --- display (section 6, version 2) -----------------------------------------------------
# The display of a bixel image B at scale s is B filtered onto the output grid: output pixel
# (u, v) is the integral of F_uv(p) B(p) dp, F_uv the filter centred on the pixel's centre
# ((u + 0.5) / s - 0.5, (v + 0.5) / s - 0.5), normalised to integrate to 1, and B clamped to
# the edge outside the sample rectangle. box: the pixel's square of side 1/s; tent: the
# separable tent of radius 1/s. B = L + R with L the boundary-free bilinear interpolant.
# Model "area": exact filtered L plus R filtered from q x q supersamples; model "paper": L at
# the pixel centre plus the same filtered R.

def tile_values(model: SpecModel, tx: int, ty: int, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """SpecModel.evaluate for many points (x, y arrays inside tile (tx, ty)) at once, step for
    step the same reading (regions by angle, dangling ends by the joint line), float64 (N, C)."""
    dx, dy = x - tx, y - ty
    whole = {k: model.value(model.corner_pos(tx, ty, k)) for k in CORNERS}
    out = model.bilinear(whole, dx[:, None], dy[:, None])
    cuts = model.cut_sides(tx, ty)
    if not cuts:
        return out
    bx, by = model.point(tx, ty)
    if len(cuts) == 1:
        (side,) = cuts
        xp, yp = bx - tx, by - ty
        near = {"AB": dy < yp, "CD": dy > yp, "DA": dx < xp, "BC": dx > xp}[side]
        cx, cy = model.crossing(tx, ty, side)

        def orient(px, py):
            return (cx - bx) * (py - by) - (cy - by) * (px - bx)

        first, second = side[0], side[1]
        holds_first = (orient(x, y) > 0) == (orient(*model.corner_pos(tx, ty, first)) > 0)
        t = {"AB": (yp - dy) / yp, "CD": (dy - yp) / (1 - yp),
             "DA": (xp - dx) / xp, "BC": (dx - xp) / (1 - xp)}[side]
        along = dx if side in ("AB", "CD") else dy
        for k, part in ((first, near & holds_first), (second, near & ~holds_first)):
            L = second if k == first else first
            e = model.ext(tx, ty, k, "x" if side in ("AB", "CD") else "y", [])
            lx, ly = OFFSET[L]
            w_l = along if (lx if side in ("AB", "CD") else ly) else 1 - along
            out[part] += (e - whole[L])[None, :] * (t * w_l)[part, None]
        return out
    cross = sorted(math.atan2(cy - by, cx - bx) for cx, cy in (model.crossing(tx, ty, s) for s in cuts))

    def sector(a: np.ndarray) -> np.ndarray:  # as in evaluate: [cross[i], cross[i + 1]), else the last
        i = np.searchsorted(cross, a, side="right") - 1
        return np.where(i < 0, len(cross) - 1, i)

    here = sector(np.arctan2(y - by, x - bx))
    corner_sector = {k: int(sector(np.array([math.atan2(py - by, px - bx)]))[0])
                     for k in CORNERS for px, py in [model.corner_pos(tx, ty, k)]}
    for n in range(len(cross)):
        part = here == n
        region = "".join(k for k in CORNERS if corner_sector[k] == n)
        if part.any():
            out[part] = model.bilinear(model.corner_values(tx, ty, region, []), dx[part, None], dy[part, None])
    return out


def bixel_values(model: SpecModel, points: np.ndarray, with_spread: bool = False):
    """B at many (N, 2) points, float64 (N, C), by tile_values (clamped to the sample
    rectangle; images one sample wide or high by SpecModel.evaluate). with_spread: (values,
    spread), where a point exactly on a boundary half-segment (bp to a crossing) belongs to
    either side (README, Known limits): it takes the mean of the values just either side of
    it, and spread half their difference (0 elsewhere); a point exactly at bp, where every
    region of the tile meets, the middle and half the range of the values just around it."""
    points = np.asarray(points, np.float64).reshape(-1, 2)
    if model.W < 2 or model.H < 2:
        values = model.evaluate_many(points)
        return (values, np.zeros_like(values)) if with_spread else values
    x = np.clip(points[:, 0], 0, model.W - 1)
    y = np.clip(points[:, 1], 0, model.H - 1)
    tx = np.minimum(np.floor(x).astype(int), model.W - 2)
    ty = np.minimum(np.floor(y).astype(int), model.H - 2)
    tile = ty * (model.W - 1) + tx
    out = np.empty((len(points), model.s.shape[2]))
    normal = np.zeros((len(points), 2))
    at_point = np.zeros(len(points), bool)
    for key in np.unique(tile):
        at = np.flatnonzero(tile == key)
        i, j = int(key % (model.W - 1)), int(key // (model.W - 1))
        out[at] = tile_values(model, i, j, x[at], y[at])
        if not with_spread:
            continue
        bx, by = model.point(i, j)
        for side in model.cut_sides(i, j):
            cx, cy = model.crossing(i, j, side)
            ux, uy = cx - bx, cy - by
            length = math.hypot(ux, uy)
            along = ((x[at] - bx) * ux + (y[at] - by) * uy) / length ** 2
            across = ((x[at] - bx) * uy - (y[at] - by) * ux) / length
            on = (np.abs(across) <= 1e-9) & (along >= -1e-9) & (along <= 1 + 1e-9)
            normal[at[on]] = (-uy / length, ux / length)
        if model.cut_sides(i, j):
            at_point[at[np.hypot(x[at] - bx, y[at] - by) <= 1e-9]] = True
    if not with_spread:
        return out
    spread = np.zeros_like(out)
    normal[at_point] = 0
    for k in np.flatnonzero(at_point):
        turns = 2 * np.pi * (np.arange(16) + 0.5) / 16
        around = bixel_values(model, np.column_stack([x[k] + 1e-7 * np.cos(turns), y[k] + 1e-7 * np.sin(turns)]))
        high, low = around.max(axis=0), around.min(axis=0)
        out[k], spread[k] = (high + low) / 2, (high - low) / 2
    tie = np.flatnonzero(normal.any(axis=1))
    if tie.size:
        base = np.column_stack([x[tie], y[tie]])
        a = bixel_values(model, base + 1e-7 * normal[tie])
        b = bixel_values(model, base - 1e-7 * normal[tie])
        out[tie], spread[tie] = (a + b) / 2, np.abs(a - b) / 2
    return out, spread


def filter_weight(offset: np.ndarray, scale: float, filt: str) -> np.ndarray:
    """F along one axis at `offset` samples from the pixel centre; integrates to 1."""
    radius = (1.0 if filt == "tent" else 0.5) / scale
    a = np.abs(offset) / radius
    if filt == "tent":
        return np.clip(1 - a, 0, None) / radius
    return np.where(a <= 1, 0.5 / radius, 0.0)


def exact_axis_quadrature(n: int, scale: float, filt: str, points: int = 3):
    """(nodes (n, K), weights (n, K)) along one axis for output indices 0..n-1: Gauss-Legendre
    on every piece of the footprint between the pieces' breakpoints (its ends, the tent's
    peak and the integer sample positions, where the clamped L has its kinks), times F. On
    a piece L times F is a polynomial of degree 2 per axis, so the tensor rule is exact
    for L: the sum of w_x w_y L(x, y) is the filtered L to rounding."""
    radius = (1.0 if filt == "tent" else 0.5) / scale
    g, gw = np.polynomial.legendre.leggauss(points)
    rows = []
    for c in (np.arange(n) + 0.5) / scale - 0.5:
        knots = {c - radius, c + radius} | ({c} if filt == "tent" else set())
        knots |= {float(k) for k in range(math.floor(c - radius) + 1, math.ceil(c + radius))}
        knots = sorted(knots)
        nodes, weights = [], []
        for a, b in zip(knots[:-1], knots[1:]):
            if b <= a:
                continue
            x = (a + b) / 2 + (b - a) / 2 * g
            nodes.append(x)
            weights.append((b - a) / 2 * gw * filter_weight(x - c, scale, filt))
        rows.append((np.concatenate(nodes), np.concatenate(weights)))
    k = max(len(r[0]) for r in rows)
    nodes = np.array([np.pad(r[0], (0, k - len(r[0])), mode="edge") for r in rows])
    weights = np.array([np.pad(r[1], (0, k - len(r[1]))) for r in rows])
    return nodes, weights


def separable_filter(values_at, xs: np.ndarray, wx: np.ndarray, ys: np.ndarray, wy: np.ndarray) -> np.ndarray:
    """sum_a sum_b wy[v, a] wx[u, b] f(xs[u, b], ys[v, a]) for every output pixel (v, u),
    with f = values_at((N, 2) points) -> (N, C) evaluated once per distinct point."""
    ux, ix = np.unique(xs.ravel(), return_inverse=True)
    uy, iy = np.unique(ys.ravel(), return_inverse=True)
    mx = np.zeros((xs.shape[0], len(ux)))
    my = np.zeros((ys.shape[0], len(uy)))
    np.add.at(mx, (np.repeat(np.arange(xs.shape[0]), xs.shape[1]), ix.ravel()), wx.ravel())
    np.add.at(my, (np.repeat(np.arange(ys.shape[0]), ys.shape[1]), iy.ravel()), wy.ravel())
    px, py = np.meshgrid(ux, uy)
    grid = values_at(np.column_stack([px.ravel(), py.ravel()])).reshape(len(uy), len(ux), -1)
    return np.einsum("va,abc,ub->vuc", my, grid, mx, optimize=True)


def output_grid(width: int, height: int, scale: float) -> tuple[int, int]:
    from support.display_model import output_size

    return output_size(width, height, scale)


def filtered_bilinear(samples: np.ndarray, scale: float, filt: str) -> np.ndarray:
    """The filter's exact integral of L (clamped to the edge) over every output pixel,
    float64 (H', W', C)."""
    from support.strategies import bilinear

    s = np.asarray(samples, np.float64)
    s = s[:, :, None] if s.ndim == 2 else s
    wo, ho = output_grid(s.shape[1], s.shape[0], scale)
    xs, wx = exact_axis_quadrature(wo, scale, filt)
    ys, wy = exact_axis_quadrature(ho, scale, filt)
    return separable_filter(lambda p: bilinear(s, p), xs, wx, ys, wy)


def filtered_residue(model: SpecModel, scale: float, filt: str, q: int):
    """R = B - L filtered from q x q supersamples per output pixel at ((j + 0.5) / q) / s - 0.5
    along each axis (box: the pixel's own q, equal weights; tent: those within one output
    pixel of its centre, weighted by the tent): (filtered R, spread), float64 (H', W', C),
    spread bounding what supersamples exactly on a boundary segment can change."""
    from support.display_model import footprint
    from support.strategies import bilinear

    wo, ho = output_grid(model.W, model.H, scale)
    xs, wx = footprint(wo, scale, q, filt)
    ys, wy = footprint(ho, scale, q, filt)

    def residue_and_spread(p):
        values, spread = bixel_values(model, p, with_spread=True)
        return np.concatenate([values - bilinear(model.s, p), spread], axis=1)

    both = separable_filter(residue_and_spread, xs, wx, ys, wy)
    return both[..., :model.s.shape[2]], both[..., model.s.shape[2]:]


def display(samples: np.ndarray, codes: np.ndarray, scale: float, model: str = "area",
            filt: str = "box", q: int = 4, with_spread: bool = False, point_bits: int = 3):
    """The display as section 6 computes it, float64 (H', W', C): under "area" the exact
    filtered L, under "paper" L at the pixel centre; plus R filtered from q x q supersamples.
    with_spread: (display, spread), see filtered_residue."""
    from support.display_model import pixel_centres
    from support.strategies import bilinear

    m = SpecModel(samples, codes, point_bits)
    wo, ho = output_grid(m.W, m.H, scale)
    if model == "area":
        base = filtered_bilinear(m.s, scale, filt)
    else:
        cx, cy = np.meshgrid(pixel_centres(wo, scale), pixel_centres(ho, scale))
        base = bilinear(m.s, np.column_stack([cx.ravel(), cy.ravel()])).reshape(ho, wo, -1)
    residue, spread = filtered_residue(m, scale, filt, q)
    return (base + residue, spread) if with_spread else base + residue


def dense_display(samples: np.ndarray, codes: np.ndarray, scale: float, filt: str = "box",
                  per_pixel: int = 32, roi: tuple[int, int, int, int] | None = None) -> np.ndarray:
    """The display's definition under "area" estimated from B itself: the filter's weights on
    per_pixel x per_pixel points per output pixel (the centres of equal slices, as for the
    supersamples, so the box takes exactly its own), float64 (H', W', C), or only output
    pixels [x0, x1) x [y0, y1) of roi."""
    from support.display_model import footprint

    m = SpecModel(samples, codes)
    wo, ho = output_grid(m.W, m.H, scale)
    x0, y0, x1, y1 = roi or (0, 0, wo, ho)
    xs, wx = footprint(wo, scale, per_pixel, filt)
    ys, wy = footprint(ho, scale, per_pixel, filt)
    return separable_filter(lambda p: bixel_values(m, p), xs[x0:x1], wx[x0:x1], ys[y0:y1], wy[y0:y1])
