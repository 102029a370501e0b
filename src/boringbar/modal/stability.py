"""Stability diagram: poles across model orders, the usual criteria, and pole selection."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from .mac import mac
from .poles import damping_ratio, natural_frequency_hz


@dataclass(frozen=True)
class OrderPoles:
    """The poles (rad/s) of one model order and their participation vectors (Q, n)."""

    order: int
    poles: np.ndarray
    participation: np.ndarray


@dataclass(frozen=True)
class StabilityCriteria:
    """Tolerances: relative frequency and damping change, participation MAC, damping range."""

    frequency: float = 0.01
    damping: float = 0.05
    vector_mac: float = 0.98
    min_damping: float = 0.0
    max_damping: float = 0.2


@dataclass
class StabilityDiagram:
    """Physical-looking poles per order, each labelled against the previous order.

    Labels: "o" new, "f" frequency stable, "d" frequency and damping stable, "v" frequency
    and vector stable, "s" all stable.
    """

    band: tuple[float, float]
    criteria: StabilityCriteria
    orders: list[int] = field(default_factory=list)
    frequencies: list[np.ndarray] = field(default_factory=list)
    dampings: list[np.ndarray] = field(default_factory=list)
    poles: list[np.ndarray] = field(default_factory=list)
    vectors: list[np.ndarray] = field(default_factory=list)
    labels: list[np.ndarray] = field(default_factory=list)

    @classmethod
    def build(cls, estimates: list[OrderPoles], band: tuple[float, float],
              criteria: StabilityCriteria | None = None, min_damping: float | None = None) -> "StabilityDiagram":
        crit = criteria or StabilityCriteria()
        diagram = cls(band, crit)
        prev = None
        for est in sorted(estimates, key=lambda e: e.order):
            lam = est.poles
            ok = np.isfinite(lam) & (np.imag(lam) > 0)
            fr = np.where(ok, natural_frequency_hz(lam), np.nan)
            zeta = np.where(ok, damping_ratio(lam), np.nan)
            lo_damp = crit.min_damping if min_damping is None else max(crit.min_damping, min_damping)
            keep = ok & (fr >= band[0]) & (fr <= band[1]) & (zeta > lo_damp) & (zeta < crit.max_damping)
            fr, zeta, lam, vec = fr[keep], zeta[keep], lam[keep], est.participation[:, keep]
            order = np.argsort(fr)
            fr, zeta, lam, vec = fr[order], zeta[order], lam[order], vec[:, order]
            labels = np.full(fr.size, "o", dtype="<U1")
            if prev is not None and prev[0].size:
                pf, pz, pv = prev
                for i in range(fr.size):
                    j = int(np.argmin(np.abs(pf - fr[i])))
                    f_ok = abs(pf[j] - fr[i]) <= crit.frequency * fr[i]
                    if not f_ok:
                        continue
                    d_ok = abs(pz[j] - zeta[i]) <= crit.damping * zeta[i]
                    near = np.flatnonzero(np.abs(pf - fr[i]) <= crit.frequency * fr[i])
                    # a repeated root (two previous poles at this frequency) has no unique
                    # participation vectors: any pair spanning the same plane is as good
                    v_ok = (vec.shape[0] < 2 or near.size >= 2
                            or float(mac(vec[:, i], pv[:, j])[0, 0]) >= crit.vector_mac)
                    labels[i] = "s" if d_ok and v_ok else ("d" if d_ok else ("v" if v_ok else "f"))
            diagram.orders.append(est.order)
            diagram.frequencies.append(fr)
            diagram.dampings.append(zeta)
            diagram.poles.append(lam)
            diagram.vectors.append(vec)
            diagram.labels.append(labels)
            prev = (fr, zeta, vec)
        return diagram

    def stable(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(order, frequency, pole) of every fully stable pole."""
        rows = [(o, f, p) for o, fr, lam, lab in zip(self.orders, self.frequencies, self.poles, self.labels)
                for f, p, lb in zip(fr, lam, lab) if lb == "s"]
        if not rows:
            return np.zeros(0, int), np.zeros(0), np.zeros(0, complex)
        o, f, p = zip(*rows)
        return np.array(o), np.array(f), np.array(p)

    def select(self, min_count: int | None = None) -> np.ndarray:
        """Physical poles by clustering stable poles across orders.

        Stable poles are sorted by frequency and split where neighbours differ by more
        than the frequency tolerance; a cluster is a mode when it holds stable poles from
        at least ``min_count`` orders (default: a third of the orders, at least 3).  Each
        mode is represented by its pole at the median frequency of the cluster.
        """
        orders, freqs, poles = self.stable()
        # a mode's half-power band must lie inside the analysis band: poles at the edges
        # (a known artefact of band-limited fits) are not modes
        half_power = damping_ratio(poles) * freqs
        inside = (freqs - self.band[0] > half_power) & (self.band[1] - freqs > half_power)
        orders, freqs, poles = orders[inside], freqs[inside], poles[inside]
        if freqs.size == 0:
            return np.zeros(0, complex)
        need = min_count if min_count is not None else max(3, len(self.orders) // 3)
        idx = np.argsort(freqs)
        orders, freqs, poles = orders[idx], freqs[idx], poles[idx]
        breaks = np.flatnonzero(np.diff(freqs) > 0.5 * self.criteria.frequency * freqs[1:]) + 1
        out = []
        for group in np.split(np.arange(freqs.size), breaks):
            group_orders = orders[group]
            if np.unique(group_orders).size < need:
                continue
            # a repeated root shows as m stable poles per order: keep m of them
            counts = np.bincount(np.unique(group_orders, return_inverse=True)[1])
            m = int(np.bincount(counts).argmax())
            med = np.median(freqs[group])
            best = None
            for o in np.unique(group_orders):
                members = group[group_orders == o]
                if members.size == m:
                    score = float(np.max(np.abs(freqs[members] - med)))
                    if best is None or score < best[0]:
                        best = (score, members)
            out.extend(poles[best[1]] if best is not None else [poles[group][int(np.argmin(np.abs(freqs[group] - med)))]])
        return np.array(out)

    def pick(self, frequencies_hz) -> np.ndarray:
        """Manual selection: for each frequency the nearest cluster of stable poles (seen in at
        least 2 orders), else the nearest single stable pole, within 2 %."""
        clusters = self.select(min_count=2)
        _, freqs, poles = self.stable()
        if freqs.size == 0:
            raise InputError("the stability diagram has no stable pole to pick")
        candidates = clusters if clusters.size else poles
        cand_f = np.abs(candidates) / (2 * np.pi)
        out = []
        for target in frequencies_hz:
            k = int(np.argmin(np.abs(cand_f - target)))
            if abs(cand_f[k] - target) > 0.02 * target:
                j = int(np.argmin(np.abs(freqs - target)))
                if abs(freqs[j] - target) > 0.02 * target:
                    raise InputError(f"no stable pole within 2 % of {target} Hz (nearest {freqs[j]:.2f} Hz)")
                out.append(poles[j])
            else:
                out.append(candidates[k])
        return np.array(out)
