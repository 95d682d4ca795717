"""Packing and unpacking code bytes (spec section 2) with numpy."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from . import _core

# The code byte's fields, from the C++ core (bixels/code.hpp).
V_INTACT = _core.CODE_V_INTACT
H_INTACT = _core.CODE_H_INTACT
NO_BOUNDARY = V_INTACT | H_INTACT
POINT_BITS = _core.CODE_POINT_BITS
POINT_STEPS = 1 << POINT_BITS


def encode_codes(
    v_intact: npt.ArrayLike, h_intact: npt.ArrayLike, i: npt.ArrayLike, j: npt.ArrayLike
) -> npt.NDArray[np.uint8]:
    """Code bytes from their fields: the V and H path bits (true = intact) and the
    boundary point indices i, j of POINT_BITS bits (the point sits at
    ((i + 0.5) / POINT_STEPS, (j + 0.5) / POINT_STEPS))."""
    i = np.asarray(i)
    j = np.asarray(j)
    if np.any((i < 0) | (i >= POINT_STEPS)) or np.any((j < 0) | (j >= POINT_STEPS)):
        raise ValueError(f"boundary point indices i and j must lie in 0-{POINT_STEPS - 1}")
    v = np.asarray(v_intact, dtype=bool)
    h = np.asarray(h_intact, dtype=bool)
    return (v * V_INTACT | h * H_INTACT | (i.astype(np.uint8) << POINT_BITS) | j.astype(np.uint8)).astype(np.uint8)


def decode_codes(codes: npt.ArrayLike) -> dict[str, np.ndarray]:
    """The fields of code bytes: ``v_intact``, ``h_intact`` (bool), ``i``, ``j`` (0-7) and the
    tile-local boundary point ``xp``, ``yp`` (float64)."""
    c = np.asarray(codes)
    if c.dtype.kind not in "iu" or np.any((c < 0) | (c > 255)):
        raise ValueError("codes must be integers in 0-255")
    c = c.astype(np.uint8)
    i = (c >> POINT_BITS) & (POINT_STEPS - 1)
    j = c & (POINT_STEPS - 1)
    return {
        "v_intact": (c & V_INTACT) != 0,
        "h_intact": (c & H_INTACT) != 0,
        "i": i,
        "j": j,
        "xp": (i + 0.5) / POINT_STEPS,
        "yp": (j + 0.5) / POINT_STEPS,
    }
