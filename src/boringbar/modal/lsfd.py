"""Residues by least squares in the frequency domain (LSFD), and pole refinement.

For given poles, every FRF p/q is fitted with

    H_pq = (jw)^n [ sum_r (A_pqr / (jw - l_r) + conj(A_pqr) / (jw - conj(l_r)))
                    + LR_pq / (jw)^2 + UR_pq + (higher terms of both series) ]

(n = 0, 1, 2 for receptance, mobility, accelerance; LR and UR the lower and upper
residuals, real; 1/(jw)^3, 1/(jw)^4, jw and (jw)^2 terms carry the damping and curvature
of modes outside the band).  The unknowns are real (Re A, Im A, LR, UR), the same basis serves all
P x Q functions, so one least-squares solve fits them all.  Real (normal) modes restrict
A to be imaginary.  ``refine_poles`` then adjusts the poles themselves by nonlinear least
squares on the same model (variable projection: residues eliminated), which makes the
estimate exact for noise-free data and maximum-likelihood-like for white noise.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from ..errors import InputError
from ..types import FRF

_POWER = {"receptance": 0, "mobility": 1, "accelerance": 2}


@dataclass(frozen=True)
class LsfdResult:
    """Receptance residues (P, Q, R), residuals (P, Q) and the fit."""

    poles: np.ndarray
    residues: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    fitted: np.ndarray     # (F, P, Q) in the FRF's own kind
    relative_error: float  # ||H - fit|| / ||H||


def _basis(frequencies: np.ndarray, poles: np.ndarray, kind: str, real_modes: bool, residuals: bool) -> np.ndarray:
    jw = 2j * np.pi * frequencies
    b1 = 1.0 / (jw[:, None] - poles[None, :])
    b2 = 1.0 / (jw[:, None] - np.conj(poles)[None, :])
    cols = [] if real_modes else [b1 + b2]
    cols.append(1j * (b1 - b2))
    if residuals:
        # out-of-band modes: below the band they act as mass lines (1/(jw)^2 and, damped, the
        # next terms of their Laurent series 1/(jw)^3, 1/(jw)^4), above as springs (1, jw, (jw)^2)
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = np.where(jw == 0, 0.0, 1.0 / np.where(jw == 0, 1.0, jw))
        cols += [(inv**2)[:, None], np.ones((jw.size, 1)), (inv**3)[:, None], (inv**4)[:, None], jw[:, None],
                 (jw**2)[:, None]]
    basis = np.hstack(cols)
    return basis * (jw ** _POWER.get(kind, 0))[:, None]


def _solve(frf: FRF, poles: np.ndarray, real_modes: bool, residuals: bool):
    kind = frf.kind if frf.kind in _POWER else "receptance"
    phi = _basis(frf.frequencies, poles, kind, real_modes, residuals)
    keep = np.all(np.isfinite(phi), axis=1)
    phi = phi[keep]
    h = frf.values[keep].reshape(int(keep.sum()), -1)
    a = np.vstack([phi.real, phi.imag])
    b = np.vstack([h.real, h.imag])
    scale = np.linalg.norm(a, axis=0)
    scale[scale == 0] = 1.0
    coef, *_ = np.linalg.lstsq(a / scale, b, rcond=None)
    coef /= scale[:, None]
    return coef, phi, keep, h


def lsfd(frf: FRF, poles: np.ndarray, real_modes: bool = False, residuals: bool = True) -> LsfdResult:
    """Residues of every FRF for the given poles (rad/s, positive imaginary parts)."""
    poles = np.asarray(poles, dtype=complex)
    if poles.size == 0:
        raise InputError("LSFD needs at least one pole")
    if np.any(poles.imag <= 0):
        raise InputError("LSFD poles must have positive imaginary parts (one per conjugate pair)")
    coef, phi, keep, h = _solve(frf, poles, real_modes, residuals)
    r = poles.size
    p_count, q_count = frf.values.shape[1:]
    if real_modes:
        a = 1j * coef[:r]
        rest = coef[r:]
    else:
        a = coef[:r] + 1j * coef[r : 2 * r]
        rest = coef[2 * r :]
    lower = rest[0].reshape(p_count, q_count) if residuals else np.zeros((p_count, q_count))
    upper = rest[1].reshape(p_count, q_count) if residuals else np.zeros((p_count, q_count))
    # (rest[2:]: the higher residual terms, part of ``fitted``)
    fitted = np.full(frf.values.shape, np.nan, dtype=complex)
    fitted[keep] = (phi @ coef).reshape(-1, p_count, q_count)
    err = np.linalg.norm((h - phi @ coef)) / np.linalg.norm(h)
    return LsfdResult(poles, a.T.reshape(p_count, q_count, r), lower, upper, fitted, float(err))


def refine_poles(frf: FRF, poles: np.ndarray, real_modes: bool = False, residuals: bool = True) -> np.ndarray:
    """Poles adjusted to minimise the LSFD misfit over all FRFs (variable projection)."""
    poles = np.asarray(poles, dtype=complex)
    wn = np.abs(poles)

    def pack(lam):
        return np.concatenate([lam.real / wn, lam.imag / wn])

    def unpack(x):
        return (x[: poles.size] + 1j * x[poles.size :]) * wn

    def residual(x):
        coef, phi, _, h = _solve(frf, unpack(x), real_modes, residuals)
        e = h - phi @ coef
        return np.concatenate([e.real.ravel(), e.imag.ravel()]) / np.linalg.norm(h)

    sol = least_squares(residual, pack(poles), method="lm", x_scale="jac", xtol=1e-14, ftol=1e-14, gtol=1e-14,
                        max_nfev=200 * (2 * poles.size + 1))
    refined = unpack(sol.x)
    refined = np.where(refined.imag > 0, refined, np.conj(refined))
    return refined
