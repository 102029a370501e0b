"""The main job on the built-in twin: the report's setup-1 campaign, end to end, with its report.

Five torques x four levels (``quick``: 10 and 30 N m x levels 1 and 4, 40 averages) are
measured on the twin, pushed through H1 and PolyLSCE, and set beside the twin's truth, the
report's Tables 3.2, 3.3 and 3.7 and the analytical Euler-Bernoulli models (Table 3.10, §4).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import reference
from ..beam.solver import natural_modes
from ..mac import mac
from ..presets import beam_preset
from ..report import plots
from ..report.html import HtmlReport, checks_summary
from ..report.text import format_table
from ..rig.acquisition import Acquisition
from ..rig.layout import ACCELEROMETER_STATIONS, DRIVING_NODE, DRIVING_Z
from . import cutting
from .config import Campaign
from .execute import run_campaign
from .run import Identification, MeasurementResult, Point, tidy_rows
from .store import claimed

BARS = {"frequency_pct": 0.1, "damping_pct": 10.0, "angle_deg": 2.0}   # pipeline vs twin truth
ANALYTICAL = ("fixed-free", "pinned-4", "elastic-4-M8")                 # setup 1's house and screws
TONES_HZ = (591.0, 600.0)
FIGURES = ("frf_per_torque", "frf_per_level", "stability", "coherence", "coherence_tones", "mac", "mode_shapes",
           "trends", "trends_level", "critical_depth", "lobes_levels")


def demo_campaign(*, quick: bool = False, seed: int = 1) -> Campaign:
    torques = (10.0, 30.0) if quick else reference.TORQUES
    levels = (1, 4) if quick else (1, 2, 3, 4)
    acq = Acquisition(averages=40) if quick else Acquisition()
    points = tuple(Point(1, t, lv) for t in torques for lv in levels)
    return Campaign("setup 1 on the twin" + (" (quick)" if quick else ""), points, acq, Identification(), seed)


@dataclass
class DemoResult:
    results: list[MeasurementResult]
    rows: list[dict]
    checks: list[tuple[str, bool, str]]
    tables: dict[str, str]
    report: Path | None
    critical_depth: dict

    def as_dict(self) -> dict:
        return {"measurements": [r.as_dict() for r in self.results],
                "checks": [{"check": c, "passed": ok, "evidence": e} for c, ok, e in self.checks],
                "critical_depth": self.critical_depth}


@dataclass(frozen=True)
class Table:
    title: str
    headers: list[str]
    body: list[list]
    flagged: list[list[bool]]     # cells whose deviation from the truth misses its bar

    def text(self) -> str:
        return format_table(self.headers, self.body, title=self.title)


def report_tables(rows: list[dict]) -> dict[str, Table]:
    """Tables in the shape of 3.2, 3.3 and 3.7: per torque and mode, a column per level with the
    identified value, its deviation from the twin's truth, and the report's value."""
    levels = sorted({r["level"] for r in rows})
    torques = sorted({r["torque_nm"] for r in rows})
    specs = {
        "3.2": ("resonance frequency [Hz]", "frequency_hz", "frequency_error_pct", ".2f", "{:+.3f} %",
                reference.TABLE_3_2, BARS["frequency_pct"]),
        "3.3": ("damping [%]", "damping_pct", "damping_error_pct", ".3f", "{:+.1f} %", reference.TABLE_3_3,
                BARS["damping_pct"]),
        "3.7": ("mode angle [deg]", "angle_deg", "angle_error_deg", ".1f", "{:+.2f}°", reference.TABLE_3_7,
                BARS["angle_deg"]),
    }
    out = {}
    for name, (what, key, dev_key, fmt, dev_fmt, table, bar) in specs.items():
        truth_key = "truth_" + key
        body, flagged = [], []
        for t in torques:
            for mode in (1, 2):
                cells, flags = [f"{t:g}", mode], [False, False]
                for lv in levels:
                    r = next((x for x in rows if x["torque_nm"] == t and x["level"] == lv and x["mode"] == mode), None)
                    if r is None or r[key] == "":
                        cells.append("-")
                        flags.append(r is not None)
                        continue
                    rep = table[t][mode - 1][lv - 1]
                    cells.append(f"{r[key]:{fmt}} / {r[truth_key]:{fmt}} ({dev_fmt.format(r[dev_key])}) [{rep:g}]")
                    flags.append(bool(abs(r[dev_key]) > bar))
                body.append(cells)
                flagged.append(flags)
        headers = ["torque [N m]", "mode"] + [f"level {lv}" for lv in levels]
        out[name] = Table(f"Table {name} on the twin: {what}, identified / the twin's truth (deviation) "
                          "[report]", headers, body, flagged)
    return out


def analytical_frequencies() -> dict[str, tuple[float, float]]:
    """First Euler-Bernoulli frequency (Hz) in y and in x of each model of setup 1's clamping."""
    out = {}
    for name in ANALYTICAL:
        model = beam_preset(name)
        out[name] = (float(natural_modes(model, "y", n_modes=1).frequencies_hz[0]),
                     float(natural_modes(model, "x", n_modes=1).frequencies_hz[0]))
    return out


