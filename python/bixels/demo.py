"""``bixels demo``: the main job on the bundled example scene.

The scene (shapes with gradients, a word from font outlines, a thin acute wedge) is
area-sampled into pixels with its exact boundaries; bixels are made from the two under the
default display model "area" (and, for comparison, the paper's model "paper"), enlarged 8x
and compared with bilinear and bicubic enlargement of the same pixels and with the truth
rendered at 8x: edge-band PSNR and the 10-90% edge rise (bixels.quality).
"""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np

import bixels

from . import quality, scenes

SCALE = 8
# Scored against the truth; the comparison picture shows all but bixels-paper (the bixels
# made and displayed with model="paper").
METHODS = ("bixels", "bixels-paper", "bilinear", "bicubic")
PICTURED = ("bixels", "bilinear", "bicubic")


def labelled_row(panels: dict[str, np.ndarray]) -> np.ndarray:
    """The panels side by side, each with its name written above it."""
    from PIL import Image, ImageDraw

    h, w = next(iter(panels.values())).shape[:2]
    label_h, gap = 22, 6
    canvas = Image.new("RGB", (len(panels) * (w + gap) - gap, h + label_h), "white")
    draw = ImageDraw.Draw(canvas)
    for k, (name, pixels) in enumerate(panels.items()):
        rgb = (np.clip(pixels, 0, 1) * 255 + 0.5).astype(np.uint8)
        canvas.paste(Image.fromarray(rgb), (k * (w + gap), label_h))
        draw.text((k * (w + gap) + 4, 4), name, fill="black")
    return np.asarray(canvas).astype(np.float32) / 255


def through_oiiotool(bxl: Path, out: Path) -> np.ndarray | None:
    """The same enlargement read back through OpenImageIO with the bixel plugin, or None
    when oiiotool is not installed."""
    tool = shutil.which("oiiotool")
    if tool is None:
        return None
    plugins = bixels.plugin_path()
    env = {**os.environ, "OIIO_LIBRARY_PATH": plugins, "OPENIMAGEIO_PLUGIN_PATH": plugins}
    done = subprocess.run([tool, "--iconfig", "bixel:scale", str(SCALE), str(bxl), "-d", "float",
                           "-o", str(out)], capture_output=True, text=True, env=env)
    if done.returncode != 0:
        raise bixels.BixelsError(f"oiiotool could not read '{bxl}': {done.stderr.strip()}")
    return bixels.read_pixels(out)


def run_demo(folder: Path, quiet: bool = False) -> dict[str, float]:
    """Writes the demo's files into folder; returns the edge-band PSNR of each method."""
    def say(text: str) -> None:
        if not quiet:
            print(text)

    folder.mkdir(parents=True, exist_ok=True)
    scene = scenes.scene("demo")
    outlines = scenes.boundaries(scene)
    pixels = scenes.render_truth(scene)
    truth = scenes.render_truth(scene, scale=SCALE)
    svg_in = folder / "demo-boundaries.svg"
    scenes.write_svg(scene, svg_in)
    bixels.write_pixels(folder / "demo-pixels.png", pixels)

    raster = bixels.rasterize(str(svg_in), scene.width, scene.height)
    img, report = bixels.make(pixels, boundaries=raster, return_report=True)
    bxl = folder / "demo.bxl"
    bixels.write(bxl, img)
    say(f"made {scene.width}x{scene.height} bixels: {raster.report.tiles_used} boundary points, "
        f"final residual {report.final_residual:.2g}")

    paper = bixels.make(pixels, boundaries=raster, model="paper")
    enlarged = {"bixels": bixels.render(img, SCALE), "bixels-paper": bixels.render(paper, SCALE),
                **{m: quality.enlarge(pixels, SCALE, m) for m in ("bilinear", "bicubic")}}
    comparison = folder / "demo-comparison.png"
    bixels.write_pixels(comparison, labelled_row({"truth": truth, **{
        f"{m} {SCALE}x": enlarged[m] for m in PICTURED}}))
    overlay = folder / "demo-overlay.png"
    bixels.overlay(img, overlay, scale=SCALE)
    svg_out = folder / "demo-extracted.svg"
    bixels.boundaries_to_svg(img, svg_out)

    band = quality.edge_band(outlines, truth.shape[:2], SCALE)
    scores = {m: quality.psnr(enlarged[m], truth, band) for m in METHODS}
    profiles = quality.edge_profiles(truth, outlines, SCALE)
    written = [svg_in, folder / "demo-pixels.png", bxl, comparison, overlay, svg_out]
    oiio = through_oiiotool(bxl, folder / "demo-oiiotool-8x.exr")
    if oiio is not None:
        written.append(folder / "demo-oiiotool-8x.exr")
        difference = float(np.abs(oiio - enlarged["bixels"]).max())
        say(f"oiiotool --iconfig bixel:scale {SCALE} read it back: largest difference from "
            f"bixels.render {difference:.2g}")
    say("wrote:\n" + "\n".join(f"  {p}" for p in written))
    say(f"edge-band PSNR against the truth at {SCALE}x (pixels within "
        f"{quality.EDGE_BAND_RADIUS:g} px of a boundary):")
    for m in METHODS:
        say(f"  {m:12s} {scores[m]:6.2f} dB")
    say(f"10-90% edge rise at {SCALE}x in output pixels, across {profiles.edges} points on straight "
        f"stretches of the boundaries (the truth: {profiles.rise(truth):.2f} px):")
    for m in METHODS:
        say(f"  {m:12s} {profiles.rise(enlarged[m]):6.2f} px")
    return scores
