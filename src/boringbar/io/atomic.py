"""Write files so that nothing a user saved is lost: temporary file, then rename."""

from __future__ import annotations

import glob
import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import BinaryIO

from ..errors import InputError, OutputExistsError


def _read_umask() -> int:
    mask = os.umask(0o022)   # the only portable way to read it; done once, at import
    os.umask(mask)
    return mask


_UMASK = _read_umask()
_SUFFIX = ".tmp"


def check_target(path: str | Path, *, overwrite: bool = False) -> Path:
    """``path`` as a file that may be written: not a directory, in a directory that exists and
    takes new files, and not existing unless ``overwrite`` (:class:`OutputExistsError`).
    Returns its folder.

    Whether the folder takes a file is tried, not guessed from its mode bits (root passes
    every permission test, yet cannot create a file in /sys): a temporary file of
    :func:`write_atomic`'s own name pattern is made there and removed at once."""
    path = Path(path)
    if path.is_dir():
        raise InputError(f"{path} is a directory; give a file name")
    if path.exists() and not overwrite:
        raise OutputExistsError(f"{path} exists; refusing to overwrite it")
    directory = path.parent if str(path.parent) else Path(".")
    if not directory.is_dir():
        what = "is not a directory" if directory.exists() else "does not exist"
        raise InputError(f"{path}: directory {directory} {what}")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=_SUFFIX, dir=directory)
    except OSError as exc:
        raise InputError(f"{path}: cannot write in directory {directory} ({exc.strerror})") from None
    os.close(fd)
    Path(tmp).unlink(missing_ok=True)
    return directory


def write_atomic(path: str | Path, write: Callable[[BinaryIO], None], *, overwrite: bool = False) -> Path:
    """Call ``write(fh)`` on a temporary file beside ``path``, then rename it into place.

    An existing ``path`` is refused unless ``overwrite``; a failed write leaves no trace.
    """
    path = Path(path)
    directory = check_target(path, overwrite=overwrite)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=_SUFFIX, dir=directory)
    except OSError as exc:
        raise InputError(f"{path}: cannot write in directory {directory} ({exc.strerror})") from None
    try:
        os.chmod(tmp, 0o666 & ~_UMASK)   # mkstemp makes 0600; a saved file gets the usual mode
        with os.fdopen(fd, "wb") as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        if exc.errno is None:
            raise
        raise InputError(f"{path}: cannot write ({exc.strerror})") from None
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def write_text(path: str | Path, text: str, *, overwrite: bool = False, encoding: str = "utf-8",
               errors: str = "strict") -> Path:
    """:func:`write_atomic` of ``text`` encoded with ``encoding`` (``errors`` as str.encode)."""
    data = text.encode(encoding, errors=errors)
    return write_atomic(path, lambda fh: fh.write(data), overwrite=overwrite)


def leftovers(path: str | Path) -> list[Path]:
    """The temporary files that :func:`write_atomic` calls for ``path`` left behind: only a
    process killed outright (SIGKILL, power loss) leaves one."""
    path = Path(path)
    return sorted(path.parent.glob(f".{glob.escape(path.name)}.*{_SUFFIX}"))
