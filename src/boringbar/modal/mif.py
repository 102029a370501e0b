"""Mode indicator functions: the multivariate MIF (report Eqs. 2.17-2.18) and the CMIF."""

from __future__ import annotations

import numpy as np
from scipy.linalg import eigh

from ..types import FRF


def multivariate_mif(frf: FRF) -> np.ndarray:
    """All Q eigenvalues per line of  Re^T Re F = lambda (Re^T Re + Im^T Im) F, ascending.

    Shape (F, Q), values in [0, 1]; a dip of the smallest towards 0 marks a mode, a dip of
    the second a repeated (or close) mode that the references also excite.
    """
    h = frf.values
    out = np.empty((h.shape[0], h.shape[2]))
    for k in range(h.shape[0]):
        re, im = h[k].real, h[k].imag
        a = re.T @ re
        b = a + im.T @ im
        scale = np.trace(b) / b.shape[0] or 1.0
        out[k] = np.clip(eigh(a / scale, b / scale + 1e-14 * np.eye(b.shape[0]), eigvals_only=True), 0.0, 1.0)
    return out


def cmif(frf: FRF) -> np.ndarray:
    """Complex MIF: the singular values of H per line, descending, shape (F, min(P, Q))."""
    return np.linalg.svd(frf.values, compute_uv=False)
