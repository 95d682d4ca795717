"""Bixel files (spec section 8) through the real OpenEXR library, the PyPI OpenEXR module
and Debian's exrheader, and the pixel-image helpers."""

from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

import bixels
from support.bixel_files import (canonical_codes, patch_channel_sampling, patch_data_window,
                         random_image)

OpenEXR = pytest.importorskip("OpenEXR")

LOSSLESS = ["none", "rle", "zips", "zip", "piz"]


def bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, np.float32).view(np.uint32)


def write_plain_exr(path: Path, channels: dict, **header) -> None:
    h = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage, **header}
    # The PyPI module takes each array's memory as it lies: pass contiguous ones.
    OpenEXR.File(h, {k: np.ascontiguousarray(v) for k, v in channels.items()}).write(str(path))


def raises_file_error(path: Path, *words: str):
    """Reads path expecting BixelsFileError naming the file and each of words."""
    with pytest.raises(bixels.BixelsFileError) as info:
        bixels.read(path)
    message = str(info.value)
    assert str(path) in message
    for w in words:
        assert w in message, message
    return message


# Round trips -------------------------------------------------------------------------


def test_float_round_trip_is_bit_exact(tmp_path):
    img = random_image(31, 19, 4, seed=1)
    special = np.array([0.0, -0.0, np.inf, -np.inf, np.nan, 1e-42, -3.4e38, 65504.0], np.float32)
    img.samples[0, : special.size, 0] = special
    bixels.write(tmp_path / "a.bxl", img)
    back = bixels.read(tmp_path / "a.bxl")
    assert back.channel_names == ["R", "G", "B", "A"]
    np.testing.assert_array_equal(bits(back.samples), bits(img.samples))
    np.testing.assert_array_equal(back.codes, canonical_codes(img))


def test_codes_are_written_canonical_and_read_as_stored(tmp_path):
    img = random_image(9, 7, 1, seed=2)
    assert not np.array_equal(img.codes, canonical_codes(img))  # the test needs raw codes
    bixels.write(tmp_path / "c.bxl", img)
    stored = OpenEXR.File(str(tmp_path / "c.bxl"), separate_channels=True).channels()["bixel.code"].pixels
    np.testing.assert_array_equal(stored, canonical_codes(img).astype(np.uint32))


def test_half_round_trip_rounds_to_half(tmp_path):
    img = random_image(20, 11, 3, seed=3)
    bixels.write(tmp_path / "h.bxl", img, half=True)
    info = bixels.read_info(tmp_path / "h.bxl")
    assert info["channel_types"] == ["half"] * 3
    back = bixels.read(tmp_path / "h.bxl")
    np.testing.assert_array_equal(back.samples, img.samples.astype(np.float16).astype(np.float32))
    np.testing.assert_array_equal(back.codes, canonical_codes(img))


@pytest.mark.parametrize("names", [["Y"], ["Y", "A"], ["R", "G", "B"], ["R", "G", "B", "A"],
                                   ["R", "G", "B", "A", "Z"], ["depth", "id.x", "id.y"]])
def test_channel_names_round_trip(tmp_path, names):
    img = random_image(8, 6, len(names), seed=4, names=names)
    bixels.write(tmp_path / "n.bxl", img)
    back = bixels.read(tmp_path / "n.bxl")
    assert back.channel_names == names
    np.testing.assert_array_equal(back.samples, img.samples)


def test_channels_come_colour_first_whatever_the_writer_order(tmp_path):
    img = random_image(5, 4, 4, seed=5, names=["Z", "B", "A", "R"])
    bixels.write(tmp_path / "o.bxl", img)
    back = bixels.read(tmp_path / "o.bxl")
    assert back.channel_names == ["R", "B", "A", "Z"]
    for c, name in enumerate(back.channel_names):
        np.testing.assert_array_equal(back.samples[..., c], img.samples[..., img.channel_names.index(name)])


@pytest.mark.parametrize("compression", bixels.COMPRESSIONS)
def test_every_compression_keeps_codes_and_lossless_ones_samples(tmp_path, compression):
    img = random_image(40, 35, 3, seed=6)
    img.samples[...] = np.clip(img.samples, 0, 1)
    bixels.write(tmp_path / "z.bxl", img, compression=compression)
    assert bixels.read_info(tmp_path / "z.bxl")["compression"] == compression
    back = bixels.read(tmp_path / "z.bxl")
    np.testing.assert_array_equal(back.codes, canonical_codes(img))
    if compression in LOSSLESS:
        np.testing.assert_array_equal(bits(back.samples), bits(img.samples))
    else:
        np.testing.assert_allclose(back.samples, img.samples, atol=0.2)


