"""Image quality against a ground truth: PSNR over the whole image and over the band round
the true boundaries, SSIM, the 10-90% edge rise across the true boundaries, and the classic
enlargements bixels are compared with.

Every image is float (H, W, C) with values nominally in [0, 1]. The baselines use the
pixel-centre convention of the spec's section 1, the one bixels.render uses: output pixel
(u, v) at scale s has its centre at sample coordinate ((u + 0.5)/s - 0.5, (v + 0.5)/s - 0.5).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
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


# The 10-90% edge rise: the mean profile of an enlarged image across straight stretches of
# the true boundaries, each pixel placed by its centre's signed distance from the boundary
# and normalised by the truth's levels on the two sides, so that the edge points, distances
# and levels are the same for every image measured.
RISE_REACH = 1.5  # samples: a profile spans this far to each side of the boundary
RISE_HALF_WIDTH = 0.25  # samples: ... and this far along it, each side of its edge point
RISE_SPACING = 0.5  # samples between edge points along a boundary
RISE_MIN_STEP = 0.1  # an edge's smallest step (its largest channel difference)
RISE_BIN = 0.1  # output pixels: the resolution of the mean profile
_STRAIGHT = 0.01  # samples: the most a boundary may leave the edge's line within its box


@dataclass(frozen=True, eq=False)
class EdgeProfiles:
    """Output pixels across straight stretches of the true boundaries at one scale: their
    indices, their centres' signed distances from the boundary along its normal (output
    pixels) and, from the truth, the level on the negative side and the step to the positive
    one, (N, C). edges: how many edge points the profiles cross."""

    rows: np.ndarray
    cols: np.ndarray
    distance: np.ndarray
    low: np.ndarray
    step: np.ndarray
    edges: int

    def profile(self, image: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The image's mean edge profile: bin centres (output pixels) and the mean fraction
        of the step reached there (0 on the negative side, 1 on the positive)."""
        if self.distance.size == 0:
            return np.zeros(0), np.zeros(0)
        value = np.asarray(image, np.float64)[self.rows, self.cols]
        t = ((value - self.low) * self.step).sum(-1) / (self.step * self.step).sum(-1)
        k = np.floor((self.distance - self.distance.min()) / RISE_BIN).astype(np.int64)
        count, total = np.bincount(k), np.bincount(k, t)
        filled = np.flatnonzero(count)
        return self.distance.min() + (filled + 0.5) * RISE_BIN, total[filled] / count[filled]

    def rise(self, image: np.ndarray) -> float:
        """The 10-90% rise of the image's mean edge profile, in output pixels: the distance
        between the 10% and 90% crossings on either side of the 50% crossing nearest the
        boundary; nan if the profile does not cross all three."""
        d, t = self.profile(image)
        mid = np.flatnonzero((t[:-1] < 0.5) & (t[1:] >= 0.5))  # 50% between bins mid and mid + 1
        if mid.size == 0:
            return math.nan
        j = mid[np.argmin(np.abs(d[mid]))]
        above, below = np.flatnonzero(t[j + 1:] >= 0.9), np.flatnonzero(t[:j + 1] <= 0.1)
        if above.size == 0 or below.size == 0:
            return math.nan

        def crossing(i: int, level: float) -> float:  # between bins i and i + 1
            return d[i] + (level - t[i]) * (d[i + 1] - d[i]) / (t[i + 1] - t[i])

        return crossing(j + above[0], 0.9) - crossing(below[-1], 0.1)


