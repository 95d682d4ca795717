"""SVG inputs the fuzzer once broke the reader with (tests/fuzz/regressions/svg): each gives
codes or a BixelsError naming the file, never another exception."""

from pathlib import Path

import pytest

import bixels

INPUTS = sorted((Path(__file__).parent / "fuzz" / "regressions" / "svg").glob("*.svg"))


@pytest.mark.parametrize("path", INPUTS, ids=[p.name for p in INPUTS])
def test_svg_regression_input(path: Path):
    try:
        bixels.rasterize(str(path), 24, 16)
    except bixels.BixelsError as e:
        assert str(path) in str(e)