def analytical_rows(results: list[MeasurementResult], models: dict[str, tuple[float, float]]) -> list[list]:
    """Euler-Bernoulli f1 in y and x beside the twin's identified fundamentals at 30 N m, max level."""
    top = max((r for r in results if r.fundamentals[0] >= 0),
              key=lambda r: (r.point.torque_nm, r.point.level), default=None)
    twin = [top.modal.modes.frequencies_hz[i] if i >= 0 else np.nan for i in top.fundamentals] if top \
        else [np.nan, np.nan]
    measured = [reference.TABLE_3_10[1][0][0], reference.TABLE_3_10[1][1][0]]
    rows = []
    for name, (fy, fx) in models.items():
        rows.append([name, f"{fy:.1f}", f"{fx:.1f}", f"{fy - fx:+.2f}", f"{min(fx, fy) - twin[0]:+.1f}",
                     f"{max(fx, fy) - twin[1]:+.1f}", f"{min(fx, fy) - measured[0]:+.1f}"])
    label = f"twin, {top.point.torque_nm:g} N m, level {top.point.level}" if top else "twin"
    rows.append([label, f"{twin[0]:.1f}", f"{twin[1]:.1f}", f"{twin[1] - twin[0]:+.2f}", "", "", ""])
    rows.append(["report Table 3.10, setup 1", f"{measured[0]:.1f}", f"{measured[1]:.1f}",
                 f"{measured[1] - measured[0]:+.2f}", "", "", ""])
    return rows


ANALYTICAL_HEADERS = ["model", "f1 y / mode 1 [Hz]", "f1 x / mode 2 [Hz]", "split [Hz]", "lower - twin mode 1",
                      "upper - twin mode 2", "lower - report mode 1"]


def checks(results: list[MeasurementResult], rows: list[dict],
           models: dict[str, tuple[float, float]]) -> list[tuple[str, bool, str]]:
    """The issue's acceptance bars and the report's qualitative findings, each with evidence."""
    out = []
    for key, bar in BARS.items():
        col = {"frequency_pct": "frequency_error_pct", "damping_pct": "damping_error_pct",
               "angle_deg": "angle_error_deg"}[key]
        values = np.array([abs(r[col]) if r.get(col, "") != "" else np.inf for r in rows])
        worst = rows[int(np.argmax(values))]
        out.append((f"identified vs truth, |{key}| <= {bar}", bool(np.all(values <= bar)),
                    f"worst {values.max():.4g} at {worst['torque_nm']:g} N m, level {worst['level']}, "
                    f"mode {worst['mode']}"))

    def f_of(t, lv, mode):
        r = next((x for x in rows if x["torque_nm"] == t and x["level"] == lv and x["mode"] == mode), None)
        return r["frequency_hz"] if r and r["frequency_hz"] != "" else np.nan

    torques = sorted({r["torque_nm"] for r in rows})
    levels = sorted({r["level"] for r in rows})
    rise = [f_of(torques[-1], lv, 1) - f_of(torques[0], lv, 1) for lv in levels]
    out.append(("mode 1 rises with torque", bool(np.all(np.array(rise) > 0)),
                f"f({torques[-1]:g} N m) - f({torques[0]:g} N m) = " + ", ".join(f"{d:+.1f}" for d in rise) + " Hz"))
    fall = [f_of(t, levels[-1], 1) - f_of(t, levels[0], 1) for t in torques]
    out.append(("mode 1 falls with level", bool(np.all(np.array(fall) < 0)),
                f"f(level {levels[-1]}) - f(level {levels[0]}) = " + ", ".join(f"{d:+.2f}" for d in fall) + " Hz"))
    split = [f_of(t, levels[0], 2) - f_of(t, levels[0], 1) for t in torques]
    out.append(("fundamentals split by tens of Hz", bool(np.all(np.array(split) > 10)),
                "f2 - f1 = " + ", ".join(f"{d:.1f}" for d in split) + " Hz (Euler-Bernoulli: 0.2 Hz)"))
    angles = [r["angle_deg"] for r in rows if r["mode"] == 1 and r["angle_deg"] != ""]
    off_axis = min(min(abs(a) % 90, 90 - abs(a) % 90) for a in angles)
    out.append(("fundamentals rotate away from the axes", bool(off_axis > 5),
                f"mode 1 angles {min(angles):.1f} to {max(angles):.1f} deg, at least {off_axis:.1f} deg off an axis"))
    fixed_free = models["fixed-free"][0]
    f1_max = np.nanmax([f_of(t, lv, 1) for t in torques for lv in levels])
    out.append(("fixed-free model overestimates", bool(fixed_free > f1_max),
                f"fixed-free {fixed_free:.1f} Hz vs the twin's highest mode 1 {f1_max:.1f} Hz (§4); "
                + ", ".join(f"{n} {f[0]:.1f} Hz" for n, f in models.items() if n != "fixed-free")
                + "; no Euler-Bernoulli model splits the pair"))
    out.extend(_tone_checks(results))
    return out


