"""Symbolic check: the coefficients the C++ core uses for every patch kind (its V'.T.W)
equal those derived with sympy from the spec's corner expressions (section 5) and the
paper's Eq. 2-3 (W = X_corner^-1), not from the paper's Appendix, which has typos."""

from __future__ import annotations

import numpy as np
import sympy as sp

import bixels
from support.spec_model import CORNERS, OFFSET, OPPOSITE, X_PARTNER, Y_PARTNER, SpecModel

dx, dy = sp.symbols("dx dy")
BASIS = [sp.Integer(1), dx, dy, dx * dy]
# Sample symbols of the 4 x 4 neighbourhood: S[(ox, oy)] for offsets -1..2.
S = {(ox, oy): sp.Symbol(f"s_{ox}_{oy}") for ox in range(-1, 3) for oy in range(-1, 3)}
SIDE_CORNERS = {0: "AB", 1: "BC", 2: "CD", 3: "DA"}

# W from Eq. 3: the inverse of the matrix whose columns are X at the corners A, B, C, D.
X_CORNER = sp.Matrix([[b.subs({dx: OFFSET[k][0], dy: OFFSET[k][1]}) for k in CORNERS] for b in BASIS])
W = X_CORNER.inv()


def bilinear_from_corners(values: dict[str, sp.Expr]) -> sp.Expr:
    v = sp.Matrix([[values[k] for k in CORNERS]])
    return sp.expand((v * W * sp.Matrix(BASIS))[0])


class Derivation:
    """Corner expressions of one tile, with path bits read from the codes."""

    def __init__(self, model: SpecModel, tx: int, ty: int):
        self.m, self.tx, self.ty = model, tx, ty

    def sample(self, k: str) -> sp.Symbol:
        return S[OFFSET[k]]

    def beyond(self, k: str, axis: str):
        """(p(K, K_out), symbol of K_out)."""
        ox, oy = OFFSET[k]
        off = (ox + (1 if ox else -1), oy) if axis == "x" else (ox, oy + (1 if oy else -1))
        kx, ky = self.tx + ox, self.ty + oy
        ox2, oy2 = self.tx + off[0], self.ty + off[1]
        p = self.m.inside(ox2, oy2) and self.m.edge_intact((kx, ky), (ox2, oy2))
        return int(p), S[off]

    def ext(self, k: str, axis: str) -> sp.Expr:
        p, out = self.beyond(k, axis)
        return self.sample(k) + p * (self.sample(k) - out)

    def corner_values(self, region: str) -> dict[str, sp.Expr]:
        val = {k: self.sample(k) for k in region}
        if len(region) == 1:  # Eq. 4
            (k,) = region
            val[X_PARTNER[k]] = self.ext(k, "x")
            val[Y_PARTNER[k]] = self.ext(k, "y")
            val[OPPOSITE[k]] = self.ext(k, "x") + self.ext(k, "y") - self.sample(k)
        elif len(region) == 2:  # Eq. 6
            a, b = region
            for k in (a, b):
                if X_PARTNER[a] == b:
                    val[Y_PARTNER[k]] = self.ext(k, "y")
                else:
                    val[X_PARTNER[k]] = self.ext(k, "x")
        elif len(region) == 3:  # the spec's form of Eq. 7
            (m,) = [k for k in CORNERS if k not in region]
            K = OPPOSITE[m]
            L1, L2 = X_PARTNER[K], Y_PARTNER[K]
            p2, o2 = self.beyond(L2, "x")
            p1, o1 = self.beyond(L1, "y")
            e1 = val[L2] + (val[L2] - o2 if p2 else val[L1] - val[K])
            e2 = val[L1] + (val[L1] - o1 if p1 else val[L2] - val[K])
            val[m] = (e1 + e2) / 2
        return val

    def dangling(self, side: str, k: str, xp, yp) -> sp.Expr:
        """Derived another way than the spec's closed form: the unique bilinear function that
        equals P_ABCD at both ends of the joint line and takes K and ext(K) (a pseudo-L) at
        the ends of the cut side."""
        whole = bilinear_from_corners({c: self.sample(c) for c in CORNERS})
        L = side[1] if k == side[0] else side[0]
        axis = "x" if side in ("AB", "CD") else "y"
        pseudo_l = self.ext(k, axis)
        # Joint-line ends: the points of the joint line on the two sides meeting the cut side.
        ends = []
        for corner in (k, L):
            cx, cy = OFFSET[corner]
            ends.append((cx, yp) if axis == "x" else (xp, cy))
        coeffs = sp.symbols("q0:4")
        q = sum(c * b for c, b in zip(coeffs, BASIS))
        eqs = [
            sp.Eq(q.subs({dx: OFFSET[k][0], dy: OFFSET[k][1]}), self.sample(k)),
            sp.Eq(q.subs({dx: OFFSET[L][0], dy: OFFSET[L][1]}), pseudo_l),
        ] + [sp.Eq(q.subs({dx: ex, dy: ey}), whole.subs({dx: ex, dy: ey})) for ex, ey in ends]
        sol = sp.solve(eqs, coeffs, dict=True)[0]
        return sp.expand(q.subs(sol))


