"""Ordinary pixel images in and out: PNG, JPEG, TIFF and OpenEXR, as float32 (H, W, C).

Integer pixels map to floats by ``v / 255`` (8 bits) and ``v / 65535`` (16 bits), and back
by ``round(clip(v, 0, 1) * 255)`` (or 65535), NaN becoming 0: no colour-space conversion
either way. Float TIFF and EXR (HALF or FLOAT) values are taken as they are.

The codecs: imagecodecs (libpng, libjpeg) for PNG and JPEG and tifffile for TIFF, because
they keep 16-bit colour images (Pillow, and so imageio, reduce 16-bit RGB PNG and TIFF to
8 bits); the bixels reader for EXR and the PyPI ``OpenEXR`` module for writing plain EXR.
Writes go through bixels._core.atomic_write (a temporary beside the destination, renamed
into place), the writer of bixel files too.
"""

from __future__ import annotations

import io
import os
from pathlib import Path
from typing import Iterable, Optional, Union

import numpy as np

from . import _core
from ._core import BixelsError, BixelsFileError, atomic_write

PathLike = Union[str, "os.PathLike[str]"]
TIFF_ROWS = 256  # rows per TIFF strip: write_pixel_strips takes strips of this many rows

_PNG, _JPEG, _TIFF, _EXR = "png", "jpeg", "tiff", "exr"
_FORMATS = {".png": _PNG, ".jpg": _JPEG, ".jpeg": _JPEG, ".tif": _TIFF, ".tiff": _TIFF, ".exr": _EXR}
# The depths each format can store; the first is the default.
_TIFF_TYPES = {"uint8": np.uint8, "uint16": np.uint16, "float": np.float32}
_DEPTHS = {_PNG: ("uint8", "uint16"), _JPEG: ("uint8",), _TIFF: ("uint8", "uint16", "float"),
           _EXR: ("float", "half")}
# Channel counts each format can store.
_CHANNELS = {_PNG: (1, 2, 3, 4), _JPEG: (1, 3), _TIFF: (1, 2, 3, 4), _EXR: None}
# The extensions read_pixels and write_pixels take (the CLI checks outputs against them).
EXTENSIONS = tuple(_FORMATS)


def _format(path: PathLike) -> str:
    suffix = Path(path).suffix.lower()
    if suffix not in _FORMATS:
        raise BixelsFileError(
            f"cannot handle pixel file '{os.fspath(path)}': unknown extension '{suffix}'; "
            f"known: {', '.join(_FORMATS)}")
    return _FORMATS[suffix]


# The largest side each format stores: JPEG's frame header holds 16-bit sizes, PNG's 31-bit.
_MAX_SIDE = {_JPEG: 65535, _PNG: 2**31 - 1}


def check_pixel_size(path: PathLike, width: int, height: int) -> None:
    """Refuses, before any work, a width x height the output's format cannot store."""
    fmt = _format(path)
    limit = _MAX_SIDE.get(fmt)
    if limit is not None and max(width, height) > limit:
        raise BixelsError(f"'{os.fspath(path)}': {fmt.upper()} stores at most {limit} pixels a side, not "
                          f"{width} x {height}; write a TIFF or EXR")


def read_pixels(path: PathLike) -> np.ndarray:
    """Reads a PNG, JPEG, TIFF or OpenEXR file as float32 (H, W, C).

    8-bit values v become v / 255, 16-bit ones v / 65535; float values are kept. EXR
    channels come R, G, B, Y, A first. A bixel file (one with a ``bixel.code`` channel) is
    refused: read it with ``bixels.read``. Raises BixelsFileError naming the file.
    """
    fmt = _format(path)
    name = os.fspath(path)
    if fmt == _EXR:
        if _core.read_info(name)["has_codes"]:
            raise BixelsFileError(f"cannot read pixel file '{name}': it is a bixel file; use bixels.read")
        return _core.read(name).samples.copy()
    if problem := _core.input_file_problem(name):  # a FIFO or device would block or never end
        raise BixelsFileError(f"cannot read pixel file '{name}': {problem}")
    try:
        data = Path(name).read_bytes()
    except OSError as e:
        raise BixelsFileError(f"cannot read pixel file '{name}': {e.strerror or e}") from None
    try:
        if fmt == _TIFF:
            import tifffile
            raw = tifffile.imread(io.BytesIO(data))
        else:
            import imagecodecs
            raw = imagecodecs.png_decode(data) if fmt == _PNG else imagecodecs.jpeg8_decode(data)
    except Exception as e:  # the codecs raise their own types for every kind of bad data
        raise BixelsFileError(f"cannot read pixel file '{name}': {e}") from None
    return _to_float(raw, name)


def _to_float(raw: np.ndarray, name: str) -> np.ndarray:
    if raw.ndim == 2:
        raw = raw[:, :, np.newaxis]
    if raw.ndim != 3:
        raise BixelsFileError(f"cannot read pixel file '{name}': pixels of shape {raw.shape} are not "
                              "one image")
    if raw.dtype == np.uint8:
        return raw.astype(np.float32) / np.float32(255)
    if raw.dtype == np.uint16:
        return raw.astype(np.float32) / np.float32(65535)
    if raw.dtype.kind == "f":
        return raw.astype(np.float32)
    raise BixelsFileError(f"cannot read pixel file '{name}': pixel type {raw.dtype} is not 8-bit, "
                          "16-bit or float")