def _tone_checks(results: list[MeasurementResult]) -> list[tuple[str, bool, str]]:
    """The hydraulic tones pull the multiple coherence down at 591 and 600 Hz and stand out of
    the FRFs there (level 1, highest torque: where they are largest against the response)."""
    res = min(results, key=lambda r: (r.point.level, -r.point.torque_nm))
    f = res.frf.spectra.frequencies
    coh = res.frf.multiple_coherence
    h_db = 20 * np.log10(np.maximum(np.abs(res.frf.frf.values), 1e-300))
    dips, spikes = [], []
    for tone in TONES_HZ:
        at = int(np.argmin(np.abs(f - tone)))
        near = (np.abs(f - tone) > 2) & (np.abs(f - tone) < 8)
        dips.append((float(np.min(coh[at])), float(np.median(coh[near]))))
        # the FRFs' departure at the tone line from a smooth (quadratic) fit of their neighbours
        x = f[near] - tone
        coef = np.polynomial.polynomial.polyfit(x, h_db[near].reshape(x.size, -1), 2)
        spikes.append(float(np.max(np.abs(h_db[at].ravel() - coef[0]))))
    where = f"({res.point.torque_nm:g} N m, level {res.point.level})"
    text = ", ".join(f"{t:g} Hz: min {d[0]:.3f} vs {d[1]:.3f} beside" for t, d in zip(TONES_HZ, dips))
    peaks = ", ".join(f"{t:g} Hz: {s:.1f} dB" for t, s in zip(TONES_HZ, spikes))
    return [("hydraulic tones show in the coherence", bool(all(d[0] < d[1] - 0.01 for d in dips)), f"{text} {where}"),
            ("hydraulic tones show in the FRFs", bool(max(spikes) > 1.0),
             f"largest departure from the smooth FRF: {peaks} {where}")]


