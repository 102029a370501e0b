"""Plain-text tables for the terminal."""

from __future__ import annotations

from collections.abc import Sequence

from ..numbers import relative_error


def format_table(headers: Sequence[str], rows: Sequence[Sequence[object]], *, title: str = "") -> str:
    """Columns padded to their widest cell; numbers right-aligned, text left-aligned."""
    cells = [[str(h) for h in headers]] + [[str(c) for c in row] for row in rows]
    numeric = [
        all(_is_number(row[j]) for row in rows) if rows else False for j in range(len(headers))
    ]
    widths = [max(len(r[j]) for r in cells) for j in range(len(headers))]

    def line(r: list[str]) -> str:
        return "  ".join(c.rjust(w) if num else c.ljust(w) for c, w, num in zip(r, widths, numeric)).rstrip()

    out = [title] if title else []
    out.append(line(cells[0]))
    out.append("  ".join("-" * w for w in widths))
    out.extend(line(r) for r in cells[1:])
    return "\n".join(out)


def _is_number(value: object) -> bool:
    if isinstance(value, (int, float)):
        return True
    try:
        float(str(value).replace("%", "").replace("+", ""))
        return True
    except ValueError:
        return False


PARAMETER_HEADERS = ("parameter", "value", "standard error", "2-sigma band", "from", "unit")
PARAMETER_UNITS = {"kt": "N/m per plane", "kr_along": "N m/rad per plane, saturated",
                   "kr_across": "N m/rad per plane, saturated",
                   "preload_half": "N, one screw's preload half locking the joint", "angle": "deg from +x",
                   "joint_loss_factor": "", "material_loss_factor": ""}
LAW_TITLE = "joint law: kr(T) = kr_sat F/(F + F_half), F = preload(T); 2 zeta = eta_m (1 - e) + eta_j e"
COMPARISON_HEADERS = ("mode", "f [Hz]", "law [Hz]", "dev", "zeta [%]", "law [%]", "MAC")
OPTION_HEADERS = ("rank", "torque", "stick-out", "screws", "first", "a_min [mm]", "2 sigma", "f1 [Hz]", "f2 [Hz]", "zeta1 [%]",
                  "zeta2 [%]", "angle1", "angle2", "extrapolation")
ONE_TORQUE = ("one torque: F_half is the prior's (half locked at the nominal torque's preload, within a factor "
              "of 3); predictions at other torques are extrapolations")


def law_parameter_rows(estimates) -> list[tuple]:
    """Rows of :data:`PARAMETER_HEADERS` for the law's estimates
    (:class:`~boringbar.rig.law_fit.LawEstimate`)."""
    rows = []
    for e in estimates:
        lo, hi = e.band(2.0)
        if e.determined_by == "held":
            se = "held"
        elif e.log_scale:
            se = f"± {100 * relative_error(e.standard_error):.3g} %"
        else:
            se = f"± {e.standard_error:.3g}"
        rows.append((e.name, f"{e.si:.4g}", se, f"{lo:.4g} .. {hi:.4g}", e.determined_by, PARAMETER_UNITS[e.name]))
    return rows


def law_comparison_rows(comparison: list[dict]) -> list[tuple]:
    """Rows of :data:`COMPARISON_HEADERS`: one measurement's modes against the law's
    (:attr:`~boringbar.rig.law_fit.LawFit.comparisons`)."""
    return [(r["mode"], f"{r['frequency_hz']:.2f}",
             "-" if "model_frequency_hz" not in r else f"{r['model_frequency_hz']:.2f}",
             "-" if "frequency_deviation" not in r else f"{100 * r['frequency_deviation']:+.3f}%",
             f"{100 * r['damping_ratio']:.3f}",
             "-" if "model_damping_ratio" not in r else f"{100 * r['model_damping_ratio']:.3f}",
             "-" if r.get("mac") is None else f"{r['mac']:.4f}") for r in comparison]


def law_fit_text(fit) -> str:
    """A fitted joint law (:class:`~boringbar.rig.law_fit.LawFit`): its parameters with
    standard errors and 2-sigma bands, then each measurement's modes against the law's."""
    out = [format_table(PARAMETER_HEADERS, law_parameter_rows(fit.estimates), title=LAW_TITLE)]
    out.append(f"start: {fit.start}; chi^2 = {fit.chi2:.4g}, dof = {fit.dof}, standard errors from {fit.scale}; "
               f"damping chi^2 = {fit.damping_chi2:.3g}, dof = {fit.damping_dof}")
    if fit.estimate("preload_half").determined_by != "data":
        out.append(ONE_TORQUE)
    for torque, comparison in zip(fit.torques_nm, fit.comparisons):
        out.append(format_table(COMPARISON_HEADERS, law_comparison_rows(comparison),
                                title=f"{torque:g} N m: measured modes against the law"))
    return "\n".join(out)


def option_rows(result) -> list[tuple]:
    """Rows of :data:`OPTION_HEADERS`: the ranked options of an
    :class:`~boringbar.description.options.OptionsResult`."""
    rows = []
    for k, p in enumerate(result.ranked):
        b = p.bands
        depth = "none" if p.min_depth_mm is None else f"{p.min_depth_mm:.4g}"
        band = "" if p.min_depth_mm is None else f"{b['depth_mm'][0]:.4g}..{b['depth_mm'][1]:.4g}"
        band += "*" if p.extrapolation and band else ""
        rows.append((k + 1, f"{p.option.torque_nm:g}", f"{1e3 * p.option.stick_out_m:g}",
                     f"{p.option.screws} x {p.option.screw}", p.option.seating, depth, band,
                     f"{p.frequencies_hz[0]:.1f}±{(b['f1_hz'][1] - b['f1_hz'][0]) / 2:.2g}",
                     f"{p.frequencies_hz[1]:.1f}±{(b['f2_hz'][1] - b['f2_hz'][0]) / 2:.2g}",
                     f"{100 * p.damping_ratios[0]:.3f}±{50 * (b['zeta1'][1] - b['zeta1'][0]):.2g}",
                     f"{100 * p.damping_ratios[1]:.3f}±{50 * (b['zeta2'][1] - b['zeta2'][0]):.2g}",
                     f"{p.angles_deg[0]:.1f}", f"{p.angles_deg[1]:.1f}",
                     "; ".join(p.extrapolation) or "-"))
    return rows


def process_line(result, *, name: str) -> str:
    """The process and speeds an :class:`~boringbar.description.options.OptionsResult` is for."""
    rpm = result.rpm
    return (f"{name}: Kt {result.process.kt:.3g}, Kr {result.process.kr:.3g} N/m², lead angle "
            f"{result.process.lead_angle_deg:g}°, {rpm[0]:g}-{rpm[1]:g} rpm; the bar as it cuts (transducers off)")


def options_text(result, *, name: str) -> str:
    """Ranked clamping options (:class:`~boringbar.description.options.OptionsResult`)."""
    return "\n".join([
        process_line(result, name=name),
        format_table(OPTION_HEADERS, option_rows(result),
                     title=f"clamping options, deepest stable cut first (bands: {result.bands})"),
        *(["* an extrapolation: its band carries the fit's parameters only, not the extrapolation's own error"]
          if any(p.extrapolation for p in result.ranked) else []),
        result.recommendation])
