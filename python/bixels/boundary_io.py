"""Boundaries in and out: vector drawings and polylines to codes, codes back to polylines."""

from __future__ import annotations

import os
from typing import Sequence, Union

import numpy as np

from . import _core
from .svg import read_svg, write_svg

Polylines = Sequence[np.ndarray]


def rasterize(boundaries: Union[str, os.PathLike, Polylines], width: int, height: int, *,
              scale: float | None = None, corner_angle: float | None = None, max_crossings: int | None = None,
              max_points: int | None = None, max_shapes: int | None = None) -> _core.Rasterized:
    """Codes for a width x height image from vector boundaries, following the spec's rules:
    one boundary point per tile, segments between 4-adjacent tiles, and every sample edge
    the boundaries separate cut and no other. An open polyline separates every edge it
    crosses; a closed loop the edges whose two samples lie on different sides of it, so a
    loop enclosing no sample is dropped. Crossings sharing one edge merge into its segment.
    (cpp/include/bixels/rasterize.hpp has the full rules, with how points are placed.)

    boundaries: an SVG file (see bixels.svg for its coordinate convention; scale overrides
    fitting its canvas to the image) or a list of (N, 2) arrays of (x, y) sample coordinates,
    closed where the last point repeats the first.
    corner_angle: vertices turning by more than this (radians, default 30 degrees) are kept
    as boundary points.
    max_crossings: the work limit, tile sides the boundaries may cross (counted before any
    work; each costs a few hundred bytes), by default the C++ rasteriser's (RasterizeOptions).
    max_points, max_shapes: the SVG reader's work limits (bixels.svg.read_svg), by default
    the C++ reader's.

    Returns a Rasterized: .codes (uint8 (height, width)) and .report (a RasterReport)."""
    svg_limits = {"max_points": max_points, "max_shapes": max_shapes}
    if isinstance(boundaries, (str, os.PathLike)):
        polylines = read_svg(boundaries, width, height, scale, max_points=max_points, max_shapes=max_shapes)
    elif scale is not None:
        raise _core.BixelsError("scale applies to SVG files only; scale polylines yourself")
    elif given := [k for k, v in svg_limits.items() if v is not None]:
        raise _core.BixelsError(f"{given[0]} applies to SVG files only")
    else:
        polylines = boundaries
    extra = {k: v for k, v in [("corner_angle", corner_angle), ("max_crossings", max_crossings)] if v is not None}
    if polylines is boundaries:
        return _core.rasterize_polylines(polylines, width, height, **extra)
    try:
        return _core.rasterize_polylines(polylines, width, height, **extra)
    except _core.BixelsError as e:  # name the drawing, as the reader's own messages do
        raise _core.BixelsError(f"{os.fsdecode(boundaries)}: {e}") from None


def boundaries_to_svg(img_or_polylines: Union[_core.BixelImage, Polylines], path: Union[str, os.PathLike],
                      width: int | None = None, height: int | None = None) -> None:
    """Writes the boundary graph of a BixelImage (or given polylines in sample coordinates)
    as an SVG in the pixel-unit convention rasterize reads, so that rasterising the file
    gives back the same codes. width and height default to the image's."""
    if isinstance(img_or_polylines, _core.BixelImage):
        polylines = _core.boundaries(img_or_polylines)
        width = img_or_polylines.width if width is None else width
        height = img_or_polylines.height if height is None else height
    else:
        polylines = list(img_or_polylines)
        if width is None or height is None:
            raise _core.BixelsError("boundaries_to_svg needs width and height when given polylines")
    write_svg(path, polylines, int(width), int(height))
