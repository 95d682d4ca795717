"""The display model (spec sections 6-8) through the OpenImageIO plugin, with Debian's real
oiiotool and iinfo: pixels written as .bxl display as the pixels again, the file records
bixel:model, a version-1 file (no bixel:model) reads as "paper", and the read hints
bixel:model and bixel:filter choose the display. Every file is checked to open as format
"bixel", since without the plugin OpenImageIO reads .bxl with its own openexr reader."""

from __future__ import annotations

import shutil
import subprocess

import numpy as np
import pytest

import bixels
from support.bixel_files import edge_image
from test_plugin import IINFO, OIIOTOOL, env, format_of, pytestmark, run  # noqa: F401 (the fixture, the skip mark)

OpenEXR = pytest.importorskip("OpenEXR")
EXRHEADER = shutil.which("exrheader")


def stored_model(path) -> str | None:
    """bixel:model as the OpenEXR library (PyPI module) reads the header; None if absent."""
    value = OpenEXR.File(str(path), header_only=True).header().get("bixel:model")
    return value.decode() if isinstance(value, bytes) else value


def exrheader_model(path) -> str | None:
    out = subprocess.run([EXRHEADER, str(path)], capture_output=True, text=True, check=True).stdout
    for line in out.splitlines():
        if line.startswith("bixel:model "):
            return line.split('"')[1]
    return None


@pytest.fixture
def pixels_png(tmp_path):
    """8-bit pixels with detail at every scale, so that a display that is not the inverse of
    the make shows."""
    px = np.random.default_rng(31).integers(0, 256, (14, 19, 3)).astype(np.float32) / 255
    bixels.write_pixels(tmp_path / "pixels.png", px)
    assert np.array_equal(bixels.read_pixels(tmp_path / "pixels.png"), px)
    return tmp_path / "pixels.png", px


def test_pixels_written_as_bixels_read_back_as_the_same_pixels(env, tmp_path, pixels_png):
    png, px = pixels_png
    bxl = tmp_path / "x.bxl"
    run(env, OIIOTOOL, png, "-o", bxl)
    assert format_of(env, bxl) == "bixel"
    # Made under the default model, area: a deconvolution, so the samples are not the pixels.
    assert stored_model(bxl) == "area"
    if EXRHEADER:
        assert exrheader_model(bxl) == "area"
    img = bixels.read(bxl)
    assert img.model == "area" and (img.codes == 0xC0).all()
    assert np.abs(img.samples - px).max() > 0.05

    run(env, OIIOTOOL, bxl, "-o", tmp_path / "back.png")
    back = bixels.read_pixels(tmp_path / "back.png")
    np.testing.assert_array_equal(np.round(back * 255), np.round(px * 255))  # the same 8-bit values

    run(env, OIIOTOOL, bxl, "-d", "float", "-o", tmp_path / "back.exr")
    np.testing.assert_allclose(bixels.read_pixels(tmp_path / "back.exr"), px, rtol=0, atol=1e-4)


def test_pixels_written_for_the_paper_model_are_stored_as_they_are(env, tmp_path, pixels_png):
    """--attrib bixel:model paper: with no boundaries the paper's display at scale 1 is the
    samples themselves (spec section 6), so make keeps the pixels; the file says paper."""
    png, px = pixels_png
    bxl = tmp_path / "p.bxl"
    run(env, OIIOTOOL, png, "--attrib", "bixel:model", "paper", "-o", bxl)
    assert format_of(env, bxl) == "bixel" and stored_model(bxl) == "paper"
    np.testing.assert_allclose(bixels.read(bxl).samples, px, rtol=2e-7, atol=0)
    run(env, OIIOTOOL, bxl, "-d", "float", "-o", tmp_path / "back.exr")
    np.testing.assert_allclose(bixels.read_pixels(tmp_path / "back.exr"), px, rtol=0, atol=1e-4)


def test_pixels_written_for_the_tent_read_back_through_the_tent_hint(env, tmp_path, pixels_png):
    """The filter is not stored: bixels made for the tent display the pixels when read with
    the tent, and not with the default box."""
    png, px = pixels_png
    bxl = tmp_path / "t.bxl"
    run(env, OIIOTOOL, png, "--attrib", "bixel:filter", "tent", "-o", bxl)
    assert format_of(env, bxl) == "bixel" and stored_model(bxl) == "area"
    np.testing.assert_allclose(bixels.read(bxl).samples, bixels.make(px, filter="tent").samples, rtol=0, atol=1e-5)
    run(env, OIIOTOOL, "--iconfig", "bixel:filter", "tent", bxl, "-d", "float", "-o", tmp_path / "tent.exr")
    np.testing.assert_allclose(bixels.read_pixels(tmp_path / "tent.exr"), px, rtol=0, atol=1e-4)
    run(env, OIIOTOOL, bxl, "-d", "float", "-o", tmp_path / "box.exr")
    assert np.abs(bixels.read_pixels(tmp_path / "box.exr") - px).max() > 1e-2


def write_version_1(path, img: bixels.BixelImage) -> None:
    """A bixel file as version 1 writers made them: the sample channels, a UINT bixel.code,
    bixel:version 1 and bixel:pointBits 3, and no bixel:model."""
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage,
              "bixel:version": 1, "bixel:pointBits": 3}
    channels = {name: np.ascontiguousarray(img.samples[:, :, c]) for c, name in enumerate(img.channel_names)}
    channels["bixel.code"] = img.codes.astype(np.uint32)
    OpenEXR.File(header, channels).write(str(path))


