"""Inputs the fuzzers once broke the readers with (tests/fuzz/regressions: SVG drawings,
bixel files): each gives codes or an image, or a BixelsError naming the file, never another
exception; and does so within bounds (1 GiB of address space, 30 s), as work bombs among
them once did not."""

from pathlib import Path

import pytest

import bixels
from support.bounded import bounded

REGRESSIONS = Path(__file__).parent / "fuzz" / "regressions"
SVG_INPUTS = sorted((REGRESSIONS / "svg").glob("*.svg"))
EXR_INPUTS = sorted(p for p in (REGRESSIONS / "exr_read").iterdir() if p.name != "README")


@pytest.mark.parametrize("path", SVG_INPUTS, ids=[p.name for p in SVG_INPUTS])
def test_svg_regression_input(path: Path):
    try:
        bixels.rasterize(str(path), 24, 16)
    except bixels.BixelsError as e:
        assert str(path) in str(e)


REPLAY = """
    import bixels
    try:
        {call}
        print("done")
    except bixels.BixelsError as e:
        print("refused" if {path!r} in str(e) else "unnamed: " + str(e))
"""


@pytest.mark.parametrize("path, call", [(p, "bixels.rasterize({path!r}, 24, 16)") for p in SVG_INPUTS]
                         + [(p, "bixels.read({path!r})") for p in EXR_INPUTS],
                         ids=[p.name for p in SVG_INPUTS + EXR_INPUTS])
def test_regression_inputs_are_bounded(path: Path, call: str):
    out = bounded(REPLAY.format(call=call.format(path=str(path)), path=str(path)))
    assert out in ("done\n", "refused\n"), out
