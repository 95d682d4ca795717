"""Making bixels: a 1024 x 1024 RGB image with boundaries, made to residual 1e-4 (max
|render(S, 1) - P| over the value range) by each solver: seconds (assembling the display
operator included) and operator applications (products with D or its transpose). The
paper's iteration runs at step 1 (its fastest here, since D is the identity plus a small
residue part) and at 0.25 and 0.1 (the paper's "small fraction"). Target: the fast solver at least
10x fewer operator applications than the paper's iteration, and under 2 s.
Prints figures; asserts nothing."""

from __future__ import annotations

import argparse
import os

import numpy as np

import bixels
from disk_scenes import boundary_tile_share, disk_scene


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--size", type=int, default=1024)
    parser.add_argument("--share", type=float, default=0.15, help="share of tiles with boundaries")
    parser.add_argument("--tol", type=float, default=1e-4)
    args = parser.parse_args()

    scene = disk_scene(args.size, 3, args.share)
    pixels = scene.samples.copy()  # the scene's samples serve as the pixels to reproduce
    print(f"{args.size} x {args.size} RGB, boundaries in {100 * boundary_tile_share(scene):.1f}% of tiles, "
          f"tol {args.tol:g}; cores: {os.cpu_count()}, load average {os.getloadavg()[0]:.2f}")
    runs = [("gmres", 1.0), ("cg", 1.0), ("paper", 1.0), ("paper", 0.25), ("paper", 0.1)]
    reports = {}
    for method, step in runs:
        img, r = bixels.make(pixels, scene.codes, method=method, step=step, tol=args.tol,
                             return_report=True)
        shown = bixels.render(img, 1.0)
        error = np.abs(shown - pixels).max() / (pixels.max() - pixels.min())
        reports[(method, step)] = r
        label = method + (f" (step {step:g})" if method == "paper" else "")
        print(f"  {label:18s} {r.seconds:6.2f} s  {r.iterations:4d} iterations  "
              f"{r.operator_applications:4d} operator applications  final residual {r.final_residual:.2e}  "
              f"render(make) - P: {error:.2e}  unknowns {r.unknowns}")
    fast = reports[("gmres", 1.0)].operator_applications
    for step in (1.0, 0.25, 0.1):
        paper = reports[("paper", step)].operator_applications
        print(f"paper (step {step:g}) / gmres operator applications: {paper / fast:.1f}x (target >= 10x)")


if __name__ == "__main__":
    main()
