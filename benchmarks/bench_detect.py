"""Boundary detection (bixels.detect_boundaries) against ground truth, next to two anchors
run in the same benchmark on the same images:

- "half-level": the 0.5-level crossing of the bilinear interpolant of each shape's exact
  coverage (computed from the scene's true colours, which favours it), by scikit-image's
  marching squares;
- "PAE": the partial-area-effect edge locator of PyPI's subpixel-edges (Trujillo-Pino et al.
  2013) on the pixels' luma, 0 and 1 iterations.

(a) Positions: scenes of 64 x 64 area-sampled pixels (straight edges at random angles and
offsets, discs of radius 2 to 28, rotated squares, stripes 1.5 and 3 wide, T-junctions),
8-bit, also with Gaussian noise 0.01 and 0.03 and as JPEG quality 80 with 4:2:0 chroma. Per
degradation and method, pooled over the scenes, of the found boundary points 6 or more
pixels from the border: the mean, 99th percentile and largest distance from the true curves,
the mean signed distance (bias, positive into the shape) and the spread (its standard
deviation); the length of true curve farther than 0.5 px from anything found (missed) and of
found curve farther than 0.5 px from the truth (false), per 100 px of true curve.
"bixels+refine" is the detected boundaries refined against the pixels (refine_boundaries).
(b) Enlargement with the boundaries withheld: the edge-band PSNR at 4x and 8x of make with
detected boundaries (and those refined), next to Lanczos and to make with the true boundaries;
the named scenes and line art (flat colours in dark outlines); and of the scenes of (a)
degraded, against their clean truth.
(c) Refinement of given boundaries: the true boundaries of the scenes of (a) moved 0.3 px
in a random direction, their distances from the truth before and after refine_boundaries.
(d) Speed: detection, refinement and making for 1024 x 1024 RGB (shapes, and small print
everywhere), on 1 and 2 threads.
Prints figures; asserts nothing."""

from __future__ import annotations

import argparse
import io
import math
import os
import time

import numpy as np
from matplotlib.path import Path
from PIL import Image
from scipy.spatial import cKDTree

import bixels
from bixels import quality, scenes

SIZE = 64
MARGIN = 6.0  # PAE leaves 5 pixels of border out
LUMA = np.array([0.299, 0.587, 0.114])
DEGRADATIONS = ("8-bit", "noise 0.01", "noise 0.03", "JPEG 80")


def flat(colour) -> scenes.Gradient:
    return scenes.Gradient((0, 0), (1, 1), colour, colour)


def polygon_shape(points, colour) -> scenes.Shape:
    return scenes.Shape((scenes.polygon(*map(tuple, points)),), flat(colour))


def half_plane(c, angle: float, colour, far: float = 4 * SIZE) -> scenes.Shape:
    n = np.array([math.cos(angle), math.sin(angle)])
    t = np.array([-n[1], n[0]])
    return polygon_shape([c + far * t, c + far * t + far * n, c + far * n - far * t, c - far * t], colour)