def test_unknown_compression_is_refused_before_any_file_exists(tmp_path):
    with pytest.raises(bixels.BixelsError, match="unknown EXR compression 'lzw'"):
        bixels.write(tmp_path / "u.bxl", random_image(), compression="lzw")
    assert list(tmp_path.iterdir()) == []


def test_attributes_pass_through(tmp_path):
    attrs = {"comment": "a disc", "frame": 12, "exposure": 0.1, "owner:name": "x"}
    bixels.write(tmp_path / "m.bxl", random_image(), attributes=attrs)
    info = bixels.read_info(tmp_path / "m.bxl")
    assert info["attributes"] == attrs
    assert info["version"] == 1 and info["has_codes"]
    assert (info["width"], info["height"]) == (23, 17)


@pytest.mark.parametrize("bad", [{"bixel:version": 2}, {"channels": "x"}, {"dataWindow": 1}, {"": 1}])
def test_reserved_attribute_names_are_refused(tmp_path, bad):
    with pytest.raises(bixels.BixelsError, match="reserved"):
        bixels.write(tmp_path / "r.bxl", random_image(), attributes=bad)


def test_attribute_values_must_be_str_int_or_float(tmp_path):
    with pytest.raises(bixels.BixelsError, match="must be a str, int or float"):
        bixels.write(tmp_path / "r.bxl", random_image(), attributes={"a": [1, 2]})


@pytest.mark.parametrize("names", [["R", "R", "B"], ["bixel.code", "G", "B"], ["", "G", "B"]])
def test_bad_channel_names_are_refused(tmp_path, names):
    img = random_image()
    img.channel_names = names
    with pytest.raises(bixels.BixelsError):
        bixels.write(tmp_path / "b.bxl", img)
    assert list(tmp_path.iterdir()) == []


def test_write_replaces_an_old_file_and_leaves_no_temporary(tmp_path):
    bixels.write(tmp_path / "a.bxl", random_image(seed=1))
    img = random_image(seed=2)
    bixels.write(tmp_path / "a.bxl", img)
    assert [p.name for p in tmp_path.iterdir()] == ["a.bxl"]
    np.testing.assert_array_equal(bixels.read(tmp_path / "a.bxl").samples, img.samples)


def test_new_files_get_the_usual_permissions(tmp_path):
    bixels.write(tmp_path / "p.bxl", random_image())
    umask = os.umask(0)
    os.umask(umask)
    assert (tmp_path / "p.bxl").stat().st_mode & 0o777 == 0o666 & ~umask


# Other EXR readers and writers -------------------------------------------------------


def test_plain_exr_reads_without_boundaries(tmp_path):
    rgb = np.random.default_rng(7).random((12, 9, 3), dtype=np.float32)
    write_plain_exr(tmp_path / "p.exr", {"R": rgb[..., 0], "G": rgb[..., 1], "B": rgb[..., 2]})
    info = bixels.read_info(tmp_path / "p.exr")
    assert not info["has_codes"] and info["version"] == 0
    img = bixels.read(tmp_path / "p.exr")
    assert img.channel_names == ["R", "G", "B"] and not img.has_boundaries()
    assert (img.codes == 0xC0).all()
    np.testing.assert_array_equal(img.samples, rgb)


def tiles(size: int):
    t = OpenEXR.TileDescription()
    t.xSize = t.ySize = size
    t.mode = OpenEXR.ONE_LEVEL
    return t


def test_tiled_plain_exr_reads(tmp_path):
    y = np.random.default_rng(14).random((10, 12), dtype=np.float32)
    write_plain_exr(tmp_path / "t.exr", {"Y": y}, type=OpenEXR.tiledimage, tiles=tiles(4))
    np.testing.assert_array_equal(bixels.read(tmp_path / "t.exr").samples[..., 0], y)


