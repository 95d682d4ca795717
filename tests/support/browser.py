"""A real headless Chromium for the viewer's tests (Debian's chromium, software WebGL2
through SwiftShader), driven by Playwright, and helpers to compare its pictures with
bixels.render."""

from __future__ import annotations

import io
import shutil

import numpy as np
from PIL import Image

CHROMIUM_FLAGS = ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader"]


def chromium_path() -> str:
    path = shutil.which("chromium") or shutil.which("chromium-browser")
    if path is None:
        raise RuntimeError("the viewer's tests need Chromium: apt-get install chromium "
                           "(scripts/setup.sh installs it)")
    return path


def launch(playwright, extra_flags: tuple[str, ...] = ()):
    return playwright.chromium.launch(executable_path=chromium_path(), args=CHROMIUM_FLAGS + list(extra_flags))


def open_view(page, url: str, timeout: float = 120_000) -> None:
    """Loads the page (or sets its fragment) and waits until it has drawn that view, with the
    text overlays hidden so that screenshots show the canvas only."""
    page.goto(url)
    wait_drawn(page, timeout)


def wait_drawn(page, timeout: float = 120_000) -> None:
    page.wait_for_function("window.bixelsView && (bixelsView.error || "
                           "(bixelsView.frames > 0 && bixelsView.drawnHash === location.hash))",
                           timeout=timeout)
    error = page.evaluate("bixelsView.error")
    if error:
        raise AssertionError(f"the page failed: {error}")
    page.add_style_tag(content="#hud, #help { display: none !important; }")
    # Two animation frames: the drawn frame has reached the screen.
    page.evaluate("new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")


def screenshot(page) -> np.ndarray:
    """The page as (H, W, 3) uint8."""
    return np.asarray(Image.open(io.BytesIO(page.screenshot())).convert("RGB"))


def view_fragment(zoom: float, ox: int, oy: int, canvas: tuple[int, int], **extra) -> str:
    """The fragment whose screen pixel (u, v) shows render output pixel (u + ox, v + oy) at
    scale zoom: #x=X&y=Y puts X at the canvas centre, so that (u + 0.5 - W/2)/zoom + X =
    (u + ox + 0.5)/zoom - 0.5."""
    w, h = canvas
    x = (ox + w / 2) / zoom - 0.5
    y = (oy + h / 2) / zoom - 0.5
    text = f"x={x!r}&y={y!r}&zoom={zoom!r}"
    for k, v in extra.items():
        text += f"&{k}={v}"
    return text
