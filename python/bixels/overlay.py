"""A picture for people: the image enlarged with its boundary segments and points drawn on."""

from __future__ import annotations

import os
from typing import Union

import numpy as np

from . import _core


def overlay(img: _core.BixelImage, path: Union[str, os.PathLike, None] = None, scale: int = 8, *,
            interpolation: str = "bilinear") -> np.ndarray:
    """The image enlarged scale times (bilinear or nearest interpolation of the samples,
    ignoring boundaries; values taken as display values in [0, 1]) with the boundary segments
    drawn in red and the boundary points as yellow dots. Returns uint8 (H*scale, W*scale, 3)
    and, given a path, writes it there as a PNG (atomically, bixels._core.atomic_write)."""
    from PIL import Image as PILImage
    from PIL import ImageDraw

    if not isinstance(scale, (int, np.integer)) or scale < 1:
        raise _core.BixelsError(f"overlay scale must be a whole number >= 1, got {scale!r}")
    if interpolation not in ("bilinear", "nearest"):
        raise _core.BixelsError(f"overlay interpolation must be 'bilinear' or 'nearest', got {interpolation!r}")
    w, h = img.width, img.height
    # Refused before the work: its peak is the float64 grid, the values and the picture, about
    # 48 + 4 C bytes an output pixel.
    _core.check_fits_in_memory(float(w * scale) * float(h * scale) * (48 + 4 * img.channels),
                               f"overlay {w * scale} x {h * scale}")
    # Output pixel (u, v) has its centre at sample coordinate ((u + 0.5)/s - 0.5, ...).
    u = (np.arange(w * scale) + 0.5) / scale - 0.5
    v = (np.arange(h * scale) + 0.5) / scale - 0.5
    if interpolation == "nearest":
        xi = np.clip(np.rint(u).astype(int), 0, w - 1)
        yi = np.clip(np.rint(v).astype(int), 0, h - 1)
        values = img.samples[yi[:, None], xi[None, :], :]
    else:
        grid = np.stack(np.meshgrid(u, v), axis=-1)
        values = img.evaluate_bilinear(grid.reshape(-1, 2)).reshape(h * scale, w * scale, img.channels)
    rgb = values[..., :3] if img.channels >= 3 else np.repeat(values[..., :1], 3, axis=-1)
    pixels = (np.clip(np.nan_to_num(rgb), 0, 1) * 255 + 0.5).astype(np.uint8)

    picture = PILImage.fromarray(pixels, "RGB")
    draw = ImageDraw.Draw(picture)

    def to_pixels(p):  # sample coordinates to PIL's, where integer coordinates are pixel centres
        return [((x + 0.5) * scale - 0.5, (y + 0.5) * scale - 0.5) for x, y in p]

    lines = _core.boundaries(img)
    width = max(1, scale // 8)
    for line in lines:
        draw.line(to_pixels(line), fill=(255, 0, 0), width=width)
    radius = max(1.0, scale / 10)
    for line in lines:
        for x, y in to_pixels(line):
            if -0.5 < x < w * scale - 0.5 and -0.5 < y < h * scale - 0.5:
                draw.ellipse((x - radius, y - radius, x + radius, y + radius), fill=(255, 255, 0))
    out = np.asarray(picture)
    if path is not None:
        _core.atomic_write(os.fspath(path), lambda tmp: picture.save(tmp, format="PNG"), "PNG")
    return out
