"""Image quality against a ground truth: PSNR over the whole image and over the band round
the true boundaries, SSIM, and the classic enlargements bixels are compared with.

Every image is float (H, W, C) with values nominally in [0, 1]. The baselines use the
pixel-centre convention of the spec's section 1, the one bixels.render uses: output pixel
(u, v) at scale s has its centre at sample coordinate ((u + 0.5)/s - 0.5, (v + 0.5)/s - 0.5).
"""

from __future__ import annotations

import math
from typing import Optional, Sequence

import numpy as np

from .scenes import output_shape, pixels_near

BASELINES = ("bilinear", "bicubic", "lanczos")
# Pixels within this many output pixels of a true boundary form the edge band.
EDGE_BAND_RADIUS = 2.0


def psnr(image: np.ndarray, truth: np.ndarray, mask: Optional[np.ndarray] = None, peak: float = 1.0) -> float:
    """Peak signal-to-noise ratio in dB, 10 log10(peak^2 / MSE), the MSE over all channels of
    the pixels where `mask` (H, W) is true (all pixels by default); inf for equal images."""
    diff = np.asarray(image, np.float64) - np.asarray(truth, np.float64)
    if mask is not None:
        diff = diff[np.asarray(mask, bool)]
    if diff.size == 0:
        raise ValueError("psnr over no pixels")
    mse = float(np.mean(diff * diff))
    return math.inf if mse == 0 else 10 * math.log10(peak * peak / mse)


def edge_band(polylines: Sequence[np.ndarray], shape: tuple[int, int], scale: float,
              radius: float = EDGE_BAND_RADIUS) -> np.ndarray:
    """Bool (H, W) mask of the output pixels, of an image enlarged by `scale`, whose centres lie
    within `radius` output pixels of a boundary polyline given in sample coordinates."""
    return pixels_near(polylines, shape, scale, radius)


def ssim(image: np.ndarray, truth: np.ndarray, peak: float = 1.0) -> float:
    """Mean structural similarity (Wang et al. 2004: Gaussian window sigma 1.5, K1 0.01,
    K2 0.03), channels averaged, by scikit-image."""
    from skimage.metrics import structural_similarity

    return float(structural_similarity(np.asarray(image, np.float64), np.asarray(truth, np.float64),
                                       data_range=peak, channel_axis=-1, gaussian_weights=True,
                                       sigma=1.5, use_sample_covariance=False))


def enlarge(pixels: np.ndarray, scale: float, method: str) -> np.ndarray:
    """Pillow's resampling of (H, W, C) pixels to output_shape(W, H, scale), per channel in
    32-bit float: "bilinear", "bicubic" (a = -0.5) or "lanczos" (3 lobes). Beyond the image
    the pixels repeat the nearest edge one (the spec's clamp to edge), and the source box is
    the output's footprint, so the scale is exactly `scale` even where the size rounds."""
    from PIL import Image

    filters = {"bilinear": Image.Resampling.BILINEAR, "bicubic": Image.Resampling.BICUBIC,
               "lanczos": Image.Resampling.LANCZOS}
    if method not in filters:
        raise ValueError(f"no baseline {method!r}; the baselines are {', '.join(BASELINES)}")
    pixels = np.asarray(pixels, np.float32)
    h, w, c = pixels.shape
    oh, ow = output_shape(w, h, scale)
    # A margin wider than Lanczos' 3 taps plus the box's rounding overhang.
    m = 4 + max(0, math.ceil(ow / scale - w), math.ceil(oh / scale - h))
    padded = np.pad(pixels, ((m, m), (m, m), (0, 0)), mode="edge")
    box = (m, m, m + ow / scale, m + oh / scale)
    return np.stack([np.asarray(Image.fromarray(np.ascontiguousarray(padded[:, :, k]))
                                .resize((ow, oh), filters[method], box=box))
                     for k in range(c)], -1)
