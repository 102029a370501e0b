"""Benchmark: the full stability diagram (orders 1-60) for 60 responses x 3 references x 5000 lines.

Bar: <= 1 s for the polyreference estimators here.  The peer, sdypy-EMA (PyPI), runs its
single-reference LSCF (orders up to 60) on the same FRFs (reference 1) in the same
process: the ratio peer / ours is printed, and its poles, picked nearest ours, are
compared (bar: 0.01 % where both find them).
"""

from __future__ import annotations

import contextlib
import io
import time
import warnings

import numpy as np

from _timing import check, run

from boringbar.modal.lsce import polylsce
from boringbar.modal.lscf import plscf
from boringbar.modal.poles import natural_frequency_hz, pole, synthesize
from boringbar.modal.stability import StabilityDiagram
from boringbar.types import FRF, Dof


def case(seed: int = 0) -> tuple[FRF, np.ndarray]:
    rng = np.random.default_rng(seed)
    freqs = np.linspace(150, 2300, 12) * (1 + 0.01 * rng.standard_normal(12))
    zetas = rng.uniform(0.005, 0.02, 12)
    lam = pole(freqs, zetas)
    res = np.einsum("pr,qr->pqr", rng.standard_normal((60, 12)), rng.standard_normal((3, 12))) / (2j * lam.imag)
    f = np.linspace(0.5, 2500.0, 5000)
    h = synthesize(f, lam, res, "accelerance")
    h += 0.002 * np.sqrt(np.mean(np.abs(h) ** 2)) * rng.standard_normal(h.shape)
    return FRF(f, h, tuple(Dof(i + 1, 3) for i in range(60)), tuple(Dof(i + 1, 3) for i in range(3)),
               "accelerance"), np.sort(freqs)


def best_of(fn, repeats=3):
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def main() -> None:
    frf, truth = case()
    band = (frf.frequencies[0], frf.frequencies[-1])
    results = {}
    for name, estimator in (("polylsce", polylsce), ("plscf", plscf)):
        t, poles = best_of(lambda: StabilityDiagram.build(estimator(frf, 60), band).select())
        f = np.sort(natural_frequency_hz(poles))
        err = max(np.min(np.abs(f - t0)) / t0 for t0 in truth)
        results[name] = (t, f)
        print(f"{name}: stability diagram 60 x 3 x 5000 lines, orders 1-60: {t:.2f} s; "
              f"{f.size} modes, worst frequency error {err:.1e}")
        check(f"{name} stability diagram, s", t, 1.0, False)
    try:
        from sdypy import EMA
    except ImportError:
        print("sdypy-EMA not installed: peer comparison skipped")
        return
    with warnings.catch_warnings(), contextlib.redirect_stderr(io.StringIO()):  # the peer's progress bars
        warnings.simplefilter("ignore")
        model = EMA.Model(frf=frf.values[:, :, 0].T, freq=frf.frequencies, lower=band[0], upper=band[1],
                          pol_order_high=60, frf_form="accelerance")
        t_peer, _ = best_of(lambda: model.get_poles(method="lscf", show_progress=False), repeats=1)
        model.select_closest_poles(list(results["polylsce"][1]), f_window=20)
    peer_f = np.sort(np.asarray(model.nat_freq, dtype=float))
    ours = results["polylsce"][1]
    pairs = [(a, peer_f[np.argmin(np.abs(peer_f - a))]) for a in ours]
    dev = max(abs(a - b) / a for a, b in pairs)
    print(f"sdypy-EMA LSCF (single reference, orders up to 60): {t_peer:.2f} s -> ratio peer/ours "
          f"{t_peer / results['polylsce'][0]:.1f} (PolyLSCE) and {t_peer / results['plscf'][0]:.1f} (p-LSCF)")
    check(f"poles, ours vs sdypy-EMA on {len(pairs)} modes: largest relative deviation", dev, 1e-4, False)


if __name__ == "__main__":
    run(main)
