"""Experiment matrices run on the twin or on measured files, and their results.

:func:`load` reads a result directory as an ``xarray.Dataset`` and a tidy
``pandas.DataFrame`` (:mod:`~boringbar.campaign.results`).  It is imported on first use:
pandas and xarray take a third of a second to import, which every campaign worker and
command would pay otherwise.
"""

__all__ = ["load"]


def __getattr__(name: str):
    if name == "load":
        from .results import load

        globals()["load"] = load
        return load
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
