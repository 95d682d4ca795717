"""Writing bixels through the OpenImageIO plugin with `--attrib bixel:boundaries SVG`, and the
C++ SVG reader behind it (cpp/src/svg_reader.cpp), against `bixels make` and
python/bixels/svg.py: the same polylines, the same codes, the same samples.
"""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import bixels
from bixels.svg import CHORD_TOLERANCE, read_svg
from test_plugin import OIIOTOOL, env, format_of, pytestmark, run  # noqa: F401 (the fixture, the skip mark)

TESTS = Path(__file__).parent
SVG_INPUTS = sorted((TESTS / "fuzz" / "seeds" / "svg").glob("*.svg")) + sorted(
    (TESTS / "fuzz" / "regressions" / "svg").glob("*.svg"))
# The C++ reader's polylines as JSON (tests/cpp/svg_polylines.cpp), built with the C++ tests
# when SVG++ is found: in the build holding the plugin, or scripts/test.sh's CTest build.
POLYLINES_TOOL = next((p for p in (Path(bixels.plugin_path()).parents[2] / "tests" / "cpp" / "bixels_svg_polylines",
                                   TESTS.parent / "build" / "ctest-release" / "tests" / "cpp" / "bixels_svg_polylines")
                       if p.is_file()), None)
needs_tool = pytest.mark.skipif(POLYLINES_TOOL is None, reason="the C++ SVG reader's test tool is not built "
                                "(it needs BIXELS_TESTS and SVG++: Debian libsvgpp-dev)")

HEAD = '<svg xmlns="http://www.w3.org/2000/svg" {}>\n{}\n</svg>\n'
# Straight shapes: the readers must agree exactly. Curves: within the flattening tolerance.
STRAIGHT = {
    "polygons and rects": HEAD.format('width="24" height="16"',
                                      '<polygon points="2,2 20,3 12,14"/><rect x="14.5" y="4" width="5" height="6"/>'),
    "relative path commands": HEAD.format('width="24" height="16"',
                                          '<path d="m 2 2 h 10 v 5 l -3 4 z M 15 1 H 22 V 9 Z"/>'),
    "viewBox with another aspect": HEAD.format('viewBox="0 0 12 4"',
                                               '<polyline points="1,1 6,3 11,1"/><line x1="0" y1="2" x2="12" y2="2.5"/>'),
    "units and a scaled canvas": HEAD.format('width="12in" height="8in" viewBox="0 0 24 16"',
                                             '<g transform="translate(1 1) scale(2)"><rect x="1" y="1" width="4pt" '
                                             'height="3" /></g>'),
    "nested groups and matrices": HEAD.format('width="24" height="16"',
                                              '<g transform="matrix(1 0 0.2 1 0 0)"><g transform="translate(2,1)">'
                                              '<polygon id="p" points="1 1 9 2 5 8"/></g></g>'),
    "nested svg, slice": HEAD.format(
        'width="24" height="8" viewBox="0 0 12 4" preserveAspectRatio="xMinYMin slice"',
        '<svg x="2" y="0" width="5" height="4" viewBox="0 0 10 10"><polygon points="1,1 9,2 5,9"/></svg>'),
    "use, defs, hidden, a and switch": HEAD.format(
        'width="24" height="16" xmlns:xlink="http://www.w3.org/1999/xlink"',
        '<defs><polygon id="t" points="1,1 6,2 3,5"/></defs><use href="#t" x="3"/>'
        '<use xlink:href="#t" transform="rotate(90 12 8)" y="2"/><polygon display="none" points="1,1 9,9 1,9"/>'
        '<g style="display:none"><polygon points="2,2 9,9 2,9"/></g><a><line x1="1" y1="14" x2="20" y2="15"/></a>'
        '<switch><polyline points="20,1 22,8 20,14"/></switch>'),
    "no namespace": '<svg width="24" height="16"><polygon points="1,1 10,2 5,9"/></svg>',
}
# Straight shapes whose coordinates the readers compute in another order: equal but for rounding.
ROUNDED = {
    "percentages": HEAD.format('width="100%" height="50%" viewBox="0 0 12 4"',
                               '<rect x="10%" y="1" width="50%" height="2"/>'),
}
CURVED = {
    "rounded rect": HEAD.format('width="24" height="16"', '<rect x="3" y="3" width="16" height="9" rx="3"/>'),
    "flipped ellipse": HEAD.format('width="24" height="16"',
                                   '<ellipse transform="scale(-1 1) translate(-24 0)" cx="9" cy="8" rx="6" ry="3"/>'),
    "arcs and curves": HEAD.format('width="48" height="32" viewBox="0 0 24 16"',
                                   '<path d="M 2 8 A 5 3 20 0 1 12 8 T 20 8 C 22 2 20 2 18 3 S 10 1 2 8"/>'),
}


