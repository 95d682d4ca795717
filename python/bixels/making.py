"""bixels.make: bixels from pixels and boundaries (spec section 7). The solve is C++
(``_core.make_bixels``); this only turns the ways of giving boundaries into codes."""

from __future__ import annotations

import os
from typing import Any, Callable, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from . import _core
from .boundary_io import rasterize


def make(pixels: npt.ArrayLike, codes: Optional[npt.ArrayLike] = None, *,
         boundaries: Union[str, os.PathLike, Sequence[np.ndarray], _core.Rasterized, None] = None,
         labels: Optional[npt.ArrayLike] = None, method: str = "gmres", tol: float = 1e-6,
         max_iter: Optional[int] = None, filter: str = "tent", supersample: int = 4,
         model: str = "display", step: float = 1.0, threads: int = 0,
         progress: Optional[Callable[[int, float], Any]] = None,
         return_report: bool = False):
    """The bixel image whose display at scale 1 reproduces ``pixels``: D(S) = P, with D the
    display operator (bixels.render at scale 1 with this filter and supersampling) for the
    given boundaries. Samples whose display reads no boundary keep their pixel values; the
    rest solve a sparse linear system.

    pixels: (H, W) or (H, W, C) real numbers.
    Boundaries, exactly one of: codes, uint8 (H, W) code bytes; boundaries, an SVG file, a
    list of (N, 2) polylines in sample coordinates (both through bixels.rasterize) or a
    bixels.Rasterized; labels, an integer label map of shape (H * f, W * f) for an integer
    factor f (through bixels.codes_from_labels).
    method: "gmres" (restarted GMRES; default, fewest operator applications), "cg"
    (conjugate gradients on the normal equations) or "paper" (the paper's
    S <- S - step * (D(S) - P) from S = P, step in (0, 2)).
    tol: stop once max |D(S) - P| <= tol * (max P - min P). max_iter: None for the method's
    default. filter: the filter that formed the pixels, "tent" or "box" (area sampling).
    model: "display" (the spec: render(S, 1) = pixels) or "area" (the filter's average of
    the bixel function = pixels, as that filter forms the pixels of a scene; every sample is
    then an unknown, and render(S, 1) differs from the pixels by the filtering of the
    bilinear part; sharper edges where the pixels are area samples of a scene).
    progress: called as progress(iteration, residual) after each iteration.
    Returns a BixelImage, or (BixelImage, MakeReport) with return_report=True.
    """
    given = [name for name, value in (("codes", codes), ("boundaries", boundaries), ("labels", labels))
             if value is not None]
    if len(given) != 1:
        raise _core.BixelsError("make needs exactly one of codes, boundaries or labels, got "
                                + (", ".join(given) if given else "none"))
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
    img, report = _core.make_bixels(_core.BixelImage(pixels, codes), method=method, tol=tol,
                                    max_iter=max_iter, filter=filter, supersample=supersample,
                                    model=model, step=step, threads=threads, progress=progress)
    return (img, report) if return_report else img
