"""A described bar's twin at a torque: its modal model, and its modes at the tool point.

The modes come from :func:`boringbar.rig.twin.modal_model` (the coupled x-y bar on the
joint law's screw planes, unit modal mass) with the description's bar and layout: what a
measurement of the twin records, under the recorder's fs/2 (the twin answers as an
identification of its measurement would).

The level enters through the joint's softening (the report's rig; a described bar's law has
none unless it says so).  The twin's modes are uncoupled (each has its own softening law),
so at a level each fundamental keeps its shape and modal damping coefficient
c_r = 2 zeta_r w_r and its stiffness falls to the Gaussian statistical linearisation
k_eq = k - E[g'(eta)] (:func:`boringbar.rig.calibration.linearised_modes`, the
calibration's own prediction): w_eq = sqrt(k_eq), zeta_eq = c_r / (2 w_eq).  This is the
best linear approximation that a linear FRF measurement estimates (the twin's truth,
:func:`boringbar.rig.twin.best_linear_truth`), without simulating 4 M samples per call: it
takes milliseconds.  The two agree within 15 % of the frequency drop at 10 N m, level 4
(tests/test_rig_twin.py), which moves the critical depth by well under 1 %.  Higher modes
do not soften in the twin.
"""

from __future__ import annotations

from dataclasses import replace

from threadpoolctl import threadpool_limits

from ..chatter.oriented import tool_point
from ..errors import InputError
from ..modes import Modes
from ..rig.acquisition import Acquisition
from ..rig.calibration import linearised_modes
from ..rig.clamp import check_torque
from ..rig.twin import ModalModel, modal_model
from .model import BarDescription
from .presets import setup_description

def twin_model(description: BarDescription, torque: float, *, n_modes: int = 6) -> ModalModel:
    """The description's twin at ``torque`` (N m): modes at its layout's DOFs."""
    with threadpool_limits(1, "blas"):   # a small eigenproblem: threads only contend
        return modal_model(description.clamp, check_torque(torque), bar=description.bar,
                           layout=description.layout.rig_layout(), n_modes=n_modes)


def description_modes(description: BarDescription, *, torque: float, level: float | None = None,
                      acquisition: Acquisition | None = None) -> Modes:
    """The twin's best linear modes at the tool point (+X, +Y of the layout's tool node),
    unit modal mass, under the recorder's fs/2.

    Parameters
    ----------
    description : BarDescription
        The bar, its holder, layout and joint law.
    torque : float
        Screw torque, N m, in (0, 60].
    level : float, optional
        Excitation level of Table 2.3, 1-4 (1:2:3:4 in force); None: the linear
        (small-motion) modes.
    acquisition : Acquisition, optional
        The recorder and shakers whose level is meant (default: Table 2.3's).
    """
    if level is not None and not (isinstance(level, (int, float)) and 1 <= level <= 4):
        raise InputError(f"level must lie in [1, 4], got {level!r}")
    acq = acquisition or Acquisition()
    model = twin_model(description, torque).below(0.5 * acq.fs)
    modes = model.modes() if level is None else linearised_modes(model, acq, level)
    state = "" if level is None else f", level {level:g}"
    return tool_point(replace(modes, source=f"twin {description.name}, {torque:g} N m{state}"),
                      description.layout.tool_node)


def twin_modes(*, setup: int, torque: float, level: float, acquisition: Acquisition | None = None) -> Modes:
    """The report's setup ``setup`` (1-6) at the tool (node 6, the bar's tip):
    :func:`description_modes` of :func:`~boringbar.description.presets.setup_description`."""
    modes = description_modes(setup_description(setup), torque=torque, level=level, acquisition=acquisition)
    return replace(modes, source=f"twin setup {setup}, {torque:g} N m, level {level:g}")



def twin_description(*, setup: int | None = None, bar: str | None = None, joint: str | None = None) -> BarDescription:
    """The bar a twin command works on: the report's ``setup`` (default 1), or the
    description file ``bar`` with, if given, its fitted ``joint`` file (which must have been
    fitted on that description) in place of its [joint]."""
    from .joint_file import read_joint
    from .toml import load_description

    if bar is None:
        if joint is not None:
            raise InputError("a joint file goes with a bar description (--bar)")
        return setup_description(1 if setup is None else setup)
    if setup is not None:
        raise InputError("give a setup or a bar description, not both")
    described = load_description(bar)
    if joint is None:
        return described
    fitted = read_joint(joint)
    fitted.check_bar(described, bar)
    return replace(described, clamp=fitted.law, source=f"{described.source} with {joint}", joint_source=str(joint))
