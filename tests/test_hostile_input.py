"""Hostile input, round two: small files that claim or cause enormous work (SVG drawings
that zigzag or copy path data without end, EXR headers claiming gigabytes of pixels),
inputs that are not regular files. Each probe runs in a child process under a memory
limit and a timeout, and must end in a clear error naming the file and what is wrong,
not in a crash, a MemoryError or a hang."""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

import bixels

# The command line and the child processes must find the same bixels as these tests.
ENV = {**os.environ, "OMP_NUM_THREADS": "1", "PYTHONPATH": os.pathsep.join(
    filter(None, [str(Path(bixels.__file__).parents[1]), os.environ.get("PYTHONPATH")]))}


def bounded(code: str, memory: int = 1 << 30, timeout: float = 30) -> str:
    """Runs Python code in a child process limited to `memory` bytes of address space (as
    prlimit --as) and `timeout` seconds; returns what it printed. A child that runs out of
    time fails the test instead of hanging it."""
    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
    try:
        done = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True,
                              timeout=timeout, env=ENV, preexec_fn=limit)
    except subprocess.TimeoutExpired:
        pytest.fail(f"still running after {timeout} s:\n{code}")
    assert done.returncode == 0, done.stderr
    return done.stdout


def refusal(call: str, memory: int = 1 << 30, timeout: float = 30) -> str:
    """The BixelsError message of `call` (Python code using bixels), run bounded."""
    out = bounded(f"""
        import bixels
        try:
            {call}
            print("no error")
        except bixels.BixelsError as e:
            print(type(e).__name__ + ":", e)
    """, memory, timeout)
    assert out.startswith("Bixels"), out
    return out.strip()


# -- inputs that are not regular files ---------------------------------------------------

@pytest.fixture
def fifo(tmp_path: Path):
    def make(name: str) -> Path:
        path = tmp_path / name
        os.mkfifo(path)
        return path
    return make


@pytest.mark.parametrize("call", ["bixels.read({p!r})", "bixels.read_info({p!r})"])
def test_a_fifo_is_refused_as_a_bixel_file_without_blocking(fifo, call):
    path = str(fifo("pipe.bxl"))
    message = refusal(call.format(p=path), timeout=20)
    assert message.startswith("BixelsFileError") and path in message and "FIFO" in message, message


def test_bixels_info_on_a_fifo_ends_with_a_clear_error(fifo):
    """The reader opened the file twice: the second open of a pipe waits for ever."""
    path = fifo("pipe.bxl")
    try:
        done = subprocess.run([sys.executable, "-m", "bixels", "info", str(path)], capture_output=True,
                              text=True, timeout=20, env=ENV)
    except subprocess.TimeoutExpired:
        pytest.fail("bixels info on a FIFO still running after 20 s")
    assert done.returncode != 0
    assert str(path) in done.stderr and "not a regular file" in done.stderr, done.stderr


def test_a_fifo_is_refused_as_an_svg_without_blocking(fifo):
    path = str(fifo("pipe.svg"))
    message = refusal(f"bixels.rasterize({path!r}, 8, 8)", timeout=20)
    assert message.startswith("BixelsFileError") and path in message and "FIFO" in message, message


def test_an_endless_device_is_refused_as_an_svg():
    """Its size is unknown (zero): it was read without bound."""
    message = refusal("bixels.rasterize('/dev/zero', 8, 8)", memory=1 << 30, timeout=20)
    assert message == ("BixelsFileError: /dev/zero: cannot read: it is a character device, "
                       "not a regular file"), message


def test_a_folder_given_as_an_svg_is_called_a_folder(tmp_path):
    (tmp_path / "drawing.svg").mkdir()
    with pytest.raises(bixels.BixelsFileError) as e:
        bixels.rasterize(tmp_path / "drawing.svg", 8, 8)
    assert str(e.value) == f"{tmp_path / 'drawing.svg'}: cannot read: it is a folder"

