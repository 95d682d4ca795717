"""Bixels: picture samples with sharp embedded boundaries.

A bixel image is a grid of samples, like pixels, where each sample carries one code that
places infinitely sharp boundaries between samples with sub-pixel precision. The work
happens in the C++ core, ``bixels._core``; this package re-exports it.
"""

from ._core import BixelImage, BixelsError, BixelsFileError, __version__
from .codes import MAX_POINT_BITS, MIN_POINT_BITS, PAPER_POINT_BITS, code_dtype, decode_codes, encode_codes
from ._core import DEFAULT_POINT_BITS
from ._core import COMPRESSIONS, read, read_info, write
from .pixels import read_pixels, write_pixels
from .plugin import plugin_path
from ._core import MakeReport, make, render, render_strips
from ._core import RasterReport, Rasterized, boundaries, codes_from_labels, codes_from_mask, rasterize
from ._core import detect_boundaries
from ._core import RefineReport, refine, refine_boundaries
from ._core import ResizeReport, resize
from .boundary_io import boundaries_to_svg
from .overlay import overlay
from . import transforms
from ._core import warp, warp_bixels

__all__ = [
    "BixelImage",
    "BixelsError",
    "BixelsFileError",
    "__version__",
    "code_dtype",
    "decode_codes",
    "encode_codes",
    "DEFAULT_POINT_BITS",
    "MAX_POINT_BITS",
    "MIN_POINT_BITS",
    "PAPER_POINT_BITS",
    "COMPRESSIONS",
    "read",
    "read_info",
    "write",
    "read_pixels",
    "write_pixels",
    "plugin_path",
    "MakeReport",
    "make",
    "render",
    "render_strips",
    "RasterReport",
    "Rasterized",
    "boundaries",
    "boundaries_to_svg",
    "codes_from_labels",
    "codes_from_mask",
    "detect_boundaries",
    "overlay",
    "rasterize",
    "refine",
    "refine_boundaries",
    "RefineReport",
    "resize",
    "ResizeReport",
    "transforms",
    "warp",
    "warp_bixels",
]
