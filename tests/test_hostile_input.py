"""Hostile input, round two: small files that claim or cause enormous work (SVG drawings
that zigzag or copy path data without end, EXR headers claiming gigabytes of pixels),
inputs that are not regular files. Each probe runs in a child process under a memory
limit and a timeout, and must end in a clear error naming the file and what is wrong,
not in a crash, a MemoryError or a hang."""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

import bixels

# The command line and the child processes must find the same bixels as these tests.
ENV = {**os.environ, "OMP_NUM_THREADS": "1", "PYTHONPATH": os.pathsep.join(
    filter(None, [str(Path(bixels.__file__).parents[1]), os.environ.get("PYTHONPATH")]))}


def bounded(code: str, memory: int = 1 << 30, timeout: float = 30) -> str:
    """Runs Python code in a child process limited to `memory` bytes of address space (as
    prlimit --as) and `timeout` seconds; returns what it printed. A child that runs out of
    time fails the test instead of hanging it."""
    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
    try:
        done = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True,
                              timeout=timeout, env=ENV, preexec_fn=limit)
    except subprocess.TimeoutExpired:
        pytest.fail(f"still running after {timeout} s:\n{code}")
    assert done.returncode == 0, done.stderr
    return done.stdout


def refusal(call: str, memory: int = 1 << 30, timeout: float = 30) -> str:
    """The BixelsError message of `call` (Python code using bixels), run bounded."""
    out = bounded(f"""
        import bixels
        try:
            {call}
            print("no error")
        except bixels.BixelsError as e:
            print(type(e).__name__ + ":", e)
    """, memory, timeout)
    assert out.startswith("Bixels"), out
    return out.strip()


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
                       "2000000 points as written (in path data and points lists, <use> copies included); raise "
                       "SvgLimits::max_points (max_points= in Python) to read it"), message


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
