"""Byte-level edits of UFF files for the tests: where the end markers are, and a file without one."""

import re

# a dataset's end marker: a "    -1" line (right after binary data, maybe) followed by the next
# dataset's start marker, or the last one of the file
_BEFORE_START = re.compile(rb"    -1[ \t]*(?:\r\n|\n|\r)(?=[ \t]*-1[ \t]*(?:\r\n|\n|\r))")
_LAST = re.compile(rb"    -1[ \t]*(?:\r\n|\n|\r)?\s*\Z")


def end_markers(data: bytes) -> list[tuple[int, int]]:
    """(start, stop) byte spans of the end-marker lines of ``data``, in file order."""
    spans = [m.span() for m in _BEFORE_START.finditer(data)]
    last = _LAST.search(data)
    if last is not None and (not spans or last.start() >= spans[-1][1]):
        spans.append((last.start(), len(data)))
    return spans


def without(data: bytes, span: tuple[int, int]) -> bytes:
    """``data`` without the bytes of ``span``."""
    start, stop = span
    return data[:start] + data[stop:]


def line_of(data: bytes, offset: int) -> int:
    """1-based number of the line in which byte ``offset`` lies."""
    return data[:offset].count(b"\n") + 1
