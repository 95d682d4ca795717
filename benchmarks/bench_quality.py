"""Quality against exact ground truth, on bixels.scenes' procedural vector scenes (shapes
with smooth gradients, text from a real font's outlines, thin acute wedges, dense spokes):
each is area-sampled at its size (the pixels) and at 4x and 8x (the truth), and its exact
boundaries are written as SVG. For each scene and scale: PSNR over the whole image and over
the edge band (output pixels within 2 pixels of a true boundary), SSIM, and the 10-90% edge
rise in output pixels (bixels.quality.edge_profiles: the mean profile across straight
stretches of the true boundaries; the truth's own rise first; a halo beside the edge of
more than a tenth of the step counts into the rise), for bixels made with each
display model ("area", the default, and "paper", the paper's display; bixels.make from the
pixels and the SVG, then bixels.render, both with the box filter the pixels were formed
with) next to bilinear, bicubic and Lanczos enlargement of the same pixels. Writes
side-by-side PNGs at 8x.
Targets: bixels-area at 8x at least 6 dB above Lanczos on the edge band (and above it over
the whole image) on every scene, and an edge rise of at most 1.1 output pixels at 8x.

Then point bits (spec section 2a): the 14 x 14 "icon" scene (and the others) made with
point_bits 3 to 7 and enlarged 8x and 40x, where a point on the paper's 1/8 grid may sit
2.5 output pixels off: edge-band PSNR next to Lanczos, and the file size (ZIP) of each.
Targets: with point_bits >= 6 at least 6 dB above Lanczos at 40x on the edge band; the
default point_bits for new boundaries is 6 where 6 gains at least 2 dB over 3 at 40x and
its file grows by less than 25%.
Prints figures; asserts nothing."""

from __future__ import annotations

import argparse
import os
import tempfile

import numpy as np
from PIL import Image

import bixels
from bixels import quality, scenes

MODELS = ("area", "paper")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", default=os.path.join(tempfile.gettempdir(), "bixels-quality"))
    parser.add_argument("--scenes", nargs="*", default=["shapes", "text", "wedges", "spokes"])
    parser.add_argument("--point-bits-scenes", nargs="*", default=["icon", "shapes", "text"])
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    print("PSNR in dB (peak 1); edge band: output pixels within 2 pixels of a true boundary; "
          "rise: 10-90% edge rise in output pixels")
    print(f"{'scene':8s} {'scale':>5s} {'method':>12s} {'PSNR':>7s} {'edge PSNR':>10s} {'SSIM':>7s} {'rise':>6s}")
    shortfalls = []
    for name in args.scenes:
        scene = scenes.scene(name)
        outlines = scenes.boundaries(scene)
        pixels = scenes.render_truth(scene)
        svg = os.path.join(args.out, f"{name}.svg")
        scenes.write_svg(scene, svg)
        made = {m: bixels.make(pixels, boundaries=svg, model=m, filter="box", return_report=True)
                for m in MODELS}
        for scale in (4, 8):
            truth = scenes.render_truth(scene, scale=scale)
            band = quality.edge_band(outlines, truth.shape[:2], scale)
            profiles = quality.edge_profiles(truth, outlines, scale)
            print(f"{name:8s} {scale:5d} {'truth':>12s} {'':27s} {profiles.rise(truth):6.2f}  "
                  f"({profiles.edges} edge points)")
            results = {m: quality.enlarge(pixels, scale, m) for m in quality.BASELINES}
            for model, (img, _) in made.items():
                results[f"bixels-{model}"] = bixels.render(img, scale, filter="box")
            whole, edge, rise = {}, {}, {}
            for method, out in results.items():
                whole[method], edge[method] = quality.psnr(out, truth), quality.psnr(out, truth, band)
                rise[method] = profiles.rise(out)
                print(f"{name:8s} {scale:5d} {method:>12s} {whole[method]:7.2f} {edge[method]:10.2f} "
                      f"{quality.ssim(out, truth):7.4f} {rise[method]:6.2f}")
            if scale == 8:
                gain, overall = edge["bixels-area"] - edge["lanczos"], whole["bixels-area"] - whole["lanczos"]
                met = gain >= 6 and overall > 0 and rise["bixels-area"] <= 1.1
                print(f"{'':8s} target at 8x: bixels-area - Lanczos {gain:+.1f} dB on the edge band (>= 6), "
                      f"{overall:+.1f} dB over the image (> 0); bixels-area rise {rise['bixels-area']:.2f} px "
                      f"(<= 1.1): {'met' if met else 'MISSED'}")
                if not met:
                    shortfalls.append(name)
                strip = np.concatenate([truth, results["bilinear"], results["lanczos"],
                                        results["bixels-area"], results["bixels-paper"]], axis=1)
                Image.fromarray((np.clip(strip, 0, 1) * 255 + 0.5).astype(np.uint8)).save(
                    os.path.join(args.out, f"{name}_8x.png"))
        for model, (_, report) in made.items():
            print(f"{'':8s} make, model {model}: {report.iterations} iterations, {report.unknowns} unknowns, "
                  f"final residual {report.final_residual:.1e}, {report.seconds:.2f} s")
    print(f"side-by-side PNGs (truth | bilinear | Lanczos | bixels-area | bixels-paper) and SVGs in {args.out}")
    print("scenes short of a target at 8x: " + (", ".join(shortfalls) or "none"))
    point_bits_section(args.out, args.point_bits_scenes)


