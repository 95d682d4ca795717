"""Quality against exact ground truth: procedural vector scenes (disks and polygons with
smooth gradients over a smooth background, text from a real font's outlines, thin acute
wedges, a dense spoke pattern), area-sampled analytically (many point samples per pixel)
at the input size (the pixels) and at 4x and 8x (the truth), with the exact visible
boundaries exported as SVG. For each scene and scale: PSNR over the whole image and over
the edge band (output pixels within 2 pixels of a true boundary), and SSIM, for bixels
(bixels.make from the pixels and the SVG, then bixels.render, both with the box filter the
pixels were made with) next to bilinear, bicubic and Lanczos enlargement (Pillow) of the
same pixels. Writes side-by-side PNGs (truth | bilinear | Lanczos | bixels) at 8x.
Target: bixels beat Lanczos on the edge band by at least 6 dB at 8x, and over the whole
image. Needs matplotlib (font outlines, point-in-polygon), Pillow and scikit-image.
Prints figures; asserts nothing."""

from __future__ import annotations

import argparse
import os
import tempfile

import numpy as np
from matplotlib.font_manager import FontProperties
from matplotlib.path import Path
from matplotlib.textpath import TextPath
from PIL import Image
from scipy.ndimage import distance_transform_edt
from skimage.metrics import structural_similarity

import bixels

SIZE = 64  # input pixels per side; geometry is in image units, pixel (i, j) = [i, i+1] x [j, j+1]


class Scene:
    """Shapes (each a list of closed loops, filled even-odd, not overlapping each other)
    with linear colour gradients, over a smooth background."""

    def __init__(self, name: str):
        self.name = name
        self.shapes: list[tuple[list[np.ndarray], np.ndarray]] = []

    def add(self, loops, colour0, colour1, direction=(1.0, 0.3)):
        d = np.asarray(direction, float) / np.hypot(*direction)
        self.shapes.append(([np.asarray(l, float) for l in loops],
                            np.array([colour0, colour1, d.tolist() + [0.0]], float)))

    @staticmethod
    def background(x, y):
        return np.stack([0.55 + 0.2 * np.sin(x / 9.0) * np.cos(y / 13.0),
                         0.45 + 0.15 * np.cos(x / 11.0 + y / 17.0),
                         0.35 + 0.1 * np.sin((x + y) / 15.0)], axis=-1)

    def sample(self, x, y):
        """Colours (..., 3) and labels at points in image units."""
        colour = self.background(x, y)
        label = np.zeros(x.shape, np.int16)
        flat = np.column_stack([x.ravel(), y.ravel()])
        for k, (loops, grad) in enumerate(self.shapes, start=1):
            inside = np.zeros(x.size, bool)
            for loop in loops:  # even-odd, each loop tested only inside its bounding box
                lo, hi = loop.min(axis=0), loop.max(axis=0)
                box = np.all((flat >= lo) & (flat <= hi), axis=1)
                inside[box] ^= Path(loop).contains_points(flat[box])
            inside = inside.reshape(x.shape)
            t = np.clip((x * grad[2, 0] + y * grad[2, 1]) / SIZE, 0, 1)[..., None]
            colour = np.where(inside[..., None], grad[0] * (1 - t) + grad[1] * t, colour)
            label[inside] = k
        return colour, label

    def area_sampled(self, scale: int, sub: int):
        """The scene at SIZE * scale pixels, each the mean of sub x sub point samples, and
        which output pixels a boundary crosses (their samples see more than one label)."""
        n = SIZE * scale
        t = (np.arange(n * sub) + 0.5) / (sub * scale)
        x, y = np.meshgrid(t, t)
        colour, label = self.sample(x, y)
        pixels = colour.reshape(n, sub, n, sub, 3).mean(axis=(1, 3)).astype(np.float32)
        blocks = label.reshape(n, sub, n, sub)
        crossed = blocks.min(axis=(1, 3)) != blocks.max(axis=(1, 3))
        return pixels, crossed

    def polylines(self):
        """The exact visible boundaries, in sample coordinates (image units - 0.5)."""
        return [np.vstack([l, l[:1]]) - 0.5 for loops, _ in self.shapes for l in loops]


def ngon(cx, cy, r, n=256, phase=0.0):
    a = phase + np.linspace(0, 2 * np.pi, n, endpoint=False)
    return np.column_stack([cx + r * np.cos(a), cy + r * np.sin(a)])


