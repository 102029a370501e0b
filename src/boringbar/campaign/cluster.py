"""Where a campaign's measurements, or one long measurement's parts, run in parallel: a
``dask.distributed`` cluster.

Either a :class:`~distributed.LocalCluster` started for the run (``workers`` processes of one
thread each: the work is numpy and numba, which hold the GIL in places, and every worker
compiles and caches its own numba code) and closed after it, or an existing cluster reached
through its scheduler's address (``tcp://HOST:PORT``), left running.

Each local worker may use its share of this process's cores (``$BORINGBAR_CORES``, see
:mod:`boringbar.cores`): a measurement's own threads (its FFTs, the filter method's stretches,
the stability diagram's orders) then do not contend with the other workers'.  A measurement
gives the same numbers on any number of cores and BLAS threads (it runs BLAS on one thread,
see :func:`~boringbar.campaign.execute.measure`), so workers of an existing cluster, started by
their owner, give the serial run's numbers when they run on the same kind of machine.
"""

from __future__ import annotations

import contextlib
import logging
import os
import signal
import threading
from collections.abc import Iterator

from ..cores import LIMIT, available_cores
from ..errors import InputError

CONNECT_TIMEOUT = 30.0     # s, to reach an existing scheduler
BLAS_ONE_THREAD = {name: "1" for name in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS")}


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
def _environ_kept() -> Iterator[None]:
    """This process's environment as it was after the workers start (dask's nanny sets the
    workers' hash seed and its own id in it, for the processes it spawns)."""
    kept = dict(os.environ)
    try:
        yield
    finally:
        for name in set(os.environ) - set(kept):
            del os.environ[name]
        os.environ.update(kept)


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
    # dask's pre-spawn settings without MALLOC_TRIM_THRESHOLD_, which stops glibc reusing freed
    # memory, so that a measurement's large arrays page-fault afresh (1.30 against 1.53 s a
    # measurement); its one BLAS thread from the start, which the task's own limit then keeps
    # (OpenBLAS takes a count set from a worker's task thread unreliably, see cores.py)
    with dask.config.set({"distributed.nanny.pre-spawn-environ": BLAS_ONE_THREAD}), _ignoring_ctrl_c(), \
            _environ_kept():
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                               silence_logs=logging.CRITICAL, env={LIMIT: str(max(1, available_cores() // workers))})
    with cluster, Client(cluster) as client:
        yield client


def mapper(client, *, progress=None):
    """A ``map(f, *iterables)`` that runs each call as a task on ``client``'s cluster and
    returns the results in order, calling ``progress(done, total)`` as tasks finish (for
    :func:`~boringbar.spectral.split.estimate_split`'s parts)."""
    from distributed import as_completed

    def run(f, *iterables):
        futures = client.map(f, *iterables, pure=False)
        for done, _ in enumerate(as_completed(futures), start=1):
            if progress:
                progress(done, len(futures))
        return client.gather(futures)

    return run
