"""Boundaries out: an image's boundary graph (or polylines) as SVG. (In: bixels.rasterize.)"""

from __future__ import annotations

import os
from typing import Sequence, Union

import numpy as np

from . import _core
from .svg import write_svg

Polylines = Sequence[np.ndarray]


def boundaries_to_svg(img_or_polylines: Union[_core.BixelImage, Polylines], path: Union[str, os.PathLike],
                      width: int | None = None, height: int | None = None) -> None:
    """Writes the boundary graph of a BixelImage (or given polylines in sample coordinates)
    as an SVG in the pixel-unit convention rasterize reads, so that rasterising the file
    gives back the same codes (rasterised with the image's point_bits). width and height
    default to the image's."""
    if isinstance(img_or_polylines, _core.BixelImage):
        polylines = _core.boundaries(img_or_polylines)
        width = img_or_polylines.width if width is None else width
        height = img_or_polylines.height if height is None else height
    else:
        polylines = list(img_or_polylines)
        if width is None or height is None:
            raise _core.BixelsError("boundaries_to_svg needs width and height when given polylines")
    write_svg(path, polylines, int(width), int(height))
