"""Figures in the report's style (matplotlib, files only: the Agg backend)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..types import FRF, Dof  # noqa: E402


def save_figure(fig, path: str | Path) -> Path:
    """Write ``fig`` as PNG (atomically; an existing figure of that name is replaced)."""
    from ..io.atomic import write_atomic

    path = Path(path)
    fig.tight_layout()
    write_atomic(path, lambda fh: fig.savefig(fh, format="png", dpi=120), overwrite=True)
    plt.close(fig)
    return path


def driving_points(frf: FRF) -> list[tuple[int, int]]:
    """(response index, reference index) pairs measured at the reference's node and axis."""
    pairs = []
    for q, ref in enumerate(frf.references):
        for p, rsp in enumerate(frf.responses):
            if rsp.node == ref.node and abs(rsp.direction) == abs(ref.direction):
                pairs.append((p, q))
                break
    return pairs


def plot_driving_points(frf: FRF, path: str | Path, band: tuple[float, float] | None = None,
                        title: str = "") -> Path:
    """Driving-point FRFs in dB (Fig. 3.3 style): 20 log10 |H| re 1 (m/s^2)/N for accelerance."""
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    f = frf.frequencies
    keep = np.ones(f.size, bool) if band is None else (f >= band[0]) & (f <= band[1])
    pairs = driving_points(frf) or [(0, q) for q in range(len(frf.references))]
    styles = ["-", "--", "-.", ":"]
    for k, (p, q) in enumerate(pairs):
        h = np.abs(frf.values[keep, p, q])
        ax.plot(f[keep], 20 * np.log10(np.maximum(h, 1e-300)), styles[k % 4], lw=1.2,
                label=f"{frf.responses[p].label} / {frf.references[q].label}")
    unit = {"accelerance": "(m/s²)/N", "mobility": "(m/s)/N", "receptance": "m/N"}.get(frf.kind, "EU")
    ax.set_xlabel("Frequency [Hz]")
    ax.set_ylabel(f"{frf.kind.capitalize() if frf.kind != 'general' else 'FRF'} [dB rel 1 {unit}]")
    ax.grid(True, alpha=0.4)
    ax.legend(title="driving point (response / reference)")
    ax.set_xlim(f[keep][0], f[keep][-1])
    if title:
        ax.set_title(title)
    return save_figure(fig, path)


def plot_multiple_coherence(frequencies: np.ndarray, coherence: np.ndarray, responses: Sequence[Dof],
                            path: str | Path, band: tuple[float, float] | None = None, title: str = "") -> Path:
    """Multiple coherence of every response (Fig. 3.17 style)."""
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    f = frequencies
    keep = np.ones(f.size, bool) if band is None else (f >= band[0]) & (f <= band[1])
    for p, dof in enumerate(responses):
        ax.plot(f[keep], coherence[keep, p], lw=0.8, label=dof.label)
    lo = float(np.nanmin(coherence[keep])) if np.any(keep) else 0.0
    ax.set_ylim(max(0.0, lo - 0.05 * (1 - lo)), 1.0 + 0.05 * (1 - lo) + 1e-6)
    ax.set_xlim(f[keep][0], f[keep][-1])
    ax.set_xlabel("Frequency [Hz]")
    ax.set_ylabel("Multiple coherence γ²(y:x)")
    ax.grid(True, alpha=0.4)
    if len(responses) <= 16:
        ax.legend(ncol=4, fontsize=7)
    if title:
        ax.set_title(title)
    return save_figure(fig, path)
