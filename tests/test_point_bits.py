"""Finer boundary points (spec section 2a): codes with p point bits, 3 <= p <= 7, through the
image, files (bixels and the PyPI OpenEXR module), the rasteriser, resampling and the
command line. (The spec model and the section-5 properties for every p are in
test_evaluate_against_spec_model.py and test_patch_properties.py; the plugin in
test_plugin.py.)"""

from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import bixels
from support.boundary_oracle import boundary_points, hausdorff, stored_segments

OpenEXR = pytest.importorskip("OpenEXR")

ALL_BITS = range(3, 8)


def random_codes(rng, shape, p):
    return rng.integers(0, 1 << (2 * p + 2), shape).astype(bixels.code_dtype(p))


# --- the image -----------------------------------------------------------------------------

@pytest.mark.parametrize("p", ALL_BITS)
def test_codes_are_bytes_for_three_point_bits_and_16_bit_words_above(p):
    rng = np.random.default_rng(p)
    codes = random_codes(rng, (5, 6), p)
    img = bixels.BixelImage(np.zeros((5, 6), np.float32), codes, point_bits=p)
    assert img.point_bits == p
    assert img.codes.dtype == (np.uint8 if p == 3 else np.uint16)
    np.testing.assert_array_equal(img.codes, codes)
    img.codes[1, 2] = 0  # a view of the image's memory, as for p = 3
    assert img.codes[1, 2] == 0
    empty = bixels.BixelImage(np.zeros((3, 3), np.float32), point_bits=p)
    assert (empty.codes == 3 << (2 * p)).all() and not empty.has_boundaries()


def test_paper_codes_stay_what_they_were():
    codes = np.arange(256, dtype=np.uint8).reshape(16, 16)
    img = bixels.BixelImage(np.zeros((16, 16), np.float32), codes)
    assert img.point_bits == 3 and img.codes.dtype == np.uint8
    np.testing.assert_array_equal(img.codes, codes)
    f = bixels.decode_codes(codes)
    np.testing.assert_array_equal(bixels.encode_codes(f["v_intact"], f["h_intact"], f["i"], f["j"]), codes)


@pytest.mark.parametrize("p", ALL_BITS)
def test_encode_and_decode_follow_the_formula(p):
    rng = np.random.default_rng(10 + p)
    v, h = rng.integers(0, 2, 50).astype(bool), rng.integers(0, 2, 50).astype(bool)
    i, j = rng.integers(0, 1 << p, 50), rng.integers(0, 1 << p, 50)
    codes = bixels.encode_codes(v, h, i, j, p)
    np.testing.assert_array_equal(codes, v * 2 ** (2 * p + 1) + h * 2 ** (2 * p) + i * 2 ** p + j)
    f = bixels.decode_codes(codes, p)
    np.testing.assert_array_equal(f["i"], i)
    np.testing.assert_array_equal(f["xp"], (i + 0.5) / 2 ** p)


@pytest.mark.parametrize("bad", [2, 8, -1])
def test_point_bits_outside_three_to_seven_are_refused(bad):
    with pytest.raises(bixels.BixelsError, match="point_bits is"):
        bixels.BixelImage(np.zeros((2, 2), np.float32), point_bits=bad)
    with pytest.raises(bixels.BixelsError, match="point_bits is"):
        bixels.rasterize([np.array([[0.2, 0.3], [1.7, 1.2]])], 3, 3, point_bits=bad)


def test_codes_with_bits_above_2p_plus_1_are_refused_naming_the_sample():
    codes = np.zeros((3, 4), np.uint16)
    codes[2, 1] = 1 << 10  # p = 4 codes are below 2^10
    with pytest.raises(bixels.BixelsError, match="code 1024 at column 1, row 2 sets bits above bit 9"):
        bixels.BixelImage(np.zeros((3, 4), np.float32), codes, point_bits=4)
    with pytest.raises(bixels.BixelsError, match="0-255"):
        bixels.BixelImage(np.zeros((3, 4), np.float32), codes.astype(np.int32) + 256)


# --- files -----------------------------------------------------------------------------------

@pytest.mark.parametrize("p", ALL_BITS)
def test_files_keep_point_bits_and_codes_as_openexr_reads_them(tmp_path, p):
    rng = np.random.default_rng(20 + p)
    img = bixels.BixelImage(rng.random((9, 11, 3), np.float32), random_codes(rng, (9, 11), p), point_bits=p)
    img.canonicalize_codes()
    path = tmp_path / "p.bxl"
    bixels.write(path, img)
    back = bixels.read(path)
    assert back.point_bits == p and bixels.read_info(path)["point_bits"] == p
    np.testing.assert_array_equal(back.codes, img.codes)
    exr = OpenEXR.File(str(path), separate_channels=True)
    assert exr.header()["bixel:pointBits"] == p
    np.testing.assert_array_equal(exr.channels()["bixel.code"].pixels, img.codes.astype(np.uint32))