def cxx_polylines(path: Path, width: int, height: int) -> dict:
    out = subprocess.run([str(POLYLINES_TOOL), str(path), str(width), str(height)], capture_output=True,
                         text=True, timeout=60)
    assert out.returncode in (0, 1), f"{path}: the C++ reader crashed: {out.returncode} {out.stderr}"
    return json.loads(out.stdout)


def python_polylines(path: Path, width: int, height: int) -> dict:
    try:
        return {"polylines": [a.tolist() for a in read_svg(path, width, height)]}
    except bixels.BixelsError as e:
        return {"error": str(e)}


def distance_to_polyline(points: np.ndarray, line: np.ndarray) -> np.ndarray:
    """Each point's distance to the nearest segment of line."""
    a, b = line[:-1][None], line[1:][None]
    p = points[:, None]
    ab = b - a
    t = np.clip(((p - a) * ab).sum(-1) / np.maximum((ab * ab).sum(-1), 1e-300), 0, 1)
    return np.linalg.norm(p - (a + t[..., None] * ab), axis=-1).min(axis=1)


def assert_same_polylines(py: dict, cxx: dict, tolerance: float) -> None:
    """Both errors, or the same polylines: point for point within tolerance when it is below the
    chord tolerance, else each within that of the other (curves flattened differently)."""
    assert ("error" in py) == ("error" in cxx), (py, cxx)
    if "error" in py:
        return
    assert len(py["polylines"]) == len(cxx["polylines"])
    for a, b in zip(py["polylines"], cxx["polylines"]):
        a, b = np.array(a), np.array(b)
        if tolerance < CHORD_TOLERANCE:
            np.testing.assert_allclose(a, b, rtol=0, atol=tolerance)
        else:
            assert distance_to_polyline(a, b).max() <= CHORD_TOLERANCE
            assert distance_to_polyline(b, a).max() <= CHORD_TOLERANCE


# -- the C++ reader against svg.py ---------------------------------------------------------

@needs_tool
@pytest.mark.parametrize("path", SVG_INPUTS, ids=lambda p: p.name)
def test_cxx_reader_agrees_with_python_on_the_test_svgs(path):
    assert_same_polylines(python_polylines(path, 24, 16), cxx_polylines(path, 24, 16), CHORD_TOLERANCE)


@needs_tool
@pytest.mark.parametrize("name", list(STRAIGHT) + list(ROUNDED) + list(CURVED))
def test_cxx_reader_agrees_with_python(tmp_path, name):
    path = tmp_path / "s.svg"
    path.write_text({**STRAIGHT, **ROUNDED, **CURVED}[name])
    tolerance = 0 if name in STRAIGHT else 1e-12 if name in ROUNDED else CHORD_TOLERANCE
    assert_same_polylines(python_polylines(path, 24, 16), cxx_polylines(path, 24, 16), tolerance)


