"""The GIL-free eigenvalue routines of the stability diagram against numpy, and the orders
run side by side in order."""

import numpy as np
import pytest

from boringbar.modal._eigen import complex_eigvals, real_eigvals
from boringbar.modal.stability import per_order


@pytest.mark.parametrize("n", [1, 2, 7, 60, 181])
def test_eigenvalues_equal_numpys(n):
    rng = np.random.default_rng(n)
    real = rng.standard_normal((n, n))
    cplx = real + 1j * rng.standard_normal((n, n))
    for ours, a in ((real_eigvals(real), real), (complex_eigvals(cplx), cplx)):
        expected = np.sort_complex(np.linalg.eigvals(a))
        scale = max(1.0, float(np.max(np.abs(expected))))
        np.testing.assert_allclose(np.sort_complex(ours), expected, rtol=0, atol=1e-11 * scale)


def test_real_eigenvalues_of_a_companion_and_a_symmetric_matrix():
    """Roots of (s - 1)(s - 2)(s^2 + 1) from its companion matrix; a symmetric matrix's real spectrum."""
    coefficients = np.poly([1.0, 2.0, 1j, -1j]).real
    companion = np.zeros((4, 4))
    companion[1:, :3] = np.eye(3)
    companion[:, 3] = -coefficients[:0:-1]
    np.testing.assert_allclose(np.sort_complex(real_eigvals(companion)), np.sort_complex([1, 2, 1j, -1j]), atol=1e-12)
    sym = np.diag([3.0, 1.0, 2.0]) + 0.1
    got = real_eigvals(sym)
    assert np.all(got.imag == 0)
    np.testing.assert_allclose(np.sort(got.real), np.linalg.eigvalsh(sym), rtol=1e-13)


def test_real_eigvals_leaves_its_input_alone():
    a = np.arange(9.0).reshape(3, 3)
    copy = a.copy()
    real_eigvals(a)
    np.testing.assert_array_equal(a, copy)


def test_per_order_keeps_the_order_and_drops_missing_estimates():
    out = per_order(lambda n: None if n == 3 else n * 10, range(1, 8))
    assert out == [10, 20, 40, 50, 60, 70]
