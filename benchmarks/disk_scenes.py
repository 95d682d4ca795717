"""Synthetic bixel images for the benchmarks: smooth colours cut by the outlines of random
disks, with boundaries in about a chosen share of the tiles."""

from __future__ import annotations

import numpy as np

import bixels


def disk_labels(size: int, count: int, rng: np.random.Generator) -> np.ndarray:
    labels = np.zeros((size, size), np.int32)
    for k in range(1, count + 1):
        cx, cy = rng.uniform(0, size, 2)
        r = rng.uniform(3.0, 12.0)  # pixels: small disks reach a high boundary share
        x0, x1 = max(int(cx - r), 0), min(int(cx + r) + 2, size)
        y0, y1 = max(int(cy - r), 0), min(int(cy + r) + 2, size)
        ys, xs = np.mgrid[y0:y1, x0:x1]
        box = labels[y0:y1, x0:x1]
        box[(xs - cx) ** 2 + (ys - cy) ** 2 < r * r] = k
    return labels


def codes_cutting_labels(labels: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Cut every sample edge joining different labels; boundary points at random."""
    h, w = labels.shape
    codes = rng.integers(0, 64, (h, w)).astype(np.uint8) | 0xC0
    codes[:, :-1] &= np.where(labels[:, :-1] != labels[:, 1:], 0xBF, 0xFF).astype(np.uint8)
    codes[:-1, :] &= np.where(labels[:-1, :] != labels[1:, :], 0x7F, 0xFF).astype(np.uint8)
    return codes


def boundary_tile_share(img: bixels.BixelImage) -> float:
    return float(img.boundary_stats()["tile_share"])


def disk_scene(size: int, channels: int, tile_share: float, seed: int = 1) -> bixels.BixelImage:
    """A size x size image whose share of tiles with boundaries is near tile_share."""
    rng = np.random.default_rng(seed)
    ys, xs = np.mgrid[0:size, 0:size] / size
    base = [np.sin(3 * xs + k) * np.cos(2 * ys - k) for k in range(channels)]
    count = max(1, int(tile_share * size / 3))
    for _ in range(12):
        labels = disk_labels(size, count, rng)
        img = bixels.BixelImage(
            np.stack(base, -1).astype(np.float32) + (labels % 7)[:, :, None] * 0.1,
            codes_cutting_labels(labels, rng))
        share = boundary_tile_share(img)
        if abs(share - tile_share) < 0.03:
            break
        # Damped: overlapping disks make the share grow slower than the count.
        count = min(max(1, int(count * (tile_share / max(share, 1e-3)) ** 0.7)), 20 * size)
    return img
