"""Helpers shared by the file and plugin tests: test images and hand-edited EXR headers."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np

import bixels


def random_image(width=23, height=17, channels=3, seed=0, names=None) -> bixels.BixelImage:
    """Random samples (including negative and > 1 values) with random code bytes."""
    rng = np.random.default_rng(seed)
    samples = rng.normal(0.5, 0.7, (height, width, channels)).astype(np.float32)
    codes = rng.integers(0, 256, (height, width), dtype=np.uint8)
    return bixels.BixelImage(samples, codes, names)


def edge_image(width=24, height=16) -> bixels.BixelImage:
    """A bright disc behind a sharp boundary: codes cut the sample edges that cross the circle."""
    y, x = np.mgrid[0:height, 0:width].astype(np.float64)
    cx, cy, r = width / 2 - 0.3, height / 2 + 0.2, min(width, height) / 3
    inside = (x - cx) ** 2 + (y - cy) ** 2 < r * r
    samples = np.where(inside[..., None], [0.9, 0.6, 0.2], [0.1, 0.2, 0.4]).astype(np.float32)
    codes = np.full((height, width), 0xC0, np.uint8)
    codes[:-1, :][inside[:-1, :] != inside[1:, :]] &= ~np.uint8(0x80)  # V: edge down is cut
    codes[:, :-1][inside[:, :-1] != inside[:, 1:]] &= ~np.uint8(0x40)  # H: edge right is cut
    codes |= np.uint8(0x24)  # boundary points near the tile centres (i = 4, j = 4)
    return bixels.BixelImage(samples, codes)


def canonical_codes(img: bixels.BixelImage) -> np.ndarray:
    c = img.copy()
    c.canonicalize_codes()
    return c.codes.copy()


def patch_channel_sampling(path: Path, channel: bytes, x_sampling: int, y_sampling: int) -> None:
    """Rewrites a channel's sampling in the header (channel list entry: name, type, pLinear,
    3 reserved bytes, xSampling, ySampling)."""
    data = bytearray(path.read_bytes())
    at = data.index(channel + b"\0") + len(channel) + 1 + 4 + 4
    data[at:at + 8] = struct.pack("<ii", x_sampling, y_sampling)
    path.write_bytes(bytes(data))


def patch_data_window(path: Path, xmin: int, ymin: int, xmax: int, ymax: int) -> None:
    """Rewrites the dataWindow attribute (box2i: four little-endian int32)."""
    data = bytearray(path.read_bytes())
    at = data.index(b"dataWindow\0box2i\0") + len(b"dataWindow\0box2i\0") + 4
    data[at:at + 16] = struct.pack("<iiii", xmin, ymin, xmax, ymax)
    path.write_bytes(bytes(data))
