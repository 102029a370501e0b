"""Segment dynamic stiffness: closed form against 40-digit arithmetic and the transfer matrix."""

import mpmath
import numpy as np
import pytest

from boringbar.beam.segment import ScaledSection, euler_bernoulli_dsm, transfer_matrix_dsm

mpmath.mp.dps = 40


def dsm_reference(beta: float, length: float) -> np.ndarray:
    """The textbook Euler-Bernoulli dynamic stiffness in 40-digit arithmetic."""
    b, x = mpmath.mpf(beta), mpmath.mpf(beta) * length
    c, s, ch, sh = mpmath.cos(x), mpmath.sin(x), mpmath.cosh(x), mpmath.sinh(x)
    d = 1 - c * ch
    k11, k12, k13 = b**3 * (c * sh + s * ch) / d, b**2 * s * sh / d, -(b**3) * (sh + s) / d
    k14, k22, k24 = b**2 * (ch - c) / d, b * (s * ch - c * sh) / d, b * (sh - s) / d
    m = [[k11, k12, k13, k14], [k12, k22, -k14, k24], [k13, -k14, k11, -k12], [k14, k24, -k12, k22]]
    return np.array([[float(v) for v in row] for row in m])


@pytest.mark.parametrize("beta_l", [1e-3, 0.05, 0.3, 0.99, 1.01, 2.0, 3.7, 4.5])
@pytest.mark.parametrize("length", [0.02, 0.35, 1.0])
def test_closed_form_to_near_machine_precision(beta_l, length):
    got = euler_bernoulli_dsm(beta_l / length, length)
    ref = dsm_reference(beta_l / length, length)
    np.testing.assert_allclose(got, ref, rtol=2e-14)


@pytest.mark.parametrize("beta_l", [0.1, 1.0, 3.0])
def test_transfer_matrix_route_agrees(beta_l):
    w2 = beta_l**4
    np.testing.assert_allclose(transfer_matrix_dsm(w2, 1.0, ScaledSection()), dsm_reference(beta_l, 1.0), rtol=1e-12)
