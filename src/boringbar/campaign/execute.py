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


def run_campaign(campaign: Campaign, progress=None) -> list[MeasurementResult]:
    """Every point of the matrix, in order; ``progress(done, total)`` after each."""
    results = []
    total = len(campaign.points)
    for i, point in enumerate(campaign.points):
        if point.source == "twin":
            results.append(run_twin(point, SETUPS[point.setup], campaign.acquisition,
                                    campaign.identification, seed=campaign.seed + i))
        else:
            results.append(run_file(point, campaign.acquisition.nfft, campaign.identification, []))
        if progress:
            progress(i + 1, total)
    return results


def tidy_rows(results: list[MeasurementResult]) -> list[dict]:
    """One row per measurement and fundamental: identified, truth and deviation columns."""
    rows = []
    for res in results:
        devs = deviations(res) if res.truth else [{}] * len(res.identified)
        for k, mode in enumerate(res.identified):
            row = {"setup": res.point.setup, "torque_nm": res.point.torque_nm, "level": res.point.level,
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
        for i, r in enumerate(results):
            p = r.point
            origin = "twin" if p.source == "twin" else Path(p.source).stem
            name = f"{i + 1:03d}_setup{p.setup}_{p.torque_nm:g}Nm_level{p.level}_{origin}.uff"
            written.append(write_frf_file(r.frf, out / "frf" / name, overwrite=overwrite))
    return written
