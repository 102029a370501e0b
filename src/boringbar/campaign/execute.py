"""Running a campaign into its output directory, one stored measurement at a time.

Each measurement's noise comes from the seed (campaign seed, index in the matrix), so one
measurement can be rerun alone, in another process or on another machine, and reproduces.
:func:`measure_and_store` is the unit of work: it measures one point of the matrix and stores
it (see :mod:`~boringbar.campaign.store`), and needs nothing but the campaign, the index and
the directory.  :func:`run_campaign` runs the measurements a directory still lacks, in this
process or in a pool of processes, then writes the summary from the stored results.
"""

from __future__ import annotations

import hashlib
import multiprocessing
import os
import signal
import threading
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path

from .. import __version__
from ..errors import ConvergenceError, InputError
from ..cores import available_cores
from ..rig.setups import SETUPS
from . import store
from .config import Campaign
from .run import MeasurementResult, run_file, run_twin


def parse_shard(text: str) -> tuple[int, int]:
    """"K/N" -> (K, N): the K-th of N shards (1 <= K <= N)."""
    try:
        k, n = (int(v) for v in text.split("/"))
    except ValueError:
        raise InputError(f"shard must look like K/N (e.g. 2/4), got {text!r}") from None
    if not 1 <= k <= n:
        raise InputError(f"shard K/N needs 1 <= K <= N, got {text!r}")
    return k, n


def shard_indices(campaign: Campaign, shard: tuple[int, int]) -> list[int]:
    """Matrix indices of shard (K, N): every N-th point from the K-th."""
    k, n = shard
    return list(range(k - 1, len(campaign.points), n))


def _file_digest(path: str) -> str:
    try:
        return store.file_sha256(path)
    except OSError as exc:
        raise InputError(f"{path}: cannot read ({exc.strerror})") from None


def fingerprint(campaign: Campaign) -> str:
    """A short hash of everything that decides a campaign's numbers: the boringbar version, the
    campaign's name, seed, acquisition and identification settings and points, a measured file
    by its content (so that shards on machines with other paths share it)."""
    points = [(p.setup, p.torque_nm, p.level, p.source if p.source == "twin" else _file_digest(p.source),
               *p.study.items()) for p in campaign.points]
    text = repr((__version__, campaign.name, campaign.seed, points, campaign.acquisition, campaign.identification))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def manifest(campaign: Campaign, *, shard: tuple[int, int] = (1, 1), extra: tuple[str, ...] = ()) -> store.Manifest:
    """What a run of ``shard`` of ``campaign`` writes (``extra``: further files of the job)."""
    frf = {i: store.frf_file(i, campaign.points[i]) for i in shard_indices(campaign, shard)}
    return store.Manifest(fingerprint(campaign), campaign.name, len(campaign.points), shard, frf, tuple(extra))


def measure(campaign: Campaign, index: int) -> MeasurementResult:
    """The measurement at ``index`` (0-based) of the campaign's matrix."""
    point = campaign.points[index]
    try:
        if point.source == "twin":
            result = run_twin(point, SETUPS[point.setup], campaign.acquisition, campaign.identification,
                              seed=point.noise_seed(campaign.seed, index))
        else:
            result = run_file(point, campaign.acquisition.nfft, campaign.identification)
    except (InputError, ConvergenceError) as exc:
        where = "twin" if point.source == "twin" else "file"
        raise type(exc)(f"measurement {index + 1} (setup {point.setup}, {point.torque_nm:g} N m, level "
                        f"{point.level}, {where}): {exc}") from None
    result.index = index
    return result


def measure_and_store(campaign: Campaign, index: int, *, out_dir: str | Path, fingerprint: str) -> dict:
    """One task: measure the point at ``index`` and store it in ``out_dir`` (prepared by
    :func:`~boringbar.campaign.store.prepare`); returns its stored result."""
    return store.store(out_dir, measure(campaign, index), fingerprint=fingerprint,
                       frf=store.frf_file(index, campaign.points[index]))


