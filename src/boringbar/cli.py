"""The ``boringbar`` command: parses, calls the library, prints.  No science here."""

from __future__ import annotations

import argparse
import json
import sys
import warnings
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from . import __version__
from .errors import BoringBarError, InputError, OutputExistsError
from .report.text import format_table


class _Parser(argparse.ArgumentParser):
    """argparse with usage errors as one line on stderr and exit code 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _integer_from(lowest: int, what: str):
    """An argparse type: an integer >= ``lowest`` ("positive", "non-negative")."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            value = lowest - 1
        if value < lowest:
            raise argparse.ArgumentTypeError(f"expected a {what} integer, got {text!r}")
        return value

    return parse


_positive_int = _integer_from(1, "positive")
_seed = _integer_from(0, "non-negative")


def _kappa(text: str) -> float | str:
    try:
        return float(text)
    except ValueError:
        return text


def _check_outputs(paths: Sequence[str | Path], *, force: bool) -> None:
    """Refuse, before any work, outputs that are directories, sit in no directory, or exist
    (unless ``force``)."""
    from .io.atomic import check_target

    for path in paths:
        check_target(path, overwrite=force)


def _check_plot_band(band: tuple[float, float], frequencies: np.ndarray) -> None:
    lo, hi = band
    if not lo < hi:
        raise InputError(f"--plot-band needs LO < HI, got {lo:g} {hi:g}")
    if not np.any((frequencies >= lo) & (frequencies <= hi)):
        raise InputError(f"--plot-band {lo:g}-{hi:g} Hz holds no line of the FRFs "
                         f"({frequencies[0]:g}-{frequencies[-1]:g} Hz)")


