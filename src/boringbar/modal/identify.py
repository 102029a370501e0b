"""Identification in one call: estimator over orders, stability, pole selection, LSFD, shapes."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..types import FRF, Dof
from .lsce import polylsce
from .lscf import plscf
from .lsfd import LsfdResult, lsfd, refine_poles
from .mif import multivariate_mif
from .poles import damping_ratio, natural_frequency_hz
from .shapes import mode_angle, mpc, node_angles, scale_to_unit_modal_mass
from .stability import StabilityCriteria, StabilityDiagram

METHODS = {"polylsce": polylsce, "plscf": plscf}


@dataclass(frozen=True)
class Mode:
    """One identified mode."""

    pole: complex
    shape: np.ndarray               # complex, one entry per response DOF
    dofs: tuple[Dof, ...]
    scaled: bool                    # True: unit modal mass from a driving point
    residues: np.ndarray            # receptance residues (P, Q)

    @property
    def frequency_hz(self) -> float:
        return float(natural_frequency_hz(self.pole))

    @property
    def damping_ratio(self) -> float:
        return float(damping_ratio(self.pole))

    @property
    def mpc(self) -> float:
        return mpc(self.shape)

    @property
    def angle_deg(self) -> float | None:
        return mode_angle(self.shape, self.dofs)

    def node_angles(self) -> dict[int, tuple[float, float]]:
        return node_angles(self.shape, self.dofs)

    def as_dict(self) -> dict:
        return {
            "frequency_hz": self.frequency_hz, "damping_ratio": self.damping_ratio, "angle_deg": self.angle_deg,
            "mpc": self.mpc, "scaled": self.scaled,
            "shape": {"dofs": [d.label for d in self.dofs], "real": self.shape.real.tolist(),
                      "imag": self.shape.imag.tolist()},
        }


@dataclass(frozen=True)
class ModalResult:
    """Modes with the diagram, MIF and fit they came from."""

    modes: list[Mode]
    diagram: StabilityDiagram
    mif: np.ndarray
    fit: LsfdResult
    frf: FRF
    method: str

    def as_dict(self) -> dict:
        return {"method": self.method, "band_hz": list(self.diagram.band),
                "references": [d.label for d in self.frf.references],
                "fit_error": self.fit.relative_error, "modes": [m.as_dict() for m in self.modes]}


SIGNIFICANCE = 0.05  # a mode must carry this fraction of the FRFs around its own resonance


def _significant(data: FRF, fit: LsfdResult) -> np.ndarray:
    """Modes whose synthesised contribution is at least 5 % of the measured FRFs over their
    own half-power band (x 3): stable noise poles carry almost nothing and are dropped."""
    f = data.frequencies
    jw = 2j * np.pi * f
    power = {"receptance": 0, "mobility": 1, "accelerance": 2}.get(data.kind, 0)
    keep = []
    for r, lam in enumerate(fit.poles):
        fr, zeta = float(natural_frequency_hz(lam)), float(damping_ratio(lam))
        near = np.abs(f - fr) <= max(3 * zeta * fr, 2 * (f[1] - f[0]))
        res = fit.residues[:, :, r]
        contrib = (res[None] / (jw[near, None, None] - lam) + np.conj(res)[None] / (jw[near, None, None] - np.conj(lam)))
        contrib *= (jw[near] ** power)[:, None, None]
        keep.append(np.linalg.norm(contrib) >= SIGNIFICANCE * np.linalg.norm(data.values[near]))
    return np.array(keep)


def band_of(frf: FRF, band: tuple[float, float] | None) -> FRF:
    if band is None:
        keep = frf.frequencies > 0
    else:
        lo, hi = band
        if not 0 <= lo < hi:
            raise InputError(f"band must satisfy 0 <= low < high, got {lo}..{hi} Hz")
        keep = (frf.frequencies >= lo) & (frf.frequencies <= hi)
    if keep.sum() < 8:
        raise InputError(f"the band holds {int(keep.sum())} lines; at least 8 are needed")
    return FRF(frf.frequencies[keep], frf.values[keep], frf.responses, frf.references, frf.kind)


def identify(frf: FRF, band: tuple[float, float] | None = None, max_order: int = 40, method: str = "polylsce",
             modes: Sequence[float] | None = None, criteria: StabilityCriteria | None = None,
             real_modes: bool = False, refine: bool | None = None) -> ModalResult:
    """Identify the modes of ``frf`` in ``band`` (Hz).

    ``modes``: frequencies (Hz) to pick by hand; default: automatic selection.  The
    physical damping floor is half a line spacing over the frequency: a "mode" narrower
    than one line (a periodic disturbance) is not a mode.  ``refine`` adjusts the poles by
    nonlinear least squares; by default (None) it is done when a mode is under-resolved
    (half-power bandwidth 2 zeta f below two line spacings), where the rational fits'
    damping is biased.  With strong out-of-band modes the residual terms limit it.
    """
    if method not in METHODS:
        raise InputError(f"unknown method {method!r}; choose one of {', '.join(METHODS)}")
    data = band_of(frf, band)
    f = data.frequencies
    lo, hi = float(f[0]), float(f[-1])
    df = float(f[1] - f[0])
    estimates = METHODS[method](data, max_order)
    diagram = StabilityDiagram.build(estimates, (lo, hi), criteria,
                                     min_damping=0.5 * df / max(hi, 1e-9))
    poles = diagram.pick(modes) if modes else diagram.select()
    if poles.size == 0:
        raise InputError(f"no stable physical pole in {lo:g}-{hi:g} Hz up to order {max_order}; "
                         "raise --max-order or pick modes with --modes")
    if refine is None:
        refine = bool(np.any(2 * damping_ratio(poles) * natural_frequency_hz(poles) < 2 * df))
    if refine:
        poles = refine_poles(data, poles, real_modes)
    poles = poles[np.argsort(natural_frequency_hz(poles))]
    fit = lsfd(data, poles, real_modes)
    if not modes:
        significant = _significant(data, fit)
        if not np.all(significant) and np.any(significant):
            poles = poles[significant]
            fit = lsfd(data, poles, real_modes)
    out = []
    for r, lam in enumerate(poles):
        res = fit.residues[:, :, r]
        scaled = scale_to_unit_modal_mass(res, lam, data.responses, data.references)
        if scaled is not None:
            shape, _ = scaled
        else:
            q = int(np.argmax(np.linalg.norm(res, axis=0)))
            shape = res[:, q] / res[np.argmax(np.abs(res[:, q])), q]
        out.append(Mode(complex(lam), shape, data.responses, scaled is not None, res))
    return ModalResult(out, diagram, multivariate_mif(data), fit, data, method)
