"""Anti-aliased display speed: a 512 x 512 RGB bixel image with boundaries in about 15% of
its tiles rendered at 8x, in output megapixels per second on 1 and 2 threads, next to plain
bilinear resizes of the same samples to the same size in the same run: bixels.render of the
image without its boundaries (the C++ bilinear path), numpy, and `oiiotool --resize` with
its triangle (bilinear) filter when oiiotool is installed (its own --runstats time for the
resize). Target: within 3x of bilinear, single-threaded. Then the same render under the
two display models, "area" (the default: the bixel image averaged over each output pixel)
and "paper" (the bilinear part at the pixel centre), on one thread. Target: area at most
1.2x the paper model's time.
Prints figures; asserts nothing."""

from __future__ import annotations

import argparse
import os

import numpy as np

import bixels
from timing import best_of, oiiotool_seconds
from disk_scenes import boundary_tile_share, disk_scene



def numpy_bilinear_resize(samples: np.ndarray, scale: float) -> np.ndarray:
    """Bilinear at the output pixel centres (u + 0.5) / s - 0.5, clamped to the samples."""
    h, w = samples.shape[:2]
    def axis(n_in, n_out):
        p = np.clip((np.arange(n_out) + 0.5) / scale - 0.5, 0, n_in - 1)
        i0 = np.minimum(p.astype(np.int64), n_in - 2)
        return i0, (p - i0).astype(np.float32)
    x0, fx = axis(w, int(np.floor(w * scale + 0.5)))
    y0, fy = axis(h, int(np.floor(h * scale + 0.5)))
    rows = samples[y0] * (1 - fy)[:, None, None] + samples[y0 + 1] * fy[:, None, None]
    return rows[:, x0] * (1 - fx)[None, :, None] + rows[:, x0 + 1] * fx[None, :, None]


def scene_with_share(size: int, share: float) -> bixels.BixelImage:
    """scenes.disk_scene, asking again until the share of boundary tiles is within 1.5%."""
    asked = share
    for _ in range(6):
        img = disk_scene(size, 3, asked)
        got = boundary_tile_share(img)
        if abs(got - share) <= 0.015:
            break
        asked *= share / got
    return img


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--size", type=int, default=512)
    parser.add_argument("--scale", type=float, default=8.0)
    parser.add_argument("--share", type=float, default=0.15, help="share of tiles with boundaries")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()

    img = scene_with_share(args.size, args.share)
    plain = bixels.BixelImage(img.samples.copy())
    out = bixels.render(img, args.scale, threads=1)
    h, w = out.shape[:2]
    mp = w * h / 1e6
    print(f"{args.size} x {args.size} RGB, boundaries in {100 * boundary_tile_share(img):.1f}% of tiles, "
          f"rendered at {args.scale:g}x to {w} x {h} ({mp:.1f} MP), supersample 4, box filter, model {img.model}")
    print(f"cores: {os.cpu_count()}; load average {os.getloadavg()[0]:.2f} (other work slows every figure)")

    rows = []
    for threads in (1, 2):
        t_bix = best_of(args.repeats, lambda: bixels.render(img, args.scale, threads=threads))
        t_bil = best_of(args.repeats, lambda: bixels.render(plain, args.scale, threads=threads))
        rows.append((f"bixels.render, antialiased, {threads} thread(s)", t_bix))
        rows.append((f"bilinear: bixels.render without boundaries, {threads} thread(s)", t_bil))
    t_np = best_of(args.repeats, lambda: numpy_bilinear_resize(img.samples, args.scale))
    rows.append(("bilinear: numpy, 1 thread", t_np))
    for threads in (1, 2):
        t_oiio = oiiotool_seconds(img.samples, ["--resize:filter=triangle", f"{w}x{h}"], "resize", threads)
        rows.append((f"bilinear: oiiotool --resize:filter=triangle, {threads} thread(s)", t_oiio))
    for name, seconds in rows:
        if seconds is None:
            print(f"  {name:72s}  (oiiotool not found or gave no --runstats)")
        else:
            print(f"  {name:72s} {seconds * 1e3:8.1f} ms  {mp / seconds:7.1f} MP/s")
    t = dict(rows)
    ratio = t["bixels.render, antialiased, 1 thread(s)"] / t["bilinear: bixels.render without boundaries, 1 thread(s)"]
    print(f"single-threaded: bixels take {ratio:.2f}x the C++ bilinear time "
          f"and {t['bixels.render, antialiased, 1 thread(s)'] / t_np:.2f}x numpy's (target: within 3x)")

    models = {m: best_of(args.repeats, lambda: bixels.render(img, args.scale, model=m, threads=1))
              for m in ("area", "paper")}
    for m, seconds in models.items():
        print(f"  {'bixels.render, model ' + m + ', 1 thread':72s} {seconds * 1e3:8.1f} ms  {mp / seconds:7.1f} MP/s")
    print(f"model area / model paper time, 1 thread: {models['area'] / models['paper']:.2f}x (target <= 1.2x)")


if __name__ == "__main__":
    main()
