"""Bixels: picture samples with sharp embedded boundaries.

A bixel image is a grid of samples, like pixels, where each sample carries one code byte
that places infinitely sharp boundaries between samples with sub-pixel precision. The work
happens in the C++ core, ``bixels._core``; this package re-exports it.
"""

from ._core import BixelImage, BixelsError, BixelsFileError, __version__
from .codes import decode_codes, encode_codes

__all__ = [
    "BixelImage",
    "BixelsError",
    "BixelsFileError",
    "__version__",
    "decode_codes",
    "encode_codes",
]