def openexr_file(path: Path, codes: np.ndarray, **attributes) -> None:
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage,
              "bixel:version": 1, **attributes}
    y = np.zeros(codes.shape, np.float32)
    OpenEXR.File(header, {"Y": y, "bixel.code": codes.astype(np.uint32)}).write(str(path))


def test_a_file_without_point_bits_has_the_papers(tmp_path):
    openexr_file(tmp_path / "v1.bxl", np.full((3, 3), 0xC0))
    assert bixels.read(tmp_path / "v1.bxl").point_bits == 3


@pytest.mark.parametrize("bad", [2, 8])
def test_files_with_point_bits_outside_the_range_are_refused(tmp_path, bad):
    openexr_file(tmp_path / "bad.bxl", np.full((3, 3), 0xC0), **{"bixel:pointBits": bad})
    for reader in (bixels.read, bixels.read_info):
        with pytest.raises(bixels.BixelsFileError, match=f"bixel:pointBits is {bad}"):
            reader(tmp_path / "bad.bxl")


def test_file_codes_above_their_point_bits_are_refused_naming_the_sample(tmp_path):
    codes = np.full((3, 4), 3 << 8)
    codes[1, 2] = 1 << 10
    openexr_file(tmp_path / "over.bxl", codes, **{"bixel:pointBits": 4})
    with pytest.raises(bixels.BixelsFileError, match="column 2, row 1; with bixel:pointBits 4 codes are 0-1023"):
        bixels.read(tmp_path / "over.bxl")


# --- rasterising on finer grids -------------------------------------------------------------------

def random_lines(rng, count, size):
    """Straight open lines at random angles and offsets, ends inside the tile grid."""
    lines = []
    for _ in range(count):
        c = rng.uniform(4, size - 5, 2)
        a = rng.uniform(0, math.pi)
        half = rng.uniform(2, 4)
        d = half * np.array([math.cos(a), math.sin(a)])
        lines.append(np.array([c - d, c + d]))
    return lines


def deviation(line, p, size):
    r = bixels.rasterize([line], size, size, point_bits=p)
    assert r.point_bits == p
    return hausdorff([line], stored_segments(r.codes, p))


def test_straight_lines_are_stored_within_a_fiftieth_of_a_sample_with_six_point_bits():
    rng = np.random.default_rng(140)
    worst = {p: 0.0 for p in ALL_BITS}
    mean = {p: 0.0 for p in ALL_BITS}
    lines = random_lines(rng, 40, 16)
    for line in lines:
        for p in ALL_BITS:
            d = deviation(line, p, 16)
            worst[p] = max(worst[p], d)
            mean[p] += d / len(lines)
    assert worst[6] <= 0.02, worst
    # Finer grids, closer boundaries: the largest deviation is at most half a grid step's
    # diagonal plus the oracle's sampling, and the mean falls with every bit.
    for p in ALL_BITS:
        assert worst[p] <= math.sqrt(2) / 2 ** (p + 1) + 0.004, (p, worst)
    assert all(mean[p + 1] < mean[p] for p in range(3, 7)), mean


@pytest.mark.parametrize("radius", [2.3, 4.1, 7.6, 15.2])
def test_circles_come_closer_with_more_point_bits(radius):
    cx, cy = 19.37, 18.61
    t = np.linspace(0, 2 * math.pi, 2001)
    circle = np.column_stack([cx + radius * np.cos(t), cy + radius * np.sin(t)])
    circle[-1] = circle[0]
    d = {p: deviation(circle, p, 40) for p in (3, 6)}
    assert d[6] < d[3], d
    # The points themselves lie on the circle to within half a grid step's diagonal.
    r = bixels.rasterize([circle], 40, 40, point_bits=6)
    for q in boundary_points(r.codes, 6).values():
        assert abs(math.dist(q, (cx, cy)) - radius) <= d[6] + 1e-9


@pytest.mark.parametrize("p", [4, 6, 7])
def test_labels_and_masks_take_point_bits(p):
    labels = np.zeros((12, 12), np.int64)
    labels[:, 5:] = 1
    assert bixels.codes_from_labels(labels, point_bits=p).point_bits == p
    mask = np.clip(np.linspace(-2, 2, 12)[None, :].repeat(12, 0) + 0.37, 0, 1)
    r = bixels.codes_from_mask(mask, point_bits=p)
    assert r.point_bits == p and r.codes.dtype == bixels.code_dtype(p)