def test_scenes() -> list[tuple[str, scenes.Scene]]:
    rng = np.random.default_rng(7)
    bg = flat((0.15, 0.25, 0.55))
    centre = np.array([SIZE / 2, SIZE / 2])
    out = []
    for k in range(6):
        a = rng.uniform(0, 2 * math.pi)
        c = centre + rng.uniform(-0.5, 0.5, 2)
        out.append(("line", scenes.Scene(f"line{k}", SIZE, SIZE, bg, (half_plane(c, a, (0.9, 0.8, 0.3)),))))
    for r in (2, 3, 5, 8, 13, 20, 28):
        c = centre + rng.uniform(-0.5, 0.5, 2)
        out.append(("disc", scenes.Scene(f"disc{r}", SIZE, SIZE, bg,
                                         (scenes.Shape((scenes.disk(*c, r),), flat((0.9, 0.4, 0.2))),))))
    for k in range(3):
        a = rng.uniform(0, math.pi / 2)
        u, v = 10 * np.array([math.cos(a), math.sin(a)]), 10 * np.array([-math.sin(a), math.cos(a)])
        c = centre + rng.uniform(-0.5, 0.5, 2)
        out.append(("square", scenes.Scene(f"square{k}", SIZE, SIZE, bg,
                                           (polygon_shape([c - u - v, c + u - v, c + u + v, c - u + v], (0.3, 0.85, 0.4)),))))
    for width in (1.5, 3.0):
        a = rng.uniform(0, math.pi)
        n, t = np.array([math.cos(a), math.sin(a)]), np.array([-math.sin(a), math.cos(a)])
        far = 4 * SIZE
        c = centre + rng.uniform(-0.5, 0.5, 2)
        out.append(("stripe", scenes.Scene(f"stripe{width}", SIZE, SIZE, bg, (polygon_shape(
            [c + far * t, c + far * t + width * n, c - far * t + width * n, c - far * t], (0.95, 0.9, 0.85)),))))
    for k in range(2):
        c = centre + rng.uniform(-0.5, 0.5, 2)
        a = rng.uniform(-0.3, 0.3)
        n, t = np.array([math.cos(a), math.sin(a)]), np.array([-math.sin(a), math.cos(a)])
        far = 4 * SIZE  # the right half, split across: a T where the split meets the middle line
        top = polygon_shape([c, c + far * n, c + far * n - far * t, c - far * t], (0.9, 0.3, 0.3))
        bottom = polygon_shape([c, c + far * t, c + far * t + far * n, c + far * n], (0.3, 0.8, 0.3))
        out.append(("T", scenes.Scene(f"T{k}", SIZE, SIZE, bg, (top, bottom))))
    return out


def rectangle(c, half_u: float, half_v: float, angle: float) -> np.ndarray:
    u = half_u * np.array([math.cos(angle), math.sin(angle)])
    v = half_v * np.array([-math.sin(angle), math.cos(angle)])
    c = np.asarray(c, float)
    return scenes.polygon(*map(tuple, (c - u - v, c + u - v, c + u + v, c - u + v)))


def line_art() -> scenes.Scene:
    """Flat colours in dark outlines 1.3 to 1.8 px wide (a cartoon's): each outline lies
    between its shape's colour and the ground's, and one divides two colours. Painted in
    order, every loop visible; not a named scene (those hold disjoint shapes)."""
    ink, deg = flat((0.06, 0.05, 0.08)), math.pi / 180
    shapes = []
    for (x, y, r, w), colour in (((34.3, 33.6, 21.2, 1.6), (0.95, 0.62, 0.12)), ((100.4, 98.7, 14.6, 1.3), (0.85, 0.2, 0.25))):
        shapes += [scenes.Shape((scenes.disk(x, y, r),), ink), scenes.Shape((scenes.disk(x, y, r - w),), flat(colour))]
    c, a = (94.2, 32.5), 17 * deg
    shapes += [scenes.Shape((rectangle(c, 19.0, 14.0, a),), ink),
               scenes.Shape((rectangle(c, 19.0 - 1.4, 14.0 - 1.4, a),), flat((0.2, 0.45, 0.85)))]
    # Two colours a dark line 1.5 px wide apart, in one outline.
    c, a, w = np.array([36.6, 95.3]), -8 * deg, 1.5
    along = np.array([math.cos(a), math.sin(a)])
    shapes += [scenes.Shape((rectangle(c, 24.0, 16.0, a),), ink),
               scenes.Shape((rectangle(c - (12.0 - w / 4) * along, 12.0 - 3 * w / 4, 16.0 - w, a),), flat((0.3, 0.75, 0.3))),
               scenes.Shape((rectangle(c + (12.0 - w / 4) * along, 12.0 - 3 * w / 4, 16.0 - w, a),), flat((0.95, 0.9, 0.35)))]
    return scenes.Scene("line art", 128, 128, flat((0.82, 0.88, 0.95)), tuple(shapes))


