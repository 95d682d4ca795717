"""The boundary rasteriser (bixels.rasterize): speed on the inputs bixels.resize gives it.

(a) The boundaries of bench_resize's 1024 x 1024 image (boundaries in about 15% of its
tiles) mapped as resizing by 2 maps them, rasterised into 2048 x 2048 samples; (b) the
same image's boundaries kept at 1x, and a 4x label map (bixels.codes_from_labels). Each on
1 and 2 threads, in seconds, polylines per second and boundary tiles (tiles_used) per
second; (c) (a)'s boundaries on 2 threads for every point_bits 3-7 (spec section 2a), with
the time as a ratio to point_bits 3 measured in the same run; (d) a soft mask that is a
one-pixel checkerboard (every tile a tangle the refinement pass cannot mend), microseconds
per pixel on 1 thread. Prints figures; asserts nothing."""

from __future__ import annotations

import argparse
import os

import numpy as np

import bixels
from bench_render import scene_with_share
from timing import best_of


def resized_boundaries(img: bixels.BixelImage, scale: float) -> list[np.ndarray]:
    """The image's boundaries where resizing by scale puts them: X = (x + 0.5) s - 0.5."""
    return [(line + 0.5) * scale - 0.5 for line in bixels.boundaries(img)]


def rasterize_lines(lines, width: int, height: int, threads: int, point_bits: int | None = None):
    return bixels.rasterize(lines, width, height, threads=threads, point_bits=point_bits)


def row(name: str, count: int, fn, repeats: int) -> None:
    for threads in (1, 2):
        result = fn(threads)
        seconds = best_of(repeats, lambda: fn(threads))
        tiles = result.report.tiles_used
        print(f"  {name:44s} {threads} thread(s) {seconds:8.3f} s {count / seconds:12.0f} polylines/s "
              f"{tiles / seconds:12.0f} tiles/s  (tiles_used {tiles}, max_distance "
              f"{result.report.max_distance:.4f})")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--size", type=int, default=1024)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    n = args.size
    img = scene_with_share(n, 0.15)
    print(f"rasterize: cores {os.cpu_count()}, load average {os.getloadavg()[0]:.2f}")

    enlarged = resized_boundaries(img, 2.0)
    row(f"(a) {n} x {n} boundaries enlarged to {2 * n} x {2 * n}", len(enlarged),
        lambda t: rasterize_lines(enlarged, 2 * n, 2 * n, t), args.repeats)

    same = resized_boundaries(img, 1.0)
    row(f"(b) the same boundaries at {n} x {n}", len(same),
        lambda t: rasterize_lines(same, n, n, t), args.repeats)

    rng = np.random.default_rng(1)
    cells = n // 16
    labels = (rng.random((cells, cells)) * 4).astype(np.int64).repeat(64, 0).repeat(64, 1)
    row(f"(b) label map {4 * n} x {4 * n} at factor 4", 1,
        lambda t: bixels._core.codes_from_labels(labels, 4, threads=t), args.repeats)

    print("  (c) (a) by point bits, 2 threads:")
    baseline = None
    for p in range(bixels.MIN_POINT_BITS, bixels.MAX_POINT_BITS + 1):
        result = rasterize_lines(enlarged, 2 * n, 2 * n, 2, p)
        seconds = best_of(args.repeats, lambda: rasterize_lines(enlarged, 2 * n, 2 * n, 2, p))
        baseline = baseline or seconds
        print(f"      point_bits {p}: {seconds:8.3f} s, {seconds / baseline:5.2f}x point_bits "
              f"{bixels.MIN_POINT_BITS}, max_distance {result.report.max_distance:.4f}")

    side = n // 2
    checkerboard = (np.indices((side, side)).sum(0) % 2).astype(np.float32)
    for p in (bixels.PAPER_POINT_BITS, bixels.DEFAULT_POINT_BITS):
        seconds = best_of(args.repeats, lambda: bixels.codes_from_mask(checkerboard, threads=1, point_bits=p))
        print(f"  (d) checkerboard mask {side} x {side}, point_bits {p}, 1 thread: {seconds:8.3f} s, "
              f"{seconds / side ** 2 * 1e6:6.1f} us per pixel")


if __name__ == "__main__":
    main()
