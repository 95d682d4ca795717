"""Running a probe in a child process bounded in memory and time, so that a regression (a
work bomb, a hang) fails its test cleanly instead of exhausting the machine or hanging the
run."""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import bixels

# The command line and the child processes must find the same bixels as these tests. One
# OpenMP thread and two malloc arenas keep the address space a limit bounds independent
# of the machine's cores.
ENV = {**os.environ, "OMP_NUM_THREADS": "1", "MALLOC_ARENA_MAX": "2", "PYTHONPATH": os.pathsep.join(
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
