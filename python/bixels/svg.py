"""Boundaries as SVG: reading polylines from SVG drawings (the C++ reader,
cpp/include/bixels/svg_reader.hpp) and writing them.

Convention: SVG user units are the image's pixels, pixel (i, j) covering [i, i+1] x [j, j+1],
as when a drawing is made over the image; so SVG point (u, v) is sample point
(u - 0.5, v - 0.5). A drawing's canvas (its width x height, else its viewBox) is fitted to
the image, unless an explicit scale (image pixels per SVG pixel) is given.
"""

from __future__ import annotations

import os
from typing import Sequence

import numpy as np

from . import _core
from ._core import BixelsError, atomic_write, read_svg  # noqa: F401  (bixels.svg.read_svg: the C++ reader)

# Largest distance between a curve and the chords that replace it, in image pixels.
CHORD_TOLERANCE = _core.SVG_CHORD_TOLERANCE


def _number(v: float) -> str:
    return repr(float(v))


def write_svg(path: str | os.PathLike, polylines: Sequence[np.ndarray], width: int, height: int) -> None:
    """Writes polylines (sample coordinates) as an SVG of width x height pixels, in the
    convention read_svg reads, atomically (bixels._core.atomic_write). Closed
    polylines (last point repeating the first) become closed paths."""
    name = os.fspath(path)
    body = []
    for k, line in enumerate(polylines):
        a = np.asarray(line, dtype=float)
        if a.ndim != 2 or a.shape[1] != 2:
            raise BixelsError(f"boundary polyline {k} must have shape (N, 2), got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise BixelsError(f"boundary polyline {k} has coordinates that are not finite numbers")
        if len(a) < 2:
            continue
        closed = len(a) >= 3 and np.array_equal(a[0], a[-1])
        pts = a[:-1] if closed else a
        d = " L ".join(f"{_number(x + 0.5)},{_number(y + 0.5)}" for x, y in pts)
        body.append(f'  <path d="M {d}{" Z" if closed else ""}"/>')
    text = (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
        f'viewBox="0 0 {width} {height}">\n'
        '<g fill="none" stroke="#ff0000" stroke-width="0.1">\n' + "\n".join(body) + "\n</g>\n</svg>\n")
    def put(tmp: str) -> None:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)

    atomic_write(name, put, "SVG")
