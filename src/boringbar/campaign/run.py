"""One measurement through the whole chain: twin (or UFF file) -> FRFs -> identification.

Per measurement the result holds the FRFs and multiple coherence, the identified modes and,
on the twin, its truth (the best linear approximation of each fundamental, see
:mod:`~boringbar.rig.twin`) and its linear modes.  Identified modes are matched to the
truth by frequency: the nearest identified mode within 2 % of each fundamental.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from ..io.uff import read_time
from ..modal.identify import METHODS, Mode, ModalResult, identify
from ..modal.shapes import angle_difference
from ..rig.acquisition import Acquisition, measure
from ..rig.setups import Setup
from ..rig.twin import FUNDAMENTALS, ModeTruth, best_linear_truth, modal_model
from ..spectral.pipeline import FrfResult, frf_from_time

MATCH_TOLERANCE = 0.02  # relative frequency window for matching an identified mode to the truth


@dataclass(frozen=True)
class Identification:
    """Where and how to identify: PolyLSCE up to ``max_order`` in ``band`` (Hz)."""

    band: tuple[float, float] = (440.0, 640.0)
    max_order: int = 12
    method: str = "polylsce"

    def __post_init__(self) -> None:
        b = self.band
        if len(b) != 2 or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in b) \
                or not 0 <= b[0] < b[1]:
            raise InputError(f"identification band must be [low, high] Hz with 0 <= low < high, got {b!r}")
        if not isinstance(self.max_order, int) or isinstance(self.max_order, bool) or self.max_order < 2:
            raise InputError(f"identification max_order must be an integer >= 2, got {self.max_order!r}")
        if self.method not in METHODS:
            raise InputError(f"identification method must be one of {', '.join(METHODS)}, got {self.method!r}")

    def run(self, frf: FrfResult) -> ModalResult:
        """Identify the modes of one measurement's FRFs."""
        return identify(frf.frf, band=self.band, max_order=self.max_order, method=self.method)


@dataclass(frozen=True)
class Point:
    """One cell of the experiment matrix."""

    setup: int
    torque_nm: float
    level: int
    source: str = "twin"     # "twin" or the path of a UFF file with time records


@dataclass
class MeasurementResult:
    point: Point
    frf: FrfResult
    modal: ModalResult
    identified: list[Mode | None]           # matched to each fundamental (None: not found)
    truth: list[ModeTruth] = field(default_factory=list)
    linear: list[ModeTruth] = field(default_factory=list)
    seconds: float = 0.0
    index: int = 0                          # position in the campaign's matrix

    def as_dict(self) -> dict:
        modes = []
        for k, mode in enumerate(self.identified):
            entry = {"identified": None if mode is None else {
                "frequency_hz": mode.frequency_hz, "damping_ratio": mode.damping_ratio, "angle_deg": mode.angle_deg,
                "mpc": mode.mpc}}
            if self.truth:
                entry["truth"] = self.truth[k].as_dict()
                entry["linear"] = self.linear[k].as_dict()
            modes.append(entry)
        return {"index": self.index, "setup": self.point.setup, "torque_nm": self.point.torque_nm,
                "level": self.point.level, "source": self.point.source, "seconds": self.seconds, "modes": modes,
                "all_modes": [{"frequency_hz": m.frequency_hz, "damping_ratio": m.damping_ratio,
                               "angle_deg": m.angle_deg} for m in self.modal.modes]}


def match(modes: list[Mode], targets: list[float]) -> list[Mode | None]:
    """The identified mode nearest each target frequency (Hz), within 2 %, each used once."""
    out, used = [], set()
    for target in targets:
        best, gap = None, MATCH_TOLERANCE
        for i, mode in enumerate(modes):
            rel = abs(mode.frequency_hz / target - 1)
            if i not in used and rel < gap:
                best, gap = i, rel
        out.append(None if best is None else modes[best])
        if best is not None:
            used.add(best)
    return out


def strongest(modes: list[Mode], *, count: int = FUNDAMENTALS) -> list[Mode | None]:
    """The ``count`` modes with the largest residues (by frequency): the fundamentals of a
    measured file, where no truth says where to look."""
    ranked = sorted(modes, key=lambda m: -float(np.linalg.norm(m.residues)))[:count]
    found: list[Mode | None] = sorted(ranked, key=lambda m: m.frequency_hz)
    return found + [None] * (count - len(found))


def run_twin(point: Point, setup: Setup, acquisition: Acquisition, identification: Identification, *,
             seed: int | tuple[int, ...] = 0) -> MeasurementResult:
    """Measure ``point`` on the twin in ``setup``, estimate FRFs (H1, rectangular window), identify."""
    t0 = time.perf_counter()
    model = modal_model(setup.clamp, point.torque_nm, bar=setup.bar)
    data = measure(model, acquisition, point.level, seed=seed)
    truth = best_linear_truth(model, data.modal, acquisition.nfft, acquisition.fs, skip=data.skip)
    linear = [model.truth(r) for r in range(FUNDAMENTALS)]
    frf = frf_from_time(data.time, acquisition.nfft)
    modal = identification.run(frf)
    identified = match(modal.modes, [t.frequency_hz for t in truth])
    return MeasurementResult(point, frf, modal, identified, truth, linear, time.perf_counter() - t0)


def run_file(point: Point, nfft: int, identification: Identification) -> MeasurementResult:
    """A measured UFF file of time records (forces as references) through the same chain;
    its fundamentals are the two strongest modes."""
    t0 = time.perf_counter()
    source = read_time(point.source)
    if source.n_samples < nfft:
        raise InputError(f"{point.source}: {source.n_samples} samples, fewer than one block of {nfft}")
    try:
        frf = frf_from_time(source, nfft)
        modal = identification.run(frf)
    except InputError as exc:
        raise InputError(f"{point.source}: {exc}") from None
    identified = strongest(modal.modes)
    return MeasurementResult(point, frf, modal, identified, seconds=time.perf_counter() - t0)


def deviations(result: MeasurementResult) -> list[dict]:
    """Per fundamental: identified minus truth (frequency %, damping % relative, angle deg)."""
    out = []
    for mode, truth in zip(result.identified, result.truth):
        if mode is None:
            out.append({"frequency_pct": np.nan, "damping_pct": np.nan, "angle_deg": np.nan})
            continue
        da = float(angle_difference(mode.angle_deg, truth.angle_deg))
        out.append({"frequency_pct": 100 * (mode.frequency_hz / truth.frequency_hz - 1),
                    "damping_pct": 100 * (mode.damping_ratio / truth.damping_ratio - 1), "angle_deg": da})
    return out


def tidy_rows(results: list[MeasurementResult]) -> list[dict]:
    """One row per measurement and fundamental: identified, truth and deviation columns ("" where
    a fundamental was not identified)."""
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
                            "frequency_error_pct": devs[k]["frequency_pct"] if mode else "",
                            "damping_error_pct": devs[k]["damping_pct"] if mode else "",
                            "angle_error_deg": devs[k]["angle_deg"] if mode else ""})
            rows.append(row)
    return rows