def scenes() -> list[Scene]:
    shapes = Scene("disks and polygons")
    shapes.add([ngon(16, 16, 10)], [0.9, 0.2, 0.1], [0.7, 0.5, 0.1])
    shapes.add([ngon(46, 18, 7.3)], [0.1, 0.3, 0.9], [0.3, 0.8, 0.9], (0.2, 1))
    shapes.add([ngon(40, 46, 12.6, n=5, phase=0.3)], [0.2, 0.8, 0.2], [0.9, 0.9, 0.3], (1, 1))
    shapes.add([[(5, 35), (27, 38), (12, 60)]], [0.95, 0.95, 0.9], [0.5, 0.3, 0.6], (0, 1))

    text = Scene("text (DejaVu Sans outlines)")
    glyphs = TextPath((0, 0), "Bix", size=30, prop=FontProperties(family="DejaVu Sans", weight="bold"))
    loops = [p for p in glyphs.to_polygons() if len(p) > 2]
    pts = np.vstack(loops)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    fit = 56 / (hi[0] - lo[0])
    loops = [np.column_stack([4 + (p[:, 0] - lo[0]) * fit, 32 + (hi[1] - lo[1]) * fit / 2 - (p[:, 1] - lo[1]) * fit])
             for p in loops]
    text.add(loops, [0.05, 0.05, 0.2], [0.3, 0.05, 0.1])

    wedges = Scene("thin wedges, acute corners")
    for k, (apex, half_angle) in enumerate([((6, 8), 0.05), ((6, 30), 0.09), ((6, 52), 0.14)]):
        tip = np.array(apex, float)
        for side in (0, 1):
            a = (-1) ** side * 0.35 if side else 0.0
            d = np.array([np.cos(a), np.sin(a)])
            n = np.array([-d[1], d[0]])
            length = 52 if side == 0 else 30
            base = tip + length * d
            w = length * np.tan(half_angle)
            if side == 0:
                wedges.add([[tip, base + w * n, base - w * n]], [0.9, 0.9, 0.2], [0.9, 0.4, 0.1])
    wedges.shapes = wedges.shapes[:3]

    spokes = Scene("dense spokes (Siemens star, 16 spokes)")
    for k in range(16):
        a0, a1 = 2 * np.pi * k / 16, 2 * np.pi * (k + 0.5) / 16
        arc = np.linspace(a0, a1, 12)
        spokes.add([np.vstack([[32, 32], np.column_stack([32 + 28 * np.cos(arc), 32 + 28 * np.sin(arc)])])],
                   [0.05, 0.05, 0.05], [0.2, 0.2, 0.25], (1, 0.5))
    return [shapes, text, wedges, spokes]


def psnr(a, b, mask=None):
    d = (a.astype(np.float64) - b) ** 2
    mse = d[mask].mean() if mask is not None else d.mean()
    return 10 * np.log10(1.0 / max(mse, 1e-12))


def pillow_resize(pixels, n, method):
    return np.stack([np.asarray(Image.fromarray(pixels[:, :, c], mode="F").resize((n, n), method))
                     for c in range(pixels.shape[2])], axis=-1)


def png(path, panels):
    strip = np.concatenate([np.clip(p, 0, 1) for p in panels], axis=1)
    Image.fromarray((strip * 255 + 0.5).astype(np.uint8)).save(path)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", default=os.path.join(tempfile.gettempdir(), "bixels-quality"))
    parser.add_argument("--truth-samples", type=int, default=6, help="point samples per truth pixel, per axis")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    methods = [("bilinear", Image.BILINEAR), ("bicubic", Image.BICUBIC), ("lanczos", Image.LANCZOS)]
    print(f"{SIZE} x {SIZE} input pixels (16 x 16 point samples each); PSNR in dB (peak 1); "
          f"edge band: output pixels within 2 pixels of a true boundary")
    print(f"{'scene':40s} {'scale':>5s} {'method':>9s} {'PSNR':>7s} {'edge PSNR':>10s} {'SSIM':>7s}")
    shortfalls = []
    for scene in scenes():
        pixels, _ = scene.area_sampled(1, 16)
        svg = os.path.join(args.out, scene.name.split(" ")[0] + ".svg")
        bixels.boundaries_to_svg(scene.polylines(), svg, SIZE, SIZE)
        made, report = bixels.make(pixels, boundaries=svg, filter="box", return_report=True)
        for scale in (4, 8):
            truth, crossed = scene.area_sampled(scale, args.truth_samples)
            band = distance_transform_edt(~crossed) <= 2
            results = {name: pillow_resize(pixels, SIZE * scale, m) for name, m in methods}
            results["bixels"] = bixels.render(made, scale, filter="box")
            for name, out in results.items():
                s = structural_similarity(truth, out, channel_axis=2, data_range=1.0)
                print(f"{scene.name:40s} {scale:5d} {name:>9s} {psnr(out, truth):7.2f} "
                      f"{psnr(out, truth, band):10.2f} {s:7.4f}")
            gain_edge = psnr(results["bixels"], truth, band) - psnr(results["lanczos"], truth, band)
            gain_all = psnr(results["bixels"], truth) - psnr(results["lanczos"], truth)
            if scale == 8 and (gain_edge < 6 or gain_all <= 0):
                shortfalls.append(f"{scene.name}: edge band {gain_edge:+.1f} dB, whole image {gain_all:+.1f} dB")
            if scale == 8:
                png(os.path.join(args.out, scene.name.split(" ")[0] + "_8x.png"),
                    [truth, results["bilinear"], results["lanczos"], results["bixels"]])
        print(f"{'':40s} make: {report.iterations} iterations, final residual {report.final_residual:.1e}")
    print(f"side-by-side PNGs (truth | bilinear | Lanczos | bixels) and SVGs in {args.out}")
    print("scenes short of the target (bixels - Lanczos at 8x): " + ("; ".join(shortfalls) or "none"))


if __name__ == "__main__":
    main()
