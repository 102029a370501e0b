"""Normalised random errors of FRF and multiple-coherence estimates (report Eqs. 2.11-2.13).

``n`` is the number of uncorrelated averages (Welch's effective count), Q the number of
references.  Each error is one standard deviation of the estimate, relative to its value.

References hit separately (``spec.parts``): the FRF errors of each column are those of its
part, with the part's own n and Q (a part of one reference: the SISO errors over its hits,
with its ordinary coherence); the multiple coherence and its error do not exist (refused).
"""

from __future__ import annotations

import numpy as np

from .coherence import multiple_coherence
from .frf import h1
from .welch import SpectralMatrices


def _dof(spec: SpectralMatrices) -> float:
    return spec.effective_averages + 1.0 - spec.n_references


def conditioned_coherence(spec: SpectralMatrices) -> np.ndarray:
    """gamma^2_{q y . rest}: input q with the other inputs removed, against the *total* output.

    |H_pq|^2 G_qq.rest / Gyy_pp with G_qq.rest = 1 / [Gxx^-1]_qq, the coherence in the
    denominator of Eq. 2.11 (Bendat & Piersol's gamma^2_{iy.(i-1)!} for the last input);
    for one reference it is the ordinary coherence.  Shape (F, P, Q).
    """
    if spec.parts:
        return spec.per_part(conditioned_coherence)
    h = h1(spec).values
    inv_diag = np.real(np.einsum("fqq->fq", np.linalg.inv(spec.gxx)))
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.abs(h) ** 2 / (inv_diag[:, None, :] * spec.gyy[:, :, None])


def magnitude_error(spec: SpectralMatrices) -> np.ndarray:
    """eps(|H_pq|) ~ sqrt((1 - gamma^2_{p:x}) / (2 (n + 1 - Q) gamma^2_{qp.rest})), shape (F, P, Q)."""
    if spec.parts:
        return spec.per_part(magnitude_error)
    g_mult = multiple_coherence(spec)[:, :, None]
    g_cond = conditioned_coherence(spec)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.sqrt(np.clip(1.0 - g_mult, 0.0, None) / (2.0 * _dof(spec) * g_cond))


def phase_error(spec: SpectralMatrices) -> np.ndarray:
    """eps(theta_pq) ~ arcsin(eps(|H_pq|)) in rad (pi/2 where the magnitude error exceeds 1)."""
    return np.arcsin(np.clip(magnitude_error(spec), 0.0, 1.0))


def coherence_error(spec: SpectralMatrices) -> np.ndarray:
    """eps(gamma^2_{p:x}) ~ sqrt(2) (1 - gamma^2) / (|gamma| sqrt(n + 1 - Q)), shape (F, P)."""
    g = multiple_coherence(spec)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.sqrt(2.0) * np.clip(1.0 - g, 0.0, None) / (np.sqrt(g) * np.sqrt(_dof(spec)))