def point_bits_section(out: str, names: list[str]) -> None:
    """Edge-band PSNR at 8x and 40x, and file sizes, for every point_bits."""
    bits = range(bixels.MIN_POINT_BITS, bixels.MAX_POINT_BITS + 1)
    print(f"\npoint bits (default for new boundaries: {bixels.DEFAULT_POINT_BITS}); edge-band PSNR in dB, "
          "gain over Lanczos, file bytes (ZIP)")
    gains_40x: dict[int, list[float]] = {p: [] for p in bits}
    growth: list[float] = []
    for name in names:
        scene = scenes.scene(name)
        outlines = scenes.boundaries(scene)
        pixels = scenes.render_truth(scene)
        svg = os.path.join(out, f"{name}.svg")
        scenes.write_svg(scene, svg)
        made, size = {}, {}
        for p in bits:
            made[p] = bixels.make(pixels, boundaries=svg, filter="box", point_bits=p)
            path = os.path.join(out, f"{name}-p{p}.bxl")
            bixels.write(path, made[p], compression="zip")
            size[p] = os.path.getsize(path)
        growth.append(size[6] / size[3] - 1)
        for scale in (8, 40):
            truth = scenes.render_truth(scene, scale=scale)
            band = quality.edge_band(outlines, truth.shape[:2], scale)
            lanczos = quality.psnr(quality.enlarge(pixels, scale, "lanczos"), truth, band)
            print(f"{name:8s} {scale:3d}x lanczos {lanczos:6.2f}")
            for p in bits:
                edge = quality.psnr(bixels.render(made[p], scale, filter="box"), truth, band)
                if scale == 40:
                    gains_40x[p].append(edge - lanczos)
                print(f"{'':8s} {scale:3d}x point_bits {p}: {edge:6.2f} ({edge - lanczos:+5.2f}) {size[p]:9d} bytes")
    for p in bits:
        print(f"point_bits {p}: gain over Lanczos at 40x {min(gains_40x[p]):+.2f} dB worst, "
              f"{np.mean(gains_40x[p]):+.2f} dB mean")
    six_over_three = min(a - b for a, b in zip(gains_40x[6], gains_40x[3]))
    target = min(min(gains_40x[p]) for p in bits if p >= 6)
    print(f"target: point_bits >= 6 at 40x {target:+.2f} dB over Lanczos (>= 6): {'met' if target >= 6 else 'MISSED'}")
    print(f"default rule: point_bits 6 over 3 at 40x {six_over_three:+.2f} dB (>= 2), file growth "
          f"{max(growth):+.1%} (< 25%): {'6' if six_over_three >= 2 and max(growth) < 0.25 else '3'} "
          f"(the library's: {bixels.DEFAULT_POINT_BITS})")


if __name__ == "__main__":
    main()
