"""The viewer (bixels view) in headless Chromium with software WebGL2 (SwiftShader, so a
floor, not what a GPU gives): frames per second for a 2048 x 2048 RGB image with
boundaries in 15% of its tiles on a 1280 x 720 canvas at zoom 1, 8 and 40, next to two
baselines measured in the same run: the same samples without boundaries in the same page
(what the boundaries cost the shader) and bixels.render of the same view on the CPU on 2
threads (what the GPU page replaces). Then the time from `bixels view` to the first picture:
until the server prints its address (reading the file, making the tables), and until an
already open browser has drawn the page. --screenshot PATH also writes a picture of the
viewer on the bundled demo scene (the README's). Prints figures; asserts nothing."""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from playwright.sync_api import sync_playwright

import bixels
from bixels import view
from bench_render import scene_with_share
from disk_scenes import boundary_tile_share
from timing import best_of

sys.path.insert(0, str(Path(__file__).parents[1] / "tests"))
from support.browser import launch, open_view  # noqa: E402

CANVAS = (1280, 720)


def fragment(img: bixels.BixelImage, zoom: float) -> str:
    return f"x={img.width / 3:.3f}&y={img.height / 3:.3f}&zoom={zoom}"


def page_fps(page, url: str, img: bixels.BixelImage, zoom: float, frames: int) -> float:
    open_view(page, url + "#" + fragment(img, zoom), timeout=600_000)
    page.evaluate("bixelsView.benchmark(2)")  # warm up
    return page.evaluate(f"bixelsView.benchmark({frames})")


def cpu_render_seconds(img: bixels.BixelImage, zoom: float) -> float:
    # The render pixels the view shows (spec section 1 and the page's fragment).
    cx, cy = img.width / 3, img.height / 3
    x0 = round((cx + 0.5) * zoom - CANVAS[0] / 2)
    y0 = round((cy + 0.5) * zoom - CANVAS[1] / 2)
    w, h = bixels._core.render_size(img, zoom)
    roi = (max(x0, 0), max(y0, 0), min(x0 + CANVAS[0], w), min(y0 + CANVAS[1], h))  # smaller images
    return best_of(2, lambda: bixels.render(img, zoom, roi=roi, threads=2))


def startup(path: Path, browser) -> tuple[float, float]:
    """Seconds from starting `bixels view` to its address, and to the first picture."""
    page = browser.new_page(viewport={"width": CANVAS[0], "height": CANVAS[1]})
    start = time.perf_counter()
    proc = subprocess.Popen([sys.executable, "-m", "bixels", "view", str(path), "--no-browser"],
                            stdout=subprocess.PIPE, text=True)
    try:
        line = proc.stdout.readline()
        ready = time.perf_counter() - start
        url = line.split(" at ")[1].split(" ")[0]
        page.goto(url)
        page.wait_for_function("window.bixelsView && bixelsView.frames > 0", timeout=600_000)
        first = time.perf_counter() - start
    finally:
        proc.terminate()
        proc.wait()
        page.close()
    return ready, first


def screenshot(browser, path: str) -> None:
    from bixels import demo

    with tempfile.TemporaryDirectory() as d:
        demo.run_demo(Path(d), quiet=True)
        bxl = next(Path(d).glob("*.bxl"))
        img = bixels.read(bxl)
        page_path = Path(d) / "page.html"
        view.export_page(img, bxl.name, str(page_path))
        page = browser.new_page(viewport={"width": 960, "height": 540})
        # The disc on the split: plain bilinear on its left half, bixels on its right.
        page.goto(page_path.as_uri() + "#x=21&y=21.5&zoom=14&split=1")
        page.wait_for_function("window.bixelsView && bixelsView.frames > 0", timeout=600_000)
        page.mouse.move(700, 300)
        page.wait_for_timeout(200)
        page.screenshot(path=path)
        page.close()
    print(f"wrote {path}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--size", type=int, default=2048)
    parser.add_argument("--frames", type=int, default=5)
    parser.add_argument("--screenshot", metavar="PATH", help="also write the README's picture of the viewer")
    args = parser.parse_args()

    img = scene_with_share(args.size, 0.15)
    plain = bixels.BixelImage(img.samples.copy())
    print(f"{args.size} x {args.size} RGB, boundaries in {100 * boundary_tile_share(img):.1f}% of tiles; "
          f"canvas {CANVAS[0]} x {CANVAS[1]}; Chromium with SwiftShader (software WebGL2)")
    print(f"cores: {os.cpu_count()}; load average {os.getloadavg()[0]:.2f} (other work slows every figure)")
    with tempfile.TemporaryDirectory() as d, sync_playwright() as p:
        browser = launch(p)
        pages = {}
        for name, image in (("bixels", img), ("plain", plain)):
            path = Path(d) / f"{name}.html"
            view.export_page(image, name, str(path))
            pages[name] = path.as_uri()
        page = browser.new_page(viewport={"width": CANVAS[0], "height": CANVAS[1]})
        print(f"{'zoom':>6s} {'page fps':>9s} {'no boundaries':>14s} {'ratio':>6s} {'CPU render fps':>15s} {'page / CPU':>10s}")
        for zoom in (1, 8, 40):
            fps = page_fps(page, pages["bixels"], img, zoom, args.frames)
            base = page_fps(page, pages["plain"], plain, zoom, args.frames)
            cpu = 1 / cpu_render_seconds(img, zoom)
            print(f"{zoom:6g} {fps:9.2f} {base:14.2f} {fps / base:6.2f} {cpu:15.2f} {fps / cpu:10.2f}")
        page.close()
        bxl = Path(d) / "image.bxl"
        bixels.write(bxl, img)
        ready, first = startup(bxl, browser)
        print(f"bixels view to its address: {ready:.2f} s; to the first picture in an open browser: {first:.2f} s")
        if args.screenshot:
            screenshot(browser, args.screenshot)
        browser.close()


if __name__ == "__main__":
    main()
