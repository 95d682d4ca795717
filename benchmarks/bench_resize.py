"""Bixel-to-bixel resizing (bixels.resize): speed and quality.

Speed: a 1024 x 1024 RGB bixel image with boundaries in about 15% of its tiles resized by
2 and by 0.5, in seconds on 1 and 2 threads, next to resampling plain pixels of the same
size in the same run: scipy.ndimage.zoom (order 1, bilinear), PIL (bilinear enlarging, box
reducing) and `oiiotool --resize` (triangle filter; its own --runstats time).

Quality, on bixels.scenes' vector scenes (area-sampled pixels as samples, exact boundaries
rasterised): PSNR of render(resize(img, 2), 4) against render(img, 8); the share of codes
that enlarging by 2 and reducing by 2 brings back (all tiles, and the cut sides and points
of the tiles holding a boundary); the rasteriser's largest deviation (max_distance, in new
samples) at 1.1x; and reducing by 2 against plain area averaging of the rendered image
(16 x 16 blocks of render(img, 8, box)): PSNR against the scene's exact area samples at
the reduced size, and once both are enlarged 4x again (bixels.render of the reduced bixels
against Lanczos of the area-averaged pixels) against the exact samples at 2x, whole image
and edge band. Prints figures; asserts nothing."""

from __future__ import annotations

import argparse
import os

import numpy as np
import scipy.ndimage
from PIL import Image

import bixels
from bixels import quality, scenes
from bench_render import scene_with_share
from timing import best_of, oiiotool_seconds

SCENES = ("shapes", "text", "wedges", "spokes")


def scene_image(name: str) -> bixels.BixelImage:
    scene = scenes.scene(name)
    r = bixels.rasterize(scenes.boundaries(scene), scene.width, scene.height)
    return bixels.BixelImage(scenes.render_truth(scene), r.codes, point_bits=r.point_bits)


def cut_sides(img: bixels.BixelImage) -> np.ndarray:
    f = bixels.decode_codes(img.codes, img.point_bits)
    h, v = ~f["h_intact"], ~f["v_intact"]
    h[:, -1] = False
    v[-1, :] = False
    return h[:-1, :-1] | h[1:, :-1] << 1 | v[:-1, :-1] << 2 | v[:-1, 1:] << 3


def point_index(img: bixels.BixelImage) -> np.ndarray:
    """Each tile's boundary point as one number (i, j)."""
    f = bixels.decode_codes(img.codes[:-1, :-1], img.point_bits)
    return f["i"] << img.point_bits | f["j"]


def agreement(a: bixels.BixelImage, b: bixels.BixelImage) -> tuple[float, float, float]:
    """Shares of equal canonical codes over all tiles, and of equal cut sides and equal
    codes over the tiles holding a boundary in either."""
    sa, sb = cut_sides(a), cut_sides(b)
    pa = np.where(sa > 0, point_index(a), 0)
    pb = np.where(sb > 0, point_index(b), 0)
    same = (sa == sb) & (pa == pb)
    boundary = (sa > 0) | (sb > 0)
    return float(same.mean()), float((sa == sb)[boundary].mean()), float(same[boundary].mean())


def pil_resize(samples: np.ndarray, size: tuple[int, int], reduce: bool) -> list[np.ndarray]:
    method = Image.Resampling.BOX if reduce else Image.Resampling.BILINEAR
    return [np.asarray(Image.fromarray(samples[..., c]).resize(size, method)) for c in range(samples.shape[2])]


