"""Quality against exact ground truth, on bixels.scenes' procedural vector scenes (shapes
with smooth gradients, text from a real font's outlines, thin acute wedges, dense spokes):
each is area-sampled at its size (the pixels) and at 4x and 8x (the truth), and its exact
boundaries are written as SVG. For each scene and scale: PSNR over the whole image and over
the edge band (output pixels within 2 pixels of a true boundary), and SSIM, for bixels
(bixels.make from the pixels and the SVG, then bixels.render, both with the box filter the
pixels were formed with) next to bilinear, bicubic and Lanczos enlargement of the same
pixels (bixels.quality). Writes side-by-side PNGs at 8x.
Target: bixels beat Lanczos on the edge band by at least 6 dB at 8x, and over the whole
image. Prints figures; asserts nothing.

One more row, "bixels-area", is bixels.make(..., model="area"), outside the spec: samples
whose box average of the bixel function is the pixels, where the spec's make solves
render(S, 1) = pixels. render at scale 1 is the bilinear value at the sample plus the
filtered residue, which is not the area average of the bixel function even with no
boundary (the box average of the bilinear interpolant weighs a sample and its neighbours
3/4 and 1/8 per axis), so for area-sampled pixels the spec's solution leaves a halo about a
sample wide along edges."""

from __future__ import annotations

import argparse
import os
import tempfile

import numpy as np
from PIL import Image

import bixels
from bixels import quality, scenes


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", default=os.path.join(tempfile.gettempdir(), "bixels-quality"))
    parser.add_argument("--scenes", nargs="*", default=["shapes", "text", "wedges", "spokes"])
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    print("PSNR in dB (peak 1); edge band: output pixels within 2 pixels of a true boundary")
    print(f"{'scene':8s} {'scale':>5s} {'method':>11s} {'PSNR':>7s} {'edge PSNR':>10s} {'SSIM':>7s}")
    shortfalls = []
    for name in args.scenes:
        scene = scenes.scene(name)
        pixels = scenes.render_truth(scene)
        svg = os.path.join(args.out, f"{name}.svg")
        scenes.write_svg(scene, svg)
        made, report = bixels.make(pixels, boundaries=svg, filter="box", return_report=True)
        area = bixels.make(pixels, made.codes, filter="box", model="area")
        for scale in (4, 8):
            truth = scenes.render_truth(scene, scale=scale)
            band = quality.edge_band(scenes.boundaries(scene), truth.shape[:2], scale)
            results = {m: quality.enlarge(pixels, scale, m) for m in quality.BASELINES}
            results["bixels"] = bixels.render(made, scale, filter="box")
            results["bixels-area"] = bixels.render(area, scale, filter="box")
            for method, out in results.items():
                print(f"{name:8s} {scale:5d} {method:>11s} {quality.psnr(out, truth):7.2f} "
                      f"{quality.psnr(out, truth, band):10.2f} {quality.ssim(out, truth):7.4f}")
            for method in ("bixels", "bixels-area") if scale == 8 else ():
                edge = quality.psnr(results[method], truth, band) - quality.psnr(results["lanczos"], truth, band)
                whole = quality.psnr(results[method], truth) - quality.psnr(results["lanczos"], truth)
                if edge < 6 or whole <= 0:
                    shortfalls.append(f"{name} {method}: edge band {edge:+.1f} dB, whole image {whole:+.1f} dB")
            if scale == 8:
                strip = np.concatenate([truth, results["bilinear"], results["lanczos"], results["bixels"],
                                        results["bixels-area"]], axis=1)
                Image.fromarray((np.clip(strip, 0, 1) * 255 + 0.5).astype(np.uint8)).save(
                    os.path.join(args.out, f"{name}_8x.png"))
        print(f"{'':8s} make: {report.iterations} iterations, {report.unknowns} unknowns, "
              f"final residual {report.final_residual:.1e}, {report.seconds:.2f} s")
    print(f"side-by-side PNGs (truth | bilinear | Lanczos | bixels | bixels-area) and SVGs in {args.out}")
    print("scenes short of the target (bixels - Lanczos at 8x): " + ("; ".join(shortfalls) or "none"))
    if shortfalls:
        print("why: the spec's display at scale 1 is not the area average of the bixel image, so "
              "make from area-sampled pixels leaves a halo along edges; the bixels-area rows "
              "solve for the area average instead")


if __name__ == "__main__":
    main()
