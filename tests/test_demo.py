"""bixels demo: the main job runs end to end and writes what it says."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np

import bixels
from bixels import demo, scenes


def test_demo_writes_its_files_and_scores(tmp_path: Path):
    env = {**os.environ, "PYTHONPATH": str(Path(bixels.__file__).parents[1])}
    done = subprocess.run([sys.executable, "-m", "bixels", "demo", "-o", str(tmp_path / "out")],
                          capture_output=True, text=True, env=env, timeout=600)
    assert done.returncode == 0, done.stderr
    out = tmp_path / "out"
    for name in ("demo.bxl", "demo-comparison.png", "demo-overlay.png", "demo-extracted.svg",
                 "demo-boundaries.svg", "demo-pixels.png"):
        assert (out / name).is_file(), name
        assert str(out / name) in done.stdout

    scene = scenes.scene("demo")
    img = bixels.read(out / "demo.bxl")
    assert (img.width, img.height) == (scene.width, scene.height) and img.has_boundaries()
    # Four labelled panels (truth, bixels, bilinear, bicubic) of the 8x enlargement.
    panel_w, panel_h = scene.width * demo.SCALE, scene.height * demo.SCALE
    assert bixels.read_pixels(out / "demo-comparison.png").shape == (panel_h + 22, 4 * panel_w + 3 * 6, 3)
    assert bixels.read_pixels(out / "demo-overlay.png").shape == (panel_h, panel_w, 3)
    # The extracted boundaries rasterise back to the same codes.
    np.testing.assert_array_equal(
        bixels.rasterize(str(out / "demo-extracted.svg"), img.width, img.height).codes, img.codes)

    scores = {line.split()[0]: float(line.split()[1]) for line in done.stdout.splitlines()
              if line.strip().endswith(" dB")}
    assert set(scores) == set(demo.METHODS)
    assert scores["bixels"] > scores["bicubic"] > 0 and scores["bixels"] > scores["bilinear"]
    if (out / "demo-oiiotool-8x.exr").exists():
        np.testing.assert_allclose(bixels.read_pixels(out / "demo-oiiotool-8x.exr"),
                                   bixels.render(img, demo.SCALE), atol=1e-6)
