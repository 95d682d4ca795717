"""Points evaluated per second on a 1024 x 1024 RGB bixel image with boundaries in about
20% of its tiles, next to plain bilinear interpolation of the same points in the same run.
Target: bixel evaluation at most 3x slower than bilinear per point, single-threaded."""

from __future__ import annotations

import argparse
import os

import numpy as np

from timing import best_of
from disk_scenes import boundary_tile_share, disk_scene



def numpy_bilinear(samples: np.ndarray, points: np.ndarray) -> np.ndarray:
    h, w = samples.shape[:2]
    x = np.clip(points[:, 0], 0, w - 1)
    y = np.clip(points[:, 1], 0, h - 1)
    x0 = np.minimum(x.astype(np.int64), w - 2)
    y0 = np.minimum(y.astype(np.int64), h - 2)
    fx, fy = (x - x0)[:, None], (y - y0)[:, None]
    return (samples[y0, x0] * (1 - fx) * (1 - fy) + samples[y0, x0 + 1] * fx * (1 - fy)
            + samples[y0 + 1, x0 + 1] * fx * fy + samples[y0 + 1, x0] * (1 - fx) * fy)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--size", type=int, default=1024)
    parser.add_argument("--points", type=int, default=2_000_000)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()

    img = disk_scene(args.size, 3, 0.20)
    rng = np.random.default_rng(0)
    points = rng.uniform(0, args.size - 1, (args.points, 2))
    n = args.points
    cores = os.cpu_count() or 1
    print(f"image {args.size}x{args.size} RGB, {boundary_tile_share(img):.1%} of tiles with "
          f"boundaries, {n:,} random points, best of {args.repeats}")

    rows = {
        "bixels evaluate, 1 thread": best_of(args.repeats, lambda: img.evaluate(points, threads=1)),
        f"bixels evaluate, {cores} threads": best_of(args.repeats, lambda: img.evaluate(points, threads=0)),
        "bilinear (C++), 1 thread": best_of(args.repeats, lambda: img.evaluate_bilinear(points)),
        "bilinear (numpy)": best_of(args.repeats, lambda: numpy_bilinear(img.samples, points)),
    }
    for name, seconds in rows.items():
        print(f"  {name:34s} {n / seconds / 1e6:8.2f} M points/s")
    ratio = rows["bixels evaluate, 1 thread"] / rows["bilinear (C++), 1 thread"]
    print(f"bixels / bilinear time per point, 1 thread: {ratio:.2f}x (target <= 3x)")


if __name__ == "__main__":
    main()
