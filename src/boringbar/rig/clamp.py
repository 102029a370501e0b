"""The clamping state of the twin: screw torque -> preload -> joint stiffness -> modes.

Each screw plane is an :class:`~boringbar.rig.bar_xy.AnisotropicSupport`.  Its translational
stiffness kt is isotropic.  Its rotational stiffness is anisotropic (the screws press along
``angle_deg``, the bore holds the bar across it) and grows with the screw preload F, then
saturates:

    kr(F) = kr_sat F / (F + F_half),     F = preload(torque)   (Eqs. 2.61-2.67)

This is a contact stiffness that stiffens with pressure until the joint is locked.  The five
parameters are fitted to the report's setup 1 (Table 3.2 frequencies and Table 3.7 angles at
level 1) by :func:`calibrate`; :data:`SETUP_1` holds the result (``boringbar rig calibrate``
recomputes it).  The level dependence (the softening joint) is not modelled yet.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace

import numpy as np
from scipy.optimize import least_squares

from .. import reference
from ..clamping.preload import preload
from ..modal.shapes import mode_angle
from ..presets import HOUSE_4_SCREWS, STANDARD_BAR
from .bar_xy import AnisotropicSupport, BarXY, Sensor

# six accelerometer stations behind and under the bar, z in m (Fig. 2.4 spacing, no masses yet)
SENSORS = tuple(Sensor(z, 0.0, i) for i, z in enumerate((0.12, 0.16, 0.20, 0.24, 0.28), start=1))


@dataclass(frozen=True)
class ClampModel:
    """Parameters of the clamp joint (SI units; angles in degrees from +x towards +y)."""

    kt: float
    kr_major: float
    kr_minor: float
    preload_half: float
    angle_deg: float
    screw: str = "M8"
    planes: tuple[float, ...] = HOUSE_4_SCREWS.screw_planes

    def supports(self, torque: float) -> list[AnisotropicSupport]:
        force = float(preload(torque, self.screw))
        s = force / (force + self.preload_half)
        return [AnisotropicSupport(z, self.kt, self.kt, self.kr_major * s, self.kr_minor * s, self.angle_deg)
                for z in self.planes]

    def modes(self, torque: float, n_modes: int = 2, n_elements: int = 60):
        """Frequencies (Hz) and mode angles (degrees) of the lowest modes at ``torque`` (N m)."""
        model = BarXY(STANDARD_BAR, self.supports(torque), list(SENSORS), "timoshenko", n_elements)
        m = model.modes(n_modes)
        return m.frequencies_hz, np.array([mode_angle(m.shapes[:, k], m.dofs) for k in range(n_modes)])


def _targets(level: int = 0):
    torques = np.array(reference.TORQUES)
    f = np.array([[reference.TABLE_3_2[t][k][level] for k in range(2)] for t in torques])
    a = np.array([[reference.TABLE_3_7[t][k][level] for k in range(2)] for t in torques])
    return torques, f, a


def _angle_difference(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Difference of two line directions, in (-90, 90] degrees."""
    return (a - b + 90.0) % 180.0 - 90.0


def comparison(model: ClampModel, level: int = 0) -> list[dict]:
    """Per torque: the twin's and the report's frequencies and angles of both modes."""
    torques, f, a = _targets(level)
    rows = []
    for t, ft, at in zip(torques, f, a):
        fm, am = model.modes(float(t))
        rows.append({"torque_Nm": float(t), "frequency_hz": fm.tolist(), "report_frequency_hz": ft.tolist(),
                     "angle_deg": am.tolist(), "report_angle_deg": at.tolist()})
    return rows


def calibrate(start: ClampModel | None = None, level: int = 0) -> ClampModel:
    """Least-squares fit of the five joint parameters to Tables 3.2 and 3.7 (one level)."""
    start = start or SETUP_1
    torques, f, a = _targets(level)

    def unpack(p):
        return replace(start, kt=10 ** p[0], kr_major=10 ** p[1], kr_minor=10 ** p[2], preload_half=10 ** p[3],
                       angle_deg=p[4])

    def residual(p):
        model = unpack(p)
        out = []
        for t, ft, at in zip(torques, f, a):
            fm, am = model.modes(float(t))
            out.extend((fm - ft) / ft * 100.0)           # percent
            out.extend(_angle_difference(am, at) / 5.0)  # 5 degrees weigh like 1 %
        return np.array(out)

    p0 = [np.log10(start.kt), np.log10(start.kr_major), np.log10(start.kr_minor), np.log10(start.preload_half),
          start.angle_deg]
    sol = least_squares(residual, p0, bounds=([8, 3, 3, 2, -180], [12, 9, 9, 6, 0]), diff_step=1e-4)
    return unpack(sol.x)


# fitted by calibrate() from a rough start (kt 1.6e10, kr 3e6 / 8e5, F_half 1e4 N, -111 deg)
SETUP_1 = ClampModel(kt=10**9.182, kr_major=10**6.662, kr_minor=10**6.260, preload_half=10**4.220,
                     angle_deg=-110.5)


def as_dict(model: ClampModel) -> dict:
    return {k: (list(v) if isinstance(v, tuple) else v) for k, v in asdict(model).items()}
