"""Messages that say what is wrong, and no silent changes: each test is a finding of
"hostile input and careless use, round two" (an arc's tiny radii, a huge warp matrix, a
header-only EXR through the plugin, bixel:version, NULs in names, the plugin's bixel:raw
hint, samples beyond HALF's range)."""

from __future__ import annotations

import math
import os
import shutil
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import bixels
from bixels.svg import read_svg
from support.bixel_files import random_image

OpenEXR = pytest.importorskip("OpenEXR")
OIIOTOOL, IINFO = shutil.which("oiiotool"), shutil.which("iinfo")
needs_oiio = pytest.mark.skipif(None in (OIIOTOOL, IINFO),
                                reason="OpenImageIO's tools are not installed (Debian: openimageio-tools)")

# The command runs in other folders: it must find the same bixels as these tests.
ENV = {**os.environ, "PYTHONPATH": os.pathsep.join(
    filter(None, [str(Path(bixels.__file__).parents[1]), os.environ.get("PYTHONPATH")]))}


def cli(*args, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "bixels", *map(str, args)], cwd=cwd, capture_output=True,
                          text=True, timeout=300, env=ENV)


@pytest.fixture(scope="module")
def plugin_env():
    folder = bixels.plugin_path()
    return {**os.environ, "OIIO_LIBRARY_PATH": folder, "OPENIMAGEIO_PLUGIN_PATH": folder}


def oiio(env, *args) -> subprocess.CompletedProcess:
    return subprocess.run([str(a) for a in args], capture_output=True, text=True, env=env, timeout=300)


def write_plain_exr(path: Path, channels: dict, **header) -> None:
    h = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage, **header}
    OpenEXR.File(h, {k: np.ascontiguousarray(v) for k, v in channels.items()}).write(str(path))


def bixel_channels(w=6, h=4) -> dict:
    return {"Y": np.zeros((h, w), np.float32), "bixel.code": np.full((h, w), 0xC0, np.uint32)}


# 1. An arc whose radii are far too small is the half-ellipse SVG 1.1 F.6.6 scales them to.


@pytest.mark.parametrize("radius", ["1e-300", "1e-320", "1e-10"])
def test_an_arc_with_tiny_radii_is_a_half_circle_on_its_chord(tmp_path, radius):
    path = tmp_path / "arc.svg"
    path.write_text('<svg xmlns="http://www.w3.org/2000/svg" width="24" height="16">'
                    f'<path d="M 1 1 A {radius} {radius} 0 0 1 5 5"/></svg>')
    (line,) = read_svg(path, 24, 16)
    # SVG point (u, v) is sample point (u - 0.5, v - 0.5): the chord's midpoint (3, 3).
    np.testing.assert_allclose(line[0], [0.5, 0.5], atol=1e-12)
    np.testing.assert_allclose(line[-1], [4.5, 4.5], atol=1e-12)
    assert len(line) > 4
    r = np.hypot(line[:, 0] - 2.5, line[:, 1] - 2.5)
    np.testing.assert_allclose(r, math.sqrt(8), rtol=1e-9)
    # Sweep flag 1 (angles increasing, y down): the half on the side of (5, 1), sample (4.5, 0.5).
    assert (line[1:-1, 0] - line[1:-1, 1] > 0).all()


def test_a_non_finite_arc_radius_is_still_refused(tmp_path):
    path = tmp_path / "arc.svg"
    path.write_text('<svg xmlns="http://www.w3.org/2000/svg" width="24" height="16">'
                    '<path d="M 1 1 A 1e999 1 0 0 1 5 5"/></svg>')
    with pytest.raises(bixels.BixelsError, match="not finite"):
        read_svg(path, 24, 16)


# 2. A warp matrix too large to invert is not called singular.


@pytest.fixture
def small_bxl(tmp_path) -> Path:
    bixels.write(tmp_path / "in.bxl", random_image(8, 6))
    return tmp_path / "in.bxl"


