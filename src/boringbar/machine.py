"""What this machine lets the toolkit use: the CPUs of this process."""

from __future__ import annotations

import os


def available_cpus() -> int:
    """The CPUs this process may run on (its affinity mask where the system has one)."""
    count = getattr(os, "process_cpu_count", None)      # Python >= 3.13
    if count is not None:
        return count() or 1
    try:
        return len(os.sched_getaffinity(0)) or 1
    except AttributeError:                              # no affinity masks (macOS, Windows)
        return os.cpu_count() or 1
