"""An independent, slow, pure-Python reading of the spec (sections 1-5), written from the
text and not from the C++ code: regions by angles around the boundary point, patches from
corner values. Tests compare the C++ core against it.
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
    def __init__(self, samples: np.ndarray, codes: np.ndarray):
        s = np.asarray(samples, dtype=np.float64)
        self.s = s[:, :, None] if s.ndim == 2 else s
        self.codes = np.asarray(codes, dtype=np.int64)
        self.H, self.W = self.codes.shape

    # --- code byte -------------------------------------------------------------------
    def inside(self, x: int, y: int) -> bool:
        return 0 <= x < self.W and 0 <= y < self.H

    def edge_intact(self, p: tuple[int, int], q: tuple[int, int]) -> bool:
        """The sample edge between 4-neighbours p and q (both in the image)."""
        (x0, y0), (x1, y1) = sorted([p, q])
        if y0 == y1:  # horizontal edge: H bit of the left sample; last column reads 1
            return x0 + 1 >= self.W or bool(self.codes[y0, x0] & 0x40)
        return y0 + 1 >= self.H or bool(self.codes[y0, x0] & 0x80)

    def point(self, tx: int, ty: int) -> tuple[float, float]:
        c = int(self.codes[ty, tx])
        return tx + (((c >> 3) & 7) + 0.5) / 8, ty + ((c & 7) + 0.5) / 8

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
