"""Packing and unpacking code bytes (spec section 2) with numpy."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

V_INTACT = 0x80
H_INTACT = 0x40
NO_BOUNDARY = V_INTACT | H_INTACT


def encode_codes(
    v_intact: npt.ArrayLike, h_intact: npt.ArrayLike, i: npt.ArrayLike, j: npt.ArrayLike
) -> npt.NDArray[np.uint8]:
    """Code bytes from their fields: the V and H path bits (true = intact) and the 3-bit
    boundary point indices i, j (the point sits at ((i + 0.5) / 8, (j + 0.5) / 8))."""
    i = np.asarray(i)
    j = np.asarray(j)
    if np.any((i < 0) | (i > 7)) or np.any((j < 0) | (j > 7)):
        raise ValueError("boundary point indices i and j must lie in 0-7")
    v = np.asarray(v_intact, dtype=bool)
    h = np.asarray(h_intact, dtype=bool)
    return (v * V_INTACT | h * H_INTACT | (i.astype(np.uint8) << 3) | j.astype(np.uint8)).astype(np.uint8)


def decode_codes(codes: npt.ArrayLike) -> dict[str, np.ndarray]:
    """The fields of code bytes: ``v_intact``, ``h_intact`` (bool), ``i``, ``j`` (0-7) and the
    tile-local boundary point ``xp``, ``yp`` (float64)."""
    c = np.asarray(codes)
    if c.dtype.kind not in "iu" or np.any((c < 0) | (c > 255)):
        raise ValueError("codes must be integers in 0-255")
    c = c.astype(np.uint8)
    i = (c >> 3) & 7
    j = c & 7
    return {
        "v_intact": (c & V_INTACT) != 0,
        "h_intact": (c & H_INTACT) != 0,
        "i": i,
        "j": j,
        "xp": (i + 0.5) / 8,
        "yp": (j + 0.5) / 8,
    }
