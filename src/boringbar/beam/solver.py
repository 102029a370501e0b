"""Natural frequencies and mode shapes of a multi-span bar by exact dynamic stiffness.

The bar is cut at every station (ends, supports, masses) and each span into segments
short enough that the transfer matrix loses no digits.  The global dynamic stiffness
K(w2) is assembled from the exact segment matrices (``segment.py``), the support springs
and the point masses; pinned and clamped DOFs are removed.  The Wittrick-Williams count

    J(w2) = sum of segment J0 + number of negative eigenvalues of K(w2)

is the exact number of natural frequencies below w2, so bisection on J isolates every
root (none can be missed), and each isolated root is polished by Brent's method on the
eigenvalue of K(w2) that changes sign there: a continuous, well-scaled characteristic
function.  Everything runs on the dimensionless quantities of ``segment.py``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm
from scipy.optimize import brentq

from ..errors import InputError
from .model import BeamModel, Direction
from .segment import (
    MAX_SEGMENT_EXPONENT,
    ScaledSection,
    clamped_count,
    segment_dsm,
    spectral_radius,
    state_matrix,
    transfer_matrix,
)
from .theory import Theory, scaled_section

_EPS = np.finfo(float).eps


@dataclass(frozen=True)
class BeamModes:
    """Natural modes of one bending plane.

    Attributes
    ----------
    direction : str
        "y" (uses Ix) or "x" (uses Iy).
    theory : str
        "euler-bernoulli" or "timoshenko".
    frequencies_hz : ndarray, shape (n_modes,)
        Natural frequencies in Hz, ascending; rigid-body modes appear as 0.
    z : ndarray or None, shape (n_points,)
        Stations of the sampled shapes in m.
    shapes : ndarray or None, shape (n_modes, n_points)
        Transverse deflection of each mode, normalised to max |u| = 1 (largest entry +1).
    """

    direction: str
    theory: str
    frequencies_hz: np.ndarray
    z: np.ndarray | None = None
    shapes: np.ndarray | None = None


class DynamicStiffnessSolver:
    """Exact modes of a :class:`BeamModel` in one bending plane.

    Parameters
    ----------
    model : BeamModel
        The bar, its supports and point masses.
    direction : {"y", "x"}
        Bending plane.
    theory : {"euler-bernoulli", "timoshenko"}
        Beam theory.
    kappa : float or str
        Shear coefficient for Timoshenko theory (number, or "cowper-circle" /
        "cowper-rectangle").
    """

    def __init__(
        self,
        model: BeamModel,
        direction: Direction = "y",
        theory: Theory = "euler-bernoulli",
        kappa: float | str = "cowper-circle",
    ) -> None:
        bar = model.bar
        self.model = model
        self.direction = direction
        self.theory = theory
        self.section: ScaledSection = scaled_section(bar, direction, theory, kappa)
        length = bar.length
        ei = bar.bending_stiffness(direction)
        rho_a = bar.mass_per_length
        self._omega2_per_w2 = bar.omega2_per_w2(direction)
        self._stations = np.array(model.stations()) / length
        n = len(self._stations)
        self._fixed = np.zeros((n, 2), dtype=bool)      # constrained [v, psi] per station
        self._spring = np.zeros((n, 2))                  # scaled [kT, kR]
        self._inertia = np.zeros((n, 2))                 # scaled [m, J]
        index = {z: i for i, z in enumerate(model.stations())}
        for s in model.supports:
            i = index[s.z]
            if s.kind == "clamped":
                self._fixed[i] = True
            elif s.kind == "pinned":
                self._fixed[i, 0] = True
            else:
                self._spring[i] += (s.kT * length**3 / ei, s.kR * length / ei)
        for m in model.masses:
            i = index[m.z]
            self._inertia[i] += (m.mass / (rho_a * length), m.rotary_inertia / (rho_a * length**3))
        self._mesh_w2 = -1.0
        self._build_mesh(1.0)
        self._rigid = self._count_rigid_modes()

    # ------------------------------------------------------------------ assembly
    def _build_mesh(self, w2_max: float) -> None:
        """Cut each span into equal segments valid (no lost digits) up to w2_max."""
        radius = spectral_radius(w2_max, self.section)
        spans = np.diff(self._stations)
        self._pieces = np.maximum(1, np.ceil(spans * radius / MAX_SEGMENT_EXPONENT)).astype(int)
        self._piece_length = spans / self._pieces
        # global node list: station nodes plus interior nodes of each span
        node_station = []
        for i, p in enumerate(self._pieces):
            node_station.append(i)
            node_station.extend([-1] * (p - 1))
        node_station.append(len(self._stations) - 1)
        fixed = np.zeros((len(node_station), 2), dtype=bool)
        for node, st in enumerate(node_station):
            if st >= 0:
                fixed[node] = self._fixed[st]
        self._node_station = np.array(node_station)
        self._dof_of = -np.ones((len(node_station), 2), dtype=int)
        free = ~fixed
        self._dof_of[free] = np.arange(int(free.sum()))
        self._n_dof = n = int(free.sum())
        # scatter plan: entry (a, b) of piece p's 4x4 matrix (taken from its span's DSM)
        # adds into K[dof_a, dof_b]; constrained DOFs are dropped
        flat, src = [], []
        node = 0
        for span, pieces in enumerate(self._pieces):
            for _ in range(pieces):
                dofs = np.concatenate([self._dof_of[node], self._dof_of[node + 1]])
                a, b = np.meshgrid(np.arange(4), np.arange(4), indexing="ij")
                keep = (dofs[a] >= 0) & (dofs[b] >= 0)
                flat.append(dofs[a[keep]] * n + dofs[b[keep]])
                src.append(span * 16 + a[keep] * 4 + b[keep])
                node += 1
        self._scatter_flat = np.concatenate(flat) if flat else np.zeros(0, dtype=int)
        self._scatter_src = np.concatenate(src) if src else np.zeros(0, dtype=int)
        # springs and point masses on the diagonal
        nodes = np.flatnonzero(self._node_station >= 0)
        stations = self._node_station[nodes]
        dofs = self._dof_of[nodes]
        keep = dofs >= 0
        self._diag_dof = dofs[keep]
        self._diag_spring = self._spring[stations][keep]
        self._diag_inertia = self._inertia[stations][keep]
        self._mesh_w2 = w2_max

    def stiffness(self, w2: float) -> np.ndarray:
        """Scaled global dynamic stiffness K(w2) over the free DOFs."""
        n = self._n_dof
        dsm = np.stack([segment_dsm(w2, length, self.section) for length in self._piece_length])
        k = np.bincount(self._scatter_flat, dsm.reshape(-1)[self._scatter_src], minlength=n * n).reshape(n, n)
        k[self._diag_dof, self._diag_dof] += self._diag_spring - w2 * self._diag_inertia
        return k

    def _clamped_total(self, w2: float) -> int:
        return int(
            sum(p * clamped_count(w2, length, self.section) for p, length in zip(self._pieces, self._piece_length))
        )

    def _count_rigid_modes(self) -> int:
        if self._n_dof == 0:
            return 0
        # zero eigenvalues of the static stiffness, judged against the bar's own
        # stiffness scale (springs may be many orders stiffer than the bar)
        eig = np.linalg.eigvalsh(self.stiffness(0.0))
        scale = max(
            float(np.max(np.abs(np.linalg.eigvalsh(segment_dsm(0.0, length, self.section)))))
            for length in self._piece_length
        )
        return int(np.sum(np.abs(eig) < 1e-10 * scale))

    def count(self, w2: float) -> int:
        """Wittrick-Williams count: natural frequencies strictly below scaled w2."""
        if w2 <= 0.0:
            return 0
        if w2 > self._mesh_w2:
            self._build_mesh(w2)
        if not self._n_dof:
            return self._clamped_total(w2)
        k = self.stiffness(w2)
        n_neg = int(np.sum(np.linalg.eigvalsh(_congruent(k, _jacobi(k))) < 0.0))
        return self._clamped_total(w2) + n_neg

    # ------------------------------------------------------------------ frequency scale
    def to_hz(self, w2: float) -> float:
        """Natural frequency in Hz of the scaled parameter w2."""
        return math.sqrt(max(w2, 0.0) * self._omega2_per_w2) / (2.0 * math.pi)

    def to_w2(self, frequency_hz: float) -> float:
        """Scaled parameter w2 of a frequency in Hz."""
        return (2.0 * math.pi * frequency_hz) ** 2 / self._omega2_per_w2

    def count_below(self, frequency_hz: float) -> int:
        """Number of natural frequencies strictly below ``frequency_hz`` (Hz)."""
        return self.count(self.to_w2(frequency_hz))

    # ------------------------------------------------------------------ roots
    def _isolate(self, n_modes: int) -> list[tuple[float, float, int, int]]:
        """Brackets (lo, hi, J(lo), J(hi)) each holding at least one of the first roots."""
        hi = 100.0
        while self.count(hi) < n_modes:
            hi *= 4.0
            if hi > 1e30:
                raise InputError("could not bracket the requested modes: check the model's stiffness values")
        stack = [(0.0, hi, self._rigid, self.count(hi))]
        brackets = []
        while stack:
            lo, hi_, clo, chi = stack.pop()
            if clo >= n_modes or chi == clo:
                continue
            if chi - clo == 1 or hi_ - lo <= 4.0 * _EPS * hi_:
                brackets.append((lo, hi_, clo, chi))
                continue
            mid = 0.5 * (lo + hi_)
            cmid = self.count(mid)
            stack.append((mid, hi_, cmid, chi))
            stack.append((lo, mid, clo, cmid))
        return sorted(brackets)

    def _polish(self, lo: float, hi: float, clo: int) -> float:
        """The root in a bracket holding exactly one, to machine precision."""
        n_neg_lo = clo - self._clamped_total(lo) if lo > 0 else clo
        if lo == 0.0 or self._clamped_total(lo) == self._clamped_total(hi):
            # Jacobi-scaled K (a congruence: same inertia, so the same sign change) keeps
            # the crossing eigenvalue accurate beside springs decades stiffer than the bar
            d = _jacobi(self.stiffness(0.5 * (lo + hi)))

            def crossing_eigenvalue(w2: float) -> float:
                return float(np.linalg.eigvalsh(_congruent(self.stiffness(w2), d))[n_neg_lo])

            f_lo, f_hi = crossing_eigenvalue(lo), crossing_eigenvalue(hi)
            if f_lo == 0.0:
                return lo
            if f_hi == 0.0:
                return hi
            if f_lo > 0.0 > f_hi:
                return brentq(crossing_eigenvalue, lo, hi, xtol=1e-300, rtol=4.0 * _EPS, maxiter=200)
        # a segment pole inside, or a bracket split out of a (numerically) double root:
        # bisection on the count itself, slower but unconditionally right
        while hi - lo > 4.0 * _EPS * hi:
            mid = 0.5 * (lo + hi)
            if self.count(mid) > clo:
                hi = mid
            else:
                lo = mid
        return 0.5 * (lo + hi)

    def roots(self, n_modes: int) -> np.ndarray:
        """The first ``n_modes`` scaled roots w2, ascending (rigid-body modes are 0)."""
        if n_modes < 1:
            raise InputError(f"number of modes must be at least 1, got {n_modes}")
        out = [0.0] * min(self._rigid, n_modes)
        for lo, hi, clo, chi in self._isolate(n_modes):
            root = self._polish(lo, hi, clo) if chi - clo == 1 else 0.5 * (lo + hi)
            out.extend([root] * min(chi - clo, n_modes - len(out)))
        return np.array(out[:n_modes])

    # ------------------------------------------------------------------ shapes
    def _nodal_vectors(self, w2: float, multiplicity: int) -> np.ndarray:
        """Null vectors of K(w2) as full nodal [v, psi] arrays, shape (m, n_nodes, 2)."""
        n_nodes = len(self._node_station)
        if self._n_dof == 0:
            return np.zeros((multiplicity, n_nodes, 2))
        k = self.stiffness(w2)
        d = _jacobi(k)
        vals, vecs = np.linalg.eigh(_congruent(k, d))
        vecs = vecs * d[:, None]  # null vectors of D K D map back as x = D y
        order = np.argsort(np.abs(vals))[:multiplicity]
        out = np.zeros((multiplicity, n_nodes, 2))
        free = self._dof_of >= 0
        for k, j in enumerate(order):
            out[k][free] = vecs[self._dof_of[free], j]
        return out

    def sample_shape(self, w2: float, nodal: np.ndarray, z: np.ndarray) -> np.ndarray:
        """Deflection at scaled stations z from nodal [v, psi] of a mode at w2."""
        a = state_matrix(w2, self.section)
        starts = np.concatenate(
            [[0.0], np.cumsum(np.repeat(self._piece_length, self._pieces))]
        )
        lengths = np.repeat(self._piece_length, self._pieces)
        piece = np.clip(np.searchsorted(starts, z, side="right") - 1, 0, len(lengths) - 1)
        u = np.empty_like(z)
        cache: dict[float, np.ndarray] = {}
        for p in np.unique(piece):
            length = lengths[p]
            if length not in cache:
                cache[length] = transfer_matrix(w2, length, self.section)
            t = cache[length]
            d0, dl = nodal[p], nodal[p + 1]
            f0 = np.linalg.solve(t[:2, 2:], dl - t[:2, :2] @ d0)
            y0 = np.concatenate([d0, f0])
            for i in np.flatnonzero(piece == p):
                u[i] = (expm(a * (z[i] - starts[p])) @ y0)[0]
        return u

    def modes(self, n_modes: int, shape_points: int | None = None) -> BeamModes:
        """The first ``n_modes`` modes, with shapes on ``shape_points`` stations if given."""
        w2 = self.roots(n_modes)
        freqs = np.array([self.to_hz(x) for x in w2])
        if not shape_points:
            return BeamModes(self.direction, self.theory, freqs)
        if shape_points < 2:
            raise InputError(f"shape points must be at least 2, got {shape_points}")
        z = np.linspace(0.0, 1.0, int(shape_points))
        shapes = np.empty((len(w2), len(z)))
        k = 0
        while k < len(w2):
            # roots equal to ~1e-10 form one eigenspace: take that many null vectors
            mult = int(np.sum(np.abs(w2[k:] - w2[k]) <= 1e-10 * max(w2[k], 1e-300)))
            vectors = self._nodal_vectors(w2[k], mult)
            for vec in vectors:
                shapes[k] = _normalise(self.sample_shape(w2[k], vec, z))
                k += 1
        return BeamModes(self.direction, self.theory, freqs, z * self.model.bar.length, shapes)


def _jacobi(k: np.ndarray) -> np.ndarray:
    """Diagonal scaling 1/sqrt(|K_ii|), floored where a diagonal entry is near zero."""
    diag = np.abs(np.diag(k))
    floor = 1e-12 * max(1.0, float(np.max(diag))) if diag.size else 1.0
    return 1.0 / np.sqrt(np.maximum(diag, max(floor, 1.0)))


def _congruent(k: np.ndarray, d: np.ndarray) -> np.ndarray:
    """D K D for the diagonal D = diag(d)."""
    return k * np.outer(d, d)


def _normalise(u: np.ndarray) -> np.ndarray:
    peak = u[np.argmax(np.abs(u))]
    if peak == 0.0:
        raise InputError("mode shape is identically zero")
    return u / peak


def natural_modes(
    model: BeamModel,
    direction: Direction = "y",
    n_modes: int = 3,
    theory: Theory = "euler-bernoulli",
    kappa: float | str = "cowper-circle",
    shape_points: int | None = None,
) -> BeamModes:
    """The first natural modes of ``model`` bending in ``direction``.

    Examples
    --------
    >>> from boringbar.presets import beam_preset
    >>> m = natural_modes(beam_preset("fixed-free"), "y", 3)
    >>> [round(f, 2) for f in m.frequencies_hz]
    [698.35, 4376.42, 12254.02]
    """
    return DynamicStiffnessSolver(model, direction, theory, kappa).modes(n_modes, shape_points)
