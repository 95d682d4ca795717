"""The OpenImageIO plugin bixel.imageio.so through Debian's real iinfo, oiiotool and idiff.

Every test checks that the format is `bixel`: without the plugin OpenImageIO opens a .bxl
file with its own openexr reader and says nothing.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import bixels
from support.bixel_files import canonical_codes, edge_image, patch_channel_sampling, random_image

OIIOTOOL, IINFO, IDIFF = (shutil.which(t) for t in ("oiiotool", "iinfo", "idiff"))
pytestmark = pytest.mark.skipif(None in (OIIOTOOL, IINFO, IDIFF),
                                reason="OpenImageIO's tools are not installed (Debian: openimageio-tools)")


@pytest.fixture(scope="module")
def env():
    folder = bixels.plugin_path()
    assert Path(folder, "bixel.imageio.so").is_file()
    # OIIO_LIBRARY_PATH for OpenImageIO 2.x, OPENIMAGEIO_PLUGIN_PATH for 3.x.
    return {**os.environ, "OIIO_LIBRARY_PATH": folder, "OPENIMAGEIO_PLUGIN_PATH": folder}


def run(env, *args, ok=True):
    r = subprocess.run([str(a) for a in args], capture_output=True, text=True, env=env, timeout=300)
    if ok:
        assert r.returncode == 0, f"{args}: {r.stdout}{r.stderr}"
    return r


def format_of(env, path) -> str:
    first_line = run(env, IINFO, "-v", path).stdout.splitlines()[0]
    return first_line.split()[-1]


def rgb_of(path) -> np.ndarray:
    """The pixels of a plain EXR, read by the bixels reader."""
    return bixels.read(path).samples


@pytest.fixture
def disc(tmp_path):
    img = edge_image(24, 16)
    bixels.write(tmp_path / "x.bxl", img, attributes={"note": "a disc", "frame": 7})
    return img, tmp_path / "x.bxl"


def test_iinfo_names_the_bixel_format_and_shows_the_metadata(env, disc):
    _, path = disc
    out = run(env, IINFO, "-v", path).stdout
    assert out.splitlines()[0].split()[-1] == "bixel"
    assert "24 x   16, 3 channel" in out
    assert "channel list: R, G, B" in out
    assert 'note: "a disc"' in out and "frame: 7" in out and "bixel:version: 1" in out


def test_without_the_plugin_openexr_takes_the_file_silently(disc):
    """Why every test checks the format."""
    _, path = disc
    bare = {k: v for k, v in os.environ.items() if k not in ("OIIO_LIBRARY_PATH", "OPENIMAGEIO_PLUGIN_PATH")}
    assert format_of(bare, path) == "openexr"


def test_default_read_is_the_render_at_scale_1(env, disc, tmp_path):
    img, path = disc
    run(env, OIIOTOOL, path, "-o", tmp_path / "y.exr")
    expected = bixels.render(img, 1)
    np.testing.assert_array_equal(rgb_of(tmp_path / "y.exr"), expected)
    bixels.write_pixels(tmp_path / "ref.exr", expected)
    run(env, IDIFF, tmp_path / "y.exr", tmp_path / "ref.exr")


@pytest.mark.parametrize("scale", ["4", "2.5"])
def test_scale_hint_gives_the_enlarged_render(env, disc, tmp_path, scale):
    img, path = disc
    run(env, OIIOTOOL, "--iconfig", "bixel:scale", scale, path, "-o", tmp_path / "z.exr")
    expected = bixels.render(img, float(scale))
    got = rgb_of(tmp_path / "z.exr")
    assert got.shape == expected.shape == (round(16 * float(scale)), round(24 * float(scale)), 3)
    np.testing.assert_array_equal(got, expected)
    bixels.write_pixels(tmp_path / "ref.exr", expected)
    run(env, IDIFF, tmp_path / "z.exr", tmp_path / "ref.exr")


def test_cached_tiles_from_many_threads_match_the_render(env, tmp_path):
    """ImageCache tiles of 4 rows, fetched by 8 threads, come from the plugin's strip cache."""
    img = random_image(70, 50, 3, seed=21)
    bixels.write(tmp_path / "r.bxl", img)
    run(env, OIIOTOOL, "--threads", "8", "--autotile", "4", "--iconfig", "bixel:scale", "3",
        tmp_path / "r.bxl", "-o", tmp_path / "t.exr")
    np.testing.assert_array_equal(rgb_of(tmp_path / "t.exr"), bixels.render(img, 3))


def test_bad_scale_hints_are_errors(env, disc, tmp_path):
    _, path = disc
    for scale in ("-1", "0", "abc"):
        r = run(env, OIIOTOOL, "--iconfig", "bixel:scale", scale, path, "-o", tmp_path / "z.exr", ok=False)
        assert r.returncode == 1 and "scale" in r.stderr, r.stderr
    assert not (tmp_path / "z.exr").exists()


