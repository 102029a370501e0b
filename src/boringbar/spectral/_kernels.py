"""Compiled inner loop of the spectral engine (numba); checked against a plain version in tests."""

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def accumulate_spectra(z, n_ref, gxx, gyx, gyy):  # pragma: no cover - compiled
    """Add the block spectra z (blocks, channels, freq) into the running sums.

    The first ``n_ref`` channels are references x, the rest responses y:
    gxx[q, r, f] += x_q conj(x_r), gyx[p, q, f] += y_p conj(x_q), gyy[p, f] += |y_p|^2.
    """
    n_blocks, n_channels, n_freq = z.shape
    n_resp = n_channels - n_ref
    for b in range(n_blocks):
        for q in range(n_ref):
            for r in range(n_ref):
                for f in range(n_freq):
                    gxx[q, r, f] += z[b, q, f] * z[b, r, f].conjugate()
            for p in range(n_resp):
                for f in range(n_freq):
                    gyx[p, q, f] += z[b, n_ref + p, f] * z[b, q, f].conjugate()
        for p in range(n_resp):
            for f in range(n_freq):
                v = z[b, n_ref + p, f]
                gyy[p, f] += v.real * v.real + v.imag * v.imag


def accumulate_spectra_reference(z: np.ndarray, n_ref: int, gxx, gyx, gyy) -> None:
    """The same sums with numpy, for tests."""
    x, y = z[:, :n_ref], z[:, n_ref:]
    gxx += np.einsum("bqf,brf->qrf", x, x.conj())
    gyx += np.einsum("bpf,bqf->pqf", y, x.conj())
    gyy += np.sum(y.real**2 + y.imag**2, axis=0)
