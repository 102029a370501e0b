"""Experiment matrices run on the twin or on measured files, and their results.

:func:`load` reads a result directory as an ``xarray.Dataset`` and a tidy
``pandas.DataFrame`` (:mod:`~boringbar.campaign.load`).
"""

from .load import load

__all__ = ["load"]
