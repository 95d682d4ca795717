"""Hostile input, round two: small files that claim or cause enormous work (SVG drawings
that zigzag or copy path data without end, EXR headers claiming gigabytes of pixels),
inputs that are not regular files. Each probe runs in a child process under a memory
limit and a timeout, and must end in a clear error naming the file and what is wrong,
not in a crash, a MemoryError or a hang."""

from __future__ import annotations

import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import bixels
from support.bounded import ENV, refusal


def default_of(function, argument: str) -> int:
    """A keyword's default in a binding's signature: the C++ options' default."""
    return int(re.search(rf"\b{argument}: [^=,]*= (\d+)", function.__doc__).group(1))


DEFAULT_MAX_POINTS = default_of(bixels._core.read_svg, "max_points")  # SvgLimits::max_points
DEFAULT_MAX_CROSSINGS = default_of(bixels._core.rasterize, "max_crossings")  # RasterizeOptions


# -- inputs that are not regular files ---------------------------------------------------

@pytest.fixture
def fifo(tmp_path: Path):
    def make(name: str) -> Path:
        path = tmp_path / name
        os.mkfifo(path)
        return path
    return make


@pytest.mark.parametrize("call", ["bixels.read({p!r})", "bixels.read_info({p!r})"])
def test_a_fifo_is_refused_as_a_bixel_file_without_blocking(fifo, call):
    path = str(fifo("pipe.bxl"))
    message = refusal(call.format(p=path), timeout=20)
    assert message.startswith("BixelsFileError") and path in message and "FIFO" in message, message


def test_bixels_info_on_a_fifo_ends_with_a_clear_error(fifo):
    """The reader opened the file twice: the second open of a pipe waits for ever."""
    path = fifo("pipe.bxl")
    try:
        done = subprocess.run([sys.executable, "-m", "bixels", "info", str(path)], capture_output=True,
                              text=True, timeout=20, env=ENV)
    except subprocess.TimeoutExpired:
        pytest.fail("bixels info on a FIFO still running after 20 s")
    assert done.returncode != 0
    assert str(path) in done.stderr and "not a regular file" in done.stderr, done.stderr


def test_a_fifo_is_refused_as_an_svg_without_blocking(fifo):
    path = str(fifo("pipe.svg"))
    message = refusal(f"bixels.rasterize({path!r}, 8, 8)", timeout=20)
    assert message.startswith("BixelsFileError") and path in message and "FIFO" in message, message


def test_an_endless_device_is_refused_as_an_svg():
    """Its size is unknown (zero): it was read without bound."""
    message = refusal("bixels.rasterize('/dev/zero', 8, 8)", memory=1 << 30, timeout=20)
    assert message == ("BixelsFileError: /dev/zero: cannot read: it is a character device, "
                       "not a regular file"), message


def test_a_folder_given_as_an_svg_is_called_a_folder(tmp_path):
    (tmp_path / "drawing.svg").mkdir()
    with pytest.raises(bixels.BixelsFileError) as e:
        bixels.rasterize(tmp_path / "drawing.svg", 8, 8)
    assert str(e.value) == f"{tmp_path / 'drawing.svg'}: cannot read: it is a folder"



# -- EXR headers claiming more than the file holds ----------------------------------------

REGRESSIONS = Path(__file__).parent / "fuzz" / "regressions"
HEADER_BOMB = REGRESSIONS / "exr_read" / "header-claims-16384x16384-floats.bxl"


@pytest.mark.parametrize("call", ["bixels.read({p!r})", "bixels.read_info({p!r})"])
def test_a_header_claiming_gigabytes_is_refused_before_allocating(call):
    """475 bytes claiming 16384 x 16384 samples of 4 FLOAT channels: 4 GiB were allocated
    (for 9 s) before OpenEXR found the pixel data missing."""
    assert HEADER_BOMB.stat().st_size < 500
    start = time.monotonic()
    message = refusal(call.format(p=str(HEADER_BOMB)), memory=1 << 30)
    assert time.monotonic() - start < 10
    assert message == (f"BixelsFileError: cannot read bixel file '{HEADER_BOMB}': its pixel data is truncated "
                       "or corrupt (its header's 16384 x 16384 samples take 16384 blocks of scan lines, at "
                       "least 262583 bytes with their offsets, and the file holds 475)"), message


def test_a_fixed_size_attribute_with_a_longer_size_field_is_refused_before_allocating():
    """595 bytes (found by the fuzzer) whose int attribute's size field says 68: OpenEXR read
    its 4 bytes and then, as the next attribute, bytes whose size field claimed 1.9 GB, and
    allocated them; the walk of the header before it had skipped the 68."""
    bomb = REGRESSIONS / "exr_read" / "int-attribute-claiming-68-bytes.bxl"
    for call in ("bixels.read({p!r})", "bixels.read_info({p!r})"):
        message = refusal(call.format(p=str(bomb)), memory=1 << 30)
        assert message == (f"BixelsFileError: cannot read bixel file '{bomb}': its header attribute "
                           "bixel/pointBits (int) claims 68 bytes, not the 4 its type holds"), message


