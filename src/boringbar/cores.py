"""The number of cores this process may run on: every thread and process count comes from it."""

from __future__ import annotations

import os

from .errors import InputError

LIMIT = "BORINGBAR_CORES"   # environment variable: at most this many cores (a campaign's workers get their share)


def _affinity() -> int:
    """Cores in this process's CPU affinity mask (what ``taskset`` and container cpusets
    allow), at least 1; the machine's count where the platform has no affinity mask."""
    count = getattr(os, "process_cpu_count", None)      # Python >= 3.13
    if count is not None:
        return max(1, count() or 1)
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:                              # macOS, Windows
        return max(1, os.cpu_count() or 1)


def available_cores() -> int:
    """The cores of the affinity mask, at most ``$BORINGBAR_CORES`` when that is set.

    A local campaign cluster sets it in its workers to their share of the machine, so that
    workers side by side do not each start a thread per core.  Only the time depends on it:
    a measurement's numbers are the same on any number of cores.

    Examples
    --------
    >>> import os
    >>> os.environ["BORINGBAR_CORES"] = "1"
    >>> available_cores()
    1
    >>> del os.environ["BORINGBAR_CORES"]
    """
    cores = _affinity()
    limit = os.environ.get(LIMIT, "").strip()
    if not limit:
        return cores
    try:
        value = int(limit)
    except ValueError:
        value = 0
    if value < 1:
        raise InputError(f"environment variable {LIMIT}={limit!r}: expected a whole number of cores >= 1")
    return min(cores, value)