def test_make_takes_the_boundaries_point_bits_and_refuses_others():
    line = [np.array([[0.3, 2.2], [9.4, 6.9]])]
    pixels = np.random.default_rng(3).random((10, 12), np.float32)
    for p in (3, 5):
        r = bixels.rasterize(line, 12, 10, point_bits=p)
        img = bixels.make(pixels, boundaries=r)
        assert img.point_bits == p
        np.testing.assert_array_equal(img.codes, r.codes)
        assert bixels.make(pixels, boundaries=line, point_bits=p).point_bits == p
    with pytest.raises(bixels.BixelsError, match="rasterised with 5 point bits, point_bits= asks for 7"):
        bixels.make(pixels, boundaries=r, point_bits=7)
    assert bixels.make(pixels).point_bits == 3  # codes given as they are: the paper's


# --- resampling ---------------------------------------------------------------------------------

@pytest.mark.parametrize("p", [3, 5, 7])
def test_resize_and_warp_keep_the_sources_point_bits_unless_told(p):
    line = [np.array([[0.3, 2.2], [13.4, 8.9]])]
    img = bixels.make(np.random.default_rng(4).random((12, 14), np.float32), boundaries=line, point_bits=p)
    assert bixels.resize(img, 2).point_bits == p
    assert bixels.resize(img, 2, point_bits=6).point_bits == 6
    shift = np.array([[1.0, 0.0, 0.5], [0.0, 1.0, 0.25]])
    assert bixels.warp_bixels(img, shift).point_bits == p
    moved = bixels.warp_bixels(img, shift, point_bits=4)
    assert moved.point_bits == 4 and moved.codes.dtype == np.uint16
    with pytest.raises(bixels.BixelsError, match="point_bits is 9"):
        bixels.resize(img, 2, point_bits=9)


# --- the command line ------------------------------------------------------------------------

ENV = {**os.environ, "PYTHONPATH": os.pathsep.join(
    filter(None, [str(Path(bixels.__file__).parents[1]), os.environ.get("PYTHONPATH")]))}


def bixels_command(*args, cwd, ok=True):
    done = subprocess.run([sys.executable, "-m", "bixels", *map(str, args)], cwd=cwd, capture_output=True,
                          text=True, timeout=300, env=ENV)
    assert (done.returncode == 0) == ok, done.stderr
    return done


def test_point_bits_on_the_command_line(tmp_path):
    pixels = np.random.default_rng(5).random((16, 20, 3))
    bixels.write_pixels(tmp_path / "px.png", pixels)
    (tmp_path / "b.svg").write_text('<svg xmlns="http://www.w3.org/2000/svg" width="20" height="16">'
                                    '<circle cx="9.3" cy="8.1" r="5.2" fill="none" stroke="black"/></svg>')
    bixels_command("make", "px.png", "-b", "b.svg", "--point-bits", "5", "-o", "m.bxl", cwd=tmp_path)
    assert bixels.read(tmp_path / "m.bxl").point_bits == 5
    assert "point bits: 5 (boundary points on a 1/32 sample grid)" in bixels_command(
        "info", "m.bxl", cwd=tmp_path).stdout
    bixels_command("resize", "m.bxl", "--scale", "2", "-o", "r.bxl", cwd=tmp_path)
    assert bixels.read(tmp_path / "r.bxl").point_bits == 5
    bixels_command("resize", "m.bxl", "--scale", "2", "--point-bits", "7", "-o", "r7.bxl", cwd=tmp_path)
    assert bixels.read(tmp_path / "r7.bxl").point_bits == 7
    bixels_command("warp", "m.bxl", "--rotate", "10", "--point-bits", "3", "-o", "w.bxl", cwd=tmp_path)
    assert bixels.read(tmp_path / "w.bxl").point_bits == 3
    refused = bixels_command("warp", "m.bxl", "--rotate", "10", "--point-bits", "3", "-o", "w.png",
                             cwd=tmp_path, ok=False)
    assert "--point-bits applies to bixel outputs" in refused.stderr and not (tmp_path / "w.png").exists()
    refused = bixels_command("make", "px.png", "--point-bits", "8", "-o", "x.bxl", cwd=tmp_path, ok=False)
    assert "--point-bits" in refused.stderr and "invalid choice" in refused.stderr


@pytest.mark.parametrize("p", [3, 6])
def test_canonicalizing_keeps_the_codes_view(p):
    """The codes are rewritten in place: a view taken before sees the canonical codes."""
    rng = np.random.default_rng(40 + p)
    img = bixels.BixelImage(np.zeros((6, 7), np.float32), random_codes(rng, (6, 7), p), point_bits=p)
    view = img.codes
    img.canonicalize_codes()
    np.testing.assert_array_equal(view, img.codes)
    assert (view[-1, :] >> (2 * p + 1) & 1).all() and (view[:, -1] >> (2 * p) & 1).all()