@pytest.mark.parametrize("half", [False, True])
def test_raw_round_trip_is_bit_for_bit(env, tmp_path, half):
    img = random_image(19, 13, 4, seed=22)
    img.model = "paper" if half else "area"
    bixels.write(tmp_path / "x.bxl", img, half=half, attributes={"note": "raw"})
    run(env, OIIOTOOL, "--iconfig", "bixel:raw", "1", tmp_path / "x.bxl", "-d", "half" if half else "float",
        "-d", "bixel.code=uint", "-o", tmp_path / "r.bxl")
    assert format_of(env, tmp_path / "r.bxl") == "bixel"
    before, after = bixels.read(tmp_path / "x.bxl"), bixels.read(tmp_path / "r.bxl")
    assert after.channel_names == ["R", "G", "B", "A"]
    assert bixels.read_info(tmp_path / "r.bxl")["channel_types"] == ["half" if half else "float"] * 4
    np.testing.assert_array_equal(after.samples.view(np.uint32), before.samples.view(np.uint32))
    np.testing.assert_array_equal(after.codes, canonical_codes(img))
    assert bixels.read_info(tmp_path / "r.bxl")["attributes"]["note"] == "raw"
    assert after.model == before.model == img.model  # bixel:model travels through the raw read


@pytest.mark.parametrize("p", range(3, 8))
def test_every_point_bits_reads_and_round_trips_raw(env, tmp_path, p):
    """Spec section 2a: iinfo shows bixel:pointBits; a raw read gives the codes as stored
    and writing them back keeps them and their point bits; the rendered read is the display."""
    rng = np.random.default_rng(30 + p)
    img = bixels.BixelImage(rng.random((13, 17, 3), np.float32),
                            rng.integers(0, 1 << (2 * p + 2), (13, 17)).astype(bixels.code_dtype(p)), point_bits=p)
    bixels.write(tmp_path / "x.bxl", img)
    assert format_of(env, tmp_path / "x.bxl") == "bixel"
    assert f'bixel:pointBits: {p}' in run(env, IINFO, "-v", tmp_path / "x.bxl").stdout
    run(env, OIIOTOOL, "--iconfig", "bixel:raw", "1", tmp_path / "x.bxl", "-d", "float", "-d", "bixel.code=uint",
        "-o", tmp_path / "r.bxl")
    assert format_of(env, tmp_path / "r.bxl") == "bixel"
    back = bixels.read(tmp_path / "r.bxl")
    assert back.point_bits == p
    np.testing.assert_array_equal(back.codes, canonical_codes(img))
    run(env, OIIOTOOL, tmp_path / "x.bxl", "-o", tmp_path / "shown.exr")
    np.testing.assert_allclose(rgb_of(tmp_path / "shown.exr"), bixels.render(img), rtol=0, atol=1e-6)


def test_raw_writes_refuse_codes_beyond_their_point_bits(env, tmp_path):
    img = bixels.BixelImage(np.zeros((4, 4), np.float32), np.full((4, 4), 3 << 10, np.uint16), point_bits=5)
    bixels.write(tmp_path / "x.bxl", img)
    r = run(env, OIIOTOOL, "--iconfig", "bixel:raw", "1", tmp_path / "x.bxl", "-d", "bixel.code=uint",
            "--attrib", "bixel:pointBits", "4", "-o", tmp_path / "r.bxl", ok=False)
    assert r.returncode == 1 and "with bixel:pointBits 4 codes are 0-1023" in r.stderr, r.stderr
    r = run(env, OIIOTOOL, "--iconfig", "bixel:raw", "1", tmp_path / "x.bxl", "-d", "bixel.code=uint",
            "--attrib", "bixel:pointBits", "9", "-o", tmp_path / "r.bxl", ok=False)
    assert r.returncode == 1 and "bixel:pointBits is 9" in r.stderr, r.stderr
    r = run(env, OIIOTOOL, "--iconfig", "bixel:raw", "1", tmp_path / "x.bxl", "-d", "bixel.code=uint",
            "--attrib:type=float", "bixel:pointBits", "5", "-o", tmp_path / "r.bxl", ok=False)
    assert r.returncode == 1 and "bixel:pointBits must be an int" in r.stderr, r.stderr
    assert not (tmp_path / "r.bxl").exists()


def test_raw_codes_survive_oiiotool_converting_every_channel_to_float(env, disc, tmp_path):
    """Without -d, oiiotool holds bixel.code as float; the writer turns it back to UINT."""
    img, path = disc
    run(env, OIIOTOOL, "--iconfig", "bixel:raw", "1", path, "-o", tmp_path / "r.bxl")
    assert format_of(env, tmp_path / "r.bxl") == "bixel"
    np.testing.assert_array_equal(bixels.read(tmp_path / "r.bxl").codes, canonical_codes(img))


