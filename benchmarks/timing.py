"""Timing for the benchmarks: the best of a few runs, the figure least disturbed by the rest
of the machine."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import tempfile
import time
from typing import Callable, Optional, Sequence

import numpy as np

import bixels


def best_of(repeats: int, fn: Callable[[], object]) -> float:
    """The shortest wall time, in seconds, of `repeats` calls of fn."""
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


def oiiotool_seconds(samples: np.ndarray, operation: Sequence[str], stat: str,
                     threads: int) -> Optional[float]:
    """One oiiotool operation alone, on samples stored as EXR: the time --runstats reports
    for `stat` (the operation's name), no output written. None without oiiotool."""
    tool = shutil.which("oiiotool")
    if tool is None:
        return None
    with tempfile.TemporaryDirectory() as tmp:
        src = os.path.join(tmp, "in.exr")
        bixels.write_pixels(src, samples)
        cmd = [tool, "--threads", str(threads), "--runstats", src, *operation]
        run = subprocess.run(cmd, check=True, capture_output=True, text=True)
        match = re.search(rf"^\s*-*{stat}\s*:\s*([0-9.]+)", run.stdout + run.stderr, re.M)
        return float(match.group(1)) if match else None