@pytest.mark.parametrize("mode", ["MIPMAP_LEVELS", "RIPMAP_LEVELS"])
@pytest.mark.parametrize("rounding", ["ROUND_DOWN", "ROUND_UP"])
def test_tiled_exr_with_levels_reads_its_first_level(tmp_path, mode, rounding):
    """The chunk offset table holds every level's tiles (the PyPI module writes level 0 only,
    leaving the others' offsets zero): its size must be counted as OpenEXR counts it."""
    y = np.random.default_rng(15).random((37, 53), dtype=np.float32)
    t = tiles(8)
    t.ySize = 5
    t.mode, t.roundingMode = getattr(OpenEXR, mode), getattr(OpenEXR, rounding)
    write_plain_exr(tmp_path / "l.exr", {"Y": y}, type=OpenEXR.tiledimage, tiles=t)
    np.testing.assert_array_equal(bixels.read(tmp_path / "l.exr").samples[..., 0], y)


def test_multi_part_exr_is_refused_rather_than_read_in_part(tmp_path):
    """Reading part 0 would drop the others without a word."""
    parts = [OpenEXR.Part({"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage, "name": n},
                          {"Y": np.full((40, 5), v, np.float32)}) for n, v in [("first", 1.0), ("second", 2.0)]]
    OpenEXR.File(parts).write(str(tmp_path / "m.exr"))
    for read in (bixels.read, bixels.read_info):
        with pytest.raises(bixels.BixelsFileError, match=r"m\.exr': it is a multi-part OpenEXR file \(2 parts\); "
                                                         r"bixel files have one part"):
            read(tmp_path / "m.exr")


def test_single_part_exr_written_as_multi_part_reads(tmp_path):
    """A file with the multi-part flag and one part is one image."""
    y = np.random.default_rng(3).random((40, 5), dtype=np.float32)
    part = OpenEXR.Part({"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage, "name": "only"},
                        {"Y": y})
    OpenEXR.File([part]).write(str(tmp_path / "one.exr"))
    np.testing.assert_array_equal(bixels.read(tmp_path / "one.exr").samples[..., 0], y)


def test_pypi_openexr_reads_our_files(tmp_path):
    img = random_image(14, 10, 3, seed=8)
    bixels.write(tmp_path / "a.bxl", img, half=True)
    f = OpenEXR.File(str(tmp_path / "a.bxl"), separate_channels=True)
    assert f.header()["bixel:version"] == 1 and f.header()["bixel:pointBits"] == 3
    channels = f.channels()
    assert sorted(channels) == ["B", "G", "R", "bixel.code"]
    code = channels["bixel.code"].pixels
    assert code.dtype == np.uint32
    np.testing.assert_array_equal(code, canonical_codes(img))
    assert channels["R"].pixels.dtype == np.float16
    np.testing.assert_array_equal(channels["G"].pixels, img.samples[..., 1].astype(np.float16))


def test_we_read_files_written_by_pypi_openexr(tmp_path):
    rng = np.random.default_rng(9)
    y = rng.random((7, 13), dtype=np.float32)
    codes = rng.integers(0, 256, (7, 13)).astype(np.uint32)
    write_plain_exr(tmp_path / "w.exr", {"Y": y, "bixel.code": codes}, **{"bixel:version": 1})
    img = bixels.read(tmp_path / "w.exr")
    assert img.channel_names == ["Y"]
    np.testing.assert_array_equal(img.samples[..., 0], y)
    np.testing.assert_array_equal(img.codes, codes.astype(np.uint8))


def test_exrheader_reads_our_files(tmp_path):
    exrheader = shutil.which("exrheader")
    if exrheader is None:
        pytest.skip("exrheader is not installed (Debian package openexr)")
    bixels.write(tmp_path / "a.bxl", random_image(), compression="piz")
    out = subprocess.run([exrheader, str(tmp_path / "a.bxl")], capture_output=True, text=True,
                         check=True).stdout
    assert "bixel.code, 32-bit unsigned integer, sampling 1 1" in out
    assert "R, 32-bit floating-point" in out
    assert "bixel:version (type int): 1" in out and "bixel:pointBits (type int): 3" in out
    assert "compression (type compression): piz" in out


# Files that must be refused ----------------------------------------------------------


def test_missing_file(tmp_path):
    raises_file_error(tmp_path / "nothing.bxl", "No such file")


def test_folder(tmp_path):
    raises_file_error(tmp_path, "folder")


@pytest.mark.parametrize("content", [b"", b"v/1", b"\x89PNG\r\n\x1a\n" + bytes(100), b"hello world" * 10])
def test_not_exr(tmp_path, content):
    (tmp_path / "x.bxl").write_bytes(content)
    raises_file_error(tmp_path / "x.bxl", "not an OpenEXR file")


@pytest.mark.parametrize("compression", ["zip", "none", "piz"])
@pytest.mark.parametrize("eighth", range(1, 8))
def test_truncated(tmp_path, compression, eighth):
    bixels.write(tmp_path / "a.bxl", random_image(60, 50, 3, seed=10), compression=compression)
    data = (tmp_path / "a.bxl").read_bytes()
    (tmp_path / "t.bxl").write_bytes(data[: len(data) * eighth // 8])
    raises_file_error(tmp_path / "t.bxl", "truncated or corrupt")


@pytest.mark.parametrize("dtype, name", [(np.float16, "HALF"), (np.float32, "FLOAT")])
def test_code_channel_of_wrong_type(tmp_path, dtype, name):
    y = np.zeros((4, 5), np.float32)
    write_plain_exr(tmp_path / "w.bxl", {"Y": y, "bixel.code": np.full((4, 5), 192, dtype)})
    raises_file_error(tmp_path / "w.bxl", f"bixel.code is {name}", "UINT")
    with pytest.raises(bixels.BixelsFileError):
        bixels.read_info(tmp_path / "w.bxl")


def test_code_values_over_255(tmp_path):
    codes = np.full((4, 5), 192, np.uint32)
    codes[2, 3] = 300
    write_plain_exr(tmp_path / "v.bxl", {"Y": np.zeros((4, 5), np.float32), "bixel.code": codes})
    raises_file_error(tmp_path / "v.bxl", "300", "column 3, row 2", "0-255")


def test_sub_sampled_code_channel(tmp_path):
    bixels.write(tmp_path / "s.bxl", random_image(8, 8, 1))
    patch_channel_sampling(tmp_path / "s.bxl", b"bixel.code", 2, 2)
    raises_file_error(tmp_path / "s.bxl", "bixel.code is sub-sampled")


def test_uint_sample_channel(tmp_path):
    write_plain_exr(tmp_path / "u.exr", {"id": np.zeros((3, 3), np.uint32),
                                         "Y": np.zeros((3, 3), np.float32)})
    raises_file_error(tmp_path / "u.exr", "channel id is UINT")


def test_data_window_not_at_origin_is_refused(tmp_path):
    window = (np.array([10, 20], np.int32), np.array([14, 27], np.int32))
    write_plain_exr(tmp_path / "o.exr", {"Y": np.zeros((8, 5), np.float32)}, dataWindow=window)
    raises_file_error(tmp_path / "o.exr", "data window starts at (10, 20)", "--origin")


@pytest.mark.parametrize("window", [(0, 0, 999_999, 999_999), (0, 0, 2**31 - 2, 2**31 - 2),
                                    (0, 0, 16383, 16384)])
def test_absurd_dimensions_are_refused_before_allocating(tmp_path, window):
    bixels.write(tmp_path / "big.bxl", random_image(4, 4, 3))
    patch_data_window(tmp_path / "big.bxl", *window)
    # With 1 GiB of address space, allocating the claimed image would fail with MemoryError.
    script = textwrap.dedent(f"""
        import resource, bixels
        resource.setrlimit(resource.RLIMIT_AS, (1 << 30, 1 << 30))
        try:
            bixels.read({str(tmp_path / "big.bxl")!r})
        except bixels.BixelsFileError as e:
            print(e)
    """)
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60,
                         env={**os.environ, "OMP_NUM_THREADS": "1"})
    assert out.returncode == 0, out.stderr
    assert "more than this reader accepts" in out.stdout and "big.bxl" in out.stdout


def test_tiny_tiles_over_a_huge_window_are_refused(tmp_path):
    """Tiles of 1 x 1 over 2^28 samples would make OpenEXR allocate 2 GiB of tile offsets."""
    write_plain_exr(tmp_path / "t.exr", {"Y": np.zeros((4, 4), np.float32)}, type=OpenEXR.tiledimage,
                    tiles=tiles(1))
    patch_data_window(tmp_path / "t.exr", 0, 0, 16383, 16383)
    raises_file_error(tmp_path / "t.exr", "tiles of 1 x 1")


def test_newer_bixel_version_is_refused(tmp_path):
    channels = {"Y": np.zeros((2, 2), np.float32), "bixel.code": np.full((2, 2), 192, np.uint32)}
    write_plain_exr(tmp_path / "n.bxl", channels, **{"bixel:version": 2})
    raises_file_error(tmp_path / "n.bxl", "bixel:version 2 is newer")


# Failed writes keep the old file -----------------------------------------------------


def test_missing_output_folder(tmp_path):
    with pytest.raises(bixels.BixelsFileError, match="no/such/folder/a.bxl"):
        bixels.write(tmp_path / "no" / "such" / "folder" / "a.bxl", random_image())


def test_output_path_is_a_folder(tmp_path):
    (tmp_path / "d.bxl").mkdir()
    with pytest.raises(bixels.BixelsFileError, match="d.bxl"):
        bixels.write(tmp_path / "d.bxl", random_image())
    assert [p.name for p in tmp_path.iterdir()] == ["d.bxl"]


def test_read_only_folder_keeps_the_old_file(tmp_path):
    bixels.write(tmp_path / "a.bxl", random_image(seed=1))
    old = (tmp_path / "a.bxl").read_bytes()
    tmp_path.chmod(0o555)
    try:
        if os.access(tmp_path, os.W_OK):
            pytest.skip("this user (root) may write into read-only folders; the file-size test covers it")
        with pytest.raises(bixels.BixelsFileError, match="a.bxl"):
            bixels.write(tmp_path / "a.bxl", random_image(seed=2))
    finally:
        tmp_path.chmod(0o755)
    assert (tmp_path / "a.bxl").read_bytes() == old


def test_write_failing_midway_keeps_the_old_file(tmp_path):
    """A file-size limit makes the write fail part way, even for root."""
    bixels.write(tmp_path / "a.bxl", random_image(seed=1))
    old = (tmp_path / "a.bxl").read_bytes()
    script = textwrap.dedent(f"""
        import resource, signal, numpy as np, bixels
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (20000, 20000))
        img = bixels.BixelImage(np.random.default_rng(0).random((300, 300, 3), dtype=np.float32))
        try:
            bixels.write({str(tmp_path / "a.bxl")!r}, img, compression="none")
        except bixels.BixelsFileError as e:
            print("refused:", e)
    """)
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert "refused:" in out.stdout and "a.bxl" in out.stdout
    assert (tmp_path / "a.bxl").read_bytes() == old
    assert [p.name for p in tmp_path.iterdir()] == ["a.bxl"]


def test_a_writer_killed_midway_leaves_the_old_file_and_a_named_temporary(tmp_path):
    """SIGKILL gives no chance to clean up: the old file stays whole, and the only leftover
    is the hidden temporary beside it, named after it."""
    bixels.write(tmp_path / "a.bxl", random_image(seed=1))
    old = (tmp_path / "a.bxl").read_bytes()
    # ZIP over random floats is slow enough (seconds) to be caught part way.
    script = textwrap.dedent(f"""
        import numpy as np, bixels
        img = bixels.BixelImage(np.random.default_rng(0).random((1500, 1500, 4), dtype=np.float32))
        bixels.write({str(tmp_path / "a.bxl")!r}, img, compression="zip")
    """)
    writer = subprocess.Popen([sys.executable, "-c", script])
    try:
        while not any(p.name != "a.bxl" and p.stat().st_size > 0 for p in tmp_path.iterdir()):
            assert writer.poll() is None, "the writer ended before it could be killed"
            time.sleep(0.001)
        os.kill(writer.pid, signal.SIGKILL)
    finally:
        writer.kill()
        writer.wait()
    assert writer.returncode == -signal.SIGKILL
    assert (tmp_path / "a.bxl").read_bytes() == old
    leftovers = sorted(p.name for p in tmp_path.iterdir())
    assert len(leftovers) == 2 and re.fullmatch(r"\.a\.bxl\.tmp-[0-9a-f]{8}", leftovers[0]), leftovers
    bixels.write(tmp_path / "a.bxl", random_image(seed=2))  # a stale temporary is no obstacle
    np.testing.assert_array_equal(bixels.read(tmp_path / "a.bxl").samples, random_image(seed=2).samples)


@pytest.fixture
def small_disk(tmp_path):
    """A 1 MiB tmpfs, mounted for the test (root only)."""
    folder = tmp_path / "small"
    folder.mkdir()
    if os.geteuid() != 0 or shutil.which("mount") is None:
        pytest.skip("mounting a small tmpfs needs root and mount(8)")
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", str(folder)],
                       capture_output=True, text=True)
    if r.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {r.stderr.strip()}")
    try:
        yield folder
    finally:
        subprocess.run(["umount", str(folder)], check=True)


def test_a_full_disk_fails_the_write_naming_the_file_and_keeps_the_old_one(small_disk):
    bixels.write(small_disk / "a.bxl", random_image(seed=1))
    old = (small_disk / "a.bxl").read_bytes()
    big = bixels.BixelImage(np.random.default_rng(3).random((400, 400, 3), dtype=np.float32))  # 2.5 MB
    with pytest.raises(bixels.BixelsFileError) as e:
        bixels.write(small_disk / "a.bxl", big, compression="none")
    assert str(small_disk / "a.bxl") in str(e.value) and "No space left on device" in str(e.value)
    assert (small_disk / "a.bxl").read_bytes() == old
    assert [p.name for p in small_disk.iterdir()] == ["a.bxl"]


# Pixel images ------------------------------------------------------------------------


def test_8_bit_png_maps_v_over_255(tmp_path):
    import imagecodecs
    v = np.arange(256, dtype=np.uint8).reshape(16, 16)
    rgb = np.stack([v, 255 - v, v // 2], axis=-1)
    (tmp_path / "a.png").write_bytes(imagecodecs.png_encode(rgb))
    px = bixels.read_pixels(tmp_path / "a.png")
    assert px.dtype == np.float32 and px.shape == (16, 16, 3)
    np.testing.assert_array_equal(px, rgb.astype(np.float32) / np.float32(255))


def test_16_bit_colour_png_keeps_16_bits(tmp_path):
    import imagecodecs
    rgb = np.random.default_rng(11).integers(0, 65536, (5, 7, 3)).astype(np.uint16)
    (tmp_path / "a.png").write_bytes(imagecodecs.png_encode(rgb))
    np.testing.assert_array_equal(bixels.read_pixels(tmp_path / "a.png"),
                                  rgb.astype(np.float32) / np.float32(65535))


@pytest.mark.parametrize("name, depth, tolerance", [
    ("a.png", "uint8", 0.5 / 255), ("a.png", "uint16", 0.5 / 65535), ("a.tif", "uint8", 0.5 / 255),
    ("a.tif", "uint16", 0.5 / 65535), ("a.tif", "float", 0), ("a.exr", "float", 0), ("a.exr", "half", 1e-3),
    ("a.jpg", "uint8", 0.05)])
@pytest.mark.parametrize("channels", [1, 3])
def test_pixels_round_trip(tmp_path, name, depth, tolerance, channels):
    px = np.random.default_rng(12).random((16, 24, channels), dtype=np.float32)
    if name.endswith(".jpg"):
        px = np.repeat(np.repeat(px[::8, ::8], 8, 0), 8, 1)  # flat 8 x 8 blocks survive JPEG
    bixels.write_pixels(tmp_path / name, px, depth=depth)
    back = bixels.read_pixels(tmp_path / name)
    assert back.shape == px.shape and back.dtype == np.float32
    np.testing.assert_allclose(back, px, atol=tolerance, rtol=0)


def test_write_pixels_clips_and_maps_nan_to_zero(tmp_path):
    px = np.array([[[-0.5], [0.25], [2.0], [np.nan]]], np.float32)
    bixels.write_pixels(tmp_path / "c.png", px)
    expected = np.array([0, 64, 255, 0], np.float32) / np.float32(255)
    np.testing.assert_array_equal(bixels.read_pixels(tmp_path / "c.png")[0, :, 0], expected)


def test_pixel_files_other_readers_see(tmp_path):
    """The PNG is a real PNG (read by imagecodecs), the EXR a plain EXR (PyPI OpenEXR)."""
    import imagecodecs
    px = np.random.default_rng(13).random((4, 6, 3), dtype=np.float32)
    bixels.write_pixels(tmp_path / "a.png", px, depth="uint16")
    np.testing.assert_array_equal(imagecodecs.png_decode((tmp_path / "a.png").read_bytes()),
                                  np.rint(px * 65535).astype(np.uint16))
    bixels.write_pixels(tmp_path / "a.exr", px)
    channels = OpenEXR.File(str(tmp_path / "a.exr"), separate_channels=True).channels()
    assert sorted(channels) == ["B", "G", "R"]
    np.testing.assert_array_equal(channels["R"].pixels, px[..., 0])


def test_pixel_errors_name_the_file(tmp_path):
    with pytest.raises(bixels.BixelsFileError, match="missing.png"):
        bixels.read_pixels(tmp_path / "missing.png")
    (tmp_path / "bad.png").write_bytes(b"not a png at all")
    with pytest.raises(bixels.BixelsFileError, match="bad.png"):
        bixels.read_pixels(tmp_path / "bad.png")
    with pytest.raises(bixels.BixelsFileError, match="unknown extension '.gif'"):
        bixels.read_pixels(tmp_path / "a.gif")
    bixels.write(tmp_path / "b.exr", random_image())
    with pytest.raises(bixels.BixelsFileError, match="bixel file; use bixels.read"):
        bixels.read_pixels(tmp_path / "b.exr")
    with pytest.raises(bixels.BixelsFileError, match="no/such"):
        bixels.write_pixels(tmp_path / "no" / "such" / "a.png", np.zeros((2, 2)))
    with pytest.raises(bixels.BixelsError, match="depth"):
        bixels.write_pixels(tmp_path / "a.jpg", np.zeros((2, 2)), depth="uint16")
    with pytest.raises(bixels.BixelsError, match="channels"):
        bixels.write_pixels(tmp_path / "a.jpg", np.zeros((2, 2, 2)))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["b.exr", "bad.png"]


def test_a_header_attribute_claiming_more_than_the_file_is_refused_before_allocating(tmp_path):
    """An attribute's size field of 2 GB in a file of a few hundred bytes: OpenEXR would
    allocate it before finding the end of the file; the reader refuses it first, within a
    1 GB address space."""
    path = tmp_path / "bomb.bxl"
    bixels.write(path, bixels.BixelImage(np.zeros((3, 4, 1), np.float32)))
    data = bytearray(path.read_bytes())
    at = data.index(b"bixel:model\x00string\x00") + len(b"bixel:model\x00string\x00")
    data[at:at + 4] = (2_000_000_000).to_bytes(4, "little")
    path.write_bytes(bytes(data))
    code = ("import bixels, sys\n"
            "try:\n    bixels.read(sys.argv[1])\nexcept bixels.BixelsFileError as e:\n    print(e)\n")
    done = subprocess.run(["prlimit", "--as=1000000000", sys.executable, "-c", code, str(path)],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert "bixel:model (string) claims 2000000000 bytes, more than the file holds" in done.stdout, done.stdout


@pytest.mark.parametrize("compression", ["zip", "piz", "none"])
def test_any_thread_count_reads_and_writes_the_same_file(tmp_path, compression):
    rng = np.random.default_rng(11)
    img = bixels.BixelImage(rng.uniform(-1, 1, (700, 300, 3)).astype(np.float32),
                            rng.integers(0, 256, (700, 300), dtype=np.uint8))
    paths = []
    for threads in (1, 2, 0):
        path = tmp_path / f"t{threads}.bxl"
        bixels.write(path, img, compression=compression, threads=threads)
        paths.append(path)
    assert len({p.read_bytes() for p in paths}) == 1  # the same bytes whatever the threads
    for threads in (1, 3):
        back = bixels.read(paths[0], threads=threads)
        np.testing.assert_array_equal(back.samples, img.samples)
        np.testing.assert_array_equal(back.codes, bixels.read(paths[0], threads=1).codes)


@pytest.mark.parametrize("compression", bixels.COMPRESSIONS)
def test_flat_images_compress_far_and_still_read(tmp_path, compression):
    """The expansion bound that refuses tiny files claiming huge images must leave the most
    compressible real files alone: constant images, in every codec."""
    img = bixels.BixelImage(np.zeros((1024, 2048, 3), np.float32))
    for half in (False, True):
        bixels.write(tmp_path / "flat.bxl", img, compression=compression, half=half)
        np.testing.assert_array_equal(bixels.read(tmp_path / "flat.bxl").samples, img.samples)
