"""Making bixels: a 1024 x 1024 RGB image with boundaries. First make under its defaults
(model "area", filter box, GMRES to 1e-6) on all cores, next to the model "paper": seconds
(assembling the system included), iterations and final residual, on two scenes: disks
area-sampled from exact outlines, the outlines rasterised (what a user's pixels and
boundaries are like), and random codes cutting disk labels with the point of every cut
tile at random, its samples as the pixels (pixels the boundaries do not explain, and
boundaries zigzagging through their tiles: the hardest case for the area model's solve).
Target: the default under 1 s on 2 cores. Then, under the model "paper", each solver to residual 1e-4 (max
|render(S, 1) - P| over the value range): seconds and operator applications (products with
D or its transpose). The paper's iteration runs at step 1 (its fastest there, since D is
the identity plus a small residue part) and at 0.25 and 0.1 (the paper's "small fraction").
Target: the fast solver at least 10x fewer operator applications than the paper's
iteration, and under 2 s. Prints figures; asserts nothing."""

from __future__ import annotations

import argparse
import os

import numpy as np

import bixels
from bixels import scenes
from disk_scenes import boundary_tile_share, disk_scene


def outlined_disks(size: int, seed: int = 2) -> tuple[np.ndarray, np.ndarray]:
    """Pixels area-sampled from random gradient disks (8 x 8 points per pixel near their
    outlines) and the codes of the outlines rasterised."""
    rng = np.random.default_rng(seed)
    def gradient(x0, y0, x1, y1):
        return scenes.Gradient((x0, y0), (x1, y1), tuple(rng.uniform(0.1, 0.9, 3)), tuple(rng.uniform(0.1, 0.9, 3)))
    shapes = []
    count = 3 * size
    for cx, cy, r in zip(rng.uniform(0, size, count), rng.uniform(0, size, count), rng.uniform(3, 12, count)):
        shapes.append(scenes.Shape((scenes.disk(cx, cy, r),), gradient(cx - r, cy - r, cx + r, cy + r)))
    scene = scenes.Scene("disks", size, size, gradient(0, 0, size, size), tuple(shapes))
    pixels = scenes.render_truth(scene, supersample=8)
    return pixels, bixels.rasterize(scenes.boundaries(scene), size, size)


def made(pixels: np.ndarray, codes: np.ndarray, label: str, **options) -> bixels.MakeReport:
    """make with these options, its figures printed on one line; returns the report."""
    img, r = bixels.make(pixels, codes, return_report=True, **options)
    error = np.abs(bixels.render(img, 1.0) - pixels).max() / (pixels.max() - pixels.min())
    print(f"  {label:28s} {r.seconds:6.2f} s  {r.iterations:4d} iterations  "
          f"{r.operator_applications:4d} operator applications  final residual {r.final_residual:.2e}  "
          f"render(make) - P: {error:.2e}  unknowns {r.unknowns}")
    return r


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--size", type=int, default=1024)
    parser.add_argument("--share", type=float, default=0.15, help="share of tiles with boundaries")
    parser.add_argument("--tol", type=float, default=1e-4, help="tolerance of the solver comparison")
    args = parser.parse_args()

    scene = disk_scene(args.size, 3, args.share)
    pixels = scene.samples.copy()  # the scene's samples serve as the pixels to reproduce
    print(f"{args.size} x {args.size} RGB, boundaries in {100 * boundary_tile_share(scene):.1f}% of tiles; "
          f"cores: {os.cpu_count()}, load average {os.getloadavg()[0]:.2f}")
    outlined, outlined_raster = outlined_disks(args.size)
    print("defaults (filter box, gmres, tol 1e-6), all cores:")
    print(f"  disks area-sampled, outlines rasterised (boundaries in "
          f"{100 * outlined_raster.report.tiles_used / (args.size - 1) ** 2:.1f}% of tiles):")
    area = made(outlined, None, "model area (the default)", boundaries=outlined_raster)
    made(outlined, None, "model paper", boundaries=outlined_raster, model="paper")
    print("  random codes, the samples as pixels:")
    random_area = made(pixels, scene.codes, "model area (the default)")
    made(pixels, scene.codes, "model paper", model="paper")
    print(f"model area: {area.seconds:.2f} s on outlined disks, {random_area.seconds:.2f} s on random codes "
          "(target < 1 s on 2 cores)")

    print(f"model paper, tol {args.tol:g}:")
    reports = {}
    for method, step in [("gmres", 1.0), ("cg", 1.0), ("paper", 1.0), ("paper", 0.25), ("paper", 0.1)]:
        label = method + (f" (step {step:g})" if method == "paper" else "")
        reports[(method, step)] = made(pixels, scene.codes, label, model="paper", method=method,
                                       step=step, tol=args.tol)
    fast = reports[("gmres", 1.0)].operator_applications
    for step in (1.0, 0.25, 0.1):
        paper = reports[("paper", step)].operator_applications
        print(f"paper (step {step:g}) / gmres operator applications: {paper / fast:.1f}x (target >= 10x)")


if __name__ == "__main__":
    main()
