"""Timing for the benchmarks: the best of a few runs, the figure least disturbed by the rest
of the machine."""

from __future__ import annotations

import time
from typing import Callable


def best_of(repeats: int, fn: Callable[[], object]) -> float:
    """The shortest wall time, in seconds, of `repeats` calls of fn."""
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best