def test_chunk_offsets_outside_the_file_are_refused_before_allocating(tmp_path):
    """The same header with room for its offset table, every offset pointing past the end."""
    data = HEADER_BOMB.read_bytes()
    table_at = len(data) - 8 - 28  # the 1 x 1 file's one offset, then its chunk: y, size, 5 x 4 bytes
    bomb = data[:table_at] + (10**9).to_bytes(8, "little") * 16384 + bytes(300_000)
    (tmp_path / "far.bxl").write_bytes(bomb)
    message = refusal(f"bixels.read({str(tmp_path / 'far.bxl')!r})", memory=1 << 30)
    assert message.startswith(f"BixelsFileError: cannot read bixel file '{tmp_path / 'far.bxl'}'"), message
    assert ("truncated or corrupt (chunk 0 of 16384 is said to start at byte 1000000000, outside the "
            f"{len(bomb)}-byte file's pixel data)") in message, message


# -- SVG work bombs ------------------------------------------------------------------------

SVG = '<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}">{body}</svg>'


def test_path_data_copied_by_use_is_refused_before_it_is_read(tmp_path):
    """One <path> of 250,000 line-tos written after a single L (repeats the old command count
    missed), used 2000 times: a 1 MB file of 5 * 10^8 points took 177 s and 3.7 GB."""
    path = tmp_path / "copies.svg"
    path.write_text(SVG.format(w=4000, h=4000, body='<defs><path id="p" d="M 1 1 L ' + "1 2 2 1 " * 125_000
                               + '"/></defs>' + '<use href="#p"/>' * 2000))
    assert path.stat().st_size < 1_100_000
    start = time.monotonic()
    message = refusal(f"bixels.rasterize({str(path)!r}, 4000, 4000)", memory=1 << 30)
    assert time.monotonic() - start < 15
    assert message == (f"BixelsError: {path}: line 1: <path id='p'>: the drawing holds more than its limit of "
                       f"{DEFAULT_MAX_POINTS} points as written (in path data and points lists, <use> copies "
                       "included); raise SvgLimits::max_points (max_points= in Python) to read it"), message


# Drawings and their points as written: repeats after one command letter count, closepaths
# count one, <use> copies count again.
WRITTEN = {
    "implicit line-tos": ('<path d="M 1 1 L 2 2 3 1 4 2 5 1 6 2"/>', 6),
    "relative moves repeat as line-tos": ('<path d="m 1 1 1 1 1 -1 1 1"/>', 4),
    "H and V take one number": ('<path d="M 1 1 H 2 3 4 V 2 3 4 5"/>', 8),
    "a cubic is three points": ('<path d="M 1 1 C 2 2 3 2 4 1 5 0 6 0 7 1"/>', 7),
    "Q and S are two": ('<path d="M 1 1 Q 2 2 3 1 4 0 5 1 S 6 2 7 1"/>', 7),
    "an arc is one": ('<path d="M 1 1 A 2 2 0 0 1 5 1 2 2 0 0 1 1 1 Z"/>', 4),
    "points lists are pairs": ('<polyline points="1,1 2,2 3,1 4,2 5,1"/>', 5),
    "use copies count again": ('<path id="p" d="M 1 1 L 2 2 3 1"/><use href="#p" x="1"/><use href="#p" y="1"/>', 9),
}


@pytest.mark.parametrize("name", WRITTEN)
def test_points_as_written_count_repeats_closepaths_and_copies(tmp_path, name):
    body, points = WRITTEN[name]
    (tmp_path / "d.svg").write_text(SVG.format(w=8, h=8, body=body))
    with pytest.raises(bixels.BixelsError, match=f"more than its limit of {points - 1} points as written"):
        bixels.svg.read_svg(tmp_path / "d.svg", 8, 8, max_points=points - 1)
    try:  # at the limit it is read, unless curves flatten to more points than are written
        bixels.svg.read_svg(tmp_path / "d.svg", 8, 8, max_points=points)
    except bixels.BixelsError as e:
        assert f"limit of {points} points" in str(e) and "as written" not in str(e), str(e)


def test_raising_the_limits_reads_a_larger_drawing(tmp_path):
    (tmp_path / "d.svg").write_text(SVG.format(w=64, h=64, body='<path d="M 1 1 L 60 60"/>' * 50))
    with pytest.raises(bixels.BixelsError, match="limit of 40 shapes .*SvgLimits::max_shapes"):
        bixels.rasterize(tmp_path / "d.svg", 64, 64, max_shapes=40)
    with pytest.raises(bixels.BixelsError, match="limit of 99 points as written .*SvgLimits::max_points"):
        bixels.rasterize(tmp_path / "d.svg", 64, 64, max_points=99)
    assert bixels.rasterize(tmp_path / "d.svg", 64, 64, max_shapes=50, max_points=100).report.cut_edges > 0


def test_svg_limits_apply_to_svg_files_only():
    with pytest.raises(bixels.BixelsError, match="max_points applies to SVG files only"):
        bixels.rasterize([np.array([[0.0, 0.0], [3.0, 3.0]])], 8, 8, max_points=10)


