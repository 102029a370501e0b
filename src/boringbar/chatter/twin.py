"""The twin's modes at the tool point, at a torque and an excitation level.

The tool sits at the bar's free end, z = 0.300 m (the S40T bar's length), where the
layout's node 6 carries the accelerometers (:mod:`~boringbar.rig.layout`).  The modes are
those of :func:`boringbar.rig.twin.modal_model` (unit modal mass, m per modal unit) that a
measurement of the twin records (under fs/2: the fundamental pair and the second bending
pair), so the twin answers as an identification of its measurement would.

The level enters through the joint's softening.  The twin's modes are uncoupled (each has
its own softening law), so at a level each fundamental keeps its shape and modal damping
coefficient c_r = 2 zeta_r w_r and its stiffness falls to the Gaussian statistical
linearisation k_eq = k - E[g'(eta)] (:func:`boringbar.rig.calibration.linearised_modes`,
the calibration's own prediction): w_eq = sqrt(k_eq), zeta_eq = c_r / (2 w_eq).  This is the
best linear approximation that a linear FRF measurement estimates (the twin's truth,
:func:`boringbar.rig.twin.best_linear_truth`), without simulating 4 M samples per call: it takes
milliseconds.  The two agree within 15 % of the frequency drop at 10 N m, level 4
(tests/test_rig_twin.py), which moves the critical depth by well under 1 %.  Higher modes
do not soften in the twin.
"""

from __future__ import annotations

from dataclasses import replace

from threadpoolctl import threadpool_limits

from ..errors import InputError
from ..modes import Modes
from ..rig.acquisition import Acquisition
from ..rig.calibration import linearised_modes
from ..rig.layout import ACCELEROMETER_STATIONS
from ..rig.setups import SETUPS
from ..rig.twin import modal_model
from .oriented import tool_point

TOOL_NODE = max(ACCELEROMETER_STATIONS, key=ACCELEROMETER_STATIONS.get)   # node 6, at z = 0.300 m


def twin_modes(*, setup: int, torque: float, level: float, acquisition: Acquisition | None = None) -> Modes:
    """The twin's best linear modes at the tool point (+X, +Y of node 6), unit modal mass.

    Parameters
    ----------
    setup : int
        Table 3.1's setup, 1-6 (:data:`boringbar.rig.setups.SETUPS`).
    torque : float
        Screw torque, N m, in (0, 60].
    level : float
        Excitation level of Table 2.3, 1-4 (1:2:3:4 in force).
    acquisition : Acquisition, optional
        The recorder and shakers whose level is meant (default: Table 2.3's).
    """
    if setup not in SETUPS:
        raise InputError(f"setup must be one of {sorted(SETUPS)}, got {setup}")
    if not (isinstance(torque, (int, float)) and 0 < torque <= 60):
        raise InputError(f"torque must lie in (0, 60] N m, got {torque!r}")
    if not (isinstance(level, (int, float)) and 1 <= level <= 4):
        raise InputError(f"level must lie in [1, 4], got {level!r}")
    acq = acquisition or Acquisition()
    s = SETUPS[setup]
    with threadpool_limits(1, "blas"):   # a small eigenproblem: threads only contend
        model = modal_model(s.clamp, float(torque), bar=s.bar).below(0.5 * acq.fs)
    modes = linearised_modes(model, acq, level)
    return tool_point(replace(modes, source=f"twin setup {setup}, {torque:g} N m, level {level:g}"), TOOL_NODE)
