"""Coupled x-y bending of the bar on anisotropic clamp springs (finite elements).

Euler-Bernoulli or Timoshenko beam elements bend the bar in both planes (y with Ix, x with
Iy).  At a clamp plane the screws push along one direction and the bore holds the bar
across it, so the support is a 2 x 2 stiffness in the x-y plane,
K = R(alpha) diag(k_major, k_minor) R(alpha)^T, for translation and for rotation.  Such a
support couples the planes: the fundamental pair splits and each mode deflects along a
direction between the axes, which the isotropic models of section 3.2 cannot show (the
report's Tables 3.7-3.10).  Sensors are point masses acting in both directions.

DOFs per node: [u_x, theta_x, u_y, theta_y] (theta_x: slope du_x/dz, theta_y: du_y/dz).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import eigh

from ..beam.fe import element_matrices
from ..beam.model import Bar
from ..beam.theory import Theory, scaled_section
from ..errors import InputError
from ..types import Dof


@dataclass(frozen=True)
class AnisotropicSupport:
    """A clamp plane at z (m): translational and rotational stiffness along ``angle_deg``
    (measured from +x towards +y) and across it."""

    z: float
    k_major: float
    k_minor: float
    kr_major: float = 0.0
    kr_minor: float = 0.0
    angle_deg: float = 90.0

    def matrices(self) -> tuple[np.ndarray, np.ndarray]:
        a = np.radians(self.angle_deg)
        r = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
        kt = r @ np.diag([self.k_major, self.k_minor]) @ r.T
        kr = r @ np.diag([self.kr_major, self.kr_minor]) @ r.T
        return kt, kr


@dataclass(frozen=True)
class Sensor:
    """A point mass (kg) at z (m), with the node label used for its DOFs."""

    z: float
    mass: float
    node: int


@dataclass(frozen=True)
class XYModes:
    frequencies_hz: np.ndarray
    shapes: np.ndarray              # (n_dof_out, n_modes), real
    dofs: tuple[Dof, ...]           # +X and +Y DOFs of every sensor node
    z: np.ndarray                   # node stations (m)
    full_shapes: np.ndarray = field(repr=False, default=None)


class BarXY:
    """FE model of the bar bending in both planes on :class:`AnisotropicSupport` planes."""

    def __init__(self, bar: Bar, supports: list[AnisotropicSupport], sensors: list[Sensor] = (), *,
                 theory: Theory = "euler-bernoulli", n_elements: int = 120) -> None:
        if not supports:
            raise InputError("the x-y bar model needs at least one support")
        length = bar.length
        for item in list(supports) + list(sensors):
            if not 0.0 <= item.z <= length:
                raise InputError(f"station z={item.z} m lies outside the bar (length {length} m)")
        stations = sorted({0.0, length, *(s.z for s in supports), *(s.z for s in sensors)})
        z = [0.0]
        for a, b in zip(stations[:-1], stations[1:]):
            n = max(1, int(round((b - a) / length * n_elements)))
            z.extend(a + (b - a) * np.arange(1, n + 1) / n)
        self.z = np.array(z)
        self.bar = bar
        self.supports = list(supports)
        self.sensors = list(sensors)
        n_nodes = self.z.size
        k = np.zeros((4 * n_nodes, 4 * n_nodes))
        m = np.zeros_like(k)
        # reference scales: the y plane's EI and rho A (both planes share rho A)
        ei = bar.youngs_modulus * bar.Ix
        rho_a = bar.density * bar.area
        self._omega2_per_w2 = bar.omega2_per_w2("y")
        for plane, direction, offset in (("x", "x", 0), ("y", "y", 2)):
            sec = scaled_section(bar, direction, theory=theory)
            ratio = bar.second_moment(direction) / bar.Ix
            for e in range(n_nodes - 1):
                h = (self.z[e + 1] - self.z[e]) / length
                be, me = element_matrices(h, sec)
                dofs = np.array([4 * e + offset, 4 * e + offset + 1, 4 * e + 4 + offset, 4 * e + 5 + offset])
                k[np.ix_(dofs, dofs)] += ratio * (be.T @ be)
                m[np.ix_(dofs, dofs)] += me
        node_of = {float(s): int(np.argmin(np.abs(self.z - s))) for s in stations}
        for sup in self.supports:
            kt, kr = sup.matrices()
            i = node_of[float(sup.z)]
            t = [4 * i, 4 * i + 2]            # u_x, u_y
            r = [4 * i + 1, 4 * i + 3]        # slopes du_x/dz, du_y/dz: same rotation of axes
            k[np.ix_(t, t)] += kt * length**3 / ei
            k[np.ix_(r, r)] += kr * length / ei
        for sen in self.sensors:
            i = node_of[float(sen.z)]
            for d in (4 * i, 4 * i + 2):
                m[d, d] += sen.mass / (rho_a * length)
        self.stiffness, self.mass = k, m

    def modes(self, n_modes: int = 4) -> XYModes:
        """Lowest modes: frequencies (Hz) and real shapes at the sensor nodes (+X, +Y)."""
        sigma = 1.0
        n = self.stiffness.shape[0]
        mu, vec = eigh(self.mass, self.stiffness + sigma * self.mass, subset_by_index=[n - n_modes, n - 1])
        w2 = np.maximum(1.0 / mu[::-1] - sigma, 0.0)
        vec = vec[:, ::-1]
        freqs = np.sqrt(w2 * self._omega2_per_w2) / (2 * np.pi)
        dofs, rows = [], []
        for sen in self.sensors:
            i = int(np.argmin(np.abs(self.z - sen.z)))
            dofs += [Dof(sen.node, 1), Dof(sen.node, 2)]
            rows += [4 * i, 4 * i + 2]
        shapes = vec[rows] if rows else np.zeros((0, n_modes))
        return XYModes(freqs, shapes, tuple(dofs), self.z, vec)
