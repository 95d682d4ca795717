"""Outputs that cannot fit are refused before the work starts, in one line: memory for
whole outputs (render, warp, overlay, new bixel images), disk space for renders written
strip by strip. Probes run in child processes capped at 1 GiB of address space."""

from __future__ import annotations

import re
import subprocess
import sys

import numpy as np
import pytest

import bixels
from support.bounded import ENV, refusal

GIB = 1 << 30


@pytest.fixture
def small_bxl(tmp_path):
    path = tmp_path / "small.bxl"
    bixels.write(path, bixels.BixelImage(np.zeros((64, 64, 3), np.float32)))
    return path


def test_a_whole_render_larger_than_memory_is_refused_naming_both_sizes():
    message = refusal("bixels.render(bixels.BixelImage(__import__('numpy').zeros((64, 64, 3))), scale=300)")
    assert re.fullmatch(r"BixelsError: render output 19200 x 19200 x 3 needs 4\.1 GiB, more than the "
                        r"1\.0 GiB of memory here", message), message


def test_a_warp_larger_than_memory_is_refused():
    message = refusal("bixels.warp(bixels.BixelImage(__import__('numpy').zeros((64, 64, 1))), "
                      "[[1, 0, 0], [0, 1, 0]], scale=300)")
    assert re.fullmatch(r"BixelsError: warp output 19200 x 19200 x 1 needs 1\.4 GiB, more than the "
                        r"1\.0 GiB of memory here", message), message


def test_a_new_bixel_image_larger_than_memory_is_refused():
    message = refusal("bixels.resize(bixels.BixelImage(__import__('numpy').zeros((64, 64, 3))), 300)")
    assert re.fullmatch(r"BixelsError: bixel image 19200 x 19200 x 3 needs 15\.8 GiB, more than the 1\.0 GiB "
                        r"of memory here", message), message


def run_cli(*args, memory=GIB):
    import resource

    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
    return subprocess.run([sys.executable, "-m", "bixels", *map(str, args)], capture_output=True, text=True,
                          env=ENV, timeout=60, preexec_fn=limit)


@pytest.mark.parametrize("command", [
    ["overlay", "{bxl}", "--scale", "200", "-o", "{tmp}/o.png"],
    ["warp", "{bxl}", "--rotate", "30", "--scale", "200", "-o", "{tmp}/w.png"],
    ["render", "{bxl}", "--scale", "100", "--roi", "0,0,6400,6400", "-o", "{tmp}/r.png"],
])
def test_the_command_line_refuses_outputs_beyond_memory_in_one_line(small_bxl, tmp_path, command):
    done = run_cli(*[a.format(bxl=small_bxl, tmp=tmp_path) for a in command])
    assert done.returncode == 1, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("bixels: error: "), done.stderr
    assert "GiB of memory here" in lines[0] or "not enough memory" in lines[0], lines[0]
    assert not list(tmp_path.glob("[orw].png"))


def test_a_strip_render_larger_than_the_free_disk_is_refused_before_the_first_strip(small_bxl, tmp_path):
    done = run_cli("render", small_bxl, "--scale", "20000", "-o", tmp_path / "huge.tif")
    assert done.returncode == 1
    assert re.fullmatch(r"bixels: error: .*huge\.tif: a 1280000 x 1280000 x 3 uint8 TIFF needs up to "
                        r"4\.\d+ TiB, and only .* is free there\n", done.stderr), done.stderr
    assert [p.name for p in tmp_path.iterdir()] == ["small.bxl"]


def test_disk_and_memory_checks_accept_what_fits(tmp_path):
    bixels._core.check_fits_on_disk(str(tmp_path / "x.tif"), 1e6, "a small TIFF")
    bixels._core.check_fits_in_memory(1e6, "a small output")
    with pytest.raises(bixels.BixelsFileError, match=r"x\.tif: a huge TIFF needs up to 888\.2 PiB"):
        bixels._core.check_fits_on_disk(str(tmp_path / "x.tif"), 1e18, "a huge TIFF")


def test_a_render_larger_than_its_format_stores_is_refused_before_rendering(tmp_path):
    """JPEG stores at most 65535 pixels a side: a 2 x 40 image at scale 1700 (3400 x 68000)
    is refused at once, in one line, and nothing is written."""
    path = tmp_path / "thin.bxl"
    bixels.write(path, bixels.BixelImage(np.zeros((40, 2), np.float32)))
    done = subprocess.run([sys.executable, "-m", "bixels", "render", str(path), "--scale", "1700",
                           "-o", str(tmp_path / "tall.jpg")], capture_output=True, text=True, env=ENV,
                          timeout=60)
    assert done.returncode == 1
    assert done.stderr.strip() == (f"bixels: error: '{tmp_path / 'tall.jpg'}': JPEG stores at most 65535 "
                                   "pixels a side, not 3400 x 68000; write a TIFF or EXR"), done.stderr
    assert not (tmp_path / "tall.jpg").exists()
    with pytest.raises(bixels.BixelsError, match="JPEG stores at most 65535 pixels a side"):
        bixels.write_pixels(tmp_path / "wide.jpg", np.zeros((1, 70000), np.float32))
