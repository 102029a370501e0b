"""Known linear systems for spectral tests: sums of discrete modal filters with exact FRFs."""

from __future__ import annotations

import numpy as np
from scipy.signal import freqz, lfilter


class ModalFilterSystem:
    """P x Q system y_p = sum_q sum_r h_pqr * x_q, each mode an impulse-invariant 2nd-order filter.

    Mode r has natural frequency f_r (Hz), damping zeta_r and residues A[p, q, r]
    (receptance form H = sum A/(jw - lambda) + conj).  The discrete FRF is exact:
    the filters' own frequency response.
    """

    def __init__(self, fs, freqs, zetas, residues):
        self.fs = fs
        self.dt = 1.0 / fs
        wn = 2 * np.pi * np.asarray(freqs)
        z = np.asarray(zetas)
        self.poles = -z * wn + 1j * wn * np.sqrt(1 - z**2)
        self.residues = np.asarray(residues, dtype=complex)  # (P, Q, R)
        e = np.exp(self.poles * self.dt)
        self.den = [np.array([1.0, -2 * e_r.real, abs(e_r) ** 2]) for e_r in e]
        self.num = np.empty(self.residues.shape + (2,))
        for r, e_r in enumerate(e):
            a = self.residues[:, :, r]
            self.num[:, :, r, 0] = self.dt * 2 * a.real
            self.num[:, :, r, 1] = -self.dt * 2 * (a * np.conj(e_r)).real

    @property
    def shape(self):
        return self.residues.shape[:2]

    def respond(self, x: np.ndarray) -> np.ndarray:
        """Responses (P, n) to inputs x (Q, n)."""
        p_count, q_count = self.shape
        y = np.zeros((p_count, x.shape[1]))
        for p in range(p_count):
            for q in range(q_count):
                for r, den in enumerate(self.den):
                    y[p] += lfilter(self.num[p, q, r], den, x[q])
        return y

    def frf(self, frequencies: np.ndarray) -> np.ndarray:
        """Exact discrete-time FRF, shape (F, P, Q)."""
        w = 2 * np.pi * np.asarray(frequencies) / self.fs
        p_count, q_count = self.shape
        h = np.zeros((len(w), p_count, q_count), dtype=complex)
        for p in range(p_count):
            for q in range(q_count):
                for r, den in enumerate(self.den):
                    h[:, p, q] += freqz(self.num[p, q, r], den, worN=w)[1]
        return h


def two_input_system(n_responses: int = 6, fs: float = 1024.0, seed: int = 3) -> ModalFilterSystem:
    """Three modes (1-3 % damping) seen from two references by ``n_responses`` outputs."""
    rng = np.random.default_rng(seed)
    freqs = [90.0, 160.0, 300.0]
    zetas = [0.03, 0.02, 0.025]
    shapes = rng.standard_normal((n_responses, 3))
    participation = rng.standard_normal((2, 3))
    residues = np.einsum("pr,qr->pqr", shapes, participation) * (-1j) * 50.0
    return ModalFilterSystem(fs, freqs, zetas, residues)
