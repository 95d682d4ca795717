"""Writing bixels through the OpenImageIO plugin with `--attrib bixel:boundaries SVG` against
`bixels make`: the same codes, the same samples. Both read the SVG with the one C++ reader
(cpp/src/boundaries/svg_*.cpp), which test_svg.py checks against the SVG specification; here the
plugin's use of it: fitting the drawing to the image, the filter, the errors.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import bixels
from test_plugin import OIIOTOOL, env, format_of, pytestmark, run  # noqa: F401 (the fixture, the skip mark)

TESTS = Path(__file__).parent
HEAD = '<svg xmlns="http://www.w3.org/2000/svg" {}>\n{}\n</svg>\n'
STRAIGHT = HEAD.format('width="24" height="16"',
                       '<polygon points="2,2 20,3 12,14"/><rect x="14.5" y="4" width="5" height="6"/>')
CURVED = HEAD.format('width="48" height="32" viewBox="0 0 24 16"',
                     '<path d="M 2 8 A 5 3 20 0 1 12 8 T 20 8 C 22 2 20 2 18 3 S 10 1 2 8"/>')


# -- the plugin against `bixels make` ------------------------------------------------------

def pixels(width=24, height=16) -> np.ndarray:
    y, x = np.mgrid[0:height, 0:width] / max(width, height)
    inside = (x * max(width, height) - 9) ** 2 + (y * max(width, height) - 8) ** 2 < 16
    return np.where(inside[..., None], [0.9, 0.5, 0.2], np.stack([x, y, 0.3 + 0 * x], -1)).astype(np.float32)


def bixels_make(png: Path, svg: Path, out: Path) -> None:
    r = subprocess.run([sys.executable, "-m", "bixels", "-q", "make", str(png), "-b", str(svg), "-o", str(out)],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr


def oiiotool(env, *args):
    r = run(env, OIIOTOOL, *args, ok=False)
    if "built without the SVG reader" in r.stdout + r.stderr:
        pytest.skip("the plugin was built without SVG++ (Debian: libsvgpp-dev)")
    return r


@pytest.mark.parametrize("svg", ["seed", "straight", "curved"])
def test_oiiotool_with_bixel_boundaries_writes_what_bixels_make_writes(env, tmp_path, svg):
    png, path = tmp_path / "in.png", tmp_path / "shapes.svg"
    bixels.write_pixels(png, pixels())
    if svg == "seed":
        path.write_bytes((TESTS / "fuzz" / "seeds" / "svg" / "shapes.svg").read_bytes())
    else:
        path.write_text(STRAIGHT if svg == "straight" else CURVED)
    bixels_make(png, path, tmp_path / "cli.bxl")
    r = oiiotool(env, png, "--attrib", "bixel:boundaries", path, "-o", tmp_path / "plugin.bxl")
    assert r.returncode == 0, r.stdout + r.stderr
    assert format_of(env, tmp_path / "plugin.bxl") == "bixel"
    ours, theirs = bixels.read(tmp_path / "plugin.bxl"), bixels.read(tmp_path / "cli.bxl")
    np.testing.assert_array_equal(ours.codes, theirs.codes)
    assert ours.has_boundaries()
    np.testing.assert_allclose(ours.samples, theirs.samples, rtol=0, atol=1e-5)
    assert ours.channel_names == theirs.channel_names
    stored = bixels.read_info(str(tmp_path / "plugin.bxl"))["attributes"]
    assert "bixel:boundaries" not in stored and "bixel:filter" not in stored


def test_bixel_point_bits_attribute_chooses_the_grid(env, tmp_path):
    png, path = tmp_path / "in.png", tmp_path / "curved.svg"
    bixels.write_pixels(png, pixels())
    path.write_text(CURVED)
    r = oiiotool(env, png, "--attrib", "bixel:boundaries", path, "--attrib", "bixel:pointBits", "5",
                 "-o", tmp_path / "p5.bxl")
    assert r.returncode == 0, r.stdout + r.stderr
    assert format_of(env, tmp_path / "p5.bxl") == "bixel"
    made = bixels.read(tmp_path / "p5.bxl")
    assert made.point_bits == 5
    np.testing.assert_array_equal(made.codes, bixels.rasterize(str(path), made.width, made.height,
                                                               point_bits=5).codes)
    r = oiiotool(env, png, "--attrib", "bixel:boundaries", path, "-o", tmp_path / "default.bxl")
    assert bixels.read(tmp_path / "default.bxl").point_bits == bixels.DEFAULT_POINT_BITS


def test_bixel_filter_and_model_attributes_choose_make_options(env, tmp_path):
    """bixel:filter and bixel:model give what bixels.make gives with the same options."""
    png, svg = tmp_path / "in.png", tmp_path / "shapes.svg"
    bixels.write_pixels(png, pixels())
    svg.write_text(CURVED)
    r = oiiotool(env, png, "--attrib", "bixel:boundaries", svg, "--attrib", "bixel:filter", "tent",
                 "--attrib", "bixel:model", "paper", "-o", tmp_path / "plugin.bxl")
    assert r.returncode == 0, r.stdout + r.stderr
    ours = bixels.read(tmp_path / "plugin.bxl")
    theirs = bixels.make(bixels.read_pixels(png), boundaries=svg, filter="tent", model="paper")
    assert ours.model == "paper"
    np.testing.assert_array_equal(ours.codes, theirs.codes)
    np.testing.assert_allclose(ours.samples, theirs.samples, rtol=0, atol=1e-5)
    assert np.abs(ours.samples - bixels.make(bixels.read_pixels(png), boundaries=svg).samples).max() > 1e-3


@pytest.mark.parametrize("problem", ["missing", "bad", "too small", "with codes", "bad filter", "bad model"])
def test_boundary_errors_name_the_problem_and_leave_no_file(env, tmp_path, problem):
    png, svg, out = tmp_path / "in.png", tmp_path / "b.svg", tmp_path / "out.bxl"
    bixels.write_pixels(png, pixels(1, 1) if problem == "too small" else pixels())
    svg.write_text(HEAD.format('width="24" height="16"', '<path d="M 1 1 L 3"/>' if problem == "bad"
                               else '<polygon points="2,2 20,3 12,14"/>'))
    args = [png, "--attrib", "bixel:boundaries", tmp_path / "none.svg" if problem == "missing" else svg]
    if problem == "bad filter":
        args += ["--attrib", "bixel:filter", "gauss"]
    if problem == "bad model":
        args += ["--attrib", "bixel:model", "display"]
    if problem == "with codes":  # a code channel and an SVG: two sources of boundaries
        bixels.write(tmp_path / "coded.bxl", bixels.BixelImage(pixels(), np.full((16, 24), 0xC0, np.uint8)))
        args = ["--iconfig", "bixel:raw", "1", tmp_path / "coded.bxl", "--attrib", "bixel:boundaries", svg]
    r = oiiotool(env, *args, "-o", out)
    message = r.stdout + r.stderr
    assert r.returncode != 0, message
    expected = {"missing": "none.svg: cannot read", "bad": "line 2: <path>", "too small": "at least 2 x 2",
                "with codes": "give the boundaries one way", "bad filter": 'bixel:filter must be "box" or "tent", got "gauss"',
                "bad model": 'bixel:model must be "area" or "paper", got "display"'}[problem]
    assert expected in message, message
    assert not out.exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".out.bxl")]  # no temporary left


def test_oiiotool_with_bixel_boundaries_detect_writes_what_bixels_make_detects(env, tmp_path):
    png = tmp_path / "in.png"
    # An area-sampled disc (8 x 8 points a pixel) over a gradient: detection reads partial pixels.
    ys, xs = (np.mgrid[0:32 * 8, 0:48 * 8] + 0.5) / 8 - 0.5
    cover = (((xs - 20.3) ** 2 + (ys - 15.6) ** 2) < 9.2 ** 2).reshape(32, 8, 48, 8).mean((1, 3))[..., None]
    y, x = np.mgrid[0:32, 0:48] / 48
    bixels.write_pixels(png, cover * [0.9, 0.5, 0.2] + (1 - cover) * np.stack([x, y, 0.3 + 0 * x], -1))
    r = subprocess.run([sys.executable, "-m", "bixels", "-q", "make", str(png), "-o", str(tmp_path / "cli.bxl")],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    r = run(env, OIIOTOOL, png, "--attrib", "bixel:boundaries", "detect", "-o", tmp_path / "plugin.bxl")
    assert format_of(env, tmp_path / "plugin.bxl") == "bixel"
    ours, theirs = bixels.read(tmp_path / "plugin.bxl"), bixels.read(tmp_path / "cli.bxl")
    assert ours.has_boundaries()
    np.testing.assert_array_equal(ours.codes, theirs.codes)
    np.testing.assert_allclose(ours.samples, theirs.samples, atol=1e-5)
