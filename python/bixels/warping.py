"""bixels.warp: a bixel image moved by a transform, as anti-aliased pixels or as bixels."""

from __future__ import annotations

from typing import Any

from . import _core
from ._core import BixelImage, BixelsError


def warp(img: BixelImage, transform: Any, scale: float = 1.0, size: tuple[int, int] | None = None,
         *, output: str = "pixels", background: Any = None, threads: int = 0,
         return_report: bool = False, **display: Any) -> Any:
    """The image moved by ``transform``, then enlarged by ``scale`` (paper section 4.2).

    Coordinates are sample coordinates: sample (x, y) sits at the point (x, y), y down.
    ``transform`` is one of

    - a (2, 3) affine matrix taking source points to destination points,
      ``x' = m[0,0] x + m[0,1] y + m[0,2]``, ``y' = m[1,0] x + m[1,1] y + m[1,2]``;
    - a callable ``f(x, y) -> (xs, ys)``, the *inverse* map: given float64 arrays of
      destination coordinates it returns the source coordinates shown there, arrays of the
      same size. It is called from the calling thread in large batches; its exceptions
      propagate;
    - a displacement field, an (H, W, 2) array at the destination samples: destination point
      p shows source point p + field(p), the field interpolated bilinearly.

    ``bixels.transforms`` makes rotations, swirls, homographies and fields.

    The destination has ``size = (width, height)`` samples: by default the field's size for
    a displacement field, else the source image's. ``output="pixels"`` returns float32
    (round(height * scale), round(width * scale), C) as ``bixels.render`` does: output pixel
    (u, v) has its centre at destination point ((u + 0.5) / scale - 0.5, (v + 0.5) / scale
    - 0.5). The display options (``model``, ``filter``, ``supersample``, ``antialias``)
    are render's, with its defaults (``bixels._core.warp_pixels`` shows them): under the
    model "area" (the image's unless ``model`` says otherwise) the value is the bixel image
    filtered over the pixel's mapped footprint, estimated from its ``supersample`` x
    ``supersample`` inverse-mapped points; under "paper" it is the boundary-free bilinear
    image at the inverse-mapped centre plus the filtered residue (bixel minus bilinear) at
    those points. Boundaries stay sharp under any warp, and with the identity the result is
    ``bixels.render(img, scale)`` (under "area" to the supersampling's error, as render
    integrates the bilinear part exactly). ``antialias=False`` point-samples the bixel image
    at the mapped pixel centres.

    Source points outside the samples take the value at the nearest point of the image, as
    evaluation does (``background=None``). With a ``background`` (one number, or one value
    per channel) the image covers [-0.5, W - 0.5] x [-0.5, H - 0.5] and the filtered share of
    supersamples outside it shows the background: an anti-aliased edge; a zero background
    with premultiplied alpha makes the outside transparent.

    ``output="bixels"`` returns the warped ``BixelImage`` of ``size`` samples instead
    (boundaries pushed through the transform; ``bixels._core.warp_bixels``), with
    ``return_report=True`` as (image, ResizeReport); there ``scale`` must be 1 and the
    display options do not apply (the warped image keeps the source's model: under "area"
    its samples are made so that its display is the source's warped display). ``threads``: 0 = all cores.
    """
    if output == "pixels":
        if return_report:
            raise BixelsError('return_report applies to output="bixels" only')
        return _core.warp_pixels(img, transform, scale, size, background=background,
                                 threads=threads, **display)
    if output != "bixels":
        raise BixelsError(f'output must be "pixels" or "bixels", got {output!r}')
    if scale != 1.0 or background is not None or display:
        raise BixelsError('output="bixels" takes no scale or background: compose the scale into '
                          "the transform, or display the result with bixels.render")
    return _core.warp_bixels(img, transform, size, threads=threads, return_report=return_report)
