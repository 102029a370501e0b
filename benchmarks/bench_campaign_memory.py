"""Benchmark: the client's peak memory over a 50- and a 200-measurement twin study on a local
dask cluster of 2 workers (examples/study-200.toml, and its first torques and one overhang
and screw size for 50).

Each study runs as ``boringbar campaign run ... --workers 2`` in a process of its own, with
its progress display; the process reports its own peak resident memory (``ru_maxrss`` of
itself: the workers are other processes).  Bar: the 200-measurement client peaks at most
5 % above the 50-measurement one (a client that kept results or futures would grow with the
count).  Printed beside it: both peaks, the wall times and the measurements per minute.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

from _timing import check, run

STUDY = Path(__file__).resolve().parents[1] / "examples" / "study-200.toml"
CLIENT = """
import resource, sys
from boringbar.cli import main
code = main(sys.argv[1:])
print(f"peak {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss}", file=sys.stderr)
sys.exit(code)
"""


def _toml(doc: dict) -> str:
    """The study as TOML (tomllib reads only): flat tables and arrays of numbers and strings."""
    def value(v):
        if isinstance(v, list):
            return "[" + ", ".join(value(x) for x in v) + "]"
        return f'"{v}"' if isinstance(v, str) else repr(v)

    lines = [f"{k} = {value(v)}" for k, v in doc.items() if not isinstance(v, (dict, list))]
    for key, table in doc.items():
        if isinstance(table, dict):
            lines += [f"[{key}]", *(f"{k} = {value(v)}" for k, v in table.items())]
        elif isinstance(table, list) and table and isinstance(table[0], dict):
            for item in table:
                lines += [f"[[{key}]]", *(f"{k} = {value(v)}" for k, v in item.items())]
    return "\n".join(lines) + "\n"


def _client_peak(study: dict, tmp: Path, name: str) -> tuple[float, float, int]:
    """(peak resident MiB of the client, wall s, measurements) of one study run."""
    config = tmp / f"{name}.toml"
    config.write_text(_toml(study), "utf-8")
    t0 = time.perf_counter()
    done = subprocess.run([sys.executable, "-c", CLIENT, "campaign", "run", str(config), "-o", str(tmp / name),
                           "--workers", "2"], stderr=subprocess.PIPE, text=True)
    wall = time.perf_counter() - t0
    lines = done.stderr.splitlines()
    if done.returncode != 0:
        sys.exit(f"{name}: the campaign failed (exit {done.returncode}): {lines[-3:]}")
    peak = next(float(line.split()[1]) for line in reversed(lines) if line.startswith("peak "))
    last = next(line for line in reversed(done.stderr.replace("\r", "\n").splitlines()) if "/" in line)
    print(f"  {name}: {last.strip()}", flush=True)
    return peak / 1024.0, wall, len(list((tmp / name / "points").iterdir()))


def main() -> None:
    full = tomllib.loads(STUDY.read_text("utf-8"))
    small = {**full, "setup": [{**full["setup"][0], "overhangs": full["setup"][0]["overhangs"][:1],
                                "screw_sizes": full["setup"][0]["screw_sizes"][:1]}]}
    with tempfile.TemporaryDirectory() as tmp:
        peaks = {}
        for name, study in (("study-50", small), ("study-200", full)):
            peaks[name] = _client_peak(study, Path(tmp), name)
    (p50, t50, n50), (p200, t200, n200) = peaks["study-50"], peaks["study-200"]
    if (n50, n200) != (50, 200):
        sys.exit(f"the studies measured {n50} and {n200} points, not 50 and 200")
    check("client peak memory, 200 against 50 measurements (ratio)", p200 / p50, 1.05, False,
          f"50: {p50:.0f} MiB in {t50:.0f} s ({60 * n50 / t50:.0f}/min), 200: {p200:.0f} MiB in {t200:.0f} s "
          f"({60 * n200 / t200:.0f}/min), load average {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    run(main)