# -- rasterising: the tile-crossing budget -----------------------------------------------



def zigzag_svg(path: Path, kilobytes: int) -> None:
    """A <polyline> zigzagging corner to corner across a 4000 x 4000 canvas."""
    corners = ["0,0 4000,4000", "0,4000 4000,0"]
    points, k = [], 0
    while sum(len(p) + 1 for p in points) < kilobytes * 1000:
        points.append(corners[k % 2])
        k += 1
    path.write_text(SVG.format(w=4000, h=4000, body=f'<polyline points="{" ".join(points)}"/>'))


def test_a_zigzag_drawing_is_refused_before_it_is_rasterised(tmp_path):
    """70 KB of polyline crossing 4000 x 4000 samples ~ 10^4 times: 8 * 10^7 tile sides,
    records the rasteriser exhausted 10 GB on."""
    path = tmp_path / "zigzag.svg"
    zigzag_svg(path, 70)
    start = time.monotonic()
    message = refusal(f"bixels.rasterize({str(path)!r}, 4000, 4000)", memory=1 << 30)
    assert time.monotonic() - start < 15
    assert message == (f"BixelsError: {path}: boundaries cross more than the limit of {DEFAULT_MAX_CROSSINGS} tile "
                       "sides (max_crossings) in a 4000 x 4000 image, reached at polyline 0; each takes about 300 "
                       "bytes to rasterise: raise RasterizeOptions::max_crossings (max_crossings= in Python) to "
                       "rasterise them"), message


def test_polylines_given_directly_are_under_the_same_budget():
    """Points from Python skip the SVG reader's limits: 4000 corner-to-corner segments."""
    message = refusal("""import numpy as np
            corners = np.array([[0, 0], [3999, 3999], [0, 3999], [3999, 0]], float)
            bixels.rasterize([np.tile(corners, (1000, 1))], 4000, 4000)""", memory=1 << 30)
    assert f"more than the limit of {DEFAULT_MAX_CROSSINGS} tile sides" in message and "polyline 0" in message, message


@pytest.mark.parametrize("line, crossings", [
    ([[0.5, 0.5], [10.5, 0.5]], 10),  # ten vertical lattice lines
    ([[0.5, 0.5], [5.5, 3.5]], 8),    # five and three
    ([[-20.0, 2.5], [40.0, 2.5]], 16),  # clipped to the image: cells -1 to 15
    ([[2.5, 2.5], [6.5, 2.5], [2.7, 2.5]], 8),  # there and back
])
def test_the_crossing_count_is_the_tile_sides_crossed(line, crossings):
    lines = [np.array(line)]
    with pytest.raises(bixels.BixelsError, match=f"more than the limit of {crossings - 1} tile sides"):
        bixels.rasterize(lines, 16, 16, max_crossings=crossings - 1)
    assert bixels.rasterize(lines, 16, 16, max_crossings=crossings).report.tiles_used > 0


@pytest.mark.parametrize("call", [
    "bixels.codes_from_labels(np.arange(64).reshape(8, 8), max_crossings=10)",
    "bixels.codes_from_mask(np.indices((8, 8)).sum(0) % 2 * 1.0, max_crossings=10)",
    "bixels.resize(img, 2, max_crossings=10)",
    "bixels.warp_bixels(img, np.eye(2, 3), max_crossings=10)",
])
def test_every_way_to_codes_takes_the_budget(call):
    img = bixels.BixelImage(np.zeros((8, 8, 1), np.float32), np.full((8, 8), 0x24, np.uint8))  # every edge cut
    with pytest.raises(bixels.BixelsError, match="more than the limit of 10 tile sides"):
        eval(call, {"bixels": bixels, "np": np, "img": img})


def test_a_dense_drawing_passes_the_default_budgets(tmp_path):
    """40,000 small rects over a 4000 x 4000 image (the reader's default shape limit):
    about 2 * 10^6 tile sides."""
    rng = np.random.default_rng(3)
    rects = "".join(f'<rect x="{x:.1f}" y="{y:.1f}" width="{w:.1f}" height="{h:.1f}"/>' for x, y, w, h in
                    zip(rng.uniform(0, 3980, 40_000), rng.uniform(0, 3980, 40_000), rng.uniform(4, 20, 40_000),
                        rng.uniform(4, 20, 40_000)))
    (tmp_path / "dense.svg").write_text(SVG.format(w=4000, h=4000, body=rects))
    report = bixels.rasterize(tmp_path / "dense.svg", 4000, 4000).report
    assert report.cut_edges > 1_500_000 and report.dropped_loops == 0


def test_pixel_readers_refuse_a_fifo_instead_of_blocking(tmp_path):
    fifo = tmp_path / "p.png"
    os.mkfifo(fifo)
    with pytest.raises(bixels.BixelsFileError, match=r"p\.png': it is a FIFO \(named pipe\), not a regular file"):
        bixels.read_pixels(fifo)
