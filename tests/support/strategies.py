"""Hypothesis strategies for random bixel images and points."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp


@st.composite
def bixel_arrays(draw, min_size: int = 2, max_size: int = 7, max_channels: int = 3,
                 codes: st.SearchStrategy | None = None):
    """(samples float32 (H, W, C) in [-1, 1], codes uint8 (H, W)) with any byte pattern."""
    w = draw(st.integers(min_size, max_size))
    h = draw(st.integers(min_size, max_size))
    c = draw(st.integers(1, max_channels))
    samples = draw(hnp.arrays(np.float32, (h, w, c),
                              elements=st.floats(-1, 1, width=32, allow_subnormal=False)))
    code_bytes = draw(hnp.arrays(np.uint8, (h, w), elements=st.integers(0, 255) if codes is None else codes))
    return samples, code_bytes


POINT_BITS = st.integers(3, 7)  # spec section 2a


@st.composite
def bixel_arrays_any_point_bits(draw, min_size: int = 2, max_size: int = 7, max_channels: int = 3,
                                boundary_free: bool = False):
    """(samples, codes, p) for p drawn from 3 to 7: codes of any value below 2^(2p+2), uint8
    for p = 3 and uint16 otherwise; boundary_free sets every V and H bit."""
    p = draw(POINT_BITS)
    samples, _ = draw(bixel_arrays(min_size, max_size, max_channels, codes=st.just(0)))
    h, w = samples.shape[:2]
    dtype = np.uint8 if p == 3 else np.uint16
    codes = draw(hnp.arrays(dtype, (h, w), elements=st.integers(0, (1 << (2 * p + 2)) - 1)))
    if boundary_free:
        codes |= dtype(3 << (2 * p))
    return samples, codes, p


def points_in(draw, w: int, h: int, n: int, margin: float = 0.0) -> np.ndarray:
    """n uniform random points over the sample rectangle grown by margin. They come from a
    seeded generator rather than hypothesis' floats, which favour round numbers: points
    exactly on a tile side or a boundary segment have no single region."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    return np.column_stack([rng.uniform(-margin, w - 1 + margin, n),
                            rng.uniform(-margin, h - 1 + margin, n)])


def bilinear(samples: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Plain bilinear interpolation of (H, W, C) samples, clamped to the sample rectangle."""
    h, w = samples.shape[:2]
    x = np.clip(points[:, 0], 0, w - 1)
    y = np.clip(points[:, 1], 0, h - 1)
    x0 = np.minimum(np.floor(x).astype(int), max(w - 2, 0))
    y0 = np.minimum(np.floor(y).astype(int), max(h - 2, 0))
    x1, y1 = np.minimum(x0 + 1, w - 1), np.minimum(y0 + 1, h - 1)
    fx, fy = (x - x0)[:, None], (y - y0)[:, None]
    s = samples.astype(np.float64)
    return (s[y0, x0] * (1 - fx) * (1 - fy) + s[y0, x1] * fx * (1 - fy)
            + s[y1, x1] * fx * fy + s[y1, x0] * (1 - fx) * fy)