def test_a_huge_warp_matrix_is_not_called_singular(tmp_path, small_bxl):
    done = cli("warp", small_bxl, "--matrix", "1e300,0,0,0,1e300,0", "-o", "w.png", cwd=tmp_path)
    message = done.stdout + done.stderr
    assert done.returncode != 0, message
    assert "singular" not in message and "inf" not in message.replace("info", ""), message
    assert "too large" in message and "inverse" in message, message
    assert not (tmp_path / "w.png").exists()


def test_a_singular_warp_matrix_keeps_its_message(tmp_path, small_bxl):
    done = cli("warp", small_bxl, "--matrix", "1,2,0,2,4,0", "-o", "w.png", cwd=tmp_path)
    assert done.returncode != 0 and "singular" in done.stderr, done.stderr


def test_a_tiny_inverse_is_computed_not_refused():
    img = random_image(8, 6)
    big = np.array([[1e150, 0, 0], [0, 1e150, 0]])
    out = bixels.warp(img, big, size=(8, 6))
    assert out.shape[:2] == (6, 8)


# 3. A header-only EXR through the plugin: the reader's message, not "unknown error".


def header_only(path: Path) -> Path:
    """A small bixel file cut right after its header, before the offset table."""
    bixels.write(path, random_image(4, 3))
    data = path.read_bytes()
    # After magic and version: attributes: name\0 type\0 size(4) value; the header ends at a lone NUL.
    pos = 8
    while data[pos] != 0:
        pos = data.index(b"\x00", pos) + 1  # name
        pos = data.index(b"\x00", pos) + 1  # type
        (size,) = struct.unpack_from("<i", data, pos)
        pos += 4 + size
    pos += 1
    path.write_bytes(data[:pos + 1])
    return path


@needs_oiio
@pytest.mark.parametrize("tool", ["oiiotool", "iinfo"])
def test_a_header_only_exr_through_the_plugin_says_why(tmp_path, plugin_env, tool):
    path = header_only(tmp_path / "x.exr")
    with pytest.raises(bixels.BixelsFileError, match="truncated") as info:
        bixels.read(path)
    reason = str(info.value)
    if tool == "oiiotool":
        done = oiio(plugin_env, OIIOTOOL, path, "-o", tmp_path / "y.png")
    else:
        done = oiio(plugin_env, IINFO, "-v", path)
    message = done.stdout + done.stderr
    assert done.returncode != 0, message
    assert "unknown error" not in message, message
    # OpenImageIO shows its openexr reader's reason (it tried that reader first, by the name) or,
    # when the bixel reader is the one that says, the bixel reader's.
    assert "Unexpected end of file" in message or reason.split(": ", 1)[-1] in message, (message, reason)


@needs_oiio
def test_a_header_only_bxl_through_the_plugin_says_why(tmp_path, plugin_env):
    path = header_only(tmp_path / "x.bxl")
    done = oiio(plugin_env, OIIOTOOL, path, "-o", tmp_path / "y.png")
    message = done.stdout + done.stderr
    assert done.returncode != 0 and "its pixel data is truncated" in message, message


# 4. One check of bixel:version for read_info and read.


@pytest.mark.parametrize("version", [-5, 0, 2])
def test_read_info_and_read_refuse_the_same_versions(tmp_path, version):
    path = tmp_path / "v.bxl"
    write_plain_exr(path, bixel_channels(), **{"bixel:version": version})
    for call in (bixels.read_info, bixels.read):
        with pytest.raises(bixels.BixelsFileError, match=f"bixel:version {version}"):
            call(path)


def test_bixel_version_1_and_absent_are_read(tmp_path):
    write_plain_exr(tmp_path / "one.bxl", bixel_channels(), **{"bixel:version": 1})
    write_plain_exr(tmp_path / "none.exr", {"Y": np.zeros((4, 6), np.float32)})
    assert bixels.read_info(tmp_path / "one.bxl")["version"] == 1
    assert bixels.read_info(tmp_path / "none.exr")["version"] == 0
    bixels.read(tmp_path / "one.bxl")
    bixels.read(tmp_path / "none.exr")


# 5. NULs in names would be cut short by OpenEXR.


