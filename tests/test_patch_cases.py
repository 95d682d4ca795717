"""One hand-computed case for each of the paper's ten patch kinds (Figure 5).

All cases use the tile (1, 1) of this 4 x 4 image, so every neighbour exists:

    y\\x  0   1   2   3          tile (1, 1): A = 5, B = 9, C = 15, D = 10
    0     1   2   4   8          A_W = 3, A_S = 2    B_E = 14, B_S = 4
    1     3   5   9  14          C_E = 21, C_N = 22  D_W = 6,  D_N = 16
    2     6  10  15  21
    3    10  16  22  30

Every boundary point sits at (i, j) = (3, 3), i.e. tile-local (0.4375, 0.4375), so every
segment runs straight between tile centres and the sectors are the quadrants around it.
"""

import numpy as np
import pytest

import bixels

SAMPLES = np.array([[1, 2, 4, 8], [3, 5, 9, 14], [6, 10, 15, 21], [10, 16, 22, 30]], np.float32)
POINT_33 = 0xC0 | (3 << 3) | 3


def image(*cuts: tuple[str, int, int]) -> bixels.BixelImage:
    """cuts: ("H", x, y) cuts the edge (x,y)-(x+1,y); ("V", x, y) the edge (x,y)-(x,y+1)."""
    codes = np.full((4, 4), POINT_33, np.uint8)
    for kind, x, y in cuts:
        codes[y, x] &= ~(0x40 if kind == "H" else 0x80) & 0xFF
    return bixels.BixelImage(SAMPLES, codes)


CUT_AB, CUT_BC, CUT_CD, CUT_DA = ("H", 1, 1), ("V", 2, 1), ("H", 1, 2), ("V", 1, 1)

CASES = {
    # No cut side: Eq. 1 at (0.25, 0.5): 5*.375 + 9*.125 + 15*.125 + 10*.375.
    "ABCD": ((), (1.25, 1.5), 15, 8.625),
    # {A}: B* = A + (A - A_W) = 7, D* = A + (A - A_S) = 8, C* = 10: the plane 5 + 2dx + 3dy.
    "A": ((CUT_AB, CUT_DA), (1.1, 1.1), 1, 5.5),
    # {A} with A's west path cut: B* = A = 5, D* = 8: 5 + 3dy.
    "A, west path cut": ((CUT_AB, CUT_DA, ("H", 0, 1)), (1.1, 1.1), 1, 5.3),
    # {B}: A* = B + (B - B_E) = 4, C* = B + (B - B_S) = 14, D* = 9: 4 + 5dx + 5dy.
    "B": ((CUT_AB, CUT_BC), (1.8, 1.1), 2, 8.5),
    # {C}: D* = C + (C - C_E) = 9, B* = C + (C - C_N) = 8, A* = 2: 2 + 6dx + 7dy.
    "C": ((CUT_BC, CUT_CD), (1.8, 1.9), 4, 13.1),
    # {D}: C* = D + (D - D_W) = 14, A* = D + (D - D_N) = 4, B* = 8: 4 + 4dx + 6dy.
    "D": ((CUT_CD, CUT_DA), (1.2, 1.7), 8, 9.0),
    # {A, D}: B* = A + (A - A_W) = 7, C* = D + (D - D_W) = 14:
    # 5 + 2dx + 5dy + 2dxdy at (0.2, 0.5).
    "AD": ((CUT_AB, CUT_CD), (1.2, 1.5), 9, 8.1),
    # {B, C}: A* = B + (B - B_E) = 4, D* = C + (C - C_E) = 9:
    # 4 + 5dx + 5dy + dxdy at (0.8, 0.5).
    "BC": ((CUT_AB, CUT_CD), (1.8, 1.5), 6, 10.9),
    # {A, B, D}: E1 = D + (D - D_W) = 14, E2 = B + (B - B_S) = 14, C* = 14:
    # 5 + 4dx + 5dy at (0.2, 0.3).
    "ABD": ((CUT_BC, CUT_CD), (1.2, 1.3), 11, 7.3),
    # Dangling end on CD, part holding C: P_ABCD + (ext_x(C) - D) (dy - yp)/(1 - yp) (1 - dx)
    # = 13.42 + (9 - 10) * (37/45) * 0.2 at (0.8, 0.9).
    "Ct": ((CUT_CD,), (1.8, 1.9), 4, 13.42 - 37 / 225),
    # Part holding D: P_ABCD + (ext_x(D) - C) (dy - yp)/(1 - yp) dx
    # = 10.48 + (14 - 15) * (37/45) * 0.2 at (0.2, 0.9).
    "Dt": ((CUT_CD,), (1.2, 1.9), 8, 10.48 - 37 / 225),
    # The far half of the same dangling end is the whole-tile patch (the paper's P_AB):
    # 5*.4 + 9*.4 + 15*.1 + 10*.1 at (0.5, 0.2).
    "AB (far half)": ((CUT_CD,), (1.5, 1.2), 15, 8.1),
}


@pytest.mark.parametrize("cuts, point, corners, expected", CASES.values(), ids=CASES.keys())
def test_patch_kind_by_hand(cuts, point, corners, expected):
    img = image(*cuts)
    assert img.patch_at(*point)["tile"] == (1, 1)
    assert img.patch_at(*point)["corners"] == corners
    assert img.evaluate([point])[0, 0] == pytest.approx(expected, abs=1e-5)


def test_dangling_parts_are_named_by_side_and_corner():
    img = image(CUT_CD)
    assert img.patch_at(1.8, 1.9)["dangling_side"] == 2  # CD
    assert img.patch_at(1.8, 1.9)["dangling_corner"] == 2  # C
    assert img.patch_at(1.2, 1.9)["dangling_corner"] == 3  # D
    assert img.patch_at(1.5, 1.2)["dangling_side"] is None
