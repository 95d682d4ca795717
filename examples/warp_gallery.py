"""Warped bixels next to warped pixels, as the paper's Figure 9: a benchmark scene made into
bixels (bixels.make from its pixels and its exact boundaries), then warped by a swirl and
by a perspective-like homography. Each picture shows bixels.warp on the left and bicubic
interpolation of the pixels (scipy.ndimage.map_coordinates, order 3) at the same output
pixel centres on the right. Outside the scene both show white.

    python examples/warp_gallery.py [--out docs] [--scale 3]

writes warp-swirl.png and warp-perspective.png into --out."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from scipy import ndimage

import bixels
from bixels import scenes, transforms
from bixels.demo import labelled_row

BACKGROUND = 1.0  # white outside the scene


def warps(width: int, height: int) -> dict[str, object]:
    """Inverse maps over destination sample coordinates, for a width x height scene."""
    cx, cy = (width - 1) / 2, (height - 1) / 2
    # Source corners (0, 0), (W-1, 0), (W-1, H-1), (0, H-1) to a quadrilateral that
    # narrows towards the top, as a picture tilted away from the viewer.
    src = np.array([[0, 0], [width - 1, 0], [width - 1, height - 1], [0, height - 1]], float)
    dst = np.array([[0.22 * width, 0.08 * height], [0.78 * width, 0.08 * height],
                    [width - 1, height - 1], [0, height - 1]], float)
    return {"swirl": transforms.swirl((cx, cy), 0.48 * min(width, height), 100.0),
            "perspective": transforms.homography(homography_through(src, dst))}


def homography_through(src: np.ndarray, dst: np.ndarray) -> np.ndarray:
    """The (3, 3) matrix taking the four points src to dst."""
    rows = []
    for (x, y), (u, v) in zip(src, dst):
        rows.append([x, y, 1, 0, 0, 0, -u * x, -u * y, -u])
        rows.append([0, 0, 0, x, y, 1, -v * x, -v * y, -v])
    return np.linalg.svd(np.array(rows))[2][-1].reshape(3, 3)


def output_centres(width: int, height: int, scale: float) -> tuple[np.ndarray, np.ndarray]:
    """Destination coordinates of the output pixel centres, as bixels.warp places them."""
    h, w = scenes.output_shape(width, height, scale)
    x = (np.arange(w) + 0.5) / scale - 0.5
    y = (np.arange(h) + 0.5) / scale - 0.5
    return np.meshgrid(x, y)


def bicubic_warp(pixels: np.ndarray, inverse, scale: float) -> np.ndarray:
    """The pixels read by cubic-spline interpolation at the inverse-mapped output centres,
    the background where those fall outside the pixels' footprint."""
    x, y = output_centres(pixels.shape[1], pixels.shape[0], scale)
    xs, ys = inverse(x, y)
    out = np.stack([ndimage.map_coordinates(pixels[..., c], [ys, xs], order=3, mode="nearest")
                    for c in range(pixels.shape[2])], axis=-1)
    h, w = pixels.shape[:2]
    out[(xs < -0.5) | (ys < -0.5) | (xs > w - 0.5) | (ys > h - 0.5)] = BACKGROUND
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parents[1] / "docs")
    parser.add_argument("--scene", default="shapes", choices=scenes.NAMES)
    parser.add_argument("--scale", type=float, default=3.0)
    args = parser.parse_args()

    scene = scenes.scene(args.scene)
    pixels = scenes.render_truth(scene)
    # render_truth area-samples the scene, the display that make inverts by default (area, box).
    img = bixels.make(pixels, boundaries=scenes.boundaries(scene))
    args.out.mkdir(parents=True, exist_ok=True)
    for name, inverse in warps(scene.width, scene.height).items():
        panels = {f"bixels.warp, {args.scale:g}x": bixels.warp(img, inverse, args.scale,
                                                               background=BACKGROUND),
                  f"bicubic pixels, {args.scale:g}x": bicubic_warp(pixels, inverse, args.scale)}
        path = args.out / f"warp-{name}.png"
        bixels.write_pixels(path, labelled_row(panels))
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