def write_pixels(path: PathLike, pixels: np.ndarray, depth: Optional[str] = None) -> None:
    """Writes float pixels (H, W) or (H, W, C) as PNG, JPEG, TIFF or OpenEXR, by extension.

    depth: PNG "uint8" (default) or "uint16"; JPEG "uint8" (quality 95, no chroma
    subsampling); TIFF "uint8"
    (default), "uint16" or "float"; EXR "float" (default) or "half", channels named Y, Y,A,
    R,G,B, R,G,B,A or c0, c1, ... For integer depths values are clipped to [0, 1] and
    scaled by 255 or 65535 and rounded; NaN becomes 0. The file is written beside the
    destination and renamed into place, so a failed write keeps any old file. Raises
    BixelsError for bad arguments and BixelsFileError when the file cannot be written.
    """
    fmt = _format(path)
    name = os.fspath(path)
    depth = depth or _DEPTHS[fmt][0]
    if depth not in _DEPTHS[fmt]:
        raise BixelsError(f"{fmt.upper()} stores depth {', '.join(_DEPTHS[fmt])}, not '{depth}'")
    a = np.asarray(pixels)
    if a.dtype.kind not in "fiu":
        raise BixelsError(f"pixels must be real numbers, got dtype {a.dtype}")
    if a.ndim == 2:
        a = a[:, :, np.newaxis]
    if a.ndim != 3 or a.shape[0] < 1 or a.shape[1] < 1 or a.shape[2] < 1:
        raise BixelsError(f"pixels must have shape (H, W) or (H, W, C), got {np.shape(pixels)}")
    if _CHANNELS[fmt] and a.shape[2] not in _CHANNELS[fmt]:
        counts = ", ".join(map(str, _CHANNELS[fmt]))
        raise BixelsError(f"{fmt.upper()} stores {counts} channels, not {a.shape[2]}")
    check_pixel_size(path, a.shape[1], a.shape[0])
    a = a.astype(np.float32)
    if fmt == _EXR:
        atomic_write(name, lambda tmp: _write_exr(tmp, a, depth), "pixel file")
        return
    if fmt == _TIFF:
        strips = (a[y:y + TIFF_ROWS] for y in range(0, a.shape[0], TIFF_ROWS))
        atomic_write(name, lambda tmp: _write_tiff(tmp, a.shape, strips, depth), "pixel file")
        return
    import imagecodecs
    stored = _quantize(a, depth)
    plane = np.ascontiguousarray(stored[:, :, 0] if stored.shape[2] == 1 else stored)
    if fmt == _PNG:
        data = imagecodecs.png_encode(plane)
    else:
        data = imagecodecs.jpeg8_encode(plane, level=95, subsampling="444")
    atomic_write(name, lambda tmp: Path(tmp).write_bytes(data), "pixel file")


def write_pixel_strips(path: PathLike, shape: tuple[int, int, int], strips: Iterable[np.ndarray],
                       depth: Optional[str] = None) -> None:
    """Writes a TIFF of float pixels given as consecutive strips of ``TIFF_ROWS`` rows (the
    last may be shorter), for images too large to hold: the same file write_pixels writes
    for the whole image (depth, compression, atomic rename), never holding it whole."""
    name = os.fspath(path)
    if _format(path) != _TIFF:
        raise BixelsError(f"'{name}' is written strip by strip, which needs a TIFF output")
    depth = depth or _DEPTHS[_TIFF][0]
    if depth not in _DEPTHS[_TIFF]:
        raise BixelsError(f"TIFF stores depth {', '.join(_DEPTHS[_TIFF])}, not '{depth}'")
    if shape[2] not in _CHANNELS[_TIFF]:
        raise BixelsError(f"TIFF stores {', '.join(map(str, _CHANNELS[_TIFF]))} channels, not {shape[2]}")
    dtype = np.dtype(_TIFF_TYPES[depth])
    # Refused before the first strip: the render can take hours to fill a disk.
    _core.check_fits_on_disk(name, float(np.prod(shape, dtype=float)) * dtype.itemsize,
                             f"a {shape[1]} x {shape[0]} x {shape[2]} {depth} TIFF")
    atomic_write(name, lambda tmp: _write_tiff(tmp, shape, strips, depth), "pixel file")


def _write_tiff(tmp: str, shape: tuple[int, int, int], strips: Iterable[np.ndarray], depth: str) -> None:
    """Strips of rows, each quantised and zlib-compressed as it comes."""
    import zlib

    import tifffile
    dtype = _TIFF_TYPES[depth]
    encoded = (zlib.compress(np.ascontiguousarray(_quantize(np.asarray(s, np.float32), depth)).tobytes(), 6)
               for s in strips)
    extra = {"extrasamples": ["unassalpha"]} if shape[2] in (2, 4) else {}
    size = int(np.prod(shape)) * np.dtype(dtype).itemsize
    tifffile.imwrite(tmp, encoded, shape=tuple(shape), dtype=dtype, rowsperstrip=TIFF_ROWS, compression="zlib",
                     photometric="rgb" if shape[2] >= 3 else "minisblack", bigtiff=size > 2**31, **extra)


def _quantize(a: np.ndarray, depth: str) -> np.ndarray:
    if depth == "float":
        return a
    top = 255 if depth == "uint8" else 65535
    scaled = np.rint(np.clip(np.nan_to_num(a, nan=0.0), 0.0, 1.0) * top)
    return scaled.astype(np.uint8 if depth == "uint8" else np.uint16)


def _write_exr(tmp: str, a: np.ndarray, depth: str) -> None:
    import OpenEXR
    names = _core.BixelImage(np.zeros((1, 1, a.shape[2]), np.float32)).channel_names  # the core's defaults
    store = np.float16 if depth == "half" else np.float32
    channels = {n: np.ascontiguousarray(a[:, :, c].astype(store)) for c, n in enumerate(names)}
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    OpenEXR.File(header, channels).write(tmp)
