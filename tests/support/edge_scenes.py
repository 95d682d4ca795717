"""Exact area-sampled test scenes of flat shapes (scenes.render_truth, 8-bit) and how far
boundaries found in them lie from the true curves: shared by the detection and the
refinement tests."""

from __future__ import annotations

import io
import math

import numpy as np
from PIL import Image
from scipy.spatial import cKDTree

from bixels import scenes

SIZE = 48


def flat(colour) -> scenes.Gradient:
    return scenes.Gradient((0, 0), (1, 1), colour, colour)


def render(shapes, noise: float = 0.0, seed: int = 0) -> np.ndarray:
    scene = scenes.Scene("test", SIZE, SIZE, flat((0.2, 0.3, 0.6)), tuple(shapes))
    pixels = scenes.render_truth(scene)
    if noise:
        pixels = pixels + np.random.default_rng(seed).normal(0, noise, pixels.shape)
    return (np.round(np.clip(pixels, 0, 1) * 255) / 255).astype(np.float32), scenes.boundaries(scene)


def jpeg_80(pixels: np.ndarray) -> np.ndarray:
    """JPEG quality 80 with 4:2:0 chroma, as Pillow writes it."""
    buffer = io.BytesIO()
    Image.fromarray(np.round(pixels * 255).astype(np.uint8)).save(buffer, "JPEG", quality=80, subsampling=2)
    return (np.asarray(Image.open(buffer).convert("RGB")) / 255).astype(np.float32)


def half_plane(angle: float, offset: float) -> scenes.Shape:
    """Everything on one side of the line through the centre + offset along its normal."""
    n = np.array([math.cos(angle), math.sin(angle)])
    t = np.array([-n[1], n[0]])
    c = np.array([SIZE / 2, SIZE / 2]) + offset * n
    far = 4 * SIZE
    corners = [c + far * t, c + far * t + far * n, c + far * n - far * t, c - far * t]
    return scenes.Shape((scenes.polygon(*map(tuple, corners)),), flat((0.9, 0.8, 0.3)))


def dense(lines, step: float = 0.02) -> np.ndarray:
    pieces = [p + np.linspace(0, 1, max(1, int(np.ceil(np.hypot(*(q - p)) / step))) + 1)[:, None] * (q - p)
              for a in lines for p, q in zip(np.asarray(a)[:-1], np.asarray(a)[1:])]
    return np.concatenate(pieces) if pieces else np.zeros((0, 2))


def errors(found, truth, margin: float = 3.0):
    """Distances of the found boundaries from the truth, and the share of the truth (away
    from the image's border) farther than half a sample from what was found."""
    inside = lambda p: p[(p.min(1) > margin) & (p.max(1) < SIZE - 1 - margin)]  # noqa: E731
    f, t = dense(found), dense(truth)
    d, _ = cKDTree(t).query(inside(f)) if len(f) else (np.array([np.inf]), None)
    missed, _ = cKDTree(f).query(inside(t)) if len(f) else (np.full(len(inside(t)), np.inf), None)
    return d, float((missed > 0.5).mean())
