"""Tightening torque to screw preload (report Eqs. 2.61-2.67).

M = Fp (rm tan(phi + eps) + mu_c rc), with rm = d2/2, rc = rm/2 (the report's contact
radius), tan(phi) = P / (pi dm) (lead angle) and tan(eps) = mu_T / cos(beta/2) (friction
angle of the 60 degree flank).  The report writes dm = d2 but its Table 2.6 follows from
dm = d (nominal diameter); ``lead_diameter`` selects which.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np

from ..errors import InputError
from .threads import thread

PROFILE_ANGLE = math.radians(60.0)


def preload(
    torque: float | np.ndarray,
    size: str,
    *,
    mu_thread: float = 0.14,
    mu_contact: float = 0.14,
    lead_diameter: Literal["pitch", "nominal"] = "pitch",
) -> float | np.ndarray:
    """Preload Fp in N for tightening ``torque`` in N m.

    Parameters
    ----------
    torque : float or array
        Tightening torque in N m (non-negative).
    size : str
        Screw size, e.g. "M8".
    mu_thread, mu_contact : float
        Friction coefficients in the thread and at the screw tip against the bar.
    lead_diameter : {"pitch", "nominal"}
        Diameter in the lead angle tan(phi) = P/(pi dm): d2 as Eq. 2.66 says, or d as the
        report's Table 2.6 was computed.

    Examples
    --------
    >>> [round(preload(t, "M8") / 1e3, 2) for t in (10, 20, 30)]   # kN
    [9.63, 19.26, 28.89]
    """
    t = thread(size)
    torque_arr = np.asarray(torque, dtype=float)
    if np.any(~np.isfinite(torque_arr)) or np.any(torque_arr < 0):
        raise InputError(f"torque must be non-negative and finite, got {torque!r}")
    for name, mu in (("mu_thread", mu_thread), ("mu_contact", mu_contact)):
        if not 0.0 <= mu < 1.0:
            raise InputError(f"{name} must lie in [0, 1), got {mu}")
    if lead_diameter not in ("pitch", "nominal"):
        raise InputError(f"lead_diameter must be 'pitch' or 'nominal', got {lead_diameter!r}")
    dm = t.d2 if lead_diameter == "pitch" else t.d
    rm = t.d2 / 2.0
    rc = rm / 2.0
    phi = math.atan(t.P / (math.pi * dm))
    eps = math.atan(mu_thread / math.cos(PROFILE_ANGLE / 2.0))
    lever = rm * math.tan(phi + eps) + mu_contact * rc
    force = torque_arr / lever
    return float(force) if np.ndim(force) == 0 else force