def _figures(results: list[MeasurementResult], rows: list[dict], out: Path) -> list[tuple[Path, str]]:
    figs = []
    band = (440.0, 640.0)
    lowest = min(r.point.level for r in results)
    by_torque = [r for r in results if r.point.level == lowest]
    dp = (0, 0)  # 7-Y / 7-Y: driving point of the -y shaker

    def curve(r, label):
        return label, r.frf.frf.frequencies, r.frf.frf.values[:, dp[0], dp[1]]

    ylabel = f"|{DRIVING_NODE}-Y / {DRIVING_NODE}-Y| [dB rel 1 (m/s²)/N]"
    figs.append((plots.plot_frf_overlay([curve(r, f"{r.point.torque_nm:g} N m") for r in by_torque],
                                        out / "frf_per_torque.png", band=band,
                                        title=f"Driving point, level {lowest}, per torque (Fig. 3.3)", ylabel=ylabel),
                 "Driving-point accelerance per tightening torque: the fundamentals rise with torque."))
    t_low = min(r.point.torque_nm for r in results)
    by_level = [r for r in results if r.point.torque_nm == t_low]
    figs.append((plots.plot_frf_overlay([curve(r, f"level {r.point.level}") for r in by_level],
                                        out / "frf_per_level.png", band=(470.0, 570.0),
                                        title=f"Driving point, {t_low:g} N m, per level (Fig. 3.4)", ylabel=ylabel),
                 "Driving-point accelerance per excitation level at the lowest torque: the softening joint."))
    ref = max((r for r in results if r.point.level == lowest), key=lambda r: r.point.torque_nm)
    name = f"{ref.point.torque_nm:g} N m, level {ref.point.level}"
    m = ref.modal
    figs.append((plots.plot_stability(m.diagram, m.mif, m.frf.frequencies, out / "stability.png",
                                      selected=list(m.modes.poles),
                                      title=f"Stability diagram and MvMIF, {name}"),
                 "Stability diagram of PolyLSCE with the multivariate mode indicator function (Fig. 3.2)."))
    s = ref.frf.spectra
    figs.append((plots.plot_multiple_coherence(s.frequencies, ref.frf.multiple_coherence, s.responses,
                                               out / "coherence.png", band=(20.0, 4000.0),
                                               title=f"Multiple coherence, {name} (Fig. 3.17)"),
                 "Multiple coherence of every response over the excited band."))
    figs.append((plots.plot_multiple_coherence(s.frequencies, ref.frf.multiple_coherence, s.responses,
                                               out / "coherence_tones.png", band=(570.0, 620.0),
                                               title=f"Multiple coherence near the hydraulic tones, {name}"),
                 "The lathe's hydraulic tones at 591 Hz and 600 Hz pull the coherence down."))
    labels = [f"{f:.1f}" for f in m.modes.frequencies_hz]
    figs.append((plots.plot_mac(mac(m.modes.shapes), labels, out / "mac.png", title=f"AutoMAC, {name}"),
                 "AutoMAC of the identified mode shapes (Fig. 3.18)."))
    positions = dict(ACCELEROMETER_STATIONS)
    positions[DRIVING_NODE] = DRIVING_Z
    figs.append((plots.plot_mode_shapes(m.modes[ref.fundamentals[ref.fundamentals >= 0]], out / "mode_shapes.png",
                                        positions=positions, title=f"Fundamental mode shapes, {name} (Fig. 3.14)"),
                 "Mode shapes of the fundamentals in the zy plane and seen along the bar (xy)."))
    figs.append((plots.plot_trends(rows, out / "trends.png", title="Identified fundamentals against torque"),
                 "Frequency and mode angle of both fundamentals against torque, one line per level."))
    figs.append((plots.plot_trends(rows, out / "trends_level.png", title="Identified fundamentals against level",
                                   along="level"),
                 "Frequency and mode angle of both fundamentals against excitation level, one line per torque."))
    return figs


def run_demo(out_dir: str | Path, *, quick: bool = False, overwrite: bool = False, progress=None,
             seed: int = 1, workers: int = 1) -> DemoResult:
    """The demo campaign into ``out_dir`` (laid out as any campaign's, see
    :mod:`~boringbar.campaign.store`, with report.html and figures/), in this process or on
    ``workers`` > 1 local dask workers (a script doing so needs ``if __name__ ==
    "__main__":``), every full result coming back to this process for the report.  An earlier run there is refused unless
    ``overwrite`` (its files are removed first)."""
    campaign = demo_campaign(quick=quick, seed=seed)
    with claimed(out_dir) as out:             # the report and figures too, by this run alone
        return _demo(campaign, out, overwrite=overwrite, progress=progress, workers=workers)


