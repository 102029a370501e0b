"""Exceptions raised by boringbar.

Every error a user can cause derives from :class:`BoringBarError`; the CLI prints
its message as one line on stderr and exits with code 2.
"""


class BoringBarError(Exception):
    """Base class of all errors boringbar raises on purpose."""


class InputError(BoringBarError, ValueError):
    """Bad input: the message names the file, field or channel at fault."""


class ConvergenceError(BoringBarError, RuntimeError):
    """A numerical method did not converge; the message says where."""


class OutputExistsError(InputError):
    """An output file or directory exists and replacing it was not asked for."""
