"""ISO metric coarse threads (ISO 261 / ISO 724 / ISO 898-1 geometry).

From the nominal diameter d and pitch P of the basic profile:
H = sqrt(3)/2 P (fundamental triangle), d2 = d - 3/4 H (pitch diameter),
d1 = d - 5/4 H (basic minor diameter), d3 = d1 - H/6 (minor diameter of the bolt).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import InputError

# nominal diameter, coarse pitch in mm (ISO 261, first-choice sizes M4-M24)
_COARSE_PITCH_MM = {
    "M4": (4.0, 0.7),
    "M5": (5.0, 0.8),
    "M6": (6.0, 1.0),
    "M8": (8.0, 1.25),
    "M10": (10.0, 1.5),
    "M12": (12.0, 1.75),
    "M14": (14.0, 2.0),
    "M16": (16.0, 2.0),
    "M18": (18.0, 2.5),
    "M20": (20.0, 2.5),
    "M22": (22.0, 2.5),
    "M24": (24.0, 3.0),
}
SCREW_SIZES: tuple[str, ...] = tuple(_COARSE_PITCH_MM)


@dataclass(frozen=True)
class Thread:
    """Geometry of an ISO metric coarse thread, lengths in m."""

    size: str
    d: float
    P: float

    @property
    def H(self) -> float:
        """Height of the fundamental triangle, sqrt(3)/2 P."""
        return math.sqrt(3.0) / 2.0 * self.P

    @property
    def d2(self) -> float:
        """Pitch (mean) diameter d - 3/4 H."""
        return self.d - 0.75 * self.H

    @property
    def d1(self) -> float:
        """Basic minor diameter d - 5/4 H."""
        return self.d - 1.25 * self.H

    @property
    def d3(self) -> float:
        """Minor diameter of the external thread, d1 - H/6."""
        return self.d1 - self.H / 6.0

    @property
    def stress_diameter(self) -> float:
        """(d2 + d3) / 2, the diameter of the tensile stress area."""
        return 0.5 * (self.d2 + self.d3)

    @property
    def stress_area(self) -> float:
        """Tensile stress area As = pi/4 ((d2 + d3)/2)^2 in m^2 (report Eq. 2.68)."""
        return math.pi / 4.0 * self.stress_diameter**2

    @property
    def stress_inertia(self) -> float:
        """Second moment of the stress section, pi/4 ((d2 + d3)/4)^4 in m^4 (Eq. 2.69)."""
        return math.pi / 4.0 * (self.stress_diameter / 2.0) ** 4


def thread(size: str) -> Thread:
    """The coarse thread of a screw size such as "M8"."""
    key = str(size).strip().upper()
    try:
        d_mm, p_mm = _COARSE_PITCH_MM[key]
    except KeyError:
        raise InputError(f"unknown screw size {size!r}; known sizes: {', '.join(SCREW_SIZES)}") from None
    return Thread(key, d_mm * 1e-3, p_mm * 1e-3)


# ISO 898-1 property class 12.9, the strongest: proof stress S_p (Pa).  The report's M8 screws
# reach 28.9 kN at 30 N m (Table 2.6), over class 8.8's proof load (21.2 kN): only a 12.9
# screw takes them, so 12.9 bounds what a torque can ask of a screw.
PROOF_STRESS_12_9 = 970e6


def proof_load(size: str) -> float:
    """The proof load (N) of a class 12.9 screw of ``size``: S_p times the stress area (ISO
    898-1), the largest axial force the strongest standard screw takes without lasting
    stretch.

    Examples
    --------
    >>> round(proof_load("M8") / 1e3, 1)   # kN: 970 N/mm^2 x 36.6 mm^2
    35.5
    """
    return PROOF_STRESS_12_9 * thread(size).stress_area
