"""Pictures for the docs: boundary detection on real photographs and graphics.

For five of scikit-image's bundled data images (camera, coins, text, horse, astronaut) this
takes a small crop with interesting edges (the table CROPS below), enlarges it three ways
and writes the panels side by side, captioned, to OUT/photos-<name>.png:

1. Lanczos (bixels.quality.enlarge: Pillow's 3-lobe Lanczos per channel in 32-bit float);
2. bixels: bixels.make(pixels, boundaries="detect"), then bixels.render at the same scale;
3. the boundaries bixels.detect_boundaries finds in the crop (the same ones make used),
   drawn in red (green on the astronaut) on a nearest-neighbour enlargement, so that each
   line can be checked against the pixels it runs through.

Pixel values are used as they are stored (8-bit display values scaled to [0, 1]), as
`bixels make in.png` reads them. The horse is a binary silhouette, so it is area-averaged
4 x 4 first, which gives it anti-aliased edges (17 levels) like a rendered graphic.
Prints, per image, the detection time (best of 3) and the number of polylines found.

Run from the repository root (scikit-image and Pillow needed):

    python benchmarks/docs_photos.py [--out docs]
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time

import numpy as np
from PIL import Image, ImageDraw, ImageFont

import bixels
from bixels import quality

GAP = 6
CAPTION = 20

# name: (x0, y0, crop size, scale, why this crop). Coordinates are in the image as loaded
# (for the horse, after its 4 x 4 area average). Panels are crop size * scale a side, 384
# output pixels (352 for the astronaut, whose colour panels compress least), so that each
# PNG stays under about 400 KB.
CROPS = {
    "camera": (236, 112, 96, 4,
               "the camera and the man's face and hair against the pale sky: hard, "
               "high-contrast edges next to soft ones"),
    "coins": (300, 140, 64, 6,
              "the big coin on the right: a curved rim on the dark background, relief inside"),
    "text": (196, 48, 96, 4,
             "pen strokes, thick and faint, and two ruled lines on textured, unevenly lit "
             "paper"),
    "horse": (36, 0, 64, 6,
              "head, ears and neck: smooth curves and sharp corners of a clean silhouette"),
    "astronaut": (133, 341, 88, 4,
                  "the mission patch on the orange suit: a purple disc in a thin magenta "
                  "ring, white lettering, flags and the shuttle: the photo's sharpest "
                  "colour edges"),
}
# The boundaries' colour in the third panel: red, except on the astronaut's orange and purple.
LINE_COLOURS = {"astronaut": (0, 255, 0)}


def load(name: str) -> np.ndarray:
    """The data image as float32 (H, W, C) in [0, 1]."""
    import skimage.data

    image = getattr(skimage.data, name)()
    if image.dtype == bool:  # the horse: average 4 x 4 blocks, for anti-aliased edges
        f = 4
        h, w = image.shape[0] // f * f, image.shape[1] // f * f
        image = image[:h, :w].astype(np.float32).reshape(h // f, f, w // f, f).mean(axis=(1, 3))
    else:
        image = image.astype(np.float32) / 255.0
    if image.ndim == 2:
        image = image[:, :, None]
    return np.ascontiguousarray(image, dtype=np.float32)


def to_rgb8(values: np.ndarray) -> np.ndarray:
    values = np.clip(np.nan_to_num(values), 0.0, 1.0)
    if values.shape[2] == 1:
        values = np.repeat(values, 3, axis=2)
    return (values[:, :, :3] * 255 + 0.5).astype(np.uint8)


def draw_boundaries(picture: Image.Image, polylines, scale: int, colour) -> None:
    """Draws sample-coordinate polylines on an enlargement: sample point (x, y) is output
    pixel ((x + 0.5) * scale - 0.5, ...), the spec's pixel convention, and PIL puts integer
    coordinates at pixel centres."""
    draw = ImageDraw.Draw(picture)
    for line in polylines:
        points = [((x + 0.5) * scale - 0.5, (y + 0.5) * scale - 0.5) for x, y in np.asarray(line)]
        draw.line(points, fill=colour, width=1)


def side_by_side(panels, captions, title: str) -> Image.Image:
    try:
        font = ImageFont.load_default(size=13)  # Pillow >= 10.1 with FreeType
    except (TypeError, OSError):
        font = ImageFont.load_default()
    size = panels[0].shape[0]
    width = len(panels) * size + (len(panels) - 1) * GAP
    sheet = Image.new("RGB", (width, size + 2 * CAPTION), (255, 255, 255))
    draw = ImageDraw.Draw(sheet)
    draw.text((2, 3), title, fill=(0, 0, 0), font=font)
    for k, (panel, caption) in enumerate(zip(panels, captions)):
        x = k * (size + GAP)
        sheet.paste(Image.fromarray(panel), (x, CAPTION))
        draw.text((x + 2, CAPTION + size + 3), caption, fill=(0, 0, 0), font=font)
    return sheet


def save_png(picture: Image.Image, path: str) -> None:
    """Writes through a temporary file in the same folder, then renames it into place."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(suffix=".png", dir=folder)
    try:
        with os.fdopen(fd, "wb") as f:
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes it 0600; a docs picture is for all
            picture.save(f, format="PNG", optimize=True)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def best_time(fn, repeats: int = 3):
    best, result = float("inf"), None
    for _ in range(repeats):
        start = time.perf_counter()
        result = fn()
        best = min(best, time.perf_counter() - start)
    return best, result


def picture(name: str, out: str) -> None:
    x0, y0, size, scale, _why = CROPS[name]
    image = load(name)
    pixels = np.ascontiguousarray(image[y0:y0 + size, x0:x0 + size])
    assert pixels.shape[:2] == (size, size), (name, pixels.shape)

    seconds, (polylines, report) = best_time(
        lambda: bixels.detect_boundaries(pixels, return_report=True))
    start = time.perf_counter()
    img = bixels.make(pixels, boundaries=polylines)  # what boundaries="detect" does
    made = time.perf_counter() - start
    big = bixels.render(img, scale=scale)
    lanczos = quality.enlarge(pixels, scale, "lanczos")

    nearest = Image.fromarray(to_rgb8(np.repeat(np.repeat(pixels, scale, 0), scale, 1)))
    draw_boundaries(nearest, polylines, scale, LINE_COLOURS.get(name, (255, 0, 0)))

    panels = [to_rgb8(lanczos), to_rgb8(big), np.asarray(nearest)]
    captions = [f"Lanczos {scale}x", f"bixels {scale}x, boundaries detected",
                f"detected boundaries ({len(polylines)}) on nearest {scale}x"]
    title = f"skimage.data.{name}(), {size} x {size} px from ({x0}, {y0})"
    if name == "horse":
        title = f"skimage.data.horse() averaged 4 x 4, {size} x {size} px from ({x0}, {y0})"
    path = os.path.join(out, f"photos-{name}.png")
    save_png(side_by_side(panels, captions, title), path)
    print(f"{name:10s} {size}x{size} at {scale}x: detection {seconds * 1000:7.1f} ms, "
          f"{len(polylines):3d} polylines, {report['junctions']} junctions, "
          f"{report['edge_pixels']} edge pixels, noise {report['noise']:.4f}; "
          f"make {made * 1000:.0f} ms; {os.path.getsize(path) // 1024} KB -> {path}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", default="docs",
                        help="folder for photos-<name>.png (default docs/)")
    parser.add_argument("--only", nargs="*", choices=sorted(CROPS), help="just these images")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    for name in args.only or CROPS:
        picture(name, args.out)


if __name__ == "__main__":
    main()