def degrade(pixels: np.ndarray, how: str, rng) -> np.ndarray:
    if how.startswith("noise"):
        pixels = pixels + rng.normal(0, float(how.split()[1]), pixels.shape)
    eight = np.round(np.clip(pixels, 0, 1) * 255).astype(np.uint8)
    if how.startswith("JPEG"):
        buffer = io.BytesIO()
        Image.fromarray(eight).save(buffer, "JPEG", quality=80, subsampling=2)  # 2: 4:2:0
        eight = np.asarray(Image.open(buffer).convert("RGB"))
    return (eight / 255).astype(np.float32)


def dense(lines, step: float = 0.02) -> np.ndarray:
    pieces = [p + np.linspace(0, 1, max(1, int(np.ceil(np.hypot(*(q - p)) / step))) + 1)[:, None] * (q - p)
              for a in lines for p, q in zip(np.asarray(a, float)[:-1], np.asarray(a, float)[1:]) if len(a) > 1]
    return np.concatenate(pieces) if pieces else np.zeros((0, 2))


def inside(p: np.ndarray) -> np.ndarray:
    return p[(p.min(1) >= MARGIN) & (p.max(1) <= SIZE - 1 - MARGIN)] if len(p) else p


def half_level(scene: scenes.Scene, pixels: np.ndarray) -> list[np.ndarray]:
    """Each shape's coverage from the true colours (least squares over the palette), then the
    0.5 level of its bilinear interpolant."""
    from skimage.measure import find_contours

    origin = np.zeros(1)
    palette = np.array([scene.background(origin, origin)[0]] + [s.colour(origin, origin)[0] for s in scene.shapes])
    d = (palette[1:] - palette[0]).T
    fractions = np.linalg.lstsq(d, (pixels - palette[0]).reshape(-1, 3).T, rcond=None)[0]
    lines = []
    for f in fractions:
        lines += [c[:, ::-1] for c in find_contours(f.reshape(pixels.shape[:2]), 0.5)]
    return lines


def pae(pixels: np.ndarray, iterations: int) -> np.ndarray:
    if not hasattr(np, "int"):
        np.int = int  # subpixel-edges 0.1.1 still uses the alias NumPy 2 removed
    from subpixel_edges import subpixel_edges

    edges = subpixel_edges((pixels @ LUMA * 255).astype(np.float64), 25, iterations, 2)
    return np.column_stack([np.ravel(edges.x), np.ravel(edges.y)])


def measure(found_points: np.ndarray, found_lines, scene: scenes.Scene):
    """Distances and signed distances of found points, missed and false length."""
    truth = dense(scenes.boundaries(scene))
    tree = cKDTree(truth)
    pts = inside(found_points)
    d, _ = tree.query(pts) if len(pts) else (np.zeros(0), None)
    inside_shape = np.zeros(len(pts), bool)
    for shape in scene.shapes:  # sign: into a shape (the centre of the T's right half)
        for loop in shape.loops:
            inside_shape |= Path(loop).contains_points(pts)
    signed = np.where(inside_shape, d, -d)
    step = 0.02
    truth_in = inside(truth)
    curve = dense(found_lines) if found_lines is not None else found_points
    if len(curve):
        near, _ = cKDTree(curve).query(truth_in)
        missed = float((near > 0.5).sum() * step)
    else:
        missed = len(truth_in) * step
    false = float((d > 0.5).sum() * (step if found_lines is not None else 1.0))
    return d, signed, missed, false, len(truth_in) * step


