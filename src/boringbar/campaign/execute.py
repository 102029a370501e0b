"""Running a campaign and storing its results: tidy CSV, JSON and FRF files per measurement.

Each measurement gets its own seed (the campaign's seed plus its index), so one
measurement can be rerun alone and reproduces.  Output files are written atomically; an
existing output directory that already holds results is refused unless ``overwrite``.
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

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


def _measure(campaign: Campaign, index: int) -> MeasurementResult:
    point = campaign.points[index]
    if point.source == "twin":
        result = run_twin(point, SETUPS[point.setup], campaign.acquisition, campaign.identification,
                          seed=campaign.seed + index)
    else:
        result = run_file(point, campaign.acquisition.nfft, campaign.identification, [])
    result.index = index
    return result


def run_campaign(campaign: Campaign, progress=None, shard: tuple[int, int] = (1, 1),
                 workers: int = 1) -> list[MeasurementResult]:
    """The points of the matrix in order, or of one shard (every N-th from the K-th), so that
    N machines can share a campaign and :func:`merge_results` joins what they wrote.

    ``workers`` > 1 measures in that many processes.  Seeds depend on the point's index in
    the whole matrix only: any split gives the same results.  ``progress(done, total)``
    after each measurement."""
    k, n = shard
    indices = list(range(k - 1, len(campaign.points), n))
    if workers < 1:
        raise InputError(f"workers must be at least 1, got {workers}")
    results = []
    if workers == 1:
        for done, i in enumerate(indices, start=1):
            results.append(_measure(campaign, i))
            if progress:
                progress(done, len(indices))
        return results
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    # spawn, not fork: the parent's OpenMP and numba threads must not be forked
    with ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn")) as pool:
        for done, result in enumerate(pool.map(_measure, [campaign] * len(indices), indices), start=1):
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
            row = {"index": res.index, "setup": res.point.setup, "torque_nm": res.point.torque_nm, "level": res.point.level,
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


def write_results(results: list[MeasurementResult], out_dir: str | Path, campaign_name: str,
                  overwrite: bool = False, frf_files: bool = True) -> list[Path]:
    """measurements.csv, results.json and (optionally) frf/<point>.uff in ``out_dir``."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    if not overwrite:
        for name in RESULT_FILES:
            if (out / name).exists():
                raise InputError(f"{out / name} exists; refusing to overwrite it (use --force to replace it)")
    rows = tidy_rows(results)
    buf = io.StringIO()
    if rows:
        names = list(dict.fromkeys(k for r in rows for k in r))
        writer = csv.DictWriter(buf, fieldnames=names, lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
    written = [write_atomic(out / "measurements.csv", lambda fh: fh.write(buf.getvalue().encode()), overwrite)]
    doc = {"campaign": campaign_name, "measurements": [r.as_dict() for r in results]}
    text = json.dumps(doc, indent=1, allow_nan=True)
    written.append(write_atomic(out / "results.json", lambda fh: fh.write(text.encode()), overwrite))
    if frf_files:
        (out / "frf").mkdir(exist_ok=True)
        for r in results:
            p = r.point
            origin = "twin" if p.source == "twin" else Path(p.source).stem
            name = f"{r.index + 1:03d}_setup{p.setup}_{p.torque_nm:g}Nm_level{p.level}_{origin}.uff"
            written.append(write_frf_file(r.frf, out / "frf" / name, overwrite=overwrite))
    return written


def merge_results(directories: list[str | Path], out_dir: str | Path, overwrite: bool = False) -> list[Path]:
    """Join the results of campaign shards (each directory from ``campaign run --shard``) into
    one: rows and measurements in matrix order; FRF files are copied."""
    rows, measurements, names = [], [], set()
    for d in map(Path, directories):
        try:
            with open(d / "measurements.csv", newline="") as fh:
                rows.extend(csv.DictReader(fh))
            doc = json.loads((d / "results.json").read_text())
        except (OSError, json.JSONDecodeError) as exc:
            raise InputError(f"{d}: not a campaign result directory ({exc})") from None
        names.add(doc.get("campaign", ""))
        measurements.extend(doc["measurements"])
    if len(names) > 1:
        raise InputError(f"these results come from different campaigns: {', '.join(sorted(names))}")
    indices = [m["index"] for m in measurements]
    if len(set(indices)) != len(indices):
        raise InputError("two shards hold the same measurement (overlapping --shard values)")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    if not overwrite:
        for name in RESULT_FILES:
            if (out / name).exists():
                raise InputError(f"{out / name} exists; refusing to overwrite it (use --force to replace it)")
    rows.sort(key=lambda r: (int(r["index"]), int(r["mode"])))
    measurements.sort(key=lambda m: m["index"])
    buf = io.StringIO()
    if rows:
        writer = csv.DictWriter(buf, fieldnames=list(dict.fromkeys(k for r in rows for k in r)), lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
    written = [write_atomic(out / "measurements.csv", lambda fh: fh.write(buf.getvalue().encode()), overwrite)]
    text = json.dumps({"campaign": names.pop() if names else "", "measurements": measurements}, indent=1)
    written.append(write_atomic(out / "results.json", lambda fh: fh.write(text.encode()), overwrite))
    for d in map(Path, directories):
        for frf in sorted((d / "frf").glob("*.uff")):
            (out / "frf").mkdir(exist_ok=True)
            written.append(write_atomic(out / "frf" / frf.name, lambda fh, src=frf: fh.write(src.read_bytes()),
                                        overwrite))
    return written
