"""Running a campaign and storing its results: tidy CSV, JSON and FRF files per measurement.

Each measurement's noise comes from the seed (campaign seed, index in the matrix), so one
measurement can be rerun alone, or on another machine, and reproduces.  Output files are written atomically; an
existing output directory that already holds results is refused unless ``overwrite``.
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..io.atomic import write_atomic
from ..rig.setups import SETUPS
from ..spectral.pipeline import write_frf_file
from .config import Campaign
from .run import MeasurementResult, deviations, run_file, run_twin

RESULT_FILES = ("measurements.csv", "results.json")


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


def _measure(campaign: Campaign, index: int) -> MeasurementResult:
    point = campaign.points[index]
    if point.source == "twin":
        result = run_twin(point, SETUPS[point.setup], campaign.acquisition, campaign.identification,
                          seed=(campaign.seed, index))
    else:
        result = run_file(point, campaign.acquisition.nfft, campaign.identification)
    result.index = index
    return result


def run_campaign(campaign: Campaign, progress=None, shard: tuple[int, int] = (1, 1),
                 workers: int = 1) -> list[MeasurementResult]:
    """The points of the matrix in order, or of one shard (every N-th from the K-th), so that
    N machines can share a campaign and :func:`merge_results` joins what they wrote.

    ``workers`` > 1 measures in that many processes.  Seeds depend on the point's index in
    the whole matrix only: any split gives the same results.  ``progress(done, total)``
    after each measurement."""
    import contextlib
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    if workers < 1:
        raise InputError(f"workers must be at least 1, got {workers}")
    indices = shard_indices(campaign, shard)
    # spawn, not fork: the parent's OpenMP and numba threads must not be forked
    pool = (ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"))
            if workers > 1 else contextlib.nullcontext())
    results = []
    with pool:
        mapper = pool.map if workers > 1 else map
        for done, result in enumerate(mapper(_measure, [campaign] * len(indices), indices), start=1):
            results.append(result)
            if progress:
                progress(done, len(indices))
    return results


def tidy_rows(results: list[MeasurementResult]) -> list[dict]:
    """One row per measurement and fundamental: identified, truth and deviation columns."""
    rows = []
    for res in results:
        devs = deviations(res) if res.truth else [{}] * len(res.identified)
        for k, mode in enumerate(res.identified):
            row = {"index": res.index, "setup": res.point.setup, "torque_nm": res.point.torque_nm,
                   "level": res.point.level,
                   "mode": k + 1, "source": res.point.source,
                   "frequency_hz": mode.frequency_hz if mode else "",
                   "damping_pct": 100 * mode.damping_ratio if mode else "",
                   "angle_deg": mode.angle_deg if mode else "", "mpc": mode.mpc if mode else ""}
            if res.truth:
                t = res.truth[k]
                row.update({"truth_frequency_hz": t.frequency_hz, "truth_damping_pct": 100 * t.damping_ratio,
                            "truth_angle_deg": t.angle_deg, "linear_frequency_hz": res.linear[k].frequency_hz,
                            "frequency_error_pct": devs[k]["frequency_pct"],
                            "damping_error_pct": devs[k]["damping_pct"], "angle_error_deg": devs[k]["angle_deg"]})
            rows.append(row)
    return rows


def fingerprint(campaign: Campaign) -> str:
    """A short hash of everything that decides a campaign's numbers (shards must share it)."""
    import hashlib

    text = repr((campaign.name, campaign.seed, campaign.points, campaign.acquisition, campaign.identification))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def frf_name(result_index: int, point) -> str:
    origin = "twin" if point.source == "twin" else Path(point.source).stem
    return f"frf/{result_index + 1:03d}_setup{point.setup}_{point.torque_nm:g}Nm_level{point.level}_{origin}.uff"


def output_names(campaign: Campaign, shard: tuple[int, int] = (1, 1)) -> list[str]:
    """The files a run of ``shard`` writes, relative to its output directory."""
    return list(RESULT_FILES) + [frf_name(i, campaign.points[i]) for i in shard_indices(campaign, shard)]