def edge_profiles(truth: np.ndarray, polylines: Sequence[np.ndarray], scale: float) -> EdgeProfiles:
    """The profiles across the boundaries (polylines in sample coordinates) of an image
    enlarged by `scale`, whose ground truth is `truth` (H, W, C). An edge point every
    RISE_SPACING samples along the boundaries is kept where, within RISE_REACH samples across
    and RISE_HALF_WIDTH along (plus half an output pixel), the boundaries are a straight line
    through it (within 0.01 samples), the box lies inside the image and the truth's step
    across it is at least RISE_MIN_STEP. As in the slanted-edge method, the mean profile is
    resolved finer than a pixel by the points' varied offsets from the pixel grid; a
    boundary exactly along a grid line offers one offset only."""
    truth = np.asarray(truth, np.float64)
    height, width = truth.shape[:2]
    points, tangents = _edge_points(polylines)
    normals = np.stack([-tangents[:, 1], tangents[:, 0]], 1)
    margin = 0.5 / scale
    keep = _straight(points, tangents, normals, polylines, RISE_HALF_WIDTH + margin, RISE_REACH + margin)
    centres = (points + 0.5) * scale - 0.5  # output pixel coordinates
    half, reach = RISE_HALF_WIDTH * scale, RISE_REACH * scale
    extent = np.abs(tangents) * half + np.abs(normals) * reach
    keep &= np.all((centres - extent >= 0) & (centres + extent <= (width - 1, height - 1)), 1)

    # Every output pixel whose centre lies in a kept point's box, with the point's index.
    r = math.ceil(math.hypot(half, reach))
    offsets = np.stack(np.meshgrid(np.arange(-r, r + 1), np.arange(-r, r + 1)), -1).reshape(-1, 2)
    owners, pixels, across = [np.zeros(0, np.int64)], [np.zeros((0, 2), np.int64)], [np.zeros(0)]
    kept = np.flatnonzero(keep)
    chunk = max(1, (1 << 20) // len(offsets))
    for c in range(0, len(kept), chunk):
        p = kept[c:c + chunk]
        pix = np.rint(centres[p])[:, None].astype(np.int64) + offsets  # (P, K, 2) as (x, y)
        rel = pix - centres[p, None]
        along, d = (rel * tangents[p, None]).sum(-1), (rel * normals[p, None]).sum(-1)
        inside = (np.abs(along) <= half) & (np.abs(d) <= reach)
        owners.append(np.broadcast_to(p[:, None], inside.shape)[inside])
        pixels.append(pix[inside])
        across.append(d[inside])
    owner, pix, d = np.concatenate(owners), np.concatenate(pixels), np.concatenate(across)

    # The truth's level on each side: its mean over the outer half of the profile there.
    value = truth[pix[:, 1], pix[:, 0]]
    n = len(keep)
    levels = []
    for side in (d <= -reach / 2, d >= reach / 2):
        count = np.bincount(owner[side], minlength=n)
        sums = np.stack([np.bincount(owner[side], value[side, k], n) for k in range(truth.shape[2])], -1)
        levels.append(sums / np.maximum(count, 1)[:, None])
        keep &= count > 0
    low, step = levels[0], levels[1] - levels[0]
    keep &= np.abs(step).max(1) >= RISE_MIN_STEP
    used = keep[owner]
    return EdgeProfiles(pix[used, 1], pix[used, 0], d[used], low[owner[used]], step[owner[used]],
                        int(keep.sum()))


def _edge_points(polylines: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Points every RISE_SPACING samples of arc length along the polylines, and the unit
    tangents of the segments they lie on."""
    points, tangents = [np.zeros((0, 2))], [np.zeros((0, 2))]
    for line in polylines:
        line = np.asarray(line, np.float64)
        seg = np.diff(line, axis=0)
        length = np.hypot(seg[:, 0], seg[:, 1])
        ends = np.concatenate([[0], np.cumsum(length)])
        s = np.arange(RISE_SPACING / 2, ends[-1], RISE_SPACING)
        k = np.clip(np.searchsorted(ends, s, "right") - 1, 0, len(seg) - 1)
        points.append(line[k] + ((s - ends[k]) / length[k])[:, None] * seg[k])
        tangents.append(seg[k] / length[k][:, None])
    return np.concatenate(points), np.concatenate(tangents)


def _straight(points: np.ndarray, tangents: np.ndarray, normals: np.ndarray,
              polylines: Sequence[np.ndarray], half: float, reach: float) -> np.ndarray:
    """True where every polyline stays within _STRAIGHT of the point's tangent line inside
    the box |along| <= half, |across| <= reach round the point (samples): each segment is
    clipped to the box and its distance from the line taken at the clipped ends."""
    ok = np.ones(len(points), bool)
    r = math.hypot(half, reach)
    for line in polylines:
        line = np.asarray(line, np.float64)
        near = np.flatnonzero(np.all((points >= line.min(0) - r) & (points <= line.max(0) + r), 1))
        e0, e1 = line[None, :-1] - points[near, None], line[None, 1:] - points[near, None]
        lo, hi = np.zeros(e0.shape[:2]), np.ones(e0.shape[:2])
        with np.errstate(over="ignore"):
            for axis, limit in ((tangents[near, None], half), (normals[near, None], reach)):
                q0, q1 = (e0 * axis).sum(-1), (e1 * axis).sum(-1)
                dq = np.where(q1 == q0, 1e-300, q1 - q0)
                u = np.sort([(-limit - q0) / dq, (limit - q0) / dq], 0)
                lo, hi = np.maximum(lo, u[0]), np.minimum(hi, u[1])
        off = np.maximum(np.abs(q0 + lo * (q1 - q0)), np.abs(q0 + hi * (q1 - q0)))  # q: across
        ok[near] &= ~np.any((lo <= hi) & (off > _STRAIGHT), 1)
    return ok