def positions(repeats_seed: int = 0) -> None:
    rng = np.random.default_rng(repeats_seed)
    methods = ("bixels", "bixels+refine", "half-level", "PAE 0", "PAE 1")
    print("(a) positions, px: pooled over the scenes; missed and false per 100 px of true curve")
    for how in DEGRADATIONS:
        pooled = {m: [[], [], 0.0, 0.0, 0.0] for m in methods}
        for kind, scene in test_scenes():
            pixels = degrade(scenes.render_truth(scene), how, rng)
            lines = bixels.detect_boundaries(pixels)
            refined = bixels.refine_boundaries(lines, pixels)
            found = {"bixels": (dense(lines), lines), "bixels+refine": (dense(refined), refined),
                     "half-level": (dense(hl := half_level(scene, pixels)), hl),
                     "PAE 0": (pae(pixels, 0), None), "PAE 1": (pae(pixels, 1), None)}
            for m, (points, curve) in found.items():
                d, s, missed, false, length = measure(points, curve, scene)
                acc = pooled[m]
                acc[0].append(d)
                acc[1].append(s)
                acc[2] += missed
                acc[3] += false
                acc[4] += length
        print(f"  {how}")
        print(f"    {'method':12s} {'mean':>7s} {'p99':>7s} {'max':>7s} {'bias':>7s} {'spread':>7s} {'missed':>7s} {'false':>7s}")
        for m in methods:
            d, s = np.concatenate(pooled[m][0]), np.concatenate(pooled[m][1])
            per100 = 100 / pooled[m][4]
            false = f"{pooled[m][3] * per100:7.2f}" if not m.startswith("PAE") else f"{int(pooled[m][3]):5d}pt"
            print(f"    {m:12s} {d.mean():7.4f} {np.percentile(d, 99):7.3f} {d.max():7.3f} {s.mean():+7.4f} "
                  f"{s.std():7.4f} {pooled[m][2] * per100:7.2f} {false}")
    print("  (PAE gives points, not curves: its missed length counts truth farther than 0.5 px from "
          "every point, its false count is of points)")


def enlargement(names) -> None:
    print("(b) enlargement with the boundaries withheld: edge-band PSNR, dB (peak 1)")
    print(f"    {'scene':9s} {'scale':>5s} {'Lanczos':>8s} {'detected':>9s} {'refined':>8s} {'true':>8s} "
          f"{'det-Lanczos':>12s} {'true-det':>9s}")
    for name in names:
        scene = line_art() if name == "line art" else scenes.scene(name)
        pixels = np.round(np.clip(scenes.render_truth(scene), 0, 1) * 255) / 255
        outlines = scenes.boundaries(scene)
        detected = bixels.make(pixels, boundaries="detect")
        refined = bixels.refine(detected, pixels)
        true = bixels.make(pixels, boundaries=outlines)
        for scale in (4, 8):
            truth = scenes.render_truth(scene, scale=scale)
            band = quality.edge_band(outlines, truth.shape[:2], scale)
            lz = quality.psnr(quality.enlarge(pixels, scale, "lanczos"), truth, band)
            de = quality.psnr(bixels.render(detected, scale), truth, band)
            re = quality.psnr(bixels.render(refined, scale), truth, band)
            tr = quality.psnr(bixels.render(true, scale), truth, band)
            print(f"    {name:9s} {scale:5d} {lz:8.2f} {de:9.2f} {re:8.2f} {tr:8.2f} {de - lz:+12.2f} {tr - de:+9.2f}")


