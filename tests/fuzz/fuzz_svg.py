"""Coverage-guided fuzzing (atheris) of the SVG-to-codes path through Python: bixels.rasterize
on arbitrary SVG bytes must give codes or raise BixelsError, never another exception, a crash
or a hang. The reader itself is C++ (cpp/src/boundaries/svg_*.cpp), which atheris does not see
into: fuzz_svg_read.cpp fuzzes it with coverage; this harness keeps the bindings' side, how
errors and results cross into Python, under the same inputs.
Run by scripts/fuzz.sh: python tests/fuzz/fuzz_svg.py CORPUS -max_total_time=30."""

import os
import sys
import tempfile

import atheris

with atheris.instrument_imports():
    import bixels
    import bixels.svg  # noqa: F401

PATH = os.path.join(tempfile.gettempdir(), f"bixels-fuzz-{os.getpid()}.svg")


def test_one_input(data: bytes) -> None:
    with open(PATH, "wb") as f:
        f.write(data)
    try:
        bixels.rasterize(PATH, 24, 16)
    except bixels.BixelsError:
        pass  # a clear refusal is the expected outcome for most inputs


if __name__ == "__main__":
    atheris.Setup(sys.argv, test_one_input)
    atheris.Fuzz()