def coefficient_table(expr: sp.Expr) -> np.ndarray:
    """(4, 4, 4) like BixelImage.patch_at: [oy + 1, ox + 1, basis]."""
    poly = sp.Poly(expr, *S.values(), dx, dy)
    table = np.zeros((4, 4, 4))
    for (ox, oy), sym in S.items():
        for b, mono in enumerate(BASIS):
            table[oy + 1, ox + 1, b] = float(poly.coeff_monomial(sym * mono))
    return table


def kind_of(patch: dict) -> str:
    held = "".join(k for i, k in enumerate(CORNERS) if patch["corners"] >> i & 1)
    if patch["dangling_side"] is not None:
        return f"{held}t/{SIDE_CORNERS[patch['dangling_side']]}"
    return held


def test_patch_coefficients_equal_the_symbolic_derivation():
    rng = np.random.default_rng(7)
    seen: dict[str, int] = {}
    for _ in range(60):
        w, h = rng.integers(3, 7, 2)
        codes = rng.integers(0, 256, (h, w)).astype(np.uint8)
        samples = rng.uniform(-1, 1, (h, w, 1)).astype(np.float32)
        img = bixels.BixelImage(samples, codes)
        model = SpecModel(samples, codes)
        for x, y in np.column_stack([rng.uniform(0, w - 1, 6), rng.uniform(0, h - 1, 6)]):
            patch = img.patch_at(x, y)
            kind = kind_of(patch)
            if seen.get(kind, 0) >= 6:
                continue
            seen[kind] = seen.get(kind, 0) + 1
            tx, ty = patch["tile"]
            c = int(codes[ty, tx])
            xp, yp = sp.Rational(2 * ((c >> 3) & 7) + 1, 16), sp.Rational(2 * (c & 7) + 1, 16)
            d = Derivation(model, tx, ty)
            if patch["dangling_side"] is not None:
                side = SIDE_CORNERS[patch["dangling_side"]]
                expr = d.dangling(side, CORNERS[patch["dangling_corner"]], xp, yp)
            else:
                held = "".join(k for i, k in enumerate(CORNERS) if patch["corners"] >> i & 1)
                expr = bilinear_from_corners(d.corner_values(held))
            np.testing.assert_allclose(patch["coefficients"], coefficient_table(expr), atol=1e-12,
                                       err_msg=f"patch kind {kind} in tile {tx, ty}")
    # Every kind under every rotation: whole tile, 4 one-corner, 4 two-corner, 4
    # three-corner regions, and the 8 parts of a dangling end's near half.
    expected = {"ABCD", "A", "B", "C", "D", "AB", "BC", "CD", "AD", "ABC", "BCD", "ACD", "ABD"}
    expected |= {f"{k}t/{s}" for s in SIDE_CORNERS.values() for k in s}
    assert expected <= set(seen), f"kinds never drawn: {expected - set(seen)}"
