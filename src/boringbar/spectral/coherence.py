"""Ordinary, multiple and partial coherence as views of the spectral matrices."""

from __future__ import annotations

import numpy as np

from .welch import SpectralMatrices


def ordinary_coherence(spec: SpectralMatrices) -> np.ndarray:
    """gamma^2_{y_p x_q} = |Gyx|^2 / (Gxx_qq Gyy_pp) (Eq. 2.3), shape (F, P, Q)."""
    gxx_diag = np.real(np.einsum("fqq->fq", spec.gxx))
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.abs(spec.gyx) ** 2 / (spec.gyy[:, :, None] * gxx_diag[:, None, :])


def _augmented(spec: SpectralMatrices) -> np.ndarray:
    """Per response, the (Q+1) x (Q+1) spectral matrix of [x, y] (Eq. 2.9, output last)."""
    f, p, q = spec.gyx.shape
    s = np.empty((f, p, q + 1, q + 1), dtype=complex)
    s[:, :, :q, :q] = spec.gxx[:, None]
    s[:, :, q, :q] = spec.gyx
    s[:, :, :q, q] = np.conj(spec.gyx)
    s[:, :, q, q] = spec.gyy
    return s


def multiple_coherence(spec: SpectralMatrices) -> np.ndarray:
    """gamma^2_{y_p:x} = 1 - det[G_{yp x x}] / (Gyy_pp det[Gxx]) (Eq. 2.10), shape (F, P)."""
    det_aug = np.real(np.linalg.det(_augmented(spec)))   # the order of [x, y] leaves det unchanged
    det_xx = np.real(np.linalg.det(spec.gxx))
    with np.errstate(divide="ignore", invalid="ignore"):
        return 1.0 - det_aug / (spec.gyy * det_xx[:, None])


def partial_coherence(spec: SpectralMatrices) -> np.ndarray:
    """gamma^2_{y_p x_q . rest}: y_p and x_q with the other inputs removed, shape (F, P, Q).

    From the inverse C of the augmented matrix: |C_qy|^2 / (C_qq C_yy).
    """
    q = spec.n_references
    c = np.linalg.inv(_augmented(spec))
    c_diag = np.real(np.einsum("fpii->fpi", c))
    return np.abs(c[:, :, :q, q]) ** 2 / (c_diag[:, :, :q] * c_diag[:, :, q : q + 1])
