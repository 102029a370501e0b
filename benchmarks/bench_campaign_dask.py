"""Benchmark: a 16-measurement twin campaign on a local dask cluster of 2 workers against
``--workers 1`` (the measurements one after the other in this process, no cluster).

Setup 1, torques 10, 20, 30, 40 N m x levels 1-4, 48 averages (Table 2.3 has 200): tens of
seconds in one process.  The 2-worker time includes starting and closing the cluster.  Bar:
ratio >= 1.6 on a 2-core machine (the issue's bar); the two results must be identical (CSV
byte for byte).  The machine may be shared: run it when the load is low.

Printed beside the ratio: the cores the in-process run kept busy on average (its CPU time over
its wall time).  A measurement is partly parallel in itself (FFTs over 2 workers, the
nonlinear filter's stretches and the stability diagram's orders in threads), so on 2 cores
the ratio cannot exceed 2 / that figure.
"""

from __future__ import annotations

import os
import resource
import tempfile
import time
from pathlib import Path

from _timing import best_times, check, run

from boringbar.campaign.config import campaign_from_dict
from boringbar.campaign.execute import run_campaign
from boringbar.cores import available_cores

CAMPAIGN = {"name": "bench", "seed": 5, "acquisition": {"averages": 48},
            "setup": [{"number": 1, "torques": [10, 20, 30, 40], "levels": [1, 2, 3, 4]}]}


def _cpu_seconds() -> float:
    """CPU time of this process (user + system, all its threads), s."""
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def main() -> None:
    campaign = campaign_from_dict(CAMPAIGN, "bench")
    assert len(campaign.points) == 16
    with tempfile.TemporaryDirectory() as tmp:
        out = {1: Path(tmp) / "w1", 2: Path(tmp) / "w2"}

        busy = []

        def serial():
            cpu0, t0 = _cpu_seconds(), time.perf_counter()
            run_campaign(campaign, out[1], workers=1, overwrite=True)
            busy.append((_cpu_seconds() - cpu0) / (time.perf_counter() - t0))

        t1, t2 = best_times(serial, lambda: run_campaign(campaign, out[2], workers=2, overwrite=True),
                            repeats=int(os.environ.get("BENCH_REPEATS", "1")))
        same = (out[1] / "measurements.csv").read_bytes() == (out[2] / "measurements.csv").read_bytes()
    check(f"16-measurement twin campaign ({campaign.acquisition.averages} averages), {available_cores()} cores: "
          "ratio time 1 worker / 2 workers", t1 / t2, 1.6, True,
          f"1 worker (in process, {max(busy):.2f} cores busy) {t1:.1f} s, 2 workers (local dask cluster) {t2:.1f} s, "
          f"load average {os.getloadavg()[0]:.2f}")
    check("2 workers against 1: summary CSV differs (1) or not (0)", 0.0 if same else 1.0, 0.0, False)


if __name__ == "__main__":
    run(main)