# ---------------------------------------------------------------------------- beam
def _cmd_beam(args: argparse.Namespace) -> int:
    from .description.toml import beam_model
    from .beam.model import DIRECTIONS
    from .beam.solver import natural_modes
    from .presets import beam_preset

    _check_outputs([args.plot] if args.plot else [], force=args.force)
    model = beam_preset(args.preset) if args.preset else beam_model(args.config)
    points = args.shapes or (201 if args.plot else None)   # a plot needs shapes even if not printed
    results = {d: natural_modes(model, d, n_modes=args.modes, theory=args.theory, kappa=args.kappa,
                                   shape_points=points) for d in DIRECTIONS}
    plot = None
    if args.plot:
        from .report.plots import plot_beam_shapes

        plot = plot_beam_shapes(results, args.plot, title=f"{model.name or args.config}: {args.theory}")
    if args.json:
        out = {"theory": args.theory, "model": model.name or (args.config or ""), "directions": {}}
        if plot:
            out["plot"] = str(plot)
        for d, m in results.items():
            entry = {"frequencies_hz": [float(f) for f in m.frequencies_hz]}
            if args.shapes:
                entry["shapes"] = {"z": m.positions.tolist(), "modes": m.shapes.real.T.tolist()}
            out["directions"][d] = entry
        print(json.dumps(out, indent=2))
        return 0
    rows = [
        (r + 1, f"{results['y'].frequencies_hz[r]:.2f}", f"{results['x'].frequencies_hz[r]:.2f}")
        for r in range(args.modes)
    ]
    title = f"{model.name or args.config}: {args.theory} natural frequencies"
    print(format_table(("mode", "y (cutting speed) [Hz]", "x (cutting depth) [Hz]"), rows, title=title))
    if plot:
        print(f"wrote {plot}")
    if args.shapes:
        for d, m in results.items():
            print(f"\nmode shapes in {d} (normalised, max |u| = 1):")
            z, u = m.positions, m.shapes.real
            step = max(1, len(z) // 10)
            idx = list(range(0, len(z), step))
            if idx[-1] != len(z) - 1:
                idx.append(len(z) - 1)
            shape_rows = [(f"{z[i] * 1e3:.1f}", *(f"{u[i, r]:+.4f}" for r in range(args.modes))) for i in idx]
            print(format_table(("z [mm]", *(f"mode {r + 1}" for r in range(args.modes))), shape_rows))
    return 0


# ---------------------------------------------------------------------------- clamp
def _cmd_clamp(args: argparse.Namespace) -> int:
    from .clamping.preload import preload
    from .clamping.stiffness import ScrewSpring

    spring = ScrewSpring(args.screw, args.overhang)
    forces = [
        preload(t, spring.size, mu_thread=args.mu_thread, mu_contact=args.mu_contact,
                lead_diameter=args.lead_diameter) for t in args.torque
    ]
    th = spring.thread
    if args.json:
        print(json.dumps({
            "screw": spring.size,
            "pitch_m": th.P, "d2_m": th.d2, "d3_m": th.d3, "H_m": th.H,
            "overhang_m": spring.overhang,
            "area_m2": th.stress_area, "inertia_m4": th.stress_inertia,
            "kT_N_per_m": spring.kT, "kR_Nm_per_rad": spring.kR,
            "plane_kT_N_per_m": 2 * spring.kT, "plane_kR_Nm_per_rad": 2 * spring.kR,
            "preload": [{"torque_Nm": t, "force_N": f} for t, f in zip(args.torque, forces)],
        }, indent=2))
        return 0
    print(format_table(
        ("screw", "P [mm]", "d2 [mm]", "d3 [mm]", "A [m2]", "I [m4]", "l [m]", "kT [N/m]", "kR [Nm/rad]"),
        [(spring.size, f"{th.P * 1e3:.3g}", f"{th.d2 * 1e3:.3f}", f"{th.d3 * 1e3:.3f}", f"{th.stress_area:.4e}",
          f"{th.stress_inertia:.4e}", f"{spring.overhang:.3g}", f"{spring.kT:.4e}", f"{spring.kR:.4e}")],
        title="one screw (a plane of two screws in parallel has twice kT and kR)",
    ))
    print()
    print(format_table(
        ("torque [Nm]", "preload [kN]"),
        [(f"{t:g}", f"{f / 1e3:.2f}") for t, f in zip(args.torque, forces)],
        title=f"torque to preload, mu_thread = {args.mu_thread}, mu_contact = {args.mu_contact}",
    ))
    return 0


# ---------------------------------------------------------------------------- reproduce
def _cmd_reproduce(args: argparse.Namespace) -> int:
    from . import reproduce

    rows = reproduce.analytical()
    theory = reproduce.theory_differences()
    if args.json:
        print(json.dumps({
            "comparisons": [
                {"table": r.table, "item": r.item, "ours": r.ours, "report": r.report, "deviation": r.deviation,
                 "relative": r.relative, "tolerance": r.tolerance, "ok": r.ok, "note": r.note} for r in rows
            ],
            "timoshenko": [
                {"preset": t.preset, "direction": t.direction, "mode": t.mode, "euler_bernoulli_hz": t.euler_bernoulli_hz,
                 "timoshenko_hz": t.timoshenko_hz, "overestimate": t.overestimate} for t in theory
            ],
        }, indent=2))
        return 0 if all(r.ok for r in rows) else 1
    for table in dict.fromkeys(r.table for r in rows):
        body = []
        for r in (r for r in rows if r.table == table):
            dev = f"{r.deviation:+.3%}" if r.relative else f"{r.deviation:+.3f}"
            tol = f"{r.tolerance:.1%}" if r.relative else f"{r.tolerance:g} Hz"
            ours, theirs = (f"{r.ours:.6g}", f"{r.report:.6g}") if r.relative else (f"{r.ours:.3f}", f"{r.report:.2f}")
            body.append((r.item, ours, theirs, dev, tol, "ok" if r.ok else "FAIL", r.note))
        print(format_table(("item", "boringbar", "report", "deviation", "tolerance", "", "note"), body,
                           title=f"Table {table}"))
        print()
    print(format_table(
        ("model", "mode", "Euler-Bernoulli [Hz]", "Timoshenko [Hz]", "EB overestimates"),
        [(t.preset, t.mode, f"{t.euler_bernoulli_hz:.2f}", f"{t.timoshenko_hz:.2f}", f"{t.overestimate:+.1%}")
         for t in theory],
        title="Beyond the report: shear and rotary inertia (Timoshenko, Cowper kappa, nu = 0.3), y direction",
    ))
    print()
    failed = sum(not r.ok for r in rows)
    print(f"{len(rows) - failed} of {len(rows)} values within tolerance")
    return 0 if failed == 0 else 1


# ---------------------------------------------------------------------------- frf
def _cmd_frf(args: argparse.Namespace) -> int:
    from .io.uff import read_time_files
    from .progress import Progress
    from .spectral.pipeline import frf_from_time, write_frf_file
    from .spectral.welch import NoReferenceError
    from .types import Dof

    plots = [f"{args.plot}_driving_points.png", f"{args.plot}_multiple_coherence.png"] if args.plot else []
    _check_outputs([args.output, *plots], force=args.force)
    split = args.workers is not None or args.scheduler is not None
    inputs = ", ".join(args.time_file)
    if split and len(args.time_file) > 1:
        raise InputError(f"{inputs}: {len(args.time_file)} time files; --workers and --scheduler split one "
                         "continuous record")
    # a split's workers read the file again: by its absolute path, not one relative to their own directory
    records = read_time_files([Path(p).resolve() if split else p for p in args.time_file])
    source = records[0] if len(records) == 1 else records
    nfft = args.nfft
    references = [Dof.parse(r) for r in args.references] if args.references else None
    if args.parts and args.workers is None and args.scheduler is None:
        raise InputError("--parts splits the record over a cluster: give --workers N or --scheduler tcp://HOST:PORT")
    options = dict(references=references, window=args.window, response_window=args.response_window,
                   overlap=args.overlap, estimator=args.estimator, band=tuple(args.band) if args.band else None,
                   hit_at=args.hit_at)
    try:
        if not split:
            result = frf_from_time(source, nfft, progress=Progress("spectral estimation"), **options)
        else:
            if len(records) > 1:
                raise InputError(f"{inputs}: {len(records)} separate records; --workers and --scheduler "
                                 "split one continuous record")
            from .campaign.cluster import connect, mapper

            with connect(workers=args.workers, scheduler=args.scheduler, security=_security(args)) as client:
                parts = args.parts or sum(client.nthreads().values())
                on_cluster = mapper(client, progress=Progress(f"spectral estimation in {parts} parts"))
                result = frf_from_time(source, nfft, parts=parts, map=on_cluster, **options)
    except NoReferenceError as exc:
        raise NoReferenceError(f"{inputs}: {exc} (--references NODE±DIR, e.g. 6-Y)") from None
    zoom = tuple(args.plot_band) if args.plot_band else None
    if zoom is not None:
        _check_plot_band(zoom, result.spectra.frequencies)
    s = result.spectra
    if args.plot and result.multiple_coherence is None:     # references hit separately: no multiple coherence
        plots[1] = f"{args.plot}_coherence.png"
        _check_outputs(plots[1:], force=args.force)
    write_frf_file(result, args.output, binary=not args.ascii, overwrite=args.force)
    summary = {"input": args.time_file[0] if len(args.time_file) == 1 else list(args.time_file),
               "output": args.output, "records": len(records), **result.summary()}
    if args.plot:
        from .report.plots import plot_driving_points, plot_multiple_coherence

        if result.multiple_coherence is None:
            labels = [f"{r.label}/{q.label}" for r in s.responses for q in s.references]
            coherence = plot_multiple_coherence(s.frequencies, result.coherence.reshape(s.frequencies.size, -1),
                                                labels, plots[1], band=zoom,
                                                ylabel="Ordinary coherence γ² per FRF column")
        else:
            coherence = plot_multiple_coherence(s.frequencies, result.multiple_coherence, s.responses, plots[1],
                                                band=zoom)
        summary["plots"] = [str(plot_driving_points(result.frf, plots[0], band=zoom)), str(coherence)]
    if args.json:
        print(json.dumps(summary, indent=2))
        return 0
    print(f"{inputs} -> {args.output}: {len(summary['references'])} references "
          f"({', '.join(summary['references'])}), {len(summary['responses'])} responses, {summary['kind']} "
          f"{summary['estimator']}")
    print(f"fs = {summary['fs_hz']:g} Hz, nfft = {summary['nfft']}, df = {summary['df_hz']:g} Hz, window "
          f"{summary['window']}, overlap {summary['overlap']:.0%}, {summary['averages']} averages "
          f"({summary['effective_averages']:.1f} effective), band {summary['band_hz'][0]:g}-"
          f"{summary['band_hz'][1]:g} Hz")
    if "block" in summary:
        print(f"block of {summary['block']['nfft']} samples: {summary['block']['reason']}")
    if summary["hit_starts_s"]:
        starts = summary["hit_starts_s"]
        at = f"{min(starts):.6g} s" if min(starts) == max(starts) else f"{min(starts):.6g}-{max(starts):.6g} s"
        print(f"hammer test: {len(starts)} hit record(s), one block each; windows from the hit at {at}")
    if summary["min_multiple_coherence"] is None:
        print(f"no multiple coherence ({summary['multiple_coherence'].partition(': ')[2]}); the ordinary "
              "coherence of each FRF column over its reference's hits:")
        rows = [(*pair.split("/"), f"{v['min']:.4f}", f"{v['at_hz']:g}")
                for pair, v in summary["min_coherence"].items()]
        print(format_table(("response", "reference", "min coherence", "at [Hz]"), rows))
    else:
        rows = [(label, f"{v['min']:.4f}", f"{v['at_hz']:g}")
                for label, v in summary["min_multiple_coherence"].items()]
        print(format_table(("response", "min multiple coherence", "at [Hz]"), rows))
    for plot in summary.get("plots", []):
        print(f"wrote {plot}")
    return 0


# ---------------------------------------------------------------------------- identify
def _cmd_identify(args: argparse.Namespace) -> int:
    from .io.uff import read_frf, read_uff
    from .modal.identify import NoModeError, PoorFitWarning, identify
    from .modal.stability import StabilityCriteria
    from .spectral.pipeline import recorded_exponential_tau

    plots = [f"{args.plot}_{name}.png" for name in ("stability", "synthesis", "mac", "shapes")] if args.plot else []
    if args.bar is not None and not args.export_modes:
        raise InputError("--bar goes with --export-modes (the stations the exported nodes sit at)")
    _check_outputs(plots + ([args.export_modes] if args.export_modes else []), force=args.force)
    records = read_uff(args.frf_file)
    frf = read_frf(args.frf_file, records=records)
    recorded, tau = recorded_exponential_tau(records)
    if args.exp_window_tau is not None:
        if recorded and (tau is None or not np.isclose(tau, args.exp_window_tau, rtol=1e-6, atol=0.0)):
            said = "no exponential response window" if tau is None else f"an exponential response window of {tau:.6g} s"
            raise InputError(f"{args.frf_file} records {said}; --exp-window-tau {args.exp_window_tau:g} contradicts it")
        tau = args.exp_window_tau
    criteria = StabilityCriteria(frequency=args.tol_frequency, damping=args.tol_damping, vector_mac=args.tol_mac)
    try:
        with warnings.catch_warnings():   # said below, in the command's terms
            warnings.simplefilter("ignore", PoorFitWarning)
            result = identify(frf, band=tuple(args.band) if args.band else None, max_order=args.max_order,
                              method=args.method, modes=args.modes, criteria=criteria, real_modes=args.real_modes,
                              refine=args.refine, exp_window_tau=tau, one_model=args.one_model)
    except NoModeError as exc:
        lo, hi = args.band if args.band else (0.0, np.inf)
        lines = int(np.count_nonzero((frf.frequencies >= lo) & (frf.frequencies <= hi) & (frf.frequencies > 0)))
        hint = (f"the band holds {lines} lines, few for order {args.max_order}: try --max-order "
                f"{max(2, lines // 2)}, a wider --band, or longer records" if lines < 2 * args.max_order else
                "widen --band, raise --max-order, or pick modes with --modes")
        raise NoModeError(f"{args.frf_file}: {exc} ({hint})") from None
    except InputError as exc:
        raise InputError(f"{args.frf_file}: {exc}") from None
    check = result.check
    if check.poor:
        peaks = " ".join(f"{v:g}" for v in check.unexplained_hz)
        tries = [check.suggested_band(prefix="--band ", separator=" ", suffix="") or ("" if peaks else
                                                                                       "a narrower --band"),
                 f"--max-order {2 * args.max_order}", f"--modes with {peaks} among them" if peaks else "",
                 "without --one-model" if args.one_model else ""]
        tries = [t for t in tries if t]
        warnings.warn(f"{args.frf_file}: {check.summary()}: try {', '.join(tries[:-1])}, or {tries[-1]}",
                      PoorFitWarning)
    summary = {"input": args.frf_file, **result.as_dict()}
    if args.export_modes:
        summary["modes_file"] = str(_export_modes(args.export_modes, result.modes, force=args.force, bar=args.bar))
    if args.plot:
        from .mac import mac
        from .report.plots import plot_mac, plot_mode_shapes, plot_stability, plot_synthesis

        shapes = result.modes.shapes
        labels = [f"{f:.1f}" for f in result.modes.frequencies_hz]
        summary["plots"] = [
            str(plot_stability(result.diagram, result.mif, result.frf.frequencies, plots[0],
                               selected=list(result.fit.poles))),
            str(plot_synthesis(result.frf, result.fit.fitted, plots[1])),
            str(plot_mac(mac(shapes), labels, plots[2])),
            str(plot_mode_shapes(result.modes, plots[3])),
        ]
    if args.json:
        print(json.dumps(summary, indent=2))
        return 0
    print(f"{args.frf_file}: {len(result.modes)} modes in {result.diagram.band[0]:g}-{result.diagram.band[1]:g} Hz "
          f"({args.method}, orders up to {max(result.diagram.orders, default=0)}); "
          f"synthesis error {result.fit.relative_error:.2%}")
    if len(result.sub_bands) > 1:
        print(f"identified in {len(result.sub_bands)} sub-bands split at FRF minima (one model did not explain "
              f"the band): {', '.join(f'{lo:g}-{hi:g}' for lo, hi in result.sub_bands)} Hz")
    if tau is not None:
        print(f"damping compensated for an exponential response window of tau = {tau:.6g} s "
              f"({1 / tau:.6g} 1/s removed from every pole's decay rate)")
    found = result.modes
    rows = [(k + 1, f"{f:.3f}", f"{100 * z:.3f}", "" if np.isnan(a) else f"{a:.1f}", f"{p:.3f}")
            for k, (f, z, a, p) in enumerate(zip(found.frequencies_hz, found.damping_ratios, found.angles_deg,
                                                 found.mpc))]
    print(format_table(("mode", "frequency [Hz]", "damping [%]", "angle [deg]", "MPC"), rows))
    for plot in summary.get("plots", []):
        print(f"wrote {plot}")
    if args.export_modes:
        print(f"wrote {summary['modes_file']}: UFF 164, 15, 82 and {len(found)} datasets 55")
    return 0


def _export_modes(path: str, modes, *, force: bool, bar: str | None = None) -> Path:
    """UFF 55 of ``modes`` with node positions: the described bar's stations (``bar``; nodes
    it does not name refused), else the rig layout's."""
    from .io.uff_modes import write_modes
    from .rig.layout import mode_positions

    layout = None
    if bar is not None:
        from .description.toml import load_description

        described = load_description(bar)
        described.layout.check_nodes(modes.dofs, where=str(modes.source or "the modes"))
        layout = described.layout.rig_layout()
    return write_modes(path, modes, positions=mode_positions(modes, layout), overwrite=force)


# ---------------------------------------------------------------------------- simulate
def _cmd_simulate(args: argparse.Namespace) -> int:
    from .nonlinear.experiment import REPORT_KC, REPORT_KS, level_sweep
    from .nonlinear.models import ModalSystem, Nonlinearity
    from .progress import Progress

    _check_outputs([f"{args.plot}_{name}.png" for name in ("frf", "coherence")] if args.plot else [], force=args.force)
    if args.mass is not None or args.damping is not None or args.stiffness is not None:
        if None in (args.mass, args.damping, args.stiffness):
            raise BoringBarError("give all of --mass, --damping and --stiffness, or none")
        system = ModalSystem.sdof(args.mass, args.damping, args.stiffness)
    else:
        try:
            residue = complex(args.residue.replace(" ", ""))
        except ValueError:
            raise BoringBarError(f"--residue {args.residue!r} is not a complex number (e.g. -1.001e-4j)") from None
        system = ModalSystem.from_pole(args.f0, args.zeta, residue)
    knl = args.knl if args.knl is not None else {"squared": REPORT_KS, "cubic": REPORT_KC, "linear": 0.0}[args.model]
    result = level_sweep(system, Nonlinearity.named(args.model, knl), levels=args.levels, method=args.method, fs=args.fs,
                         nfft=args.nfft, averages=args.averages, band=tuple(args.band), reading=args.reading,
                         seed=args.seed, model_name=args.model,
                         progress=Progress(f"simulating {args.model} ({args.method})"), hold=args.hold)
    out = result.as_dict()
    if args.plot:
        from .report.plots import plot_level_sweep

        out["plots"] = [str(p) for p in plot_level_sweep(result, args.plot, tuple(args.band))]
    if args.json:
        print(json.dumps(out, indent=2))
        return 0
    mck = system.mck() if system.poles.size == 1 else None
    head = f"{args.model} spring (k_nl = {knl:g}), {args.method} method, {result.samples} samples per level"
    if mck:
        head += f"; m = {mck.mass:.4g} kg, c = {mck.damping:.5g} N s/m, k = {mck.stiffness:.5g} N/m"
    rows = [(f"{r.level:g}", f"{r.frequency_hz:.2f}", f"{100 * r.damping_ratio:.3f}", f"{r.coherence_min:.4f}")
            for r in result.levels]
    print(format_table(("level [N]", "frequency [Hz]", "damping [%]", "min coherence"), rows, title=head))
    print(f"simulation {result.simulation_seconds:.2f} s")
    for plot in out.get("plots", []):
        print(f"wrote {plot}")
    return 0


# ---------------------------------------------------------------------------- nonlinear-fit
def _cmd_nonlinear_fit(args: argparse.Namespace) -> int:
    from .nonlinear.fit import UNITS, SystemMismatchError, confirm, fit_sweep

    system = None
    table_options = {"--mass": args.mass, "--damping": args.damping, "--stiffness": args.stiffness,
                     "--reading": args.reading, "--fs": args.fs, "--samples": args.samples}
    if Path(args.input).is_dir():
        from .campaign.config import load_campaign
        from .campaign.sweep import campaign_sweep

        given = [name for name, value in table_options.items() if value is not None]
        if given:
            raise InputError(f"{', '.join(given)} describe a table's system and force; a campaign's are the twin's")
        campaign = load_campaign(args.campaign) if args.campaign else None
        try:
            sweep = campaign_sweep(args.input, campaign=campaign, setup=args.setup, torque=args.torque, mode=args.mode)
        except InputError as exc:
            hint = " (--campaign FILE.toml)" if "campaign file" in str(exc) else (
                " (--setup, --torque)" if "name one setup" in str(exc) else "")
            raise InputError(f"{exc}{hint}") from None
    else:
        from .poles import SdofParameters
        from .nonlinear.sweeps import table_sweep

        if args.campaign or args.setup is not None or args.torque is not None:
            raise InputError("--campaign, --setup and --torque select a campaign directory's sweep; "
                             f"{args.input} is a table")
        system = None
        if args.mass is not None or args.damping is not None or args.stiffness is not None:
            if None in (args.mass, args.damping, args.stiffness):
                raise InputError("give all of --mass, --damping and --stiffness, or none (the report's SDOF)")
            system = SdofParameters(args.mass, args.damping, args.stiffness)
        extra = {k: v for k, v in (("fs", args.fs), ("samples", args.samples)) if v is not None}
        sweep = table_sweep(args.input, system=system, reading=args.reading or "std", **extra)
    try:
        fit = fit_sweep(sweep)
    except SystemMismatchError as exc:
        own = ("the system: the campaign's twin" if Path(args.input).is_dir() else
               "the system: the report's SDOF; give the table's own with --mass, --damping and --stiffness"
               if system is None else "the system: --mass, --damping and --stiffness as given")
        raise SystemMismatchError(f"{exc} ({own})") from None
    if not args.no_confirm:
        from dataclasses import replace

        fit = replace(fit, confirmation=confirm(fit, averages=args.averages, seed=args.seed))
    if args.json:
        print(json.dumps(fit.as_dict(), indent=2))
        return 0
    s, chosen, sim = fit.sweep, fit.chosen, fit.confirmation
    known = "" if s.stiffness is None else f", k = {s.stiffness:.5g} N/m ({float(s.frequency_of(s.stiffness)):.3f} Hz)"
    print(f"{s.source}: levels as {s.level_name}; m = {s.mass:.5g} kg, c = {s.damping:.5g} N s/m{known}")
    rows = [(name, f"{f.coefficient:.4g}", UNITS[name], f"{f.interval[0]:.4g} .. {f.interval[1]:.4g}",
             f"{float(s.frequency_of(f.stiffness)):.3f}", f"{f.rms_hz:.3g}",
             " ".join(f"{r:+.3f}" for r in f.residuals_hz)) for name, f in fit.fits.items()]
    print(format_table(("law", "coefficient", "unit", "95 % CI", "f0 [Hz]", "rms [Hz]", "residuals [Hz]"), rows,
                       title="both laws fitted (intercept f0 free), by Gaussian statistical linearisation"))
    print(f"chosen: {fit.law}, k = {chosen.coefficient:.4g} {UNITS[fit.law]} (95 % CI {chosen.interval[0]:.4g} .. "
          f"{chosen.interval[1]:.4g}); Akaike weight {fit.weight:.4f} (dAIC {fit.delta_aic:.1f}; choosing needs 0.95)")
    heads = ["level", "f [Hz]", "law f [Hz]", "zeta [%]", "law zeta [%]"]
    body = [[f"{lv:g}", f"{f:.3f}", f"{g:.3f}", f"{100 * z:.3f}", f"{100 * zp:.3f}"]
            for lv, f, g, z, zp in zip(s.levels, s.frequencies_hz, chosen.fitted_hz, s.damping_ratios,
                                       fit.damping_predicted)]
    if sim is not None:
        heads += ["simulated f [Hz]", "sim - f [Hz]", "simulated zeta [%]"]
        for row, f, fsim, zsim in zip(body, s.frequencies_hz, sim.frequencies_hz, sim.damping_ratios):
            row += [f"{fsim:.3f}", f"{fsim - f:+.3f}", f"{100 * zsim:.3f}"]
    print(format_table(heads, body))
    print(f"damping: {fit.damping_statement()}")
    if sim is not None:
        print(f"simulated: the fitted law by the filter method, {sim.averages} averages "
              f"({sim.samples} samples per level, {sim.seconds:.1f} s)")
    if s.truth:
        t = s.truth
        print(f"twin: {t['law']}; small-motion kc = {t['kc_small_motion']:.4g} N/m^3 (unit modal mass), "
              f"sigma / x_sat {t['sigma_over_x_sat'][0]:.3f} .. {t['sigma_over_x_sat'][-1]:.3f}")
    return 0


# ---------------------------------------------------------------------------- rig
_RIG_OPTIONS = {"calibrate": {"json"}, "show": {"json"}, "setups": {"fit", "json"},
                "measure": {"setup", "bar", "joint", "torque", "level", "averages", "seed", "output", "force"},
                "modes": {"setup", "bar", "joint", "torque", "level", "output", "force", "json"},
                "hammer": {"setup", "bar", "joint", "torque", "hits", "record", "seed", "output", "force"}}
_RIG_DEFAULTS = {"setup": 1, "torque": 30.0, "averages": 200, "seed": 1}


def _rig_options(args: argparse.Namespace) -> None:
    """Refuse an option the action does not use, then fill in the defaults of those it does."""
    for name in ("fit", "setup", "bar", "joint", "torque", "level", "averages", "hits", "record", "seed", "output",
                 "force", "json"):
        value = getattr(args, name)
        if value is not None and value is not False and name not in _RIG_OPTIONS[args.action]:
            users = [a for a, names in _RIG_OPTIONS.items() if name in names]
            flag = "-o/--output" if name == "output" else f"--{name}"
            raise InputError(f"rig {args.action} does not take {flag} (it is for rig {', '.join(users)})")
    if args.bar is not None and args.setup is not None:
        raise InputError("give --setup (the report's rig) or --bar (a described bar), not both")
    if args.joint is not None and args.bar is None:
        raise InputError("--joint goes with --bar (the described bar whose joint it is)")
    for name, value in _RIG_DEFAULTS.items():
        if getattr(args, name) is None and not (name in ("setup", "torque") and args.bar is not None):
            setattr(args, name, value)
    if args.action == "measure" and args.level is None:
        args.level = 1


def _cmd_rig(args: argparse.Namespace) -> int:
    _rig_options(args)
    if args.action == "measure":
        return _rig_measure(args)
    if args.action == "setups":
        return _rig_setups(args)
    if args.action == "modes":
        return _rig_modes(args)
    if args.action == "hammer":
        return _rig_hammer(args)
    from .rig.calibration import calibrate, comparison
    from .rig.clamp import SETUP_1, as_dict

    model = calibrate(SETUP_1) if args.action == "calibrate" else SETUP_1
    rows = comparison(model)
    if args.json:
        print(json.dumps({"parameters": as_dict(model), "comparison": [r.as_dict() for r in rows]}, indent=2))
        return 0
    print(f"clamp joint ({'fitted now' if args.action == 'calibrate' else 'stored'}): kt = {model.kt:.4g} N/m, "
          f"kr = {model.kr_major:.4g} / {model.kr_minor:.4g} N m/rad along/across {model.angle_deg:.1f} deg, "
          f"F_half = {model.preload_half:.4g} N ({model.screw}); softening {model.softening_slack:.4g} N m/rad^3 "
          f"across, x{model.softening_along:.3g} along; damping {model.zeta_locked} + {model.zeta_slack} (1 - s)")
    body, worst = [], np.zeros(3)
    for r in rows:
        c = r.comparison
        df, dd, da = 100 * c.frequency_deviation, 100 * c.damping_deviation, c.angle_difference_deg
        body.append([f"{r.torque_nm:g}", r.level, *_comparison_cells(r)])
        typo = (r.torque_nm == 10 and r.level == 4)   # the report's 0.26 % (mode 2) is a misprint
        worst = np.maximum(worst, [np.max(np.abs(df)), np.max(np.abs(dd[:1] if typo else dd)), np.max(np.abs(da))])
    print(format_table(["torque", "level", *_COMPARISON_HEADS], body,
                       title="setup 1: twin (equivalent linearisation) against Tables 3.2, 3.3 and 3.7"))
    print(f"worst: frequency {worst[0]:.2f} % (bar 1.5), damping {worst[1]:.1f} % (bar 25; the misprinted "
          f"0.26 % left out), angle {worst[2]:.1f} deg (bar 5)")
    return 0


_COMPARISON_HEADS = [f"{q}{k}" for k in (1, 2) for q in ("f", "report ", "dev ", "zeta% ", "report ", "angle ",
                                                          "report ", "dev ")]


def _comparison_cells(row) -> list[str]:
    """Per fundamental of a calibration.TableComparison: twin, report and deviation of f, zeta, angle."""
    c, twin, table = row.comparison, row.twin, row.report
    cells = []
    for k in range(2):
        i = int(c.index_a[k])
        if i < 0:
            cells += ["-", f"{table.frequencies_hz[k]:.2f}", "no match", "-", f"{100 * table.damping_ratios[k]:.2f}",
                      "-", f"{table.angles_deg[k]:.1f}", "-"]
            continue
        cells += [f"{twin.frequencies_hz[i]:.2f}", f"{table.frequencies_hz[k]:.2f}",
                  f"{100 * c.frequency_deviation[k]:+.2f}%", f"{100 * twin.damping_ratios[i]:.2f}",
                  f"{100 * table.damping_ratios[k]:.2f}", f"{twin.angles_deg[i]:.1f}", f"{table.angles_deg[k]:.1f}",
                  f"{c.angle_difference_deg[k]:+.1f}"]
    return cells


def _rig_setups(args: argparse.Namespace) -> int:
    from .rig.calibration import fit_setup, setup_comparison
    from .rig.setups import FREE, SETUPS, STARTS

    setups = {n: (fit_setup(STARTS[n], FREE[n]) if args.fit and n in FREE else s) for n, s in SETUPS.items()}
    rows = [setup_comparison(s) for s in setups.values()]
    if args.json:
        print(json.dumps({"comparison": [r.as_dict() for r in rows]}, indent=2))
        return 0
    body = [[n, s.bar_name, s.screws, s.tightened_first_from, *_comparison_cells(r)]
            for (n, s), r in zip(setups.items(), rows)]
    fitted = "fitted now" if args.fit else "stored"
    print(format_table(["setup", "bar", "screws", "first", *_COMPARISON_HEADS], body,
                       title=f"Table 3.10 (30 N m, level 4): twin ({fitted}) against the report"))
    return 0


def _twin_description(args: argparse.Namespace, no_output: str):
    """The described bar (--bar, with its fitted --joint) or the setup (--setup) a ``rig``
    action writes a file from, after checking -o, --torque and that the output may be written."""
    from .description.twin import check_torque, twin_description

    if args.output is None:
        raise InputError(no_output)
    if args.torque is not None:
        check_torque(args.torque)
    _check_outputs([args.output], force=args.force)
    described = twin_description(setup=args.setup, bar=args.bar, joint=args.joint)
    if args.torque is None:       # a described bar: its holder's nominal torque
        args.torque = described.holder.torque_nm
    return described


def _rig_modes(args: argparse.Namespace) -> int:
    from .io.uff_modes import write_modes
    from .rig.acquisition import Acquisition
    from .description.twin import twin_model
    from .rig.calibration import linearised_modes

    described = _twin_description(args, "rig modes needs -o FILE.uff")
    model = twin_model(described, args.torque)
    if args.level is None:
        modes, state = model.modes(), "linear (small motion)"
    else:
        modes, state = linearised_modes(model, Acquisition(), args.level), f"level {args.level}"
    path = write_modes(args.output, modes, overwrite=args.force,
                       description=f"boringbar twin {described.source} {args.torque:g} Nm "
                                   + ("linear" if args.level is None else f"level {args.level}"))
    if args.json:
        print(json.dumps({"output": str(path), "setup": args.setup, "bar": args.bar, "torque_nm": args.torque,
                          "level": args.level, **modes.as_dict()}, indent=1))
        return 0
    print(f"wrote {path}: {len(modes)} twin modes ({', '.join(f'{f:.1f}' for f in modes.frequencies_hz)} Hz) at "
          f"{len(set(d.node for d in modes.dofs))} nodes, {described.source}, {args.torque:g} N m, {state}")
    return 0


def _rig_hammer(args: argparse.Namespace) -> int:
    from .description.twin import twin_model
    from .io.uff import time_functions, write_uff
    from .rig.hammer import HammerTest, hammer_records

    described = _twin_description(args, "rig hammer needs -o FILE.uff for the hit records")
    test = HammerTest(hits=5 if args.hits is None else args.hits, record_s=1.0 if args.record is None else args.record)
    records = hammer_records(twin_model(described, args.torque), test, seed=args.seed)
    description = f"boringbar twin {described.source} {args.torque:g} Nm hammer"
    path = write_uff(args.output, [f for rec in records for f in time_functions(rec, description=description)],
                     overwrite=args.force)
    directions = ", ".join(d.label for d in described.layout.references)
    print(f"wrote {path}: {len(records)} hit records ({test.hits} along each of {directions}), "
          f"{test.record_s:g} s at {test.fs:g} Hz, the hit {1e3 * test.hit_at:g} ms in "
          f"({described.source}, {args.torque:g} N m)")
    return 0


def _rig_measure(args: argparse.Namespace) -> int:
    from .description.twin import twin_model
    from .io.uff import time_functions, write_uff
    from .rig.acquisition import Acquisition, measure

    described = _twin_description(args, "rig measure needs -o FILE.uff for the time records")
    acq = Acquisition(averages=args.averages)
    data = measure(twin_model(described, args.torque), acq, args.level, seed=args.seed)
    description = f"boringbar twin {described.source} {args.torque:g} Nm level {args.level}"
    path = write_uff(args.output, time_functions(data.time, description=description), overwrite=args.force)
    print(f"wrote {path}: {data.time.data.shape[0]} channels x {data.time.n_samples} samples at "
          f"{acq.fs:g} Hz ({described.source}, {args.torque:g} N m, level {args.level})")
    return 0


# ---------------------------------------------------------------------------- stability
def _stability_modes(args: argparse.Namespace):
    """Tool-point modes from a modes file and --tool-point, or from the twin."""
    from .chatter.oriented import tool_point
    from .description.twin import twin_modes
    from .modes import read_modes_file

    if args.twin == (args.modes_file is not None):
        raise InputError("give a modes file (MODES.json --tool-point NODE) or --twin, not both or neither")
    if args.twin:
        if args.tool_point is not None:
            raise InputError("--tool-point is for a modes file; the twin's tool point is its description's")
        if args.bar is None:
            return twin_modes(setup=args.setup, torque=args.torque, level=args.level)
        from .description.twin import description_modes, twin_description

        described = twin_description(setup=None, bar=args.bar, joint=args.joint)
        if described.joint_source == "default":
            raise InputError(f"{args.bar} has no [joint] and no --joint was given: the holder's default law is a start "
                             "for update --bar, not a prediction; fit the joint (update --bar ... -o JOINT.json)")
        torque = described.holder.torque_nm if args.torque is None else args.torque
        return description_modes(described.cutting(), torque=torque)
    if any(v is not None for v in (args.setup, args.torque, args.level, args.bar, args.joint)):
        raise InputError("--setup, --bar, --joint, --torque and --level are for --twin")
    modes = read_modes_file(args.modes_file, command="stability", accept_poor=args.accept_poor_fit)
    try:
        return tool_point(modes, args.tool_point)
    except InputError as exc:
        given = "" if args.tool_point is None else f" (--tool-point {args.tool_point})"
        raise InputError(f"{args.modes_file}: {exc}{given}") from None


def _cmd_stability(args: argparse.Namespace) -> int:
    from .chatter import CuttingProcess, sdm_stability, zoa_stability

    _check_outputs([args.plot] if args.plot else [], force=args.force)
    if args.plot:
        from .report.plots import plot_format

        plot_format(args.plot)
    if args.method == "sdm" and args.lobes is not None:
        raise InputError("--lobes lists the zero-order lobes; --method sdm gives the envelope alone")
    process = CuttingProcess(args.kt, args.kr, args.lead_angle)
    if args.twin and args.bar is not None:
        if args.setup is not None or args.level is not None:
            raise InputError("--bar describes the bar: --setup and --level are for the report's rig")
    elif args.joint is not None:
        raise InputError("--joint goes with --twin --bar")
    elif args.twin:   # the twin's defaults, so that --twin alone runs setup 1 at 30 N m, level 1
        args.setup = 1 if args.setup is None else args.setup
        args.torque = 30.0 if args.torque is None else args.torque
        args.level = 1.0 if args.level is None else args.level
    modes = _stability_modes(args)
    if args.method == "sdm":
        result = sdm_stability(modes, process, tuple(args.rpm), points=args.points)
    else:
        result = zoa_stability(modes, process, tuple(args.rpm), points=args.points,
                               lobes=40 if args.lobes is None else args.lobes)
    if args.plot:
        from .report.lobes import plot_lobes

        plot_lobes(result, args.plot, title=f"{modes.source}: Kt {args.kt:.3g}, Kr {args.kr:.3g} N/m², "
                                            f"κ {args.lead_angle:g}° ({args.method.upper()})")
    if args.json:
        print(json.dumps(result.as_dict(), indent=2))
        return 0
    print(f"{modes.source}: {len(modes)} modes ({_frequency_list(modes.frequencies_hz)} Hz); "
          f"Kt = {args.kt:.4g} N/m², Kr = {args.kr:.4g} N/m², lead angle {args.lead_angle:g}°; "
          f"{args.method.upper()} over {args.rpm[0]:g}-{args.rpm[1]:g} rpm")
    if result.min_depth_mm is None:
        print("no chatter at any depth of cut in this speed range (no mode moves the chip: Re Phi >= 0)")
    else:
        chatter = "" if result.min_chatter_hz is None else f", chatter at {result.min_chatter_hz:.1f} Hz"
        print(f"minimum stable depth of cut {result.min_depth_mm:.4g} mm at {result.min_depth_rpm:.1f} rpm{chatter}")
    step = max(1, result.rpm.size // 12)
    picks = sorted(set(range(0, result.rpm.size, step)) | {result.rpm.size - 1})
    heads = ("speed [rpm]", "critical depth [mm]") + (("chatter [Hz]", "lobe") if args.method == "zoa" else ())
    rows = [(f"{result.rpm[i]:.1f}", "none" if not np.isfinite(result.depth_mm[i]) else f"{result.depth_mm[i]:.4g}")
            + (("" if not np.isfinite(result.chatter_hz[i]) else f"{result.chatter_hz[i]:.1f}",
                "" if result.lobe_index[i] < 0 else str(result.lobe_index[i])) if args.method == "zoa" else ())
            for i in picks]
    print(format_table(heads, rows, title=f"envelope ({len(picks)} of {result.rpm.size} speeds)"))
    if args.plot:
        print(f"wrote {args.plot}")
    return 0


def _frequency_list(frequencies: np.ndarray, *, most: int = 12) -> str:
    """Frequencies (Hz) for a header line: all of a few, the first and last of many."""
    cells = [f"{f:.1f}" for f in frequencies]
    if len(cells) <= most:
        return ", ".join(cells)
    return f"{', '.join(cells[:most // 2])}, ... {', '.join(cells[-2:])}"


# ---------------------------------------------------------------------------- update
def _print_update(result) -> None:
    from .rig.update import MIN_DOF_FOR_RESIDUAL_SCALE, si_value, unit_of

    rows = []
    for e in result.estimates:
        lo, hi = e.band(2.0)
        if e.is_angle:
            rows.append((e.name, f"{e.si:.3f}", f"± {e.standard_error:.3g} deg", f"{lo:.3f} .. {hi:.3f}", "deg"))
        else:
            rows.append((e.name, f"{e.si:.4g}", f"± {100 * e.relative_standard_error:.3g} %",
                         f"{lo:.4g} .. {hi:.4g}", unit_of(e.name)))
    print(format_table(("parameter", "value", "standard error", "2-sigma band", "unit"), rows))
    if result.scale == "residuals":
        scale = "the residuals (s^2 = chi^2/dof)"
    elif result.dof < MIN_DOF_FOR_RESIDUAL_SCALE:
        scale = f"the stated uncertainties (s^2 = 1: under {MIN_DOF_FOR_RESIDUAL_SCALE} degrees of freedom)"
    else:
        scale = "the stated uncertainties (s^2 = 1: the residuals scatter less than stated; they are the floor)"
    print(f"standard errors from {scale}; chi^2 = {result.chi2:.4g}, dof = {result.dof}")
    for name, why in result.not_determined:
        print(f"not determined by the data, held at the start: {name} = "
              f"{si_value(name, result.start.value(name)):.4g} {unit_of(name)}: {why}")
    if result.held:
        print("held by choice at the start: " + ", ".join(
            f"{n} = {si_value(n, result.start.value(n)):.4g} {unit_of(n)}" for n in result.held))
    names = [e.name for e in result.estimates]
    if result.held_names:
        print(format_table(["d estimate / d held"] + list(result.held_names),
                           [[n] + [f"{v:+.3f}" for v in row] for n, row in zip(names, result.sensitivity)],
                           title="sensitivity to the held values (log10 units and degrees): the errors above "
                                 "hold them exact"))
    print(format_table(["correlation"] + names, [[n] + [f"{c:+.3f}" for c in row]
                                                 for n, row in zip(names, result.correlation)]))
    body = []
    for r in result.comparison_rows():
        def cell(v, fmt):
            return "-" if v is None else format(v, fmt)
        body.append((r["mode"], "yes" if r["used"] else "no", f"{r['frequency_hz']:.2f}",
                     cell(r["model_frequency_hz"], ".2f"),
                     "-" if r["frequency_deviation"] is None else f"{100 * r['frequency_deviation']:+.3f}%",
                     cell(r["angle_deg"], ".2f"), cell(r["model_angle_deg"], ".2f"),
                     cell(r["angle_difference_deg"], "+.2f"), cell(r["mac"], ".4f")))
    print(format_table(("mode", "used", "f [Hz]", "model [Hz]", "dev", "angle [deg]", "model", "diff", "MAC"), body,
                       title="measured modes against the fitted model"))


def _update_tables(args: argparse.Namespace) -> int:
    from .rig.joint_tables import kt_at_analytical, report_table_fits, worst_deviations

    if args.plot:
        from .report.plots import plot_format

        _check_outputs([args.plot], force=args.force)
        plot_format(args.plot)
    fits = report_table_fits()
    plot = None
    if args.plot:
        from .report.joint_plot import plot_joint_vs_torque

        plot = str(plot_joint_vs_torque(fits, args.plot))
    if args.json:
        print(json.dumps({"fits": [f.as_dict() for f in fits], **({"plot": plot} if plot else {})}, indent=1))
        return 0
    rows = []
    for f in fits:
        cells = [f"{f.torque_nm:g}", f"{f.preload_n / 1e3:.1f}"]
        for name in ("kr_along", "kr_across"):
            e = f.fit.estimate(name)
            lo, hi = e.band(2.0)
            cells += [f"{e.si:.3e}", f"{lo:.3e}..{hi:.3e}", f"{getattr(f.twin, name)[0]:.3e}"]
        a = f.fit.estimate("angle")
        moved = kt_at_analytical(f)
        cells += [f"{a.si:.2f}", f"±{2 * a.standard_error:.2f}", f"{f.fit.joint.kt_along[0]:.3e}",
                  f"{100 * moved['kr_along']:+.1f}%", f"{100 * moved['kr_across']:+.1f}%"]
        rows.append(cells)
    heads = ["torque", "preload kN", "kr along", "2-sigma band", "twin", "kr across", "2-sigma band", "twin",
             "angle", "2 sigma", "kt (held)", "kt=kT: along", "across"]
    print(format_table(heads, rows, title="setup 1, level 1: joint per screw plane fitted to Tables 3.2 and 3.7 "
                                          "(N m/rad, N/m, degrees)"))
    df, da = worst_deviations(fits)
    print(f"analytical screw springs per plane (two {fits[0].screw} screws, section 2.3.5): "
          f"kT = {fits[0].analytical_kt:.3e} N/m, kR = {fits[0].analytical_kr:.3e} N m/rad, at every torque")
    print(f"fitted modes against the tables: worst frequency {100 * df:.2g} %, worst angle {da:.2f} deg; "
          "errors from the stated uncertainties (0.1 % frequency, 1 deg angle; 1 degree of freedom)")
    print("kt is not determined by the tables (correlation -1.000 with kr along): held at the twin's calibration; "
          "the bands hold it exact; 'kt=kT': how far kr moves (first order) with kt held at the analytical kT")
    if plot:
        print(f"wrote {plot}")
    return 0


def _update_bar(args: argparse.Namespace) -> int:
    from .description.joint_file import write_joint
    from .description.update import update_joint

    for name in ("setup", "house", "screw", "free", "plot"):
        if getattr(args, name) not in (None, False):
            raise InputError(f"--{name} is for the report's rig; --bar fits the described bar's joint law")
    if args.output is None:
        raise InputError("update --bar needs -o JOINT.json for the fitted joint")
    _check_outputs([args.output], force=args.force)
    result = update_joint(args.bar, args.modes_file, torques=args.torques, accept_poor=args.accept_poor_fit,
                          frequency_sd=args.sigma_frequency / 100, angle_sd_deg=args.sigma_angle,
                          shape_sd=args.sigma_shape)
    path = write_joint(args.output, result.fit, description=result.description, description_file=args.bar,
                       measurements=result.measurements(), overwrite=args.force)
    if args.json:
        print(json.dumps({"output": str(path), **result.fit.as_dict()}, indent=1))
        return 0
    from .report.text import law_fit_text

    print(f"{result.description.name}: joint law fitted to {len(result.files)} measurement(s) at "
          f"{', '.join(f'{t:g}' for t in result.torques_nm)} N m")
    print(law_fit_text(result.fit))
    print(f"wrote {path}")
    return 0


def _cmd_update(args: argparse.Namespace) -> int:
    from .rig.clamp import check_torque
    from .rig.setups import SETUPS
    from .rig.update import Joint, combined, fit_from_starts, house_clamp, read_measured

    if args.bar is not None:
        return _update_bar(args)
    if args.torques is not None or args.output is not None:
        raise InputError("--torques and -o go with --bar (a described bar's joint law)")
    if args.report_tables:
        if args.modes_file:
            raise InputError("give MODES.json or --report-tables, not both")
        return _update_tables(args)
    if not args.modes_file:
        raise InputError("update needs MODES.json (or --report-tables)")
    if args.plot:
        raise InputError("--plot goes with --report-tables")
    if args.setup is not None and (args.house is not None or args.screw is not None):
        raise InputError("give --setup or --house with --screw, not both")
    if (args.house is None) != (args.screw is None):
        raise InputError("--house and --screw go together")
    check_torque(args.torque)
    setup = SETUPS[args.setup if args.setup is not None else 1]
    clamp = setup.clamp if args.house is None else house_clamp(args.house, args.screw, base=SETUPS[1].clamp)
    measured = combined([read_measured(path, frequency_sd=args.sigma_frequency / 100, angle_sd_deg=args.sigma_angle,
                                       shape_sd=args.sigma_shape, accept_poor=args.accept_poor_fit)
                         for path in args.modes_file])
    free = tuple(args.free) if args.free else ("kt_along", "kt_across", "kr_along", "kr_across", "angle")
    start = Joint.from_clamp(clamp, args.torque)
    started = fit_from_starts(measured, start=start, free=free,
                              bar=setup.bar if args.house is None else SETUPS[1].bar, reduce=not args.strict)
    result = started.result
    where = (f"setup {args.setup if args.setup is not None else 1}" if args.house is None
             else f"the house with {args.house} {args.screw} screws")
    if args.json:
        print(json.dumps({"input": args.modes_file, "start": {"clamp": where, "torque_nm": args.torque,
                                                               "joint": start.as_dict(), "won": started.start},
                          **result.as_dict()}, indent=1))
        return 0
    data = (f"frequencies and shapes at {len(measured.modes.dofs)} DOFs" if measured.has_shapes
            else "frequencies and angles")
    print(f"{' + '.join(args.modes_file)}: joint of {where} (planes at "
          f"{', '.join(f'{1e3 * z:g}' for z in start.planes)} mm) fitted to {len(result.pairs)} modes ({data}); "
          f"start: the twin's joint at {args.torque:g} N m ({started.start} won)")
    _print_update(result)
    return 0

# ---------------------------------------------------------------------------- options
def _cmd_options(args: argparse.Namespace) -> int:
    from .chatter import CuttingProcess
    from .description.joint_file import read_joint
    from .description.options import options_grid, rank_options
    from .description.toml import load_description
    from .progress import Progress

    outputs = [args.plot] if args.plot else []
    _check_outputs(outputs, force=args.force)
    if args.plot:
        from .report.plots import plot_format

        plot_format(args.plot)
    description = load_description(args.bar)
    joint = read_joint(args.joint)
    joint.check_bar(description, args.bar)
    stick_outs = None if args.stick_outs is None else [s / 1e3 for s in args.stick_outs]
    options = options_grid(description, joint, torques=args.torques, stick_outs=stick_outs, screws=args.screws,
                           counts=args.screw_counts, seatings=args.seatings)
    process = CuttingProcess(args.kt, args.kr, args.lead_angle)
    progress = Progress("options", enabled=not args.json)
    try:
        result = rank_options(description, joint, options, process=process, rpm=tuple(args.rpm), progress=progress)
    finally:
        progress.close()
    if args.plot:
        from .report.lobes import plot_envelopes
        from .description.options import figure_envelopes

        curves, measured = figure_envelopes(description, joint, result)
        plot_envelopes(curves, args.plot, title=f"{description.name}: the best options", reference=measured)
    if args.json:
        print(json.dumps(result.as_dict(), indent=1))
        return 0
    from .report.text import options_text

    print(options_text(result, name=description.name))
    if args.plot:
        print(f"wrote {args.plot}")
    return 0


# ---------------------------------------------------------------------------- report
def _cmd_report(args: argparse.Namespace) -> int:
    from .chatter import CuttingProcess
    from .progress import Progress
    from .report.html import checks_summary
    from .report.user import MeasurementFiles, user_report

    own = {"--bar": args.bar, "--joint": args.joint, "--measurement": args.measurement}
    if args.campaign is not None:
        given = [name for name, value in own.items() if value is not None]
        if given:
            raise InputError(f"--campaign reports a campaign's own measurements and fits their joint: give it without "
                             f"{', '.join(given)}")
        if args.campaign_file is None:
            raise InputError("--campaign DIR needs --campaign-file CAMPAIGN.toml, the file it was run from: the "
                             "directory records neither the bar's description file nor the identification's settings")
    else:
        missing = [name for name, value in own.items() if value is None]
        if args.campaign_file is not None:
            raise InputError("--campaign-file goes with --campaign DIR")
        if missing:
            raise InputError(f"report needs {', '.join(missing)} (a described bar, its joint and its measurements), "
                             "or --campaign DIR --campaign-file CAMPAIGN.toml (a campaign's)")
    measurements = []
    for group in args.measurement or ():
        if len(group) not in (2, 3):
            raise InputError(f"--measurement takes FRF.uff MODES.json and optionally the torque in N m, got "
                             f"{len(group)} value(s): {' '.join(group)}")
        try:
            torque = None if len(group) == 2 else float(group[2])
        except ValueError:
            raise InputError(f"--measurement {' '.join(group)}: the torque must be a number of N m, got "
                             f"{group[2]!r}") from None
        measurements.append(MeasurementFiles(group[0], group[1], torque))
    stick_outs = None if args.stick_outs is None else [s / 1e3 for s in args.stick_outs]
    progress = Progress("report: options", enabled=not args.json)
    common = dict(process=CuttingProcess(args.kt, args.kr, args.lead_angle), rpm=tuple(args.rpm),
                  out_dir=args.output, torques=args.torques, stick_outs=stick_outs, screws=args.screws,
                  counts=args.screw_counts, seatings=args.seatings, accept_poor=args.accept_poor_fit,
                  overwrite=args.force, progress=progress)
    try:
        if args.campaign is not None:
            from .report.campaign_report import campaign_report

            result = campaign_report(args.campaign, args.campaign_file, **common)
        else:
            result = user_report(args.bar, args.joint, measurements, **common)
    finally:
        progress.close()
    passed = all(c.passed is not False for c in result.checks)
    if args.json:
        print(json.dumps(result.as_dict(), indent=1))
        return 0 if passed else 1
    for line in result.answer():
        print(line)
    print(checks_summary(result.checks))
    failed = [[c.check, "NO", c.evidence] for c in result.checks if c.passed is False]
    if failed:
        print(format_table(["check", "passed", "evidence"], failed))
    joint = f"; the fitted joint: {result.origin['joint']}" if result.origin else ""
    print(f"wrote {result.path} ({len(result.figures)} figures in {result.path.parent / 'figures'}){joint}")
    return 0 if passed else 1


# ---------------------------------------------------------------------------- campaign, demo
def _tls_options(parser: argparse.ArgumentParser) -> None:
    """--tls-ca-file, --tls-cert, --tls-key: this client's credentials for a tls:// scheduler."""
    parser.add_argument("--tls-ca-file", metavar="CA.pem", help="with --scheduler tls://...: the cluster's CA")
    parser.add_argument("--tls-cert", metavar="CERT.pem", help="with --scheduler tls://...: this client's certificate")
    parser.add_argument("--tls-key", metavar="KEY.pem", help="with --scheduler tls://...: its private key")


def _security(args: argparse.Namespace):
    from .campaign.cluster import credentials

    return credentials(ca_file=args.tls_ca_file, cert=args.tls_cert, key=args.tls_key)


# what names a campaign's measurement: (heading, row key, format), each shown where a row has it
_CAMPAIGN_NAMES = [("setup", "setup", "{}"), ("bar", "bar", "{}"), ("file", "source", "{}"),
                   ("torque", "torque_nm", "{:g}"), ("level", "level", "{}"), ("overhang [m]", "overhang_m", "{:g}"),
                   ("stick-out [m]", "stick_out_m", "{:g}"), ("screw", "screw_size", "{}"),
                   ("screws", "screws", "{}")]


def _named_columns(rows: list[dict]) -> list[tuple[str, str, str]]:
    """The columns of :data:`_CAMPAIGN_NAMES` that some row fills (a measured file's "file"
    column: its name; the twin's rows show "-" there)."""
    def filled(key):
        if key == "source":
            return any(r.get(key) not in ("twin", "", None) for r in rows)
        if key in ("torque_nm", "level"):     # always shown: "-" where a measured file gives none
            return True
        return any(r.get(key) not in ("", None) and not (isinstance(r.get(key), float) and r[key] != r[key])
                   for r in rows)

    return [c for c in _CAMPAIGN_NAMES if filled(c[1])]


def _cell(value, key: str, fmt: str) -> str:
    if value in ("", None) or (isinstance(value, float) and value != value):
        return "-"
    if key == "source":
        return "-" if value == "twin" else Path(value).name
    if key in ("setup", "level", "screws") and isinstance(value, float):
        value = int(value)
    return fmt.format(value)


def _print_campaign(rows: list[dict]) -> None:
    columns = _named_columns(rows) + [
        ("mode", "mode", "{}"), ("f [Hz]", "frequency_hz", "{:.2f}"), ("zeta [%]", "damping_pct", "{:.3f}"),
        ("angle", "angle_deg", "{:.1f}")]
    if any("truth_frequency_hz" in r for r in rows):
        columns += [("truth f", "truth_frequency_hz", "{:.2f}"), ("dev %", "frequency_error_pct", "{:+.3f}"),
                    ("truth zeta", "truth_damping_pct", "{:.3f}"), ("dev %", "damping_error_pct", "{:+.2f}"),
                    ("truth angle", "truth_angle_deg", "{:.1f}"), ("dev deg", "angle_error_deg", "{:+.2f}")]
    body = [[_cell(r.get(key), key, fmt) for _, key, fmt in columns] for r in rows]
    print(format_table([head for head, _, _ in columns], body))


def _print_study(records: list[dict]) -> None:
    """Mean and spread over seeds per point (campaign.summary)."""
    from .campaign.results import results_frame
    from .campaign.summary import seed_summary

    table = seed_summary(results_frame(records)).to_dict("records")
    columns = [c for c in _named_columns(table) if c[1] != "source"] + [
        (head, key, fmt) for head, key, fmt in (
            ("mode", "mode", "{}"), ("f [Hz]", "frequency_hz_mean", "{:.3f}"), ("std", "frequency_hz_std", "{:.3f}"),
            ("zeta [%]", "damping_pct_mean", "{:.4f}"), ("std", "damping_pct_std", "{:.4f}"),
            ("angle", "angle_deg_mean", "{:.2f}"), ("std", "angle_deg_std", "{:.2f}"),
            ("f dev %", "frequency_error_pct_mean", "{:+.4f}"), ("std", "frequency_error_pct_std", "{:.4f}"))
        if table and key in table[0]]
    body = [[_cell(r.get(key), key, fmt) for _, key, fmt in columns] + [f"{r['n']}/{r['seeds']}"] for r in table]
    print(format_table([head for head, _, _ in columns] + ["seeds"], body,
                       title="mean and standard deviation over seeds (identified/measured)"))


_RUN_HINTS = {"unfinished": "add --resume to finish it, or --force to start over",
              "finished": "add --force to replace it", "other": "add --force to replace it, or choose another directory"}


def _cmd_campaign(args: argparse.Namespace) -> int:
    from .campaign.config import load_campaign
    from .campaign.execute import FailedMeasurements, run_campaign
    from .cores import available_cores
    from .campaign.store import ExistingRun, read_manifest, stored
    from .progress import Progress

    campaign = load_campaign(args.campaign)
    bar = Progress(f"campaign {campaign.name}")
    counts = []

    def progress(done: int, total: int, failed: int = 0) -> None:
        counts.append(done)
        bar(done, total, failed)

    workers = None if args.scheduler is not None else args.workers or available_cores()
    try:
        records = run_campaign(campaign, args.output, workers=workers, scheduler=args.scheduler,
                               security=_security(args), resume=args.resume, overwrite=args.force,
                               progress=progress)
    except ExistingRun as exc:
        raise InputError(f"{exc}; {_RUN_HINTS[exc.state]}") from None
    except FailedMeasurements as exc:
        bar.close()
        raise InputError(f"{exc}; run the same command with --resume to measure them again") from None
    except KeyboardInterrupt:
        bar.close()
        found = read_manifest(args.output)
        kept = f"{len(stored(args.output, found))} of {len(found.indices)}" if found else "no"
        print(f"boringbar: interrupted: {kept} measurements kept in {args.output}; run the same command with "
              "--resume to finish", file=sys.stderr)
        return 130
    if args.json:
        print(json.dumps({"measurements": [r["measurement"] for r in records]}, indent=1))
        return 0
    rows = [row for r in records for row in r["rows"]]
    if any("seed" in row for row in rows):
        _print_study(records)
    else:
        _print_campaign(rows)
    bare = [r for r in records if r["modes"]["file"] is None]
    if bare:
        print(f"{len(bare)} measurement{'s' * (len(bare) > 1)} without a modes file (measurement {bare[0]['index'] + 1}: "
              f"{bare[0]['modes']['skipped']})")
    now = counts[-1] - counts[0] if counts else 0
    print(f"{len(records)} measurements in {args.output} ({now} measured now, "
          f"{len(records) - now} from an earlier run)")
    return 0


def _cmd_demo(args: argparse.Namespace) -> int:
    from .campaign.demo import run_demo
    from .cores import available_cores
    from .campaign.store import ExistingRun
    from .progress import Progress

    progress = Progress("demo")
    try:
        demo = run_demo(args.output, quick=args.quick, overwrite=args.force, progress=progress,
                        workers=args.workers or available_cores())
    except ExistingRun as exc:
        raise InputError(f"{exc}; add --force to start over") from None
    except KeyboardInterrupt:
        progress.close()
        print(f"boringbar: interrupted: the demo in {args.output} is unfinished; run it again with --force",
              file=sys.stderr)
        return 130
    if args.json:
        print(json.dumps(demo.as_dict(), indent=1))
        return 0 if all(ok for _, ok, _ in demo.checks) else 1
    for name in ("3.2", "3.3", "3.7", "analytical", "critical_depth", "critical_depth_setups"):
        print(demo.tables[name])
        print()
    print(format_table(["check", "passed", "evidence"], [[c, "yes" if ok else "NO", e] for c, ok, e in demo.checks]))
    print(f"\nreport: {demo.report}")
    return 0 if all(ok for _, ok, _ in demo.checks) else 1


def _number(text: str, what: str, ok) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}") from None
    if not (np.isfinite(value) and ok(value)):
        raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}")
    return value