def _worker_start(parent: int) -> None:
    """In each worker: leave Ctrl-C to the parent (which stops the pool), and end with the
    parent should it be killed outright."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(0.2)
        os._exit(1)

    threading.Thread(target=watch, daemon=True).start()


def _pool(workers: int):
    """``workers`` processes, started by spawn (the parent's OpenMP and numba threads must not
    be forked) with Ctrl-C ignored: they inherit that from the start, so that no worker still
    importing dies of it."""
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        return multiprocessing.get_context("spawn").Pool(workers, initializer=_worker_start, initargs=(os.getpid(),))
    finally:
        signal.signal(signal.SIGINT, previous)


def run_campaign(campaign: Campaign, out_dir: str | Path, *, shard: tuple[int, int] = (1, 1),
                 workers: int | None = None, resume: bool = False, overwrite: bool = False, progress=None,
                 extra: tuple[str, ...] = (),
                 on_result: Callable[[MeasurementResult], None] | None = None) -> list[dict]:
    """Measure ``shard`` (K, N) of the matrix (every N-th point from the K-th) into ``out_dir``,
    each measurement stored as it finishes, then write the summary; returns the stored results
    in matrix order.  N machines can share a campaign, and :func:`merge_results` joins what
    they wrote.

    The directory is checked before any work (:func:`~boringbar.campaign.store.prepare`):
    with ``resume``, the measurements it holds whole are kept and only the others run; with
    ``overwrite``, its earlier run's files are removed first.

    ``workers`` (default: the CPUs this process may use) measure in that many processes, at
    most one per measurement to run; 1 measures in this process.  Seeds depend on the point's
    index in the whole matrix only: any split gives the same results.  ``progress(done,
    total)`` after each measurement; ``on_result(result)`` receives each new full result, which
    only a run in this process has (``workers=1``).  Interrupted (Ctrl-C), the pool is stopped
    and the measurements finished so far stay stored.
    """
    workers = available_cores() if workers is None else workers
    if not isinstance(workers, int) or isinstance(workers, bool) or workers < 1:
        raise InputError(f"workers must be an integer >= 1, got {workers!r}")
    if on_result is not None and workers != 1:
        raise InputError("on_result needs the measurements in this process (workers=1)")
    plan = manifest(campaign, shard=shard, extra=extra)
    records = store.prepare(out_dir, plan, resume=resume, overwrite=overwrite)
    pending = [i for i in plan.indices if i not in records]
    total = len(plan.indices)

    def finished(record: dict) -> None:
        records[record["index"]] = record
        if progress:
            progress(len(records), total)

    workers = min(workers, len(pending))
    if workers <= 1:
        for index in pending:
            result = measure(campaign, index)
            finished(store.store(out_dir, result, fingerprint=plan.fingerprint, frf=plan.frf[index]))
            if on_result:
                on_result(result)
    else:
        task = partial(measure_and_store, campaign, out_dir=out_dir, fingerprint=plan.fingerprint)
        pool = _pool(workers)
        try:
            for record in pool.imap_unordered(task, pending):
                finished(record)
            pool.close()
            pool.join()
        except BaseException:
            pool.terminate()               # workers killed mid-write leave temporary files
            pool.join()
            store.remove_leftovers(out_dir, plan)
            raise
    store.write_summary(out_dir, plan, list(records.values()))
    return [records[i] for i in plan.indices]


def merge_results(directories: list[str | Path], out_dir: str | Path, *, overwrite: bool = False) -> list[Path]:
    """Join the results of campaign shards (each directory from a run of one shard) into one
    directory laid out as a run of the whole matrix: measurements and rows in matrix order, FRF
    files copied.  Every shard must be complete, its FRF files whole (size and SHA-256 as its
    results name them), and the shards must come from one campaign (same fingerprint) and
    together hold every measurement once."""
    shards = []
    if any(Path(d).resolve() == Path(out_dir).resolve() for d in directories):
        raise InputError(f"{out_dir} is one of the shards to merge; merge into another directory")
    for d in map(Path, directories):
        found = store.read_manifest(d) if d.is_dir() else None
        if found is None:
            raise InputError(f"{d}: not a campaign result directory (no {store.MANIFEST})")
        shards.append((d, found, store.complete(d, found)))
    prints = {m.fingerprint for _, m, _ in shards}
    if len(prints) > 1:
        raise InputError(f"these results come from different campaigns (fingerprints {', '.join(sorted(prints))})")
    indices = sorted(i for _, m, _ in shards for i in m.indices)
    if len(set(indices)) != len(indices):
        raise InputError("two shards hold the same measurement (overlapping shards)")
    first = shards[0][1]
    missing = sorted(set(range(first.points)) - set(indices))
    if missing:
        raise InputError(f"the shards are incomplete: measurements {', '.join(str(i + 1) for i in missing)} "
                         f"of {first.points} are missing")
    frf = {i: name for _, m, _ in shards for i, name in m.frf.items()}
    whole = store.Manifest(first.fingerprint, first.campaign, first.points, (1, 1), frf)
    store.prepare(out_dir, whole, overwrite=overwrite)
    records = []
    for d, _, stored in shards:
        for record in stored:
            store.copy_measurement(d, Path(out_dir), record)
            records.append(record)
    store.write_summary(out_dir, whole, records)
    return [Path(out_dir) / name for name in whole.files()]
