"""A small progress bar on stderr (only when stderr is a terminal)."""

from __future__ import annotations

import sys
import time


class Progress:
    """Callable ``progress(done, total)`` drawing ``label [#####.....]  45 %  12.3 s``."""

    def __init__(self, label: str, *, stream=None, width: int = 30, enabled: bool | None = None) -> None:
        self.label = label
        self.stream = stream or sys.stderr
        self.width = width
        self.enabled = self.stream.isatty() if enabled is None else enabled
        self.start = time.perf_counter()
        self._last = -1

    def __call__(self, done: int, total: int) -> None:
        if not self.enabled or total <= 0:
            return
        pct = int(100 * done / total)
        if pct == self._last:
            return
        self._last = pct
        filled = int(self.width * done / total)
        elapsed = time.perf_counter() - self.start
        self.stream.write(f"\r{self.label} [{'#' * filled}{'.' * (self.width - filled)}] {pct:3d} %  {elapsed:5.1f} s")
        if done >= total:
            self.stream.write("\n")
        self.stream.flush()

    def close(self) -> None:
        """End the line of a bar left unfinished (by an interruption), so that a message can follow."""
        if self.enabled and 0 <= self._last < 100:
            self.stream.write("\n")
            self.stream.flush()
            self._last = 100
