"""Finite-element cross-check: two-node beam elements, Euler-Bernoulli or Timoshenko.

The element is the "interdependent interpolation" element: its shape functions are the
exact static solution of the Timoshenko beam (v cubic, psi quadratic), so with zero shear
flexibility it is the Hermite cubic Euler-Bernoulli element, and it does not lock.  Mass is
consistent (translation and rotary inertia).  All matrices are in the dimensionless
units of ``segment.py``; element matrices are built on a unit element and scaled to each
element length, and the eigenproblem is solved for the *largest* eigenvalues mu of
(M, K + sigma M), mu = 1 / (w2 + sigma), so the lowest frequencies keep their relative
accuracy however fine the mesh (the plain (K, M) problem loses digits as N^4).
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import eigh

from ..errors import InputError
from .model import BeamModel, Direction
from .segment import ScaledSection
from .solver import BeamModes, _normalise
from .theory import Theory, scaled_section

_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(5)
_GAUSS_X = 0.5 * (_GAUSS_X + 1.0)
_GAUSS_W = 0.5 * _GAUSS_W


def unit_element(shear: float, rotary: float) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness and mass of a unit-length element, DOFs [v0, psi0, v1, psi1].

    ``shear`` and ``rotary`` are the section parameters relative to the element length.
    """
    # v = a0 + b1 x + b2 x^2/2 + b3 (x^3/3 - 2 s x),  psi = b1 + b2 x + b3 x^2
    s = shear
    g_mat = np.array(
        [
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [1.0, 1.0, 0.5, 1.0 / 3.0 - 2.0 * s],
            [0.0, 1.0, 1.0, 1.0],
        ]
    )
    g_inv = np.linalg.inv(g_mat)
    k_c = np.zeros((4, 4))
    k_c[2:, 2:] = [[1.0, 1.0], [1.0, 4.0 / 3.0]]  # bending: int (b2 + 2 b3 x)^2
    k_c[3, 3] += 4.0 * s                           # shear: (v' - psi)^2 / s = 4 s b3^2
    m_c = np.zeros((4, 4))
    for x, w in zip(_GAUSS_X, _GAUSS_W):
        nv = np.array([1.0, x, 0.5 * x * x, x**3 / 3.0 - 2.0 * s * x])
        npsi = np.array([0.0, 1.0, x, x * x])
        m_c += w * (np.outer(nv, nv) + rotary * np.outer(npsi, npsi))
    return g_inv.T @ k_c @ g_inv, g_inv.T @ m_c @ g_inv


def element_matrices(length: float, sec: ScaledSection) -> tuple[np.ndarray, np.ndarray]:
    """Scaled stiffness and mass of an element of scaled ``length``."""
    k1, m1 = unit_element(sec.shear / length**2, sec.rotary / length**2)
    t = np.array([1.0 / length, 1.0, 1.0 / length, 1.0])
    k = k1 * np.outer(t, t) / length
    s = np.array([1.0, length, 1.0, length])
    m = m1 * np.outer(s, s) * length
    return k, m


class FiniteElementModel:
    """FE discretisation of a :class:`BeamModel` in one bending plane.

    Parameters
    ----------
    model, direction, theory, kappa
        As for :class:`~boringbar.beam.solver.DynamicStiffnessSolver`.
    n_elements : int
        Approximate total number of elements, spread over the spans by length
        (at least one per span).
    """

    def __init__(
        self,
        model: BeamModel,
        direction: Direction = "y",
        theory: Theory = "euler-bernoulli",
        kappa: float | str = "cowper-circle",
        n_elements: int = 100,
    ) -> None:
        if n_elements < 1:
            raise InputError(f"n_elements must be at least 1, got {n_elements}")
        bar = model.bar
        self.model = model
        self.direction = direction
        self.theory = theory
        self.section = scaled_section(bar, direction, theory, kappa)
        length = bar.length
        ei = bar.youngs_modulus * bar.second_moment(direction)
        rho_a = bar.density * bar.area
        self._omega2_per_w2 = ei / (rho_a * length**4)
        stations = np.array(model.stations()) / length
        spans = np.diff(stations)
        per_span = np.maximum(1, np.round(spans * n_elements).astype(int))
        z = [0.0]
        for a, span, n in zip(stations[:-1], spans, per_span):
            z.extend(a + span * np.arange(1, n + 1) / n)
        z = np.array(z)
        z[np.searchsorted(z, stations[-1] - 1e-12):] = stations[-1]
        self.z = z
        n_nodes = len(z)
        k = np.zeros((2 * n_nodes, 2 * n_nodes))
        m = np.zeros_like(k)
        for e in range(n_nodes - 1):
            ke, me = element_matrices(z[e + 1] - z[e], self.section)
            sl = slice(2 * e, 2 * e + 4)
            k[sl, sl] += ke
            m[sl, sl] += me
        node_of = {float(s): int(np.argmin(np.abs(z - s))) for s in stations}
        fixed = np.zeros(2 * n_nodes, dtype=bool)
        for sup in model.supports:
            node = node_of[float(sup.z / length)]
            if sup.kind == "clamped":
                fixed[2 * node : 2 * node + 2] = True
            elif sup.kind == "pinned":
                fixed[2 * node] = True
            else:
                k[2 * node, 2 * node] += sup.kT * length**3 / ei
                k[2 * node + 1, 2 * node + 1] += sup.kR * length / ei
        for pm in model.masses:
            node = node_of[float(pm.z / length)]
            m[2 * node, 2 * node] += pm.mass / (rho_a * length)
            m[2 * node + 1, 2 * node + 1] += pm.rotary_inertia / (rho_a * length**3)
        self._free = np.flatnonzero(~fixed)
        self.stiffness = k[np.ix_(self._free, self._free)]
        self.mass = m[np.ix_(self._free, self._free)]

    def roots(self, n_modes: int) -> tuple[np.ndarray, np.ndarray]:
        """The lowest ``n_modes`` scaled eigenvalues w2 and their eigenvectors (free DOFs)."""
        n = self.stiffness.shape[0]
        if not 1 <= n_modes <= n:
            raise InputError(f"number of modes must lie in 1..{n} for this mesh, got {n_modes}")
        sigma = 1.0
        mu, vec = eigh(self.mass, self.stiffness + sigma * self.mass, subset_by_index=[n - n_modes, n - 1])
        w2 = 1.0 / mu[::-1] - sigma
        return np.maximum(w2, 0.0), vec[:, ::-1]

    def modes(self, n_modes: int) -> BeamModes:
        """Frequencies in Hz and nodal deflection shapes (normalised to max |u| = 1)."""
        w2, vec = self.roots(n_modes)
        freqs = np.sqrt(w2 * self._omega2_per_w2) / (2.0 * np.pi)
        full = np.zeros((2 * len(self.z), n_modes))
        full[self._free] = vec
        shapes = np.array([_normalise(full[0::2, j]) for j in range(n_modes)])
        return BeamModes(self.direction, self.theory, freqs, self.z * self.model.bar.length, shapes)
