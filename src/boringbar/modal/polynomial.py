"""Matrix polynomials shared by the estimators."""

from __future__ import annotations

import numpy as np


def left_null_vectors(coefficients: np.ndarray, roots: np.ndarray, wanted: np.ndarray) -> np.ndarray:
    """u with u^T sum_r C_r x^r = 0 at each wanted root x (others NaN); coefficients (n+1, Q, Q)."""
    q = coefficients.shape[1]
    out = np.full((q, roots.size), np.nan, dtype=complex)
    idx = np.flatnonzero(wanted & np.isfinite(roots))
    if idx.size:
        x = roots[idx]
        # Horner: M(x) = (...(C_n x + C_{n-1}) x + ...) + C_0, for all roots at once
        m = np.broadcast_to(coefficients[-1].astype(complex), (idx.size, q, q)).copy()
        for c in coefficients[-2::-1]:
            m = m * x[:, None, None] + c
        _, _, vh = np.linalg.svd(np.swapaxes(m, 1, 2))
        out[:, idx] = vh[:, -1, :].conj().T
    return out