BAD = {
    "empty": ("", "malformed SVG"),
    "not SVG": ("<html><path d='M 1 1 L 3 3'/></html>", "not an SVG document"),
    "wrong namespace": ('<svg xmlns="http://example.com/svg"><path d="M 1 1 L 3 3"/></svg>', "xmlns"),
    "no shapes": (HEAD.format('width="8" height="8"', ""), "no boundaries found"),
    "text": (HEAD.format('width="8" height="8"', "<text>hello</text>"), "line 2: <text>"),
    "bad path data": (HEAD.format('width="8" height="8"', '<path id="a" d="M NaN 1 L 3 3"/>'),
                      "line 2: <path id='a'>: cannot parse path data"),
    "unparsable path data": (HEAD.format('width="8" height="8"', '<path d="M 1 1 L 3"/>'), "line 2: <path>"),
    "bad transform": (HEAD.format('width="8" height="8"', '<g transform="spin(3)"><path d="M 1 1 L 3 3"/></g>'),
                      "cannot interpret transform"),
    "odd points": (HEAD.format('width="8" height="8"', '<polyline points="1,1 2"/>'), "odd number"),
    "negative radius": (HEAD.format('width="8" height="8"', '<circle cx="1" cy="1" r="-2"/>'), "negative"),
    "huge coordinates": (HEAD.format('width="8" height="8"', '<path id="far" d="M 1 1 L 1e20 3"/>'), "1e12"),
    "enormous circle": (HEAD.format('width="8" height="8"', '<circle cx="4" cy="4" r="1e12"/>'), "points"),
    "deep nesting": (HEAD.format('width="8" height="8"', "<g>" * 220 + '<path d="M 1 1 L 3 3"/>' + "</g>" * 220),
                     "nested more than 200 deep"),
    "very deep nesting": (HEAD.format('width="8" height="8"', "<g>" * 10_000 + "</g>" * 10_000), "malformed SVG"),
    # svg.py reads simple internal entities (expat's amplification limit stops bombs); the
    # C++ reader refuses every entity declaration.
    "external entity": ('<?xml version="1.0"?><!DOCTYPE svg [<!ENTITY x SYSTEM "file:///etc/hostname">]>'
                        + HEAD.format('width="8" height="8"', '<path d="&x;"/>'), "entit"),
}


# What svg.py reads but the C++ reader refuses, clearly rather than by drawing something else.
ONLY_CXX_REFUSES = {
    "use of a symbol": (HEAD.format('width="8" height="8"', '<symbol id="s"><path d="M 1 1 L 3 3"/></symbol>'
                                    '<use href="#s"/>'), "line 2: <use>: a <use> of an <symbol>"),
    "transform on svg": ('<svg xmlns="http://www.w3.org/2000/svg" width="8" height="8" transform="scale(2)">'
                         '<path d="M 1 1 L 3 3"/></svg>', 'line 1: <svg>: cannot interpret it (Unexpected attribute'),
}


@needs_tool
@pytest.mark.parametrize("name", list(BAD) + list(ONLY_CXX_REFUSES))
def test_bad_svgs_are_errors_naming_the_file_and_problem(tmp_path, name):
    text, words = {**BAD, **ONLY_CXX_REFUSES}[name]
    path = tmp_path / "bad.svg"
    path.write_text(text)
    result = cxx_polylines(path, 8, 8)
    assert "error" in result, result
    assert str(path) in result["error"] and words in result["error"], result["error"]
    assert ("error" in python_polylines(path, 8, 8)) == (name in BAD)


@needs_tool
def test_use_copies_are_bounded(tmp_path):
    """Ten <use> of ten <use> of ... copy 10^9 elements unless the reader counts them."""
    levels = ['<g id="u0">' + "<g/>" * 10 + "</g>"] + [
        f'<g id="u{k}">' + f'<use href="#u{k - 1}"/>' * 10 + "</g>" for k in range(1, 10)]
    path = tmp_path / "bomb.svg"
    path.write_text(HEAD.format('width="8" height="8"', "<defs>" + "".join(levels) + '</defs><use href="#u9"/>'))
    start = time.monotonic()
    assert "too large" in cxx_polylines(path, 8, 8)["error"]
    assert time.monotonic() - start < 10