def test_a_nul_in_a_channel_name_is_refused_naming_it(tmp_path):
    img = random_image(channels=2, names=["R\x00G", "B"])
    with pytest.raises(bixels.BixelsError, match=r"R\\x00G") as info:
        bixels.write(tmp_path / "n.bxl", img)
    assert "NUL" in str(info.value)
    assert list(tmp_path.iterdir()) == []


def test_a_nul_in_an_attribute_name_is_refused_naming_it(tmp_path):
    with pytest.raises(bixels.BixelsError, match=r"a\\x00b") as info:
        bixels.write(tmp_path / "n.bxl", random_image(), attributes={"a\x00b": 1})
    assert "NUL" in str(info.value)
    assert list(tmp_path.iterdir()) == []


# 6. The plugin's bixel:raw hint is 0 or 1.


@needs_oiio
@pytest.mark.parametrize("value", ["5", "abc", "0.5", "-1"])
def test_a_bad_raw_hint_is_refused_naming_it(tmp_path, plugin_env, value):
    bixels.write(tmp_path / "x.bxl", random_image(8, 6))
    out = tmp_path / "y.exr"
    done = oiio(plugin_env, OIIOTOOL, "--iconfig", "bixel:raw", value, tmp_path / "x.bxl", "-d", "float",
                "-o", out)
    message = done.stdout + done.stderr
    assert done.returncode != 0, message
    assert "bixel:raw" in message and value in message, message
    assert not out.exists()


@needs_oiio
@pytest.mark.parametrize("value, channels", [("0", 3), ("1", 4)])
def test_raw_hints_0_and_1_still_work(tmp_path, plugin_env, value, channels):
    bixels.write(tmp_path / "x.bxl", random_image(8, 6))
    done = oiio(plugin_env, OIIOTOOL, "--iconfig", "bixel:raw", value, tmp_path / "x.bxl", "--printinfo")
    assert done.returncode == 0, done.stdout + done.stderr
    assert f"{channels} channel" in done.stdout, done.stdout


# 7. Samples beyond HALF's range are refused when writing HALF, not turned into inf.


def test_writing_half_refuses_samples_beyond_its_range(tmp_path):
    img = random_image(8, 6)
    samples = img.samples.copy()
    samples[2, 5, 1] = 1e6
    samples[4, 1, 0] = -7e4
    img = bixels.BixelImage(samples, img.codes)
    with pytest.raises(bixels.BixelsError) as info:
        bixels.write(tmp_path / "h.bxl", img, half=True)
    message = str(info.value)
    assert "(5, 2)" in message and "G" in message and "1e+06" in message and "FLOAT" in message, message
    assert list(tmp_path.iterdir()) == []
    bixels.write(tmp_path / "f.bxl", img)  # FLOAT holds them
    assert bixels.read(tmp_path / "f.bxl").samples[2, 5, 1] == 1e6


def test_writing_half_keeps_the_largest_half_and_non_finite_samples(tmp_path):
    img = random_image(8, 6)
    samples = img.samples.copy()
    samples[0, 0, 0], samples[0, 1, 0], samples[0, 2, 0] = 65504, np.inf, np.nan
    img = bixels.BixelImage(samples, img.codes)
    bixels.write(tmp_path / "h.bxl", img, half=True)
    back = bixels.read(tmp_path / "h.bxl").samples
    assert back[0, 0, 0] == 65504 and back[0, 1, 0] == np.inf and np.isnan(back[0, 2, 0])


@needs_oiio
def test_the_plugin_refuses_samples_beyond_half_when_writing_half(tmp_path, plugin_env):
    rgb = np.full((4, 6, 3), 0.5, np.float32)
    rgb[1, 3, 2] = 1e6
    write_plain_exr(tmp_path / "p.exr", {"R": rgb[..., 0], "G": rgb[..., 1], "B": rgb[..., 2]})
    out = tmp_path / "h.bxl"
    done = oiio(plugin_env, OIIOTOOL, tmp_path / "p.exr", "-d", "half", "-o", out)
    message = done.stdout + done.stderr
    assert done.returncode != 0, message
    # The writer makes bixels from the pixels, so the first sample beyond HALF may be a neighbour's.
    assert "beyond HALF" in message and "FLOAT" in message, message
    assert not out.exists()