def _demo(campaign: Campaign, out: Path, *, overwrite: bool, progress, workers: int) -> DemoResult:
    results: list[MeasurementResult] = []
    extra = ("report.html",) + tuple(f"figures/{f}.png" for f in FIGURES)
    run_campaign(campaign, out, workers=workers, overwrite=overwrite, progress=progress, extra=extra,
                 on_result=results.append)
    results.sort(key=lambda result: result.index)       # in the order they finished
    rows = tidy_rows(results)
    measured = report_tables(rows)
    models = analytical_frequencies()
    depths = CriticalDepths.of(results)
    found = checks(results, rows, models) + [depths.check()]
    analytical = analytical_rows(results, models)
    tables = {name: t.text() for name, t in measured.items()}
    tables.update(depths.tables())
    tables["analytical"] = format_table(ANALYTICAL_HEADERS, analytical,
                                        title="Analytical Euler-Bernoulli models beside the twin (Table 3.10, §4)")
    (out / "figures").mkdir(exist_ok=True)
    figs = _figures(results, rows, out / "figures")
    report = HtmlReport(f"boringbar: {campaign.name}")
    acq = campaign.acquisition
    report.paragraph(f"{len(results)} measurements on the digital twin of the report's rig: burst random "
                     f"{acq.burst_fraction:.0%}, {acq.band[0]:g}-{acq.band[1]:g} Hz, fs {acq.fs:g} Hz, blocks of "
                     f"{acq.nfft}, {acq.averages} averages, H1, PolyLSCE up to order "
                     f"{campaign.identification.max_order} in {campaign.identification.band[0]:g}-"
                     f"{campaign.identification.band[1]:g} Hz. The truth is the twin's own best linear "
                     "approximation of each fundamental at that level.", note=True)
    depths.render(report, out / "figures", summary=checks_summary(found))          # the answer first
    report.part("evidence", "The evidence: identified against the twin's truth and the report")
    for name, table in measured.items():
        report.heading(table.title, level=3)
        report.table(table.headers, table.body, flagged=table.flagged)
        if name == "3.3":
            report.paragraph("The report's 0.26 % (10 N m, level 4, mode 2) is a misprint: its neighbours are "
                             "1.31-1.46 %.", note=True)
    report.heading("Analytical models (Table 3.10, §4)", level=3)
    report.table(ANALYTICAL_HEADERS, analytical)
    report.heading("Figures", level=3)
    for png, caption in figs:
        report.figure(png, caption)
    report.part("appendix", "Appendix: acceptance checks")
    report.checks(found)
    path = report.write(out / "report.html", overwrite=True)    # listed in the run's manifest
    return DemoResult(results, rows, found, tables, path, depths.as_dict())


IDENTIFIED_DEPTH_BAR_PCT = 5.0   # identified fundamentals' minimum depth against their truth's


