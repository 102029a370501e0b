"""Timing and bars shared by the benchmarks.

Times are the best of a few runs (the machines are noisy).  Every bar goes through
:func:`check`, which prints the measured value beside its bar and what it was measured
against in the same run, and records a miss; :func:`run` runs a benchmark's ``main`` and
exits 1 if any bar was missed, so ``make bench`` fails.
"""

from __future__ import annotations

import sys
import time

_missed: list[str] = []


def best_time(fn, repeats: int = 3) -> float:
    """Shortest wall time of ``repeats`` calls of ``fn`` in seconds."""
    return best_times(fn, repeats=repeats)[0]


def best_times(*fns, repeats: int = 3) -> list[float]:
    """Shortest wall time of each of ``fns``, called in turn ``repeats`` times (so a change
    of the machine's load falls on all of them alike), in seconds."""
    times = [[] for _ in fns]
    for _ in range(repeats):
        for fn, out in zip(fns, times):
            t0 = time.perf_counter()
            fn()
            out.append(time.perf_counter() - t0)
    return [min(t) for t in times]


def check(name: str, value: float, bar: float, higher_is_better: bool, baseline: str = "") -> bool:
    """Print ``name``'s measured ``value`` against its ``bar`` and record a miss.

    ``higher_is_better``: the bar is a lower bound (a speed-up), else an upper bound (a
    time, an error).  ``baseline``: what the value was measured against in this run (the
    peer's time, for a ratio).  A value that is not a number misses.  Returns True when
    the bar holds."""
    holds = value >= bar if higher_is_better else value <= bar
    line = f"{'ok  ' if holds else 'MISS'} {name}: {value:.4g} (bar {'>=' if higher_is_better else '<='} {bar:g})"
    print(line + (f"; {baseline}" if baseline else ""), flush=True)
    if not holds:
        _missed.append(name)
    return holds


def run(main) -> None:
    """Run a benchmark's ``main`` and exit: 1 if any bar was missed, else 0."""
    main()
    if _missed:
        print(f"{len(_missed)} bar(s) missed: {'; '.join(_missed)}", flush=True)
    sys.exit(1 if _missed else 0)
