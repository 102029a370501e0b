"""Dask processes started by the tests: waiting for a scheduler's address."""

import json
import time
from pathlib import Path


def scheduler_address(info: Path, process, *, timeout: float = 60.0) -> str:
    """The address a scheduler started with ``--scheduler-file info`` writes there, once it has
    (the file exists before its content is written: read until it parses)."""
    t0 = time.monotonic()
    while True:
        try:
            return json.loads(info.read_text())["address"]
        except (FileNotFoundError, json.JSONDecodeError, KeyError):
            assert process.poll() is None and time.monotonic() - t0 < timeout, "the scheduler did not start"
            time.sleep(0.05)
