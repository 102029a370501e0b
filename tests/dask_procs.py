"""Dask processes started by the tests: waiting for a scheduler's address."""

import json
import time
from pathlib import Path


def scheduler_address(info: Path, process, *, timeout: float = 60.0) -> str:
    """The address a scheduler started with ``--scheduler-file info`` writes there, once it has."""
    t0 = time.monotonic()
    while not info.exists():
        assert process.poll() is None and time.monotonic() - t0 < timeout, "the scheduler did not start"
        time.sleep(0.05)
    return json.loads(info.read_text())["address"]
