"""Benchmark: a 16-measurement twin campaign on a local dask cluster of 2 workers against
``--workers 1`` (the measurements one after the other in this process, no cluster).

Setup 1, torques 10, 20, 30, 40 N m x levels 1-4, 48 averages (Table 2.3 has 200): tens of
seconds in one process.  The 2-worker time includes starting and closing the cluster.  Bar:
ratio >= 1.6 on a 2-core machine (the issue's bar); the two results must be identical (CSV
byte for byte).  The machine may be shared: run it when the load is low.

Beside the ratio, what this machine can give two streams of the same work at all (the
ceiling no scheduler passes): two processes started side by side, each measuring half of
the campaign on one core in itself (torques 10, 20 and 30, 40), timed inside from after
their imports, so that neither dask nor a start counts.  The cores a measurement keeps busy
on its own (its FFTs, the filter method's stretches and the stability diagram's orders
run in threads) are printed too.
"""

from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _timing import best_times, check, run

from boringbar.campaign.config import campaign_from_dict
from boringbar.campaign.execute import run_campaign
from boringbar.cores import LIMIT, available_cores

CAMPAIGN = {"name": "bench", "seed": 5, "acquisition": {"averages": 48},
            "setup": [{"number": 1, "torques": [10, 20, 30, 40], "levels": [1, 2, 3, 4]}]}
HALF = """
import json, sys, time
from boringbar.campaign.config import campaign_from_dict
from boringbar.campaign.execute import run_campaign
campaign = campaign_from_dict(json.loads(sys.argv[2]), "half")
t0 = time.perf_counter()
run_campaign(campaign, sys.argv[1], workers=1)
print(time.perf_counter() - t0)
"""


def _cpu_seconds() -> float:
    """CPU time of this process (user + system, all its threads), s."""
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def _two_halves(tmp: Path) -> float:
    """Wall time (s) of the slower of two one-core processes measuring half the campaign each."""
    env = {**os.environ, LIMIT: "1"}
    torques = CAMPAIGN["setup"][0]["torques"]
    halves = [{**CAMPAIGN, "setup": [{**CAMPAIGN["setup"][0], "torques": part}]}
              for part in (torques[: len(torques) // 2], torques[len(torques) // 2 :])]
    procs = [subprocess.Popen([sys.executable, "-c", HALF, str(tmp / f"half{k}"), json.dumps(half)], env=env,
                              stdout=subprocess.PIPE, text=True)
             for k, half in enumerate(halves)]
    times = []
    for proc in procs:
        out, _ = proc.communicate()
        if proc.returncode != 0:
            for other in procs:
                other.kill()
            sys.exit(f"a half campaign failed (exit {proc.returncode})")
        times.append(float(out.split()[-1]))
    return max(times)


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

        halves = []
        t1, t2, _ = best_times(serial, lambda: run_campaign(campaign, out[2], workers=2, overwrite=True),
                               lambda: halves.append(_two_halves(Path(tmp))),
                               repeats=int(os.environ.get("BENCH_REPEATS", "1")))
        same = (out[1] / "measurements.csv").read_bytes() == (out[2] / "measurements.csv").read_bytes()
    ceiling = t1 / min(halves)
    check(f"16-measurement twin campaign ({campaign.acquisition.averages} averages), {available_cores()} cores: "
          "ratio time 1 worker / 2 workers", t1 / t2, 1.6, True,
          f"1 worker (in process, {max(busy):.2f} cores busy) {t1:.1f} s, 2 workers (local dask cluster) {t2:.1f} s; "
          f"this machine's ceiling for two streams {ceiling:.2f} (two one-core processes, half each, "
          f"{min(halves):.1f} s), so dask gives {t1 / t2 / ceiling:.0%} of it; load average {os.getloadavg()[0]:.2f}")
    check("2 workers against 1: summary CSV differs (1) or not (0)", 0.0 if same else 1.0, 0.0, False)


if __name__ == "__main__":
    run(main)
