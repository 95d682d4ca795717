"""The defaults agree across the four surfaces (spec sections 6 and 7: model "area", filter
"box", q = 4), by behaviour: the same pixels and SVG boundaries made with no options through
Python (bixels.make + bixels.write), the command line (`bixels make`) and the OpenImageIO
plugin (`oiiotool --attrib bixel:boundaries`, C++) give the same file, and a file rendered
with no options through bixels.render, `bixels render` and `oiiotool --iconfig bixel:scale`
gives the same pixels. The signatures' defaults are bixels._core.DEFAULTS, the C++ ones."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest

import bixels
from bixels import _core, cli
from test_cli import run as run_cli
from test_plugin import OIIOTOOL, env, format_of, run  # noqa: F401 (the fixture)
from test_plugin_model import stored_model

SVG = ('<svg xmlns="http://www.w3.org/2000/svg" width="24" height="16">'
       '<polygon points="2,2 20,3 12,14"/><circle cx="17" cy="10" r="4"/></svg>')


@pytest.fixture
def inputs(tmp_path):
    y, x = np.mgrid[0:16, 0:24] / 24
    px = np.stack([x, y, 0.3 + 0 * x], -1)
    px[4:9, 6:12] = [0.9, 0.5, 0.2]
    px[10:15, 14:20] = [0.1, 0.8, 0.6]
    bixels.write_pixels(tmp_path / "px.png", px)
    (tmp_path / "b.svg").write_text(SVG)
    return tmp_path


def test_the_library_defaults_are_the_specs():
    assert _core.DEFAULTS["render"]["filter"] == "box" and _core.DEFAULTS["render"]["supersample"] == 4
    assert _core.DEFAULTS["make"]["model"] == "area" and _core.DEFAULTS["make"]["filter"] == "box"
    assert _core.DEFAULTS["make"]["supersample"] == _core.DEFAULTS["render"]["supersample"]


def test_made_with_no_options_python_command_line_and_plugin_agree(env, inputs):
    pixels = bixels.read_pixels(inputs / "px.png")
    bixels.write(inputs / "a.bxl", bixels.make(pixels, boundaries=str(inputs / "b.svg")))
    run_cli("make", "px.png", "-b", "b.svg", "-o", "b.bxl", cwd=inputs)
    r = run(env, OIIOTOOL, inputs / "px.png", "--attrib", "bixel:boundaries", inputs / "b.svg",
            "-o", inputs / "c.bxl", ok=False)
    if "built without the SVG reader" in r.stdout + r.stderr:
        pytest.skip("the plugin was built without SVG++ (Debian: libsvgpp-dev)")
    assert r.returncode == 0, r.stdout + r.stderr
    assert format_of(env, inputs / "c.bxl") == "bixel"

    made = {name: bixels.read(inputs / f"{name}.bxl") for name in "abc"}
    assert made["a"].boundary_stats()["points"] > 20  # the boundaries are there
    for name in "bc":
        np.testing.assert_array_equal(made[name].codes, made["a"].codes, err_msg=name)
        np.testing.assert_allclose(made[name].samples, made["a"].samples, rtol=0, atol=1e-5, err_msg=name)
    models = {name: (img.model, stored_model(inputs / f"{name}.bxl")) for name, img in made.items()}
    assert set(models.values()) == {(_core.DEFAULTS["make"]["model"],) * 2}, models
    # made for the default display: read back with no options it shows the pixels
    np.testing.assert_allclose(bixels.render(made["a"]), pixels, rtol=0, atol=1e-5)


@pytest.mark.parametrize("model", ["area", "paper"])
def test_rendered_with_no_options_python_command_line_and_plugin_agree(env, inputs, model):
    pixels = bixels.read_pixels(inputs / "px.png")
    path = inputs / "f.bxl"
    bixels.write(path, bixels.make(pixels, boundaries=str(inputs / "b.svg"), model=model))
    img = bixels.read(path)
    assert img.model == model
    run_cli("render", "f.bxl", "--scale", "3", "-o", "r.exr", cwd=inputs)
    run(env, OIIOTOOL, "--iconfig", "bixel:scale", "3", path, "-d", "float", "-o", inputs / "o.exr")
    assert format_of(env, path) == "bixel"
    expected = bixels.render(img, 3)
    d = _core.DEFAULTS["render"]
    np.testing.assert_array_equal(
        expected, bixels.render(img, 3, filter=d["filter"], supersample=d["supersample"], model=model))
    for name in ("r.exr", "o.exr"):
        got = bixels.read_pixels(inputs / name)
        assert got.shape == expected.shape == (48, 72, 3), name
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-5, err_msg=name)
    # The choice matters for this image: another model or filter shows something else.
    other = "paper" if model == "area" else "area"
    assert np.abs(bixels.render(img, 3, model=other) - expected).max() > 1e-3
    assert np.abs(bixels.render(img, 3, filter="tent") - expected).max() > 1e-3


def signature_defaults(line: str) -> dict:
    """The defaults of a pybind11 signature line `name(arg: type = default, ...) -> type`."""
    head = line.split(" -> ")[0]
    tree = ast.parse(f"def {head}: pass")
    args = tree.body[0].args
    positional = args.args[len(args.args) - len(args.defaults):]
    pairs = list(zip(positional, args.defaults)) + list(zip(args.kwonlyargs, args.kw_defaults))
    return {a.arg: ast.literal_eval(d) for a, d in pairs if d is not None}


def stub_defaults() -> dict[str, dict]:
    """The defaults of every function (and BixelImage.__init__) in the typed stubs."""
    tree = ast.parse((Path(bixels.__file__).parent / "_core.pyi").read_text())
    out = {}
    for node in tree.body:
        bodies = [(node.name, node)] if isinstance(node, ast.FunctionDef) else []
        if isinstance(node, ast.ClassDef):
            bodies = [(f"{node.name}.{f.name}", f) for f in node.body if isinstance(f, ast.FunctionDef)]
        for name, f in bodies:
            positional = f.args.args[len(f.args.args) - len(f.args.defaults):]
            pairs = [*zip(positional, f.args.defaults), *zip(f.args.kwonlyargs, f.args.kw_defaults)]
            out[name] = {a.arg: ast.literal_eval(d) for a, d in pairs if isinstance(d, ast.Constant)}
    return out


CHECKED = {  # callable: the DEFAULTS table its display or make options come from
    "render": "render", "render_strips": "render", "warp": "render", "make": "make",
}


def check_defaults(defaults: dict, table: str, where: str):
    expected = _core.DEFAULTS[table]
    shared = set(defaults) & set(expected)
    assert shared, where
    assert {k: defaults[k] for k in shared} == {k: expected[k] for k in shared}, where
    if "model" in defaults:  # render-like calls: None is the image's own model
        assert defaults["model"] == (expected["model"] if table == "make" else None), where


@pytest.mark.parametrize("name", sorted(CHECKED))
def test_signature_defaults_are_the_cpp_defaults(name):
    line = getattr(_core, name).__doc__.strip().splitlines()[0]
    check_defaults(signature_defaults(line), CHECKED[name], f"{name} signature: {line}")
    check_defaults(stub_defaults()[name], CHECKED[name], f"{name} in _core.pyi")


def test_image_defaults():
    line = _core.BixelImage.__init__.__doc__.strip().splitlines()[0]
    assert signature_defaults(line)["model"] == _core.DEFAULTS["make"]["model"]
    assert stub_defaults()["BixelImage.__init__"]["model"] == _core.DEFAULTS["make"]["model"]


def test_command_line_defaults_are_the_cpp_defaults():
    parser = cli.build_parser()
    make = parser.parse_args(["make", "p.png", "-o", "o.bxl"])
    for option, key in [("filter", "filter"), ("model", "model"), ("supersample", "supersample"),
                        ("tol", "tol"), ("solver", "method")]:
        assert getattr(make, option) == _core.DEFAULTS["make"][key], option
    render = parser.parse_args(["render", "i.bxl", "-o", "o.png"])
    for option in ("scale", "filter", "supersample"):
        assert getattr(render, option) == _core.DEFAULTS["render"][option], option
    assert render.model is None  # the file's model
