"""Modal assurance criterion (report Eq. 2.19)."""

from __future__ import annotations

import numpy as np


def mac(a: np.ndarray, b: np.ndarray | None = None) -> np.ndarray:
    """MAC between the columns of a (n, ka) and b (n, kb): |a^H b|^2 / ((a^H a)(b^H b))."""
    a = np.atleast_2d(np.asarray(a, dtype=complex).T).T if np.ndim(a) == 1 else np.asarray(a, dtype=complex)
    b = a if b is None else (np.asarray(b, dtype=complex)[:, None] if np.ndim(b) == 1 else np.asarray(b, dtype=complex))
    num = np.abs(a.conj().T @ b) ** 2
    den = np.real(np.sum(a.conj() * a, axis=0))[:, None] * np.real(np.sum(b.conj() * b, axis=0))[None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        return num / den
