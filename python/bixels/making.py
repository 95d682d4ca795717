"""bixels.make: bixels from pixels and boundaries (spec section 7). The solve is C++
(``_core.make_bixels``); this only turns the ways of giving boundaries into codes."""

from __future__ import annotations

import os
from typing import Any, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from . import _core
from .boundary_io import rasterize


def make(pixels: npt.ArrayLike, codes: Optional[npt.ArrayLike] = None, *,
         boundaries: Union[str, os.PathLike, Sequence[np.ndarray], _core.Rasterized, None] = None,
         labels: Optional[npt.ArrayLike] = None, return_report: bool = False, **options: Any):
    """The bixel image whose display at scale 1 reproduces ``pixels``: D(S) = P, with D the
    display (bixels.render at scale 1) under the model and filter that formed the pixels,
    for the given boundaries, so that ``bixels.render(make(P, ...))`` (with the same filter)
    returns P to the solver's tolerance, where that is possible (see MakeReport.converged).

    pixels: (H, W) or (H, W, C) real numbers.
    Boundaries, at most one of (none: no boundaries): codes, uint8 (H, W) code bytes;
    boundaries, an SVG file, a list of (N, 2) polylines in sample coordinates (both through
    bixels.rasterize) or a bixels.Rasterized; labels, an integer label map of shape
    (H * f, W * f) for an integer factor f (through bixels.codes_from_labels).

    The solver's options go to ``bixels._core.make_bixels``, whose signature shows the C++
    library's defaults: model, "area" (the pixels are the filter's average of the bixel
    image, as a renderer or camera forms them; every sample is an unknown) or "paper" (the
    paper's display; only samples whose display reads a boundary are unknowns), which the
    image carries; filter, the filter that formed the pixels, "box" (area sampling) or
    "tent" (render the result with the same filter to get the pixels back); method,
    "gmres" (restarted GMRES, fewest operator applications), "cg" (conjugate gradients on
    the normal equations) or "paper" (the paper's S <- S - step * (D(S) - P), step in
    (0, 2)); tol, stop once max |D(S) - P| <= tol * (max P - min P); max_iter, None for the
    method's default; supersample, threads as in render.
    progress: called as progress(iteration, residual) after each iteration.
    Returns a BixelImage, or (BixelImage, MakeReport) with return_report=True.
    """
    given = [name for name, value in (("codes", codes), ("boundaries", boundaries), ("labels", labels))
             if value is not None]
    if len(given) > 1:
        raise _core.BixelsError("make takes at most one of codes, boundaries or labels, got "
                                + ", ".join(given))
    shape = np.shape(pixels)
    if len(shape) not in (2, 3):
        raise _core.BixelsError(f"pixels must have shape (H, W) or (H, W, C), got {shape}")
    height, width = shape[0], shape[1]
    if boundaries is not None:
        raster = boundaries if isinstance(boundaries, _core.Rasterized) else rasterize(boundaries, width, height)
        codes = raster.codes
    elif labels is not None:
        label_shape = np.shape(labels)
        factor = label_shape[1] // width if len(label_shape) == 2 and width else 0
        if factor < 1 or label_shape != (height * factor, width * factor):
            raise _core.BixelsError(f"labels must have shape (H * f, W * f) for the pixels' "
                                    f"({height}, {width}) and an integer f >= 1, got {label_shape}")
        codes = _core.codes_from_labels(labels, factor).codes
    img, report = _core.make_bixels(_core.BixelImage(pixels, codes), **options)
    return (img, report) if return_report else img
