"""The bixels command on real files, checking what it writes, not only its exit status."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import bixels
from bixels import cli

WIDTH, HEIGHT = 48, 40
# The command runs in other folders: it must find the same bixels as these tests.
ENV = {**os.environ, "PYTHONPATH": os.pathsep.join(
    filter(None, [str(Path(bixels.__file__).parents[1]), os.environ.get("PYTHONPATH")]))}


def run(*args: str, cwd: Path, ok: bool = True) -> subprocess.CompletedProcess:
    done = subprocess.run([sys.executable, "-m", "bixels", *args], cwd=cwd, capture_output=True,
                          text=True, timeout=300, env=ENV)
    if ok:
        assert done.returncode == 0, f"bixels {' '.join(args)}:\n{done.stdout}\n{done.stderr}"
    return done


@pytest.fixture
def scene(tmp_path: Path) -> Path:
    """A disk over a background: pixels (area-sampled), its outline as SVG, a mask, labels."""
    ss = 8
    ys, xs = (np.mgrid[0:HEIGHT * ss, 0:WIDTH * ss] + 0.5) / ss  # pixel units
    inside = (xs - 20.5) ** 2 + (ys - 18.5) ** 2 < 12.3 ** 2
    cover = inside.reshape(HEIGHT, ss, WIDTH, ss).mean(axis=(1, 3))[:, :, None]
    pixels = cover * [0.9, 0.3, 0.2] + (1 - cover) * [0.1, 0.2, 0.6]
    bixels.write_pixels(tmp_path / "pixels.png", pixels)
    bixels.write_pixels(tmp_path / "mask.png", cover)
    labels = inside.astype(np.float32)[:, :, None] * [1.0, 0.0, 0.0]
    bixels.write_pixels(tmp_path / "labels.png", labels)  # at 8x the pixels' size
    (tmp_path / "disk.svg").write_text(
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}">'
        '<circle cx="20.5" cy="18.5" r="12.3" fill="none" stroke="black"/></svg>')
    return tmp_path


def test_make_render_info_boundaries_overlay(scene: Path):
    made = run("make", "pixels.png", "-b", "disk.svg", "-o", "disk.bxl", cwd=scene)
    assert "final residual" in made.stdout and "junctions" in made.stdout
    img = bixels.read(scene / "disk.bxl")
    assert (img.width, img.height, img.channels) == (WIDTH, HEIGHT, 3)
    np.testing.assert_array_equal(img.codes, bixels.rasterize(str(scene / "disk.svg"), WIDTH, HEIGHT).codes)
    pixels = bixels.read_pixels(scene / "pixels.png")
    np.testing.assert_allclose(bixels.render(img, 1, filter="box"), pixels, atol=1e-4)

    run("render", "disk.bxl", "--scale", "2.5", "-o", "big.exr", cwd=scene)
    big = bixels.read_pixels(scene / "big.exr")
    assert big.shape == (100, 120, 3)
    np.testing.assert_allclose(big, bixels.render(img, 2.5), atol=1e-6)

    run("render", "disk.bxl", "--scale", "4", "--roi", "10,20,70,50", "-o", "crop.exr", cwd=scene)
    np.testing.assert_allclose(bixels.read_pixels(scene / "crop.exr"),
                               bixels.render(img, 4)[20:50, 10:70], atol=1e-6)

    info = run("info", "disk.bxl", cwd=scene).stdout
    stats = img.boundary_stats()
    assert f"{WIDTH} x {HEIGHT}" in info and "R float, G float, B float" in info
    assert f"boundary points: {stats['points']}" in info
    assert f"closed loops: {stats['closed_loops']}" in info and stats["closed_loops"] == 1
    assert "display model: area" in info

    run("boundaries", "disk.bxl", "-o", "out.svg", cwd=scene)
    np.testing.assert_array_equal(bixels.rasterize(str(scene / "out.svg"), WIDTH, HEIGHT).codes, img.codes)

    run("overlay", "disk.bxl", "--scale", "3", "-o", "overlay.png", cwd=scene)
    assert bixels.read_pixels(scene / "overlay.png").shape == (HEIGHT * 3, WIDTH * 3, 3)


def test_make_with_the_area_model(scene: Path):
    run("make", "pixels.png", "-b", "disk.svg", "--model", "area", "-o", "area.bxl", cwd=scene)
    img = bixels.read(scene / "area.bxl")
    want = bixels.make(bixels.read_pixels(scene / "pixels.png"), img.codes, filter="box", model="area",
                       point_bits=img.point_bits)
    np.testing.assert_allclose(img.samples, want.samples, atol=1e-5)


def test_make_from_mask_and_labels(scene: Path):
    run("make", "pixels.png", "--mask", "mask.png", "-o", "m.bxl", cwd=scene)
    run("make", "pixels.png", "--labels", "labels.png", "-o", "l.bxl", cwd=scene)
    for name in ("m.bxl", "l.bxl"):
        img = bixels.read(scene / name)
        assert img.boundary_stats()["closed_loops"] == 1, name


def test_huge_render_is_written_strip_by_strip(scene: Path, monkeypatch):
    run("make", "pixels.png", "-b", "disk.svg", "-o", "disk.bxl", cwd=scene)
    monkeypatch.setattr(cli, "STRIP_THRESHOLD", 10_000)
    assert cli.main(["--quiet", "render", str(scene / "disk.bxl"), "--scale", "6", "--depth", "float",
                     "-o", str(scene / "huge.tif")]) == 0
    img = bixels.read(scene / "disk.bxl")
    np.testing.assert_allclose(bixels.read_pixels(scene / "huge.tif"), bixels.render(img, 6), atol=1e-6)
    assert cli.main(["--quiet", "render", str(scene / "disk.bxl"), "--scale", "6",
                     "-o", str(scene / "huge.png")]) == 1


def test_plugin_path_holds_the_plugin(tmp_path: Path):
    folder = Path(run("plugin-path", cwd=tmp_path).stdout.strip())
    assert (folder / "bixel.imageio.so").is_file()


@pytest.mark.parametrize("args, message", [
    (["render", "missing.bxl", "-o", "a.png"], "missing.bxl"),
    (["make", "pixels.png", "-b", "broken.svg", "-o", "a.bxl"], "broken.svg"),
    (["make", "missing.png", "-b", "disk.svg", "-o", "a.bxl"], "missing.png"),
    (["info", "pixels.png"], "pixels.png"),
])
def test_errors_are_one_line_naming_the_file(scene: Path, args, message):
    (scene / "broken.svg").write_text("<svg><path d='M 0 0 L")
    done = run(*args, cwd=scene, ok=False)
    assert done.returncode == 1
    assert done.stderr.count("\n") == 1 and done.stderr.startswith("bixels: error:")
    assert message in done.stderr and "Traceback" not in done.stderr
    assert not (scene / "a.png").exists() and not (scene / "a.bxl").exists()


def test_debug_shows_the_traceback(tmp_path: Path):
    done = run("--debug", "render", "missing.bxl", "-o", "a.png", cwd=tmp_path, ok=False)
    assert done.returncode != 0 and "Traceback" in done.stderr


@pytest.mark.parametrize("scale", ["0", "-2", "nan", "abc"])
def test_bad_scale_is_a_usage_error(scene: Path, scale):
    done = run("render", "disk.bxl", "--scale", scale, "-o", "a.png", cwd=scene, ok=False)
    assert done.returncode == 2 and "--scale" in done.stderr


def test_failed_commands_leave_outputs_alone(scene: Path):
    run("make", "pixels.png", "-b", "disk.svg", "-o", "disk.bxl", cwd=scene)
    done = run("render", "disk.bxl", "-o", "no/such/folder/a.png", cwd=scene, ok=False)
    assert done.returncode == 1 and "no/such/folder/a.png" in done.stderr
    (scene / "old.png").write_bytes(b"the user's file")
    done = run("render", "disk.bxl", "--roi", "0,0,9999,5", "-o", "old.png", cwd=scene, ok=False)
    assert done.returncode == 1 and "roi" in done.stderr.lower()
    assert (scene / "old.png").read_bytes() == b"the user's file"
    assert sorted(p.name for p in scene.iterdir() if p.name.startswith(".")) == []


def test_every_subcommand_explains_itself_with_an_example(tmp_path: Path):
    for name, example in cli.EXAMPLES.items():
        out = run(name, "--help", cwd=tmp_path).stdout
        assert "example:" in out and example in out, name


def test_resize_writes_the_library_result(scene: Path):
    run("make", "pixels.png", "-b", "disk.svg", "-o", "disk.bxl", cwd=scene)
    img = bixels.read(scene / "disk.bxl")
    done = run("resize", "disk.bxl", "--scale", "2", "-o", "big.bxl", cwd=scene)
    assert "dropped loops" in done.stdout
    big, expected = bixels.read(scene / "big.bxl"), bixels.resize(img, 2)
    np.testing.assert_array_equal(big.codes, expected.codes)
    np.testing.assert_array_equal(big.samples, expected.samples)
    run("resize", "big.bxl", "--size", f"{WIDTH}x{HEIGHT}", "-o", "back.bxl", cwd=scene)
    assert bixels.read(scene / "back.bxl").samples.shape == (HEIGHT, WIDTH, 3)


def test_warp_writes_the_library_result(scene: Path):
    from bixels import transforms

    run("make", "pixels.png", "-b", "disk.svg", "-o", "disk.bxl", cwd=scene)
    img = bixels.read(scene / "disk.bxl")
    center = ((WIDTH - 1) / 2, (HEIGHT - 1) / 2)
    run("warp", "disk.bxl", "--rotate", "30", "--scale", "2", "-o", "turned.exr", cwd=scene)
    np.testing.assert_allclose(bixels.read_pixels(scene / "turned.exr"),
                               bixels.warp(img, transforms.rotation(30, center), scale=2), atol=1e-6)
    run("warp", "disk.bxl", "--matrix", "1,0,3,0,1,-2", "-o", "moved.exr", cwd=scene)
    np.testing.assert_allclose(bixels.read_pixels(scene / "moved.exr"),
                               bixels.warp(img, [[1, 0, 3], [0, 1, -2]]), atol=1e-6)
    field = np.zeros((HEIGHT, WIDTH, 3), np.float32)
    field[:, :, 0] = 1.5  # every destination sample shows the source 1.5 samples right of it
    bixels.write_pixels(scene / "field.exr", field)
    run("warp", "disk.bxl", "--field", "field.exr", "-o", "shifted.exr", cwd=scene)
    np.testing.assert_allclose(bixels.read_pixels(scene / "shifted.exr"),
                               bixels.warp(img, [[1, 0, -1.5], [0, 1, 0]]), atol=1e-5)
    run("warp", "disk.bxl", "--swirl", "90", "-o", "swirled.bxl", cwd=scene)
    swirled = bixels.read(scene / "swirled.bxl")
    assert (swirled.width, swirled.height) == (WIDTH, HEIGHT) and swirled.has_boundaries()


def test_warp_refuses_a_field_without_two_channels(scene: Path):
    run("make", "pixels.png", "-b", "disk.svg", "-o", "disk.bxl", cwd=scene)
    done = run("warp", "disk.bxl", "--field", "mask.png", "-o", "x.png", cwd=scene, ok=False)
    assert done.returncode == 1 and "needs two channels" in done.stderr


def test_make_without_boundaries_displays_the_pixels_and_render_takes_the_model(scene: Path):
    run("make", "pixels.png", "--no-detect", "-o", "plain.bxl", cwd=scene)
    img = bixels.read(scene / "plain.bxl")
    assert not img.has_boundaries() and img.model == "area"
    run("render", "plain.bxl", "-o", "back.exr", cwd=scene)
    np.testing.assert_allclose(bixels.read_pixels(scene / "back.exr"), bixels.read_pixels(scene / "pixels.png"),
                               atol=1e-5)
    run("render", "plain.bxl", "--model", "paper", "-o", "samples.exr", cwd=scene)
    np.testing.assert_allclose(bixels.read_pixels(scene / "samples.exr"), img.samples, atol=1e-6)


def test_strip_render_size_rounds_halves_up_as_the_library(scene: Path, monkeypatch):
    """A render written strip by strip takes its size from the library, which rounds halves
    up: 33 x 2.5 = 82.5 and 47 x 1.5 = 70.5 give 83 and 71 (Python's round(): 82 and 70);
    and it is the file the whole-image writer writes (depth, compression, alpha tag)."""
    import tifffile

    rgba = np.random.default_rng(3).random((33, 47, 4), np.float32)
    bixels.write(scene / "odd.bxl", bixels.BixelImage(rgba))
    monkeypatch.setattr(cli, "STRIP_THRESHOLD", 100)
    for scale, size in ((2.5, (118, 83)), (1.5, (71, 50))):
        out, whole_out = scene / f"odd-{scale}.tif", scene / f"whole-{scale}.tif"
        assert cli.main(["render", str(scene / "odd.bxl"), "--scale", str(scale), "-o", str(out), "-q"]) == 0
        whole = bixels.render(bixels.read(scene / "odd.bxl"), scale)
        bixels.write_pixels(whole_out, whole)
        strips = bixels.read_pixels(out)
        assert strips.shape[1::-1] == size
        np.testing.assert_array_equal(strips, bixels.read_pixels(whole_out))
        with tifffile.TiffFile(out) as a, tifffile.TiffFile(whole_out) as b:
            pa, pb = a.pages[0], b.pages[0]
            assert (pa.dtype, pa.compression, pa.extrasamples) == (pb.dtype, pb.compression, pb.extrasamples)
            assert pa.compression != 1 and pa.dtype == np.uint8 and len(pa.extrasamples) == 1


def test_warp_to_bixels_refuses_display_options(scene: Path):
    run("make", "pixels.png", "-b", "disk.svg", "-o", "disk.bxl", cwd=scene)
    r = run("warp", "disk.bxl", "--rotate", "30", "--scale", "4", "-o", "w.bxl", cwd=scene, ok=False)
    assert r.returncode == 1 and "--scale and --model apply to pixel outputs" in r.stderr, r.stderr
    assert not (scene / "w.bxl").exists()
