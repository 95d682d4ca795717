"""Warp speed: a 1024 x 1024 RGB bixel image with boundaries in about 15% of its tiles
swirled and enlarged to 2048 x 2048 by bixels.warp, on 1 and 2 threads, with the swirl given
as a displacement field and as a Python callable; next to scipy.ndimage.map_coordinates of
the samples as pixels (order 1 and 3) at the same output pixel centres in the same run (the
coordinates computed once, outside the timing), and an affine warp by bixels.warp next to
`oiiotool --warp` of the pixels when oiiotool is installed (its own --runstats time).
Prints figures; asserts nothing."""

from __future__ import annotations

import argparse
import os

import numpy as np
from scipy import ndimage

import bixels
from bixels import transforms
from bench_render import scene_with_share
from disk_scenes import boundary_tile_share
from timing import best_of, oiiotool_seconds


def map_coordinates(samples: np.ndarray, xs: np.ndarray, ys: np.ndarray, order: int) -> np.ndarray:
    return np.stack([ndimage.map_coordinates(samples[..., c], [ys, xs], order=order, mode="nearest")
                     for c in range(samples.shape[2])], axis=-1)


def oiio_matrix(m: np.ndarray, scale: float) -> str:
    """oiiotool's --warp matrix (row vectors, pixel centres at + 0.5) for bixels' affine m
    (source sample -> destination sample) followed by the enlargement by scale."""
    a = np.vstack([m, [0, 0, 1]])
    to_samples = np.array([[1, 0, -0.5], [0, 1, -0.5], [0, 0, 1]])
    to_output = np.array([[scale, 0, 0.5 * scale], [0, scale, 0.5 * scale], [0, 0, 1]])
    return ",".join(f"{v:.12g}" for v in (to_output @ a @ to_samples).T.ravel())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--size", type=int, default=1024)
    parser.add_argument("--scale", type=float, default=2.0)
    parser.add_argument("--share", type=float, default=0.15, help="share of tiles with boundaries")
    parser.add_argument("--repeats", type=int, default=2)
    args = parser.parse_args()

    img = scene_with_share(args.size, args.share)
    n = args.size
    swirl = transforms.swirl(((n - 1) / 2, (n - 1) / 2), 0.45 * n, 120.0)
    field = transforms.displacement_field(swirl, n, n)
    turn = transforms.rotation(10.0, ((n - 1) / 2, (n - 1) / 2))
    out = bixels.warp(img, field, args.scale, threads=1)
    h, w = out.shape[:2]
    mp = w * h / 1e6
    print(f"{n} x {n} RGB, boundaries in {100 * boundary_tile_share(img):.1f}% of tiles, swirled and "
          f"enlarged {args.scale:g}x to {w} x {h} ({mp:.1f} MP), supersample 4, tent filter")
    print(f"cores: {os.cpu_count()}; load average {os.getloadavg()[0]:.2f} (other work slows every figure)")

    rows = []
    for threads in (1, 2):
        rows.append((f"bixels.warp, displacement field, {threads} thread(s)",
                     best_of(args.repeats, lambda: bixels.warp(img, field, args.scale, threads=threads))))
        rows.append((f"bixels.warp, Python callable, {threads} thread(s)",
                     best_of(args.repeats, lambda: bixels.warp(img, swirl, args.scale, threads=threads))))
        rows.append((f"bixels.warp, antialias=False (point samples), field, {threads} thread(s)",
                     best_of(args.repeats, lambda: bixels.warp(img, field, args.scale, antialias=False,
                                                              threads=threads))))
    x, y = np.meshgrid((np.arange(w) + 0.5) / args.scale - 0.5, (np.arange(h) + 0.5) / args.scale - 0.5)
    xs, ys = swirl(x, y)
    for order in (1, 3):
        rows.append((f"pixels: scipy.ndimage.map_coordinates order={order}, 1 thread",
                     best_of(args.repeats, lambda: map_coordinates(img.samples, xs, ys, order))))
    rows.append(("  (the callable's swirl at the output pixel centres alone, numpy)",
                 best_of(args.repeats, lambda: swirl(x, y))))
    for threads in (1, 2):
        rows.append((f"bixels.warp, affine (10 degree turn), {threads} thread(s)",
                     best_of(args.repeats, lambda: bixels.warp(img, turn, args.scale, threads=threads))))
    matrix = oiio_matrix(turn, args.scale)
    for threads in (1, 2):
        rows.append((f"pixels: oiiotool --warp:filter=lanczos3, same affine, {threads} thread(s)",
                     oiiotool_seconds(img.samples, ["--crop", f"{w}x{h}+0+0", "--warp:filter=lanczos3:recompute_roi=0",
                                                    matrix], "warp", threads)))
    for name, seconds in rows:
        if seconds is None:
            print(f"  {name:72s}  (oiiotool not found or gave no --runstats)")
        else:
            print(f"  {name:72s} {seconds:7.3f} s  {mp / seconds:6.1f} MP/s")


if __name__ == "__main__":
    main()