def degraded_enlargement(seed: int = 0, scale: int = 8) -> None:
    """The scenes of (a), degraded, enlarged: edge-band PSNR against the clean truth, pooled
    (the mean squared error over the scenes), 6 px or more from the border."""
    rng = np.random.default_rng(seed)
    print(f"    the scenes of (a) at {scale}x, pooled:")
    print(f"    {'pixels':12s} {'Lanczos':>8s} {'detected':>9s} {'true':>8s}")
    for how in DEGRADATIONS[1:]:
        errors = {"lanczos": [], "detected": [], "true": []}
        for _, scene in test_scenes():
            pixels = degrade(scenes.render_truth(scene), how, rng)
            truth = scenes.render_truth(scene, scale=scale)
            outlines = scenes.boundaries(scene)
            band = quality.edge_band(outlines, truth.shape[:2], scale)
            m = int(MARGIN * scale)
            band[:m], band[-m:], band[:, :m], band[:, -m:] = False, False, False, False
            for name, enlarged in (("lanczos", quality.enlarge(pixels, scale, "lanczos")),
                                   ("detected", bixels.render(bixels.make(pixels, boundaries="detect"), scale)),
                                   ("true", bixels.render(bixels.make(pixels, boundaries=outlines), scale))):
                errors[name].append(float(((enlarged - truth) ** 2)[band].mean()))
        db = {name: 10 * math.log10(1 / np.mean(e)) for name, e in errors.items()}
        print(f"    {how:12s} {db['lanczos']:8.2f} {db['detected']:9.2f} {db['true']:8.2f}")


def refinement(seed: int = 1) -> None:
    rng = np.random.default_rng(seed)
    print("(c) given boundaries 0.3 px off, refined: distances from the truth, px")
    print(f"    {'pixels':12s} {'before':>7s} {'mean':>7s} {'p99':>7s} {'max':>7s} {'misfit before':>14s} {'after':>7s}")
    for how in DEGRADATIONS:
        before, after, misfit = [], [], [0.0, 0.0]
        for kind, scene in test_scenes():
            pixels = degrade(scenes.render_truth(scene), how, rng)
            a = rng.uniform(0, 2 * math.pi)
            off = [np.asarray(loop) + 0.3 * np.array([math.cos(a), math.sin(a)]) for loop in scenes.boundaries(scene)]
            refined, report = bixels.refine_boundaries(off, pixels, return_report=True)
            for lines, out in ((off, before), (refined, after)):
                out.append(measure(dense(lines), lines, scene)[0])
            misfit[0] += report.error_before
            misfit[1] += report.error_after
        b, d = np.concatenate(before), np.concatenate(after)
        n = len(test_scenes())
        print(f"    {how:12s} {b.mean():7.4f} {d.mean():7.4f} {np.percentile(d, 99):7.3f} {d.max():7.3f} "
              f"{misfit[0] / n:14.5f} {misfit[1] / n:7.5f}")


def speed() -> None:
    shapes = scenes.render_truth(scenes.scene("shapes"), scale=8)
    # Small print everywhere: the text scene tiled 8 x 8, its strokes too thin for one line
    # a block (the detector's slowest kind of picture).
    text = np.tile(scenes.render_truth(scenes.scene("text")), (8, 8, 1))
    print(f"(d) speed on 1024 x 1024 RGB; load average {os.getloadavg()[0]:.2f}")
    for name, truth in (("the shapes scene at 8x", shapes), ("the text scene tiled 8 x 8", text)):
        pixels = (np.round(np.clip(truth, 0, 1) * 255) / 255).astype(np.float32)
        print(f"    {name}")
        for threads in (1, 2):
            t0 = time.perf_counter()
            lines = bixels.detect_boundaries(pixels, threads=threads)
            t1 = time.perf_counter()
            bixels.make(pixels, boundaries=lines, threads=threads)
            t2 = time.perf_counter()
            bixels.refine_boundaries(lines, pixels, threads=threads)
            t3 = time.perf_counter()
            print(f"      {threads} thread(s): detection {t1 - t0:.2f} s, making {t2 - t1:.2f} s, "
                  f"together {t2 - t0:.2f} s ({len(lines)} polylines); refinement {t3 - t2:.2f} s")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--scenes", nargs="*", default=["shapes", "text", "wedges", "demo", "line art"])
    args = parser.parse_args()
    positions()
    enlargement(args.scenes)
    degraded_enlargement()
    refinement()
    speed()


if __name__ == "__main__":
    main()