def speed(args) -> None:
    img = scene_with_share(args.size, 0.15)
    pixels = np.ascontiguousarray(img.samples)
    n = args.size
    print(f"speed: {n} x {n} RGB bixel image, boundaries in {100 * np.mean(cut_sides(img) > 0):.1f}% "
          f"of tiles; cores: {os.cpu_count()}, load average {os.getloadavg()[0]:.2f}")
    for scale in (2.0, 0.5):
        m = round(n * scale)
        rows = [(f"bixels.resize, {t} thread(s)", best_of(args.repeats, lambda t=t: bixels.resize(img, scale, threads=t)))
                for t in (1, 2)]
        rows.append(("scipy.ndimage.zoom order=1 (pixels), 1 thread",
                     best_of(args.repeats, lambda: scipy.ndimage.zoom(pixels, (scale, scale, 1), order=1,
                                                                     grid_mode=True, mode="nearest"))))
        rows.append((f"PIL {'box' if scale < 1 else 'bilinear'} (pixels), 1 thread",
                     best_of(args.repeats, lambda: pil_resize(pixels, (m, m), scale < 1))))
        for t in (1, 2):
            rows.append((f"oiiotool --resize:filter=triangle (pixels), {t} thread(s)",
                         oiiotool_seconds(pixels, ["--resize:filter=triangle", f"{m}x{m}"], "resize", t)))
        _, report = bixels.resize(img, scale, return_report=True)
        print(f"  by {scale:g} to {m} x {m}: {report!r}")
        for name, seconds in rows:
            print(f"    {name:60s} " + ("(not available)" if seconds is None else f"{seconds:8.3f} s"))


def quality_figures() -> None:
    print("quality, per scene (128 x 128):")
    print(f"  {'scene':8s} {'PSNR 2x.4 vs 8x':>16s} {'codes back':>10s} {'cuts back':>10s} {'points back':>11s} "
          f"{'1.1x dev':>9s}")
    for name in SCENES:
        img = scene_image(name)
        psnr = quality.psnr(bixels.render(bixels.resize(img, 2), 4), bixels.render(img, 8))
        every, cuts, points = agreement(img, bixels.resize(bixels.resize(img, 2), 0.5))
        _, small = bixels.resize(img, 1.1, return_report=True)
        print(f"  {name:8s} {psnr:13.2f} dB {100 * every:9.2f}% {100 * cuts:9.2f}% {100 * points:10.2f}% "
              f"{small.raster.max_distance:9.3f}")
    print("reducing by 2: region-aware bixels vs area average of render(img, 8, box); PSNR in dB against")
    print("the exact area samples at 0.5x, and enlarged 4x again (bixels.render of the reduced bixels,")
    print("Lanczos of the area-averaged pixels) against the exact samples at 2x, whole and edge band:")
    print(f"  {'scene':8s} {'at 0.5x bixels':>14s} {'area avg':>9s} {'4x bixels':>10s} {'4x Lanczos':>11s} "
          f"{'edge bixels':>12s} {'edge Lanczos':>13s}  report")
    for name in SCENES:
        scene = scenes.scene(name)
        img = scene_image(name)
        reduced, report = bixels.resize(img, 0.5, return_report=True)
        rendered = bixels.render(img, 8, filter="box")
        h, w = reduced.height, reduced.width
        area = rendered.reshape(h, 16, w, 16, -1).mean(axis=(1, 3))
        truth_half = scenes.render_truth(scene, scale=0.5)
        truth_2x = scenes.render_truth(scene, scale=2)
        band = quality.edge_band(scenes.boundaries(scene), truth_2x.shape[:2], 2)
        bix_4x = bixels.render(reduced, 4, filter="box")
        lanczos_4x = quality.enlarge(area, 4, "lanczos")
        print(f"  {name:8s} {quality.psnr(bixels.render(reduced, 1, filter='box'), truth_half):14.2f} "
              f"{quality.psnr(area, truth_half):9.2f} {quality.psnr(bix_4x, truth_2x):10.2f} "
              f"{quality.psnr(lanczos_4x, truth_2x):11.2f} {quality.psnr(bix_4x, truth_2x, band):12.2f} "
              f"{quality.psnr(lanczos_4x, truth_2x, band):13.2f}  merged {report.merged_points}, "
              f"dropped islands {report.dropped_regions}, region-limited {report.region_limited_samples}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--size", type=int, default=1024)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    speed(args)
    quality_figures()


if __name__ == "__main__":
    main()