@dataclass(frozen=True)
class CriticalDepths:
    """The engineer's answer: minimum stable depth against torque, level and setup."""

    process: cutting.CuttingProcess
    rpm: tuple[float, float]
    by_torque: list[cutting.DepthRow]
    by_setup: list[cutting.DepthRow]
    lobes_torque: float
    lobes: dict

    @classmethod
    def of(cls, results: list[MeasurementResult]) -> "CriticalDepths":
        process, rpm = cutting.STEEL_BORING, cutting.STEEL_BORING_RPM
        t_low = min(r.point.torque_nm for r in results)
        return cls(process, rpm, cutting.setup_1_depths(results, process=process, rpm=rpm),
                   cutting.setups_depths(process=process, rpm=rpm), t_low,
                   cutting.level_lobes(t_low, process=process, rpm=rpm))

    def check(self) -> tuple[str, bool, str]:
        errors = [abs(r.identification_error_pct) for r in self.by_torque if np.isfinite(r.identified_mm)]
        worst = max(errors) if errors else np.nan
        return (f"identified modes give their truth's minimum depth within {IDENTIFIED_DEPTH_BAR_PCT:g} %",
                bool(errors) and worst <= IDENTIFIED_DEPTH_BAR_PCT, f"worst {worst:.2f} % over {len(errors)} measurements")

    def tables(self) -> dict[str, str]:
        return {"critical_depth": format_table(cutting.DEPTH_HEADERS, cutting.depth_table(self.by_torque),
                                               title="Minimum stable depth of cut, setup 1"),
                "critical_depth_setups": format_table(cutting.SETUP_HEADERS, cutting.setup_table(self.by_setup),
                                                      title="Minimum stable depth of cut, Table 3.10's setups")}

    def as_dict(self) -> dict:
        def row(r):
            return {"setup": r.setup, "torque_nm": r.torque_nm, "level": r.level,
                    "min_depth_mm": r.twin.min_depth_mm, "min_depth_rpm": r.twin.min_depth_rpm,
                    "chatter_hz": r.twin.min_chatter_hz,
                    "identified_mm": None if not np.isfinite(r.identified_mm) else r.identified_mm,
                    "truth_mm": None if not np.isfinite(r.truth_mm) else r.truth_mm}

        return {"process": self.process.as_dict(), "rpm": list(self.rpm), "setup_1": [row(r) for r in self.by_torque],
                "setups": [row(r) for r in self.by_setup], "lobes_torque_nm": self.lobes_torque,
                "levels": {str(lv): {"min_depth_mm": res.min_depth_mm, "min_depth_rpm": res.min_depth_rpm}
                           for lv, res in self.lobes.items()}}

    def answer(self) -> str:
        """The answer in one line: setup 1's depth at its lowest and highest torque, and the
        setup that cuts deepest."""
        level = min(r.level for r in self.by_torque)
        rows = sorted((r for r in self.by_torque if r.level == level), key=lambda r: r.torque_nm)
        text = f"Setup 1 at level {level}: minimum stable depth " + ", ".join(
            f"{_depth_mm(r.twin.min_depth_mm)} at {r.torque_nm:g} N m" for r in (rows[0], rows[-1])[:len(rows)])
        best = max(self.by_setup, key=lambda r: np.inf if r.twin.min_depth_mm is None else r.twin.min_depth_mm)
        s = cutting.SETUPS[best.setup]
        return (text + f". Of the six setups at {best.torque_nm:g} N m, level {best.level}, setup {best.setup} "
                f"({s.bar_name}, {s.screws}) cuts deepest: {_depth_mm(best.twin.min_depth_mm)}.")

    def render(self, report: HtmlReport, figures: Path, *, summary: str = "") -> None:
        """The report's answer part: the minimum stable depths, then ``summary`` (the checks')."""
        p = self.process
        report.part("answer", "How deep can it cut? Chatter stability of the boring operation")
        report.paragraph(self.answer(), key=True)
        if summary:
            report.paragraph(summary, key=True)
        report.paragraph(f"Boring a carbon steel (Kt = {p.kt:.2g} N/m², Kr = {p.kr:.2g} N/m², lead angle "
                         f"{p.lead_angle_deg:g}°; round figures of the order of a plain carbon steel's, "
                         f"boringbar.chatter.process says why) at {self.rpm[0]:g}-{self.rpm[1]:g} rpm, the tool at the bar's "
                         f"tip (node {cutting.TOOL_NODE}): the smallest depth of cut a_p that chatters anywhere in the "
                         "speed range, from the zero-order stability lobes of the tool point's modes. Below it every "
                         "speed cuts stably.")
        report.table(cutting.DEPTH_HEADERS, cutting.depth_table(self.by_torque),
                     flagged=[[False] * 7 + [bool(np.isfinite(r.identified_mm)
                                                  and abs(r.identification_error_pct) > IDENTIFIED_DEPTH_BAR_PCT)]
                              for r in self.by_torque])
        report.paragraph("The twin's columns use its best linear modes at that level (statistical linearisation, "
                         "with the second bending pair); 'identified' uses the two fundamentals this campaign "
                         "identified from the measurement, 'its truth' the twin's best linear fundamentals from the "
                         "same records.", note=True)
        report.table(cutting.SETUP_HEADERS, cutting.setup_table(self.by_setup))
        labels = [f"{r.setup}\n{cutting.SETUPS[r.setup].bar_name}\n{cutting.SETUPS[r.setup].screws}"
                  for r in self.by_setup]
        report.figure(plots.plot_critical_depth(self.by_torque, self.by_setup, labels, figures / "critical_depth.png",
                                                title="Minimum stable depth of cut"),
                      "Minimum stable depth of cut against torque and level (setup 1) and across the six setups.")
        text = ", ".join(f"level {lv}: {r.min_depth_mm:.4f} mm at {r.min_depth_rpm:.0f} rpm"
                         if r.min_depth_mm is not None else f"level {lv}: no chatter" for lv, r in self.lobes.items())
        levels = list(self.lobes)
        report.figure(plots.plot_level_lobes(self.lobes, figures / "lobes_levels.png",
                                             title=f"Setup 1, {self.lobes_torque:g} N m: the softening joint moves "
                                                   "the lobes"),
                      f"Stability envelopes at levels {levels[0]} and {levels[-1]} ({self.lobes_torque:g} N m): {text}.")


def _depth_mm(depth: float | None) -> str:
    return "no chatter" if depth is None else f"{depth:.4g} mm"
