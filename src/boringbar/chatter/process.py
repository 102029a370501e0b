"""The cutting process of boring at the tool point: force coefficients, lead angle, orientation.

Axes are the report's at the tool point (those of identify's UFF DOFs, so identified modes
feed in unchanged): x is the cutting-depth (radial) direction, +x into the material, so a
+x tool displacement thickens the chip; y is the reversed cutting-speed direction (the
workpiece surface passes the edge in -y); z is the bar's axis.

Chip and forces, with the lead (entering) angle kappa between the straight cutting edge and
the feed axis z (ISO's entering angle), so that the chip-thickness normal, square to the
edge, lies in the x-z plane at kappa from x:

* chip width b = a_p / sin(kappa) for a depth of cut a_p (m);
* the chip-thickness change is cos(kappa) [x(t) - x(t - tau)], tau = 60 / n s per
  revolution at n rpm (the surface left one revolution ago is cut again);
* the forces on the tool are F_x = -Kr cos(kappa) b h and F_y = -Kt b h: the chip pushes the
  tool out of the material and along the cutting speed (the report's shakers push in -x and
  -y for this reason).

With the tool-point receptance G(jw) in +x, +y, the regenerative loop is scalar,
1 + b (1 - exp(-j w tau)) Phi(w) = 0, through the oriented FRF Phi = n^T G d with

    n = (cos kappa, 0)      (which displacement changes the chip),
    d = (Kr cos kappa, Kt)  (which way the dynamic force pushes, per unit b h, sign -1 taken out).

A mode moving along y only has n^T phi = 0 and cannot regenerate the chip; the Kt term
enters through the cross receptance G_xy, which changes sign when a mode pair is mirrored
about x (the orientation effect of boring bars).

The axes are the report's (its section 2.1: "y in the reversed cutting speed direction");
the wording "y the cutting-speed direction" of the issue that asked for this code names the
same axis by its line, and the signs here follow the report.  The test
``test_one_inclined_mode_follows_the_cutting_physics`` pins them: a mode at -110 degrees and
one at +110 degrees give different depths.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError


@dataclass(frozen=True)
class CuttingProcess:
    """Mechanistic cutting coefficients and the lead angle.

    Attributes
    ----------
    kt : float
        Tangential cutting coefficient, N/m^2 (force along the cutting speed per chip area).
    kr : float
        Edge-normal (radial-feed plane) cutting coefficient, N/m^2.
    lead_angle_deg : float
        Lead (entering) angle kappa in degrees, 0 < kappa < 180 (90: the edge is square to the
        feed and radial motion no longer changes the chip thickness).
    """

    kt: float
    kr: float
    lead_angle_deg: float = 45.0

    def __post_init__(self) -> None:
        for name in ("kt", "kr", "lead_angle_deg"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)) \
                    or not np.isfinite(value):
                raise InputError(f"cutting process {name} must be a finite number, got {value!r}")
            object.__setattr__(self, name, float(value))
        if self.kt <= 0:
            raise InputError(f"cutting process kt must be positive (N/m^2), got {self.kt:g}")
        if self.kr < 0:
            raise InputError(f"cutting process kr must be >= 0 (N/m^2), got {self.kr:g}")
        if not 0.0 < self.lead_angle_deg < 180.0:
            raise InputError(f"cutting process lead angle must lie in (0, 180) degrees, got {self.lead_angle_deg:g}")

    @property
    def cos_kappa(self) -> float:
        """cos(kappa), exactly 0 at 90 degrees (so that no round-off chatter appears there)."""
        return 0.0 if self.lead_angle_deg == 90.0 else float(np.cos(np.radians(self.lead_angle_deg)))

    @property
    def sin_kappa(self) -> float:
        return float(np.sin(np.radians(self.lead_angle_deg)))

    @property
    def chip_normal(self) -> np.ndarray:
        """n = (cos kappa, 0): the chip-thickness change per tool displacement in +x, +y."""
        return np.array([self.cos_kappa, 0.0])

    @property
    def force_direction(self) -> np.ndarray:
        """d = (Kr cos kappa, Kt), N/m^2: minus the dynamic force on the tool per unit b h."""
        return np.array([self.kr * self.cos_kappa, self.kt])

    def depth_of_width(self, b):
        """Depth of cut a_p = b sin(kappa) (same unit as the chip width b)."""
        return np.asarray(b) * self.sin_kappa

    def as_dict(self) -> dict:
        return {"kt_n_per_m2": self.kt, "kr_n_per_m2": self.kr, "lead_angle_deg": self.lead_angle_deg}


# The demo's default process: boring a medium-carbon steel.
#
# Kt = 2.0e9 N/m^2 and Kr = 0.8e9 N/m^2 (Kr / Kt = 0.4) stand for a plain carbon steel
# (AISI 1045 / C45): a specific cutting force of 2 kN/mm^2, inside the 1.5-3 kN/mm^2 that
# tool makers' cutting data give C45 at the thin chips of finish boring, and a feed force
# 0.4 of the cutting force, typical of positive inserts.  They are round figures of the
# right order, not a measurement: the mechanistic model behind them is that of Y. Altintas,
# Manufacturing Automation, 2nd ed., Cambridge University Press (2012), ch. 2-3, where the
# coefficients are identified from cutting tests; a user with such tests passes --kt and
# --kr.  Scaling Kt and Kr together scales every depth inversely (b_lim = -1 / (2 Re Phi))
# and keeps the ranking of the clampings; their ratio moves the ranking through the Kt G_xy term.  kappa = 45 degrees: a 45 degree holder (the report's
# PDUNR holder has 93 degrees and cuts mostly on its nose radius at small depths, which this
# straight-edge model does not describe).  Speeds 300-1600 rpm: carbide on steel at
# 150-250 m/min in bores of 50-160 mm, those a 40 mm bar (S40T, 300 mm long) is made for.
# At the 550-558 Hz the twin chatters at, these speeds put 20 to 111 chatter waves on one revolution
# (lobes k = 20-111).
STEEL_BORING = CuttingProcess(kt=2.0e9, kr=0.8e9, lead_angle_deg=45.0)
STEEL_BORING_RPM = (300.0, 1600.0)