@pytest.fixture
def version_1(tmp_path):
    img = edge_image(24, 16)  # a disc behind a sharp boundary: the two models differ
    path = tmp_path / "v1.bxl"
    write_version_1(path, img)
    assert stored_model(path) is None
    return img, path


def test_a_version_1_file_reads_as_the_paper_model(env, version_1, tmp_path):
    img, path = version_1
    assert bixels.read_info(path)["model"] == "paper"
    back = bixels.read(path)
    assert back.model == "paper"
    np.testing.assert_array_equal(back.samples, img.samples)
    np.testing.assert_array_equal(bixels.render(back), bixels.render(img, model="paper"))

    assert format_of(env, path) == "bixel"
    assert 'bixel:model: "paper"' in run(env, IINFO, "-v", path).stdout
    run(env, OIIOTOOL, path, "-d", "float", "-o", tmp_path / "shown.exr")
    shown = bixels.read_pixels(tmp_path / "shown.exr")
    np.testing.assert_array_equal(shown, bixels.render(img, model="paper"))
    assert np.abs(shown - bixels.render(img, model="area")).max() > 1e-2  # the model matters here


@pytest.fixture
def area_file(tmp_path):
    """Bixels with boundaries made under the default model, written by bixels.write."""
    truth = edge_image(24, 16)
    img = bixels.make(truth.samples, truth.codes)
    path = tmp_path / "a.bxl"
    bixels.write(path, img)
    assert stored_model(path) == "area"
    img = bixels.read(path)
    shown = bixels.render(img)  # each hint below changes what this image shows
    assert np.abs(bixels.render(img, model="paper") - shown).max() > 1e-2
    assert np.abs(bixels.render(img, filter="tent") - shown).max() > 1e-2
    return img, path


@pytest.mark.parametrize("hints, kwargs", [
    ([], {}),
    (["--iconfig", "bixel:model", "paper"], {"model": "paper"}),
    (["--iconfig", "bixel:model", "area"], {"model": "area"}),
    (["--iconfig", "bixel:filter", "tent"], {"filter": "tent"}),
    (["--iconfig", "bixel:filter", "box"], {"filter": "box"}),
    (["--iconfig", "bixel:model", "paper", "--iconfig", "bixel:filter", "tent", "--iconfig", "bixel:scale", "2.5"],
     {"model": "paper", "filter": "tent", "scale": 2.5}),
])
def test_read_hints_choose_the_display(env, area_file, tmp_path, hints, kwargs):
    img, path = area_file
    assert format_of(env, path) == "bixel"
    run(env, OIIOTOOL, *hints, path, "-d", "float", "-o", tmp_path / "shown.exr")
    expected = bixels.render(img, **kwargs)
    np.testing.assert_array_equal(bixels.read_pixels(tmp_path / "shown.exr"), expected)


def test_the_paper_hint_on_a_version_1_file_and_the_area_hint(env, version_1, tmp_path):
    img, path = version_1
    run(env, OIIOTOOL, "--iconfig", "bixel:model", "area", path, "-d", "float", "-o", tmp_path / "area.exr")
    np.testing.assert_array_equal(bixels.read_pixels(tmp_path / "area.exr"), bixels.render(img, model="area"))


@pytest.mark.parametrize("name, value", [("bixel:model", "gauss"), ("bixel:model", "display"),
                                         ("bixel:filter", "lanczos")])
def test_a_bad_hint_fails_naming_it(env, area_file, tmp_path, name, value):
    _, path = area_file
    out = tmp_path / "shown.exr"
    r = run(env, OIIOTOOL, "--iconfig", name, value, path, "-d", "float", "-o", out, ok=False)
    message = r.stdout + r.stderr
    assert r.returncode != 0, message
    assert name in message and value in message, message
    assert not out.exists()


def test_a_bad_model_attribute_on_write_fails_naming_it(env, tmp_path, pixels_png):
    png, _ = pixels_png
    out = tmp_path / "bad.bxl"
    r = run(env, OIIOTOOL, png, "--attrib", "bixel:model", "gauss", "-o", out, ok=False)
    message = r.stdout + r.stderr
    assert r.returncode != 0 and "bixel:model" in message and "gauss" in message, message
    assert not out.exists()


def test_samples_with_codes_and_no_model_are_stored_as_the_paper_model(env, version_1, tmp_path):
    """A bixel.code channel without bixel:model comes from a version-1 source (spec section
    8): here a version-1 file named .exr, which OpenImageIO reads with its own openexr
    reader, so that no bixel:model reaches the writer."""
    img, path = version_1
    exr, out = tmp_path / "v1.exr", tmp_path / "p.bxl"
    shutil.copy(path, exr)
    run(env, OIIOTOOL, exr, "-d", "float", "-d", "bixel.code=uint", "-o", out)
    assert format_of(env, out) == "bixel" and stored_model(out) == "paper"
    back, original = bixels.read(out), bixels.read(path)
    original.canonicalize_codes()  # as every writer stores them
    np.testing.assert_array_equal(back.samples, img.samples)
    np.testing.assert_array_equal(back.codes, original.codes)
