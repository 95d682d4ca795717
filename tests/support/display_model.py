"""An independent reading of the spec's display (sections 1 and 6), for tests: the residue
(evaluate minus evaluate_bilinear) taken at every supersample of every output pixel's
footprint, weighted by the filter, added to the bilinear value at the pixel centre. It
shares nothing with the C++ renderer but BixelImage.evaluate."""

from __future__ import annotations

import math

import numpy as np

from support.strategies import bilinear


def output_size(width: int, height: int, scale: float) -> tuple[int, int]:
    """round(W * s) x round(H * s), halves rounded up."""
    return math.floor(width * scale + 0.5), math.floor(height * scale + 0.5)


def pixel_centres(n: int, scale: float) -> np.ndarray:
    return (np.arange(n) + 0.5) / scale - 0.5


def footprint(n: int, scale: float, q: int, filt: str) -> tuple[np.ndarray, np.ndarray]:
    """(positions (n, L) in sample coordinates, weights (n, L)) of each output pixel's
    supersamples along one axis: q per pixel at the centres of q equal slices; the box
    takes the pixel's own, the tent those within one output pixel of its centre."""
    reach = q // 2 if filt == "tent" else 0
    j = np.arange(n)[:, None] * q - reach + np.arange(q + 2 * reach)[None, :]
    offset = (j + 0.5) / q - (np.arange(n)[:, None] + 0.5)  # in output pixels
    w = np.clip(1 - np.abs(offset), 0, None) if filt == "tent" else np.ones(offset.shape)
    return (j + 0.5) / q / scale - 0.5, w / w.sum(axis=1, keepdims=True)


def area_average(img, q: int = 4, filt: str = "tent") -> np.ndarray:
    """The filter's average of the bixel function over each pixel at scale 1 (the Area
    pixel model of make), float64 (H, W, C)."""
    xs, wx = footprint(img.width, 1.0, q, filt)
    ys, wy = footprint(img.height, 1.0, q, filt)
    px, py = np.meshgrid(xs.ravel(), ys.ravel())
    values = img.evaluate(np.column_stack([px.ravel(), py.ravel()])).astype(np.float64)
    values = values.reshape(img.height, ys.shape[1], img.width, xs.shape[1], img.channels)
    return np.einsum("vk,uw,vkuwc->vuc", wy, wx, values)


def display(img, scale: float, q: int = 4, filt: str = "tent") -> np.ndarray:
    """The spec's anti-aliased display of a BixelImage, float64 (H', W', C)."""
    wo, ho = output_size(img.width, img.height, scale)
    xs, wx = footprint(wo, scale, q, filt)
    ys, wy = footprint(ho, scale, q, filt)
    px, py = np.meshgrid(xs.ravel(), ys.ravel())
    points = np.column_stack([px.ravel(), py.ravel()])
    residue = img.evaluate(points).astype(np.float64) - img.evaluate_bilinear(points)
    residue = residue.reshape(ho, ys.shape[1], wo, xs.shape[1], img.channels)
    filtered = np.einsum("vk,uw,vkuwc->vuc", wy, wx, residue)
    cx, cy = np.meshgrid(pixel_centres(wo, scale), pixel_centres(ho, scale))
    centres = np.column_stack([cx.ravel(), cy.ravel()])
    base = bilinear(img.samples, centres).reshape(ho, wo, img.channels)
    return base + filtered