def test_png_becomes_a_bixel_file_without_boundaries(env, tmp_path):
    px = np.random.default_rng(23).random((10, 14, 3), dtype=np.float32)
    bixels.write_pixels(tmp_path / "in.png", px)
    run(env, OIIOTOOL, tmp_path / "in.png", "-o", tmp_path / "p.bxl")
    assert format_of(env, tmp_path / "p.bxl") == "bixel"
    info = bixels.read_info(tmp_path / "p.bxl")
    assert info["has_codes"] and info["version"] == 1 and info["channel_types"] == ["float"] * 3
    img = bixels.read(tmp_path / "p.bxl")
    assert not img.has_boundaries() and (img.codes == 0xC0).all() and img.model == "area"
    # Made so that the display is the pixels: the samples are deconvolved.
    np.testing.assert_allclose(bixels.render(img), bixels.read_pixels(tmp_path / "in.png"), atol=1e-5)
    assert np.abs(img.samples - px).max() > 0.05
    # Under the paper's model the samples are the pixels. OpenImageIO scales by 1/255 where
    # read_pixels divides by 255: they differ by an ulp.
    run(env, OIIOTOOL, tmp_path / "in.png", "--attrib", "bixel:model", "paper", "-o", tmp_path / "q.bxl")
    paper = bixels.read(tmp_path / "q.bxl")
    assert paper.model == "paper"
    np.testing.assert_allclose(paper.samples, bixels.read_pixels(tmp_path / "in.png"), rtol=2e-7, atol=0)


def test_half_exr_becomes_a_half_bixel_file_with_the_asked_compression(env, tmp_path):
    px = np.random.default_rng(24).random((6, 9, 1), dtype=np.float32)
    bixels.write_pixels(tmp_path / "in.exr", px, depth="half")
    run(env, OIIOTOOL, tmp_path / "in.exr", "--compression", "piz", "-o", tmp_path / "h.bxl")
    info = bixels.read_info(tmp_path / "h.bxl")
    assert (info["channel_names"], info["channel_types"], info["compression"]) == (["Y"], ["half"], "piz")
    halves = px.astype(np.float16).astype(np.float32)
    # The made samples are stored as HALF: the display is the pixels to HALF's precision.
    np.testing.assert_allclose(bixels.render(bixels.read(tmp_path / "h.bxl")), halves, atol=2e-3)
    run(env, OIIOTOOL, tmp_path / "in.exr", "--attrib", "bixel:model", "paper", "-o", tmp_path / "p.bxl")
    np.testing.assert_array_equal(bixels.read(tmp_path / "p.bxl").samples, halves)


def test_writing_codes_over_255_is_an_error(env, tmp_path):
    r = run(env, OIIOTOOL, "--pattern", "fill:color=0.5", "4x4", "2", "--chnames", "Y,bixel.code",
            "-o", tmp_path / "bad.bxl", ok=False)
    assert r.returncode == 1 and "0-255" in r.stderr, r.stderr
    assert not (tmp_path / "bad.bxl").exists()


def _broken_files(folder: Path) -> dict:
    import OpenEXR
    files = {}
    bixels.write(folder / "good.bxl", random_image(60, 50, 3, seed=25), compression="none")
    data = (folder / "good.bxl").read_bytes()
    for eighth in range(1, 8):
        files[f"truncated at {eighth}/8"] = folder / f"t{eighth}.bxl"
        files[f"truncated at {eighth}/8"].write_bytes(data[: len(data) * eighth // 8])
    files["not EXR"] = folder / "junk.bxl"
    files["not EXR"].write_bytes(b"not an image at all" * 10)
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    y = np.zeros((4, 5), np.float32)
    for name, codes in [("HALF codes", np.full((4, 5), 192, np.float16)),
                        ("FLOAT codes", np.full((4, 5), 192, np.float32)),
                        ("codes over 255", np.full((4, 5), 256, np.uint32))]:
        files[name] = folder / f"{name.replace(' ', '_')}.bxl"
        OpenEXR.File(header, {"Y": y, "bixel.code": codes}).write(str(files[name]))
    files["sub-sampled codes"] = folder / "sub.bxl"
    bixels.write(files["sub-sampled codes"], random_image(8, 8, 1))
    patch_channel_sampling(files["sub-sampled codes"], b"bixel.code", 2, 2)
    return files


def test_broken_files_are_errors_not_crashes(env, tmp_path):
    for problem, path in _broken_files(tmp_path).items():
        out = tmp_path / "out.exr"
        r = run(env, OIIOTOOL, path, "-o", out, ok=False)
        assert r.returncode == 1, f"{problem}: {r.returncode} {r.stderr}"  # negative: killed by a signal
        assert f"cannot read bixel file '{path}'" in r.stderr, f"{problem}: {r.stderr}"
        assert not out.exists(), problem