@needs_tool
def test_a_missing_svg_is_a_file_error(tmp_path):
    result = cxx_polylines(tmp_path / "none.svg", 8, 8)
    assert "none.svg: cannot read" in result["error"]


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
        path.write_text(STRAIGHT["polygons and rects"] if svg == "straight" else CURVED["arcs and curves"])
    bixels_make(png, path, tmp_path / "cli.bxl")
    r = oiiotool(env, png, "--attrib", "bixel:boundaries", path, "-o", tmp_path / "plugin.bxl")
    assert r.returncode == 0, r.stdout + r.stderr
    assert format_of(env, tmp_path / "plugin.bxl") == "bixel"
    ours, theirs = bixels.read(tmp_path / "plugin.bxl"), bixels.read(tmp_path / "cli.bxl")
    np.testing.assert_array_equal(ours.codes, theirs.codes)
    assert (ours.codes != 0xC0).any()  # the boundaries are there
    np.testing.assert_allclose(ours.samples, theirs.samples, rtol=0, atol=1e-5)
    assert ours.channel_names == theirs.channel_names
    stored = bixels.read_info(str(tmp_path / "plugin.bxl"))["attributes"]
    assert "bixel:boundaries" not in stored and "bixel:filter" not in stored


def test_bixel_filter_tent_gives_what_bixels_make_gives_by_default(env, tmp_path):
    """`bixels make` (the command) defaults to the box filter, bixels.make (the function) to tent."""
    png, svg = tmp_path / "in.png", tmp_path / "shapes.svg"
    bixels.write_pixels(png, pixels())
    svg.write_text(CURVED["arcs and curves"])
    r = oiiotool(env, png, "--attrib", "bixel:boundaries", svg, "--attrib", "bixel:filter", "tent",
                 "-o", tmp_path / "plugin.bxl")
    assert r.returncode == 0, r.stdout + r.stderr
    ours, theirs = bixels.read(tmp_path / "plugin.bxl"), bixels.make(bixels.read_pixels(png), boundaries=svg)
    np.testing.assert_array_equal(ours.codes, theirs.codes)
    np.testing.assert_allclose(ours.samples, theirs.samples, rtol=0, atol=1e-5)


@pytest.mark.parametrize("problem", ["missing", "bad", "too small", "with codes", "bad filter"])
def test_boundary_errors_name_the_problem_and_leave_no_file(env, tmp_path, problem):
    png, svg, out = tmp_path / "in.png", tmp_path / "b.svg", tmp_path / "out.bxl"
    bixels.write_pixels(png, pixels(1, 1) if problem == "too small" else pixels())
    svg.write_text(HEAD.format('width="24" height="16"', '<path d="M 1 1 L 3"/>' if problem == "bad"
                               else '<polygon points="2,2 20,3 12,14"/>'))
    args = [png, "--attrib", "bixel:boundaries", tmp_path / "none.svg" if problem == "missing" else svg]
    if problem == "bad filter":
        args += ["--attrib", "bixel:filter", "gauss"]
    if problem == "with codes":  # a code channel and an SVG: two sources of boundaries
        bixels.write(tmp_path / "coded.bxl", bixels.BixelImage(pixels(), np.full((16, 24), 0xC0, np.uint8)))
        args = ["--iconfig", "bixel:raw", "1", tmp_path / "coded.bxl", "--attrib", "bixel:boundaries", svg]
    r = oiiotool(env, *args, "-o", out)
    message = r.stdout + r.stderr
    assert r.returncode != 0, message
    expected = {"missing": "none.svg: cannot read", "bad": "line 2: <path>", "too small": "at least 2 x 2",
                "with codes": "give the boundaries one way", "bad filter": "box or tent, got gauss"}[problem]
    assert expected in message, message
    assert not out.exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".out.bxl")]  # no temporary left
