"""Figure: the clamp joint's stiffness against torque, fitted with bands, beside the models."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .plots import _subplots, save_figure


def plot_joint_vs_torque(fits, path: str | Path) -> Path:
    """Three panels against torque (N m): rotational stiffness per plane along and across
    the screws (fitted, +-2 sigma bands; the twin's calibrated law; the analytical screws'
    kR), translational stiffness (held: the value used; the analytical kT) and the screws'
    angle (fitted, +-2 sigma).  ``fits``: :func:`~boringbar.rig.joint_tables.report_table_fits`."""
    from ..rig.joint_tables import stiffness_bands

    t = np.array([f.torque_nm for f in fits])
    fig, (ax_r, ax_t, ax_a) = _subplots(1, 3, figsize=(13, 4.3))
    for name, colour in (("kr_along", "tab:blue"), ("kr_across", "tab:orange")):
        band = stiffness_bands(fits, name)
        ax_r.fill_between(t, band[:, 1], band[:, 2], color=colour, alpha=0.25, lw=0)
        ax_r.plot(t, band[:, 0], "o-", color=colour, label=f"{name.replace('_', ' ')}: fitted, ±2σ")
        twin = [getattr(f.twin, name)[0] for f in fits]
        ax_r.plot(t, twin, "--", color=colour, lw=1, label=f"{name.replace('_', ' ')}: twin calibration")
    ax_r.axhline(fits[0].analytical_kr, color="k", lw=1, ls=":", label="screws' kR (analytical)")
    ax_r.set_yscale("log")
    ax_r.set_ylabel("Rotational stiffness per plane [N m/rad]")
    ax_r.set_title("Rotational: determined by the tables")
    held = [f.fit.joint.kt_along[0] for f in fits]
    ax_t.plot(t, held, "s-", color="tab:green", label="kt used (held: twin calibration)")
    ax_t.axhline(fits[0].analytical_kt, color="k", lw=1, ls=":", label="screws' kT (analytical)")
    ax_t.set_yscale("log")
    ax_t.set_ylim(min(held + [fits[0].analytical_kt]) / 3, max(held + [fits[0].analytical_kt]) * 3)
    ax_t.set_ylabel("Translational stiffness per plane [N/m]")
    ax_t.set_title("Translational: not determined (held)")
    angle = np.array([[f.fit.estimate("angle").si, *f.fit.estimate("angle").band(2.0)] for f in fits])
    ax_a.fill_between(t, angle[:, 1], angle[:, 2], color="tab:purple", alpha=0.25, lw=0)
    ax_a.plot(t, angle[:, 0], "o-", color="tab:purple", label="fitted, ±2σ")
    ax_a.plot(t, [f.twin.angle_deg for f in fits], "--", color="tab:purple", lw=1, label="twin calibration")
    ax_a.set_ylabel("Screws' axis [deg from +x]")
    ax_a.set_title("Stiff axis")
    for ax in (ax_r, ax_t, ax_a):
        ax.set_xlabel("Screw torque [N m]")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("Setup 1: clamp joint fitted to Tables 3.2 and 3.7 (level 1)")
    return save_figure(fig, path)