def refuse_existing(out_dir: str | Path, names: list[str], overwrite: bool) -> None:
    """Stop before any work if one of the outputs exists and ``overwrite`` is not set."""
    if overwrite:
        return
    for name in names:
        path = Path(out_dir) / name
        if path.exists():
            raise InputError(f"{path} exists; refusing to overwrite it (use --force to replace it)")


def _clean(value):
    """NaN -> None, so that results.json is standard JSON."""
    if isinstance(value, float) and not np.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_clean(v) for v in value]
    return value


def _write_table(out: Path, rows: list[dict], doc: dict, overwrite: bool) -> list[Path]:
    buf = io.StringIO()
    if rows:
        writer = csv.DictWriter(buf, fieldnames=list(dict.fromkeys(k for r in rows for k in r)), lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
    text = json.dumps(_clean(doc), indent=1, allow_nan=False)
    return [write_atomic(out / "measurements.csv", lambda fh: fh.write(buf.getvalue().encode()), overwrite),
            write_atomic(out / "results.json", lambda fh: fh.write(text.encode()), overwrite)]


def write_results(results: list[MeasurementResult], out_dir: str | Path, campaign: Campaign,
                  overwrite: bool = False, shard: tuple[int, int] = (1, 1)) -> list[Path]:
    """measurements.csv, results.json and frf/<point>.uff in ``out_dir``; every name is
    checked before the first is written."""
    out = Path(out_dir)
    refuse_existing(out, list(RESULT_FILES) + [frf_name(r.index, r.point) for r in results], overwrite)
    (out / "frf").mkdir(parents=True, exist_ok=True)
    doc = {"campaign": campaign.name, "fingerprint": fingerprint(campaign), "points": len(campaign.points),
           "shard": list(shard), "measurements": [r.as_dict() for r in results]}
    written = _write_table(out, tidy_rows(results), doc, overwrite)
    for r in results:
        written.append(write_frf_file(r.frf, out / frf_name(r.index, r.point), overwrite=overwrite))
    return written


def merge_results(directories: list[str | Path], out_dir: str | Path, overwrite: bool = False) -> list[Path]:
    """Join the results of campaign shards (each directory from ``campaign run --shard``) into
    one: rows and measurements in matrix order; FRF files are copied.  The shards must come
    from one campaign (same fingerprint) and together hold every measurement once."""
    rows, measurements, prints, totals = [], [], set(), set()
    for d in map(Path, directories):
        try:
            with open(d / "measurements.csv", newline="") as fh:
                rows.extend(csv.DictReader(fh))
            doc = json.loads((d / "results.json").read_text())
            prints.add(doc["fingerprint"])
            totals.add(int(doc["points"]))
            measurements.extend(doc["measurements"])
        except (OSError, json.JSONDecodeError, KeyError, TypeError, ValueError) as exc:
            raise InputError(f"{d}: not a campaign result directory ({type(exc).__name__}: {exc})") from None
    if len(prints) > 1:
        raise InputError("these results come from different campaigns (fingerprints "
                         f"{', '.join(sorted(prints))})")
    indices = sorted(int(m["index"]) for m in measurements)
    if len(set(indices)) != len(indices):
        raise InputError("two shards hold the same measurement (overlapping --shard values)")
    total = totals.pop()
    missing = sorted(set(range(total)) - set(indices))
    if missing:
        raise InputError(f"the shards are incomplete: measurements {', '.join(str(i + 1) for i in missing)} "
                         f"of {total} are missing")
    out = Path(out_dir)
    frfs = [f for d in map(Path, directories) for f in sorted((d / "frf").glob("*.uff"))]
    refuse_existing(out, list(RESULT_FILES) + [f"frf/{f.name}" for f in frfs], overwrite)
    (out / "frf").mkdir(parents=True, exist_ok=True)
    rows.sort(key=lambda r: (int(r["index"]), int(r["mode"])))
    measurements.sort(key=lambda m: m["index"])
    doc = {"campaign": doc.get("campaign", ""), "fingerprint": prints.pop(), "points": total, "shard": [1, 1],
           "measurements": measurements}
    written = _write_table(out, rows, doc, overwrite)
    for frf in frfs:
        written.append(write_atomic(out / "frf" / frf.name, lambda fh, src=frf: fh.write(src.read_bytes()),
                                    overwrite))
    return written
