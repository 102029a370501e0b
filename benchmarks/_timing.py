"""Timing helper shared by the benchmarks: best of a few runs (the machines are noisy)."""

from __future__ import annotations

import time


def best_time(fn, repeats: int = 3) -> float:
    """Shortest wall time of ``repeats`` calls of ``fn`` in seconds."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)
