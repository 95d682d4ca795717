"""Packing and unpacking codes (spec sections 2 and 2a) with numpy.

With p point bits a code is ``V * 2**(2p+1) + H * 2**(2p) + i * 2**p + j``; p = 3 is the
paper's byte (V = 0x80, H = 0x40)."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from . import _core

# The code's range, from the C++ core (bixels/code.hpp).
PAPER_POINT_BITS: int = _core.PAPER_POINT_BITS
MIN_POINT_BITS: int = _core.MIN_POINT_BITS
MAX_POINT_BITS: int = _core.MAX_POINT_BITS


def _check_point_bits(point_bits: int) -> int:
    p = int(point_bits)
    if not MIN_POINT_BITS <= p <= MAX_POINT_BITS:
        raise _core.BixelsError(f"point_bits is {point_bits}; point bits must be {MIN_POINT_BITS} to "
                                f"{MAX_POINT_BITS} (spec section 2a)")
    return p


def code_dtype(point_bits: int = PAPER_POINT_BITS) -> np.dtype:
    """The dtype codes with these point bits are held in: uint8 for 3, else uint16."""
    return np.dtype(np.uint8 if _check_point_bits(point_bits) == PAPER_POINT_BITS else np.uint16)


def encode_codes(
    v_intact: npt.ArrayLike,
    h_intact: npt.ArrayLike,
    i: npt.ArrayLike,
    j: npt.ArrayLike,
    point_bits: int = PAPER_POINT_BITS,
) -> np.ndarray:
    """Codes from their fields: the V and H path bits (true = intact) and the boundary point
    indices i, j in 0 to 2**point_bits - 1 (the point sits at ((i + 0.5) / 2**point_bits,
    (j + 0.5) / 2**point_bits)). uint8 for 3 point bits, else uint16."""
    p = _check_point_bits(point_bits)
    steps = 1 << p
    i = np.asarray(i).astype(np.int64)
    j = np.asarray(j).astype(np.int64)
    if np.any((i < 0) | (i >= steps)) or np.any((j < 0) | (j >= steps)):
        raise _core.BixelsError(f"boundary point indices i and j must lie in 0-{steps - 1} with {p} point bits")
    v = np.asarray(v_intact, dtype=bool).astype(np.int64)
    h = np.asarray(h_intact, dtype=bool).astype(np.int64)
    return (v << (2 * p + 1) | h << (2 * p) | i << p | j).astype(code_dtype(p))


def decode_codes(codes: npt.ArrayLike, point_bits: int = PAPER_POINT_BITS) -> dict[str, np.ndarray]:
    """The fields of codes: ``v_intact``, ``h_intact`` (bool), ``i``, ``j`` (0 to
    2**point_bits - 1) and the tile-local boundary point ``xp``, ``yp`` (float64)."""
    p = _check_point_bits(point_bits)
    steps = 1 << p
    c = np.asarray(codes)
    limit = 1 << (2 * p + 2)
    if c.dtype.kind not in "iu" or np.any((c < 0) | (c >= limit)):
        raise _core.BixelsError(f"codes must be integers in 0-{limit - 1} with {p} point bits")
    c = c.astype(np.int64)
    i = (c >> p) & (steps - 1)
    j = c & (steps - 1)
    return {
        "v_intact": (c >> (2 * p + 1) & 1) != 0,
        "h_intact": (c >> (2 * p) & 1) != 0,
        "i": i,
        "j": j,
        "xp": (i + 0.5) / steps,
        "yp": (j + 0.5) / steps,
    }
