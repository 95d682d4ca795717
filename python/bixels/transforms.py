"""Ready-made transforms for ``bixels.warp``, in the forms it takes.

Coordinates are sample coordinates (sample (x, y) sits at the point (x, y), y down).
Affine transforms are (2, 3) matrices mapping source to destination; general warps are
inverse maps, callables ``f(x, y) -> (xs, ys)`` taking arrays of destination coordinates
to the source coordinates they show.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from ._core import BixelsError

InverseMap = Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]


def rotation(degrees: float, center: tuple[float, float]) -> np.ndarray:
    """Turns the image by ``degrees`` (clockwise on screen, y being down) about ``center``."""
    t = np.radians(degrees)
    c, s = np.cos(t), np.sin(t)
    cx, cy = center
    return np.array([[c, -s, cx - c * cx + s * cy],
                     [s, c, cy - s * cx - c * cy]])


def swirl(center: tuple[float, float], radius: float, degrees: float) -> InverseMap:
    """A swirl: points at distance r from ``center`` turn by ``degrees * (1 - r / radius)^2``,
    points beyond ``radius`` stay. The result is the inverse map (it turns back)."""
    if not radius > 0:
        raise BixelsError(f"swirl radius must be positive, got {radius}")
    cx, cy = center
    peak = np.radians(degrees)

    def inverse(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        dx, dy = x - cx, y - cy
        fall = np.clip(1 - np.hypot(dx, dy) / radius, 0, 1)
        t = -peak * fall * fall
        c, s = np.cos(t), np.sin(t)
        return cx + c * dx - s * dy, cy + s * dx + c * dy

    return inverse


def homography(matrix) -> InverseMap:
    """A perspective warp: ``matrix`` (3, 3) maps source (x, y, 1) to destination; the
    result is its inverse map."""
    m = np.asarray(matrix, dtype=np.float64)
    if m.shape != (3, 3):
        raise BixelsError(f"a homography is a (3, 3) matrix, got shape {m.shape}")
    inv = np.linalg.inv(m)

    def inverse(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        w = inv[2, 0] * x + inv[2, 1] * y + inv[2, 2]
        return ((inv[0, 0] * x + inv[0, 1] * y + inv[0, 2]) / w,
                (inv[1, 0] * x + inv[1, 1] * y + inv[1, 2]) / w)

    return inverse


def displacement_field(inverse: InverseMap, width: int, height: int) -> np.ndarray:
    """An inverse map sampled as a displacement field: (height, width, 2) with
    source = p + field[p] at every destination sample p."""
    y, x = np.mgrid[0:height, 0:width].astype(np.float64)
    xs, ys = inverse(x, y)
    return np.stack([xs - x, ys - y], axis=-1)