def _coefficient(text: str) -> float:
    from .chatter.process import parse_coefficient

    try:
        return parse_coefficient(text)
    except InputError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _open_fraction(text: str) -> float:
    return _number(text, "a number in (0, 1)", lambda v: 0.0 < v < 1.0)


def _closed_fraction(text: str) -> float:
    return _number(text, "a number in [0, 1]", lambda v: 0.0 <= v <= 1.0)


def _frequency(text: str) -> float:
    return _number(text, "a positive frequency in Hz", lambda v: v > 0.0)


def _seconds(text: str) -> float:
    return _number(text, "a positive time in seconds", lambda v: v > 0.0)


def _nonnegative_seconds(text: str) -> float:
    return _number(text, "a time in seconds, 0 or more", lambda v: v >= 0.0)


def _fraction(text: str) -> float:
    return _number(text, "a fraction in [0, 1)", lambda v: 0.0 <= v < 1.0)


# ---------------------------------------------------------------------------- parser
def build_parser() -> argparse.ArgumentParser:
    from .beam.theory import THEORIES
    from .clamping.stiffness import DEFAULT_OVERHANG
    from .presets import BEAM_PRESETS

    parser = _Parser(prog="boringbar", description="Dynamics of clamped boring bars.")
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    beam = sub.add_parser("beam", help="natural frequencies and mode shapes of a clamped bar")
    src = beam.add_mutually_exclusive_group(required=True)
    src.add_argument("--preset", choices=BEAM_PRESETS, help="a model from the report")
    src.add_argument("--config", metavar="FILE.toml", help="a model described in TOML")
    beam.add_argument("--modes", type=_positive_int, default=3, help="modes per direction (default 3)")
    beam.add_argument("--theory", choices=THEORIES, default="euler-bernoulli")
    beam.add_argument("--kappa", type=_kappa, default="cowper-circle",
                      help="Timoshenko shear coefficient: a number, cowper-circle (default) or cowper-rectangle")
    beam.add_argument("--shapes", type=_positive_int, metavar="NPTS", help="sample mode shapes on NPTS stations")
    beam.add_argument("--plot", metavar="FILE.png", help="plot the mode shapes of both planes")
    beam.add_argument("--force", action="store_true", help="replace existing plot files")
    beam.add_argument("--json", action="store_true", help="machine-readable output")
    beam.set_defaults(func=_cmd_beam)

    clamp = sub.add_parser("clamp", help="clamp-screw stiffness and torque-to-preload")
    clamp.add_argument("--screw", required=True, help="ISO metric coarse size, M4..M24")
    clamp.add_argument("--torque", type=float, nargs="+", default=[10, 15, 20, 25, 30], metavar="NM")
    clamp.add_argument("--overhang", type=float, default=DEFAULT_OVERHANG, help="free screw length in m")
    clamp.add_argument("--mu-thread", type=float, default=0.14)
    clamp.add_argument("--mu-contact", type=float, default=0.14)
    clamp.add_argument("--lead-diameter", choices=("pitch", "nominal"), default="pitch",
                       help="diameter of the lead angle: d2 (Eq. 2.66) or d (as the report's Table 2.6)")
    clamp.add_argument("--json", action="store_true")
    clamp.set_defaults(func=_cmd_clamp)

    frf = sub.add_parser("frf", help="FRFs and multiple coherence from UFF time data")
    frf.add_argument("time_file", metavar="TIME.uff", nargs="+",
                     help="UFF 58/58b time records (function type 1); several files are one test of their hit "
                          "records (e.g. one file per hammer direction)")
    frf.add_argument("-o", "--output", required=True, metavar="FRF.uff")
    frf.add_argument("--nfft", type=_positive_int,
                     help="block length in samples (default: a hit record's own length; a burst stream's period, blocks "
                          "from a burst's start; a random stream's min(8192, record))")
    frf.add_argument("--window", default="rectangular",
                     help="rectangular, hann, flattop, force:WIDTH, exponential:END (default rectangular); on hit "
                          "records force:WIDTH windows the references from the hit")
    frf.add_argument("--response-window",
                     help="a different window for the responses (impact testing: exponential:END from the hit, "
                          "applied to the force too)")
    frf.add_argument("--hit-at", type=_nonnegative_seconds, metavar="SECONDS",
                     help="hit records: the windows begin this long after each record's start (default: at each "
                          "record's detected hit)")
    frf.add_argument("--overlap", type=_fraction, default=0.0, help="block overlap fraction (default 0)")
    frf.add_argument("--estimator", choices=("H1", "H2", "Hv"), default="H1")
    frf.add_argument("--references", nargs="+", metavar="NODE±DIR",
                     help="reference DOFs, e.g. 6-Y 6-X (default: the force channels)")
    frf.add_argument("--band", type=float, nargs=2, metavar=("LO", "HI"), help="frequency band in Hz")
    frf.add_argument("--plot", metavar="PREFIX",
                     help="write PREFIX_driving_points.png and PREFIX_multiple_coherence.png (references hit "
                          "separately: PREFIX_coherence.png, the ordinary coherence of each FRF column)")
    frf.add_argument("--plot-band", type=float, nargs=2, metavar=("LO", "HI"), help="frequency range of the plots")
    split = frf.add_mutually_exclusive_group()
    split.add_argument("--workers", type=_positive_int,
                       help="split the record's blocks over N local dask workers (the spectral sums add: the "
                            "single pass's result to rounding); default: one pass in this process")
    split.add_argument("--scheduler", metavar="tls://HOST:PORT",
                       help="split the record's blocks over an existing dask cluster (its workers read the file "
                            "at the same path; tcp:// is unauthenticated: see the README)")
    _tls_options(frf)
    frf.add_argument("--parts", type=_positive_int,
                     help="parts of the split (default: the cluster's worker threads)")
    frf.add_argument("--ascii", action="store_true", help="write ASCII 58 instead of binary 58b")
    frf.add_argument("--force", action="store_true", help="replace the output file if it exists")
    frf.add_argument("--json", action="store_true")
    frf.set_defaults(func=_cmd_frf)

    ident = sub.add_parser("identify", help="modal parameters from UFF FRFs")
    ident.add_argument("frf_file", metavar="FRF.uff", help="UFF 58/58b FRF records (function type 4)")
    ident.add_argument("--band", type=float, nargs=2, metavar=("LO", "HI"), help="frequency band in Hz")
    ident.add_argument("--max-order", type=_positive_int, default=40,
                       help="highest model order (default 40; see --one-model)")
    ident.add_argument("--method", choices=("polylsce", "plscf"), default="polylsce")
    ident.add_argument("--modes", type=_frequency, nargs="+", metavar="F",
                       help="pick the stable poles nearest these frequencies in Hz, each mode once (default: "
                            "automatic selection of the modes the FRFs show)")
    ident.add_argument("--tol-frequency", type=_open_fraction, default=0.01,
                       help="stability: relative frequency change, in (0, 1) (default 0.01)")
    ident.add_argument("--tol-damping", type=_open_fraction, default=0.05,
                       help="stability: relative damping change, in (0, 1) (default 0.05)")
    ident.add_argument("--tol-mac", type=_closed_fraction, default=0.98,
                       help="stability: participation-vector MAC, in [0, 1] (default 0.98)")
    ident.add_argument("--one-model", action="store_true",
                       help="one model of the whole band at --max-order (default: when it leaves a prominent peak "
                            "without a mode or a synthesis error above 15 %%, the band is identified again in "
                            "sub-bands split at FRF minima, and a part that cannot be split at twice the order)")
    ident.add_argument("--real-modes", action="store_true", help="fit real (normal) modes")
    ident.add_argument("--refine", action="store_true", default=None,
                       help="refine every pole by nonlinear least squares (default: the poles of under-resolved "
                            "modes, narrower than two lines)")
    ident.add_argument("--exp-window-tau", type=_seconds, metavar="SECONDS",
                       help="decay time tau of the exponential window exp(-t/tau) the responses were measured "
                            "through (impact testing): 1/tau is removed from every pole's decay rate. FRF files "
                            "written by `boringbar frf` record their window and are compensated without it; for "
                            "exponential:END over N samples at fs, tau = -(N-1) / (fs ln END)")
    ident.add_argument("--plot", metavar="PREFIX",
                       help="write PREFIX_stability.png, _synthesis.png, _mac.png, _shapes.png")
    ident.add_argument("--export-modes", metavar="FILE.uff",
                       help="write the modes as UFF 55 with the bar's nodes (15), centreline (82) and units (164); "
                            "the FRFs' DOFs must be the rig layout's")
    ident.add_argument("--bar", metavar="BAR.toml",
                       help="with --export-modes: the described bar whose stations give the nodes' positions "
                            "(default: the report's rig layout)")
    ident.add_argument("--json", action="store_true")
    ident.add_argument("--force", action="store_true", help="replace existing plot and modes files")
    ident.set_defaults(func=_cmd_identify)

    sim = sub.add_parser("simulate", help="nonlinear clamp: level sweep by the filter or ODE method")
    sim.add_argument("--model", choices=("linear", "squared", "cubic"), default="squared")
    sim.add_argument("--method", choices=("filter", "ode"), default="filter")
    sim.add_argument("--hold", choices=("linear", "quadratic"), default="linear",
                     help="filter method: the report's linear hold of the total force, or a quadratic hold of "
                          "the nonlinear force (more accurate)")
    sim.add_argument("--mass", type=float, help="kg (with --damping and --stiffness instead of a pole)")
    sim.add_argument("--damping", type=float, help="N s/m")
    sim.add_argument("--stiffness", type=float, help="N/m")
    sim.add_argument("--f0", type=float, default=555.675, help="natural frequency in Hz (default 555.675)")
    sim.add_argument("--zeta", type=float, default=0.00966, help="damping ratio (default 0.00966)")
    sim.add_argument("--residue", default="-1.001e-4j", help="receptance residue (default -1.001e-4j)")
    sim.add_argument("--knl", type=float, help="nonlinear stiffness (default 8e12 N/m2 squared, 4e19 N/m3 cubic)")
    sim.add_argument("--levels", type=float, nargs="+", default=[0.1, 0.2, 0.3, 0.4], metavar="N")
    sim.add_argument("--reading", choices=("std", "peak"), default="std",
                     help="what a level means for Gaussian noise (default: its standard deviation)")
    sim.add_argument("--fs", type=float, default=10000.0)
    sim.add_argument("--nfft", type=_positive_int, default=20480)
    sim.add_argument("--averages", type=_positive_int, default=800)
    sim.add_argument("--band", type=float, nargs=2, default=[450.0, 650.0], metavar=("LO", "HI"))
    sim.add_argument("--seed", type=_seed, default=1)
    sim.add_argument("--plot", metavar="PREFIX", help="write PREFIX_frf.png and PREFIX_coherence.png")
    sim.add_argument("--force", action="store_true", help="replace existing plot files")
    sim.add_argument("--json", action="store_true")
    sim.set_defaults(func=_cmd_simulate)

    nlf = sub.add_parser("nonlinear-fit", help="the nonlinear law (signed square or cubic) from a level sweep")
    nlf.add_argument("input", metavar="INPUT",
                     help="a campaign result directory, or a .csv/.toml table with columns level (N), frequency_hz, "
                          "damping_pct")
    nlf.add_argument("--campaign", metavar="FILE.toml", help="the campaign file the directory was run from "
                                                               "(not needed for the demo's)")
    nlf.add_argument("--setup", type=int, help="campaign: the setup of the sweep (if the directory holds several)")
    nlf.add_argument("--torque", type=float, help="campaign: the torque in N m (if the directory holds several)")
    nlf.add_argument("--mode", type=int, choices=(1, 2), default=1, help="campaign: the fundamental (default 1)")
    nlf.add_argument("--mass", type=float, help="table: kg (with --damping and --stiffness; default the report's "
                                                "SDOF of section 3.3)")
    nlf.add_argument("--damping", type=float, help="table: N s/m")
    nlf.add_argument("--stiffness", type=float, help="table: N/m")
    nlf.add_argument("--reading", choices=("std", "peak"),
                     help="table: a level is the Gaussian force's standard deviation (default) or its largest |f|")
    nlf.add_argument("--fs", type=_frequency, help="table: the force's sampling rate in Hz (default 10000)")
    nlf.add_argument("--samples", type=_positive_int,
                     help="table, peak reading: samples per record (default the report's 8202240)")
    nlf.add_argument("--no-confirm", action="store_true", help="skip the simulation of the fitted law")
    nlf.add_argument("--averages", type=_positive_int, default=40,
                     help="blocks of 20480 samples per level in the simulation (default 40)")
    nlf.add_argument("--seed", type=_seed, default=1)
    nlf.add_argument("--json", action="store_true")
    nlf.set_defaults(func=_cmd_nonlinear_fit)

    rig = sub.add_parser("rig", aliases=["twin"], help="the digital twin: of the report's rig (--setup) or of a "
                                                       "described bar (--bar)")
    rig.add_argument("action", choices=("calibrate", "show", "setups", "measure", "modes", "hammer"),
                     help="calibrate: fit the clamp joint to setup 1 now; show: the stored calibration; "
                          "setups: the six setups against Table 3.10; "
                          "measure: one measurement written as UFF 58b time records; "
                      "modes: the twin's linear modes written as UFF 55 with the bar's geometry; "
                          "hammer: a hammer test at the excitation DOFs, separate hit records as UFF 58b")
    rig.add_argument("--fit", action="store_true", help="setups: refit setups 2-6 now")
    rig.add_argument("--setup", type=int, help="measure, modes: the setup 1-6 (default 1)")
    rig.add_argument("--bar", metavar="BAR.toml", help="measure, modes: a described bar instead of a setup")
    rig.add_argument("--joint", metavar="JOINT.json", help="with --bar: its fitted joint law (update --bar -o) "
                                                           "instead of the description's [joint]")
    rig.add_argument("--torque", type=float, help="measure, modes, hammer: screw torque in N m (default 30, or the "
                                                   "described holder's nominal torque)")
    rig.add_argument("--level", type=int, choices=(1, 2, 3, 4),
                     help="measure: excitation level (default 1); modes: the twin's equivalent linearisation at "
                          "that level (the fundamentals soften; default: the linear, small-motion modes)")
    rig.add_argument("--averages", type=_positive_int, help="measure: blocks of 20480 samples (default 200)")
    rig.add_argument("--hits", type=_positive_int, help="hammer: hits per direction (default 5)")
    rig.add_argument("--record", type=_seconds, metavar="SECONDS",
                     help="hammer: each hit record's length (default 1 s; a lightly damped bar rings longer)")
    rig.add_argument("--seed", type=_seed, help="measure, hammer: the noise's seed (default 1)")
    rig.add_argument("-o", "--output", help="UFF file to write (measure, modes)")
    rig.add_argument("--force", action="store_true", help="measure, modes: replace an existing output file")
    rig.add_argument("--json", action="store_true", help="machine-readable output (calibrate, show, setups, modes)")
    rig.set_defaults(func=_cmd_rig)

    stab = sub.add_parser("stability", help="chatter stability lobes of boring at the tool point")
    stab.add_argument("modes_file", nargs="?", metavar="MODES.json",
                      help="modes with unit-modal-mass shapes: `boringbar identify --json` output, or UFF 55 "
                           "(identify --export-modes, rig modes -o)")
    stab.add_argument("--tool-point", type=_seed, metavar="NODE",
                      help="the tool's node (its X and Y DOFs); not needed when the shapes are at one node")
    stab.add_argument("--twin", action="store_true", help="the twin's modes at the bar's tip instead of a file")
    stab.add_argument("--setup", type=int, help="twin: setup 1-6 (default 1)")
    stab.add_argument("--bar", metavar="BAR.toml", help="twin: a described bar, as it cuts (transducers off)")
    stab.add_argument("--joint", metavar="JOINT.json", help="twin --bar: its fitted joint law (update --bar -o)")
    stab.add_argument("--torque", type=float, help="twin: screw torque in N m (default 30)")
    stab.add_argument("--level", type=float, help="twin: excitation level 1-4 (default 1)")
    stab.add_argument("--kt", type=_coefficient, required=True,
                      help="tangential cutting coefficient: N/m² (0.2e9-15e9 for metals), or with a unit: "
                           "2000N/mm2, 2000MPa, 2GPa, 2e9Pa")
    stab.add_argument("--kr", type=_coefficient, required=True,
                      help="radial (edge-normal) cutting coefficient, N/m² or with a unit (0.05-2 times Kt)")
    stab.add_argument("--lead-angle", type=float, default=45.0, metavar="DEG",
                      help="lead (entering) angle in degrees (default 45)")
    stab.add_argument("--rpm", type=float, nargs=2, required=True, metavar=("LO", "HI"), help="spindle speeds")
    stab.add_argument("--points", type=_positive_int, default=400, help="speeds of the envelope (default 400)")
    stab.add_argument("--lobes", type=_positive_int,
                      help="zoa: lobes k = 0 .. N-1 to list and draw, those that reach the speed range (default 40)")
    stab.add_argument("--method", choices=("zoa", "sdm"), default="zoa",
                      help="zoa: zero-order lobes (exact for boring); sdm: semi-discretisation check, envelope only")
    stab.add_argument("--plot", metavar="FILE.png",
                      help="the lobes diagram with the chatter frequency (.png, .pdf or .svg)")
    stab.add_argument("--force", action="store_true", help="replace an existing plot file")
    stab.add_argument("--accept-poor-fit", action="store_true",
                      help="take modes whose identification identify marked poor (refused by default)")
    stab.add_argument("--json", action="store_true")
    stab.set_defaults(func=_cmd_stability)

    upd = sub.add_parser("update", help="the clamp joint's stiffness from measured modes (model updating)")
    upd.add_argument("modes_file", nargs="*", metavar="MODES.json",
                     help="`boringbar identify --json` output (several: the bands of one measurement), or a "
                          "table: {\"modes\": [{\"frequency_hz\", \"damping_ratio\", \"angle_deg\"}, ...]}")
    upd.add_argument("--setup", type=int, choices=range(1, 7), metavar="1..6",
                     help="the setup whose bar and twin joint start the fit (default 1)")
    upd.add_argument("--house", type=int, choices=(4, 6), help="a house with 4 or 6 screws (with --screw)")
    upd.add_argument("--screw", choices=("M8", "M10"), help="the screws' size (with --house)")
    upd.add_argument("--torque", type=float, default=30.0, help="torque of the start joint, N m (default 30)")
    upd.add_argument("--bar", metavar="BAR.toml",
                     help="a described bar (its holder, layout): fit its joint law to the modes, one file per torque")
    upd.add_argument("--torques", type=float, nargs="+", metavar="NM",
                     help="with --bar: the torque of each modes file, in order (default: each file's 'torque_nm')")
    upd.add_argument("-o", "--output", metavar="JOINT.json", help="with --bar: the fitted joint law")
    upd.add_argument("--free", nargs="+", metavar="NAME",
                     help="parameters to fit: kt_along kt_across kr_along kr_across angle, a stiffness @Zmm for "
                          "one plane (default: all five, tied over the planes; those the data do not determine are "
                          "held, see --strict)")
    upd.add_argument("--strict", action="store_true",
                     help="refuse when the data do not determine a parameter (default: hold it and say so)")
    upd.add_argument("--sigma-frequency", type=lambda t: _number(t, "a positive percentage", lambda v: v > 0),
                     default=0.1, metavar="PERCENT", help="frequency uncertainty where the file gives none (0.1)")
    upd.add_argument("--sigma-angle", type=lambda t: _number(t, "a positive angle", lambda v: v > 0), default=1.0,
                     metavar="DEG", help="mode-angle uncertainty where the file gives none (1)")
    upd.add_argument("--sigma-shape", type=lambda t: _number(t, "a positive number", lambda v: v > 0),
                     default=0.01, help="per component of the unit-length shape, where the file gives none (0.01)")
    upd.add_argument("--report-tables", action="store_true",
                     help="fit setup 1's joint to Tables 3.2 and 3.7 at every torque (level 1)")
    upd.add_argument("--plot", metavar="FILE.png", help="with --report-tables: stiffness against torque")
    upd.add_argument("--force", action="store_true", help="replace an existing plot file")
    upd.add_argument("--accept-poor-fit", action="store_true",
                     help="take modes whose identification identify marked poor (refused by default)")
    upd.add_argument("--json", action="store_true")
    upd.set_defaults(func=_cmd_update)

    opt = sub.add_parser("options", help="clamping options for a described bar, predicted from its fitted joint, "
                                         "ranked by the minimum stable depth")
    opt.add_argument("--bar", required=True, metavar="BAR.toml", help="the described bar")
    opt.add_argument("--joint", required=True, metavar="JOINT.json", help="its joint law (update --bar -o)")
    opt.add_argument("--torques", type=float, nargs="+", metavar="NM", help="screw torques (default: the measured)")
    opt.add_argument("--stick-outs", type=lambda t: _number(t, "a positive length in mm", lambda v: v > 0),
                     nargs="+", metavar="MM", help="the bar's free lengths in mm (default: the description's)")
    opt.add_argument("--screws", nargs="+", metavar="SIZE", help="screw sizes, e.g. M8 M10 M12 (default: the holder's)")
    opt.add_argument("--screw-counts", type=_positive_int, nargs="+", metavar="N",
                     help="screws in the holder, a multiple of its screws per plane (default: the holder's)")
    opt.add_argument("--seatings", nargs="+", choices=("top", "bottom"),
                     help="the side tightened first (default: the holder's; the other: the report's effect)")
    opt.add_argument("--kt", type=_coefficient, required=True, help="tangential cutting coefficient (as stability)")
    opt.add_argument("--kr", type=_coefficient, required=True, help="radial cutting coefficient (as stability)")
    opt.add_argument("--lead-angle", type=float, default=45.0, metavar="DEG", help="lead angle (default 45)")
    opt.add_argument("--rpm", type=float, nargs=2, required=True, metavar=("LO", "HI"), help="spindle speeds")
    opt.add_argument("--plot", metavar="FILE.png", help="the best options' stability limits over the measured one")
    opt.add_argument("--force", action="store_true", help="replace an existing plot file")
    opt.add_argument("--json", action="store_true")
    opt.set_defaults(func=_cmd_options)

    rpt = sub.add_parser("report", help="report.html for a described bar from its measurements, or from a campaign "
                                        "on it: the answer (minimum stable depth, the best clamping) first, then the "
                                        "evidence")
    rpt.add_argument("--bar", metavar="BAR.toml", help="the described bar")
    rpt.add_argument("--joint", metavar="JOINT.json", help="its joint law (update --bar -o)")
    rpt.add_argument("--measurement", action="append", nargs="+", metavar="FRF.uff MODES.json [NM]",
                     help="one measurement: its FRF file (frf -o), its modes file (identify --json) and, unless the "
                          "modes file records it as 'torque_nm', its screw torque in N m; repeat per measurement")
    rpt.add_argument("--campaign", metavar="DIR",
                     help="instead of --bar, --joint and --measurement: a finished campaign's result directory "
                          "(campaign run -o DIR) on one described bar; its joint is fitted to the measurements at the "
                          "described stick-out and screws (written to the report's joint.json), the others validate "
                          "its predictions")
    rpt.add_argument("--campaign-file", metavar="CAMPAIGN.toml",
                     help="with --campaign: the campaign file it was run from (its bar description and "
                          "identification settings; matched by the directory's fingerprint)")
    rpt.add_argument("--kt", type=_coefficient, required=True, help="tangential cutting coefficient (as stability)")
    rpt.add_argument("--kr", type=_coefficient, required=True, help="radial cutting coefficient (as stability)")
    rpt.add_argument("--lead-angle", type=float, default=45.0, metavar="DEG", help="lead angle (default 45)")
    rpt.add_argument("--rpm", type=float, nargs=2, required=True, metavar=("LO", "HI"), help="spindle speeds")
    rpt.add_argument("--torques", type=float, nargs="+", metavar="NM",
                     help="options: screw torques (default: the measured)")
    rpt.add_argument("--stick-outs", type=lambda t: _number(t, "a positive length in mm", lambda v: v > 0),
                     nargs="+", metavar="MM", help="options: the bar's free lengths in mm (default: the description's; "
                                                   "with --campaign, those it measured)")
    rpt.add_argument("--screws", nargs="+", metavar="SIZE",
                     help="options: screw sizes (default: the holder's; with --campaign, those it measured)")
    rpt.add_argument("--screw-counts", type=_positive_int, nargs="+", metavar="N",
                     help="options: screws in the holder, a multiple of its screws per plane (default: the holder's)")
    rpt.add_argument("--seatings", nargs="+", choices=("top", "bottom"),
                     help="options: the side tightened first (default: the holder's; the other: the report's effect)")
    rpt.add_argument("-o", "--output", required=True, metavar="DIR",
                     help="the report's directory: DIR/report.html and DIR/figures/ (refused if it holds anything, "
                          "unless --force)")
    rpt.add_argument("--force", action="store_true",
                     help="write into a directory that holds files: the report's own are replaced, nothing else "
                          "is touched")
    rpt.add_argument("--accept-poor-fit", action="store_true",
                     help="take modes whose identification identify marked poor (refused by default)")
    rpt.add_argument("--json", action="store_true", help="machine-readable output (exit code 1 when a check fails)")
    rpt.set_defaults(func=_cmd_report)

    camp = sub.add_parser("campaign", help="run an experiment matrix on the twin or on measured files")
    camp.add_argument("action", choices=("run",), help="run: measure the campaign's matrix")
    camp.add_argument("campaign", metavar="CAMPAIGN.toml")
    camp.add_argument("-o", "--output", default="campaign-output", help="directory for CSV, JSON and FRF files")
    where = camp.add_mutually_exclusive_group()
    where.add_argument("--workers", type=_positive_int,
                       help="processes of a local dask cluster measuring in parallel (default: the CPUs "
                            "available; 1: in this process, no cluster)")
    where.add_argument("--scheduler", metavar="tls://HOST:PORT",
                       help="measure on an existing dask.distributed cluster (its workers need this boringbar; "
                            "tcp:// is unauthenticated: see the README)")
    _tls_options(camp)
    again = camp.add_mutually_exclusive_group()
    again.add_argument("--resume", action="store_true",
                       help="finish an interrupted run in the output directory (same campaign)")
    again.add_argument("--force", action="store_true",
                       help="start over: remove the files an earlier run wrote there (only those), then run")
    camp.add_argument("--json", action="store_true")
    camp.set_defaults(func=_cmd_campaign)

    demo = sub.add_parser("demo", help="the report's setup-1 campaign on the twin, with report.html")
    demo.add_argument("--quick", action="store_true", help="10 and 30 N m x levels 1 and 4, 40 averages")
    demo.add_argument("--workers", type=_positive_int,
                      help="local dask workers measuring side by side (default: the CPUs available; 1: in this "
                           "process); the numbers do not depend on it")
    demo.add_argument("-o", "--output", default="boringbar-demo", help="output directory (default boringbar-demo)")
    demo.add_argument("--force", action="store_true",
                      help="start over: remove the files an earlier demo wrote there (only those), then run")
    demo.add_argument("--json", action="store_true")
    demo.set_defaults(func=_cmd_demo)

    rep = sub.add_parser("reproduce", help="reproduce the report's tables")
    rep.add_argument("what", choices=("analytical",))
    rep.add_argument("--json", action="store_true")
    rep.set_defaults(func=_cmd_reproduce)
    return parser


def _warning_line(message, category, filename, lineno, file=None, line=None) -> None:
    print(f"boringbar: warning: {message}", file=sys.stderr)


def main(argv: Sequence[str] | None = None) -> int:
    """The command line.  BLAS runs on one thread: its results round differently with another
    thread count, a command's numbers must not depend on the machine's cores (a campaign's
    measurement gives the same bits as `rig measure` and `frf` on its records), and the
    products here are small or vectorised over many small ones, which threads only slow."""
    from .cores import one_blas_thread

    parser = build_parser()
    args = parser.parse_args(argv)
    with warnings.catch_warnings(), one_blas_thread():
        warnings.showwarning = _warning_line   # a warning is one line, like an error
        try:
            return args.func(args)
        except OutputExistsError as exc:
            print(f"boringbar: error: {exc} (use --force to replace it)", file=sys.stderr)
            return 2
        except BoringBarError as exc:
            print(f"boringbar: error: {exc}", file=sys.stderr)
            return 2
        except BrokenPipeError:
            return 0
        except KeyboardInterrupt:
            print("boringbar: interrupted", file=sys.stderr)
            return 130


if __name__ == "__main__":
    sys.exit(main())
