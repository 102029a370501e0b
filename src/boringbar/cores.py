"""The number of cores this process may run on: every thread and process count comes from it."""

from __future__ import annotations

import os


def available_cores() -> int:
    """Cores in this process's CPU affinity mask (what ``taskset`` and container cpusets
    allow), at least 1; the machine's count where the platform has no affinity mask."""
    count = getattr(os, "process_cpu_count", None)      # Python >= 3.13
    if count is not None:
        return max(1, count() or 1)
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:                              # macOS, Windows
        return max(1, os.cpu_count() or 1)
