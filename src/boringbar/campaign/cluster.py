"""Where a campaign's measurements run in parallel: a ``dask.distributed`` cluster.

Either a :class:`~distributed.LocalCluster` started for the run (``workers`` processes of one
thread each: the work is numpy and numba, which hold the GIL in places, and every worker
compiles and caches its own numba code) and closed after it, or an existing cluster reached
through its scheduler's address (``tcp://HOST:PORT``), left running.

The local workers keep this process's BLAS and OpenMP thread settings (dask would set them to
one thread): the eigenvalue and least-squares routines round differently with another thread
count, and a measurement must give the same numbers wherever it runs.  Workers of an existing
cluster are started by their owner; they give the same numbers when they run on the same
kind of machine with the same settings (``dask worker`` sets one thread unless
``DASK_DISTRIBUTED__NANNY__PRE_SPAWN_ENVIRON='{}'``).
"""

from __future__ import annotations

import contextlib
import logging
import signal
import threading
from collections.abc import Iterator

from ..errors import InputError

CONNECT_TIMEOUT = 30.0     # s, to reach an existing scheduler
THREAD_SETTINGS = ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS")


def _quiet() -> None:
    """dask's and tornado's log lines off (their loggers set levels of their own): the run's
    progress, warnings and errors speak for it."""
    names = [n for n in logging.root.manager.loggerDict if n.split(".")[0] in ("distributed", "tornado")]
    for name in ["distributed", "tornado", *names]:
        logging.getLogger(name).setLevel(logging.CRITICAL)


@contextlib.contextmanager
def _ignoring_ctrl_c() -> Iterator[None]:
    """Ctrl-C ignored while the workers start: they inherit that, leaving Ctrl-C to this
    process, which closes the cluster (a worker still importing would die of it, printing)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


@contextlib.contextmanager
def connect(*, workers: int | None = None, scheduler: str | None = None) -> Iterator:
    """A :class:`distributed.Client` on a new local cluster of ``workers`` processes, or on
    the cluster of ``scheduler``; the local cluster is closed on leaving (also on an error or
    an interruption)."""
    import dask
    from distributed import Client, LocalCluster

    if (workers is None) == (scheduler is None):
        raise InputError("a cluster needs either a number of local workers or a scheduler's address")
    _quiet()
    if scheduler is not None:
        try:
            client = Client(scheduler, timeout=CONNECT_TIMEOUT)
        except (OSError, TimeoutError, ValueError, TypeError) as exc:
            raise InputError(f"scheduler {scheduler}: cannot connect ({exc})") from None
        with client:
            yield client
        return
    key = "distributed.nanny.pre-spawn-environ"
    environ = {k: v for k, v in dask.config.get(key).items() if k not in THREAD_SETTINGS}
    with dask.config.set({key: environ}), _ignoring_ctrl_c():
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                               silence_logs=logging.CRITICAL)
    with cluster, Client(cluster) as client:
        yield client
