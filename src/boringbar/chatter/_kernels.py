"""Compiled monodromy of the semi-discretised boring equation (numba).

The pure-Python reference (the dense step matrix raised to the m-th power) is in the tests
and in benchmarks/bench_chatter.py.
"""

import numpy as np
from .._numba import njit


@njit(cache=True)
def monodromy(p, w0, w1, c, m):
    """Monodromy of z_{i+1} = G z_i over one revolution (m steps), z = [x; y_{i-1} .. y_{i-m}].

    x_{i+1} = P x_i + w0 y_{i-m} + w1 y_{i-m+1} and y_i = C x_i, so the chain only shifts:
    the kernel carries x (n rows) and the outputs y_0 .. y_{m-1} (one row each) of the
    unit initial states instead of multiplying (n + m)^2 matrices.  Rows of the result:
    x_m, then y_{m-1}, y_{m-2}, .., y_0 (the chain after one revolution).

    Parameters: p (n, n); w0, w1 (n,) the delayed-term weights (depth included); c (n,); m >= 2.
    """
    n = p.shape[0]
    size = n + m
    x = np.zeros((n, size))
    for i in range(n):
        x[i, i] = 1.0
    y = np.zeros((m, size))
    new = np.empty((n, size))
    for i in range(m):
        for col in range(size):
            acc = 0.0
            for r in range(n):
                acc += c[r] * x[r, col]
            y[i, col] = acc
        for r in range(n):
            for col in range(size):
                acc = 0.0
                for q in range(n):
                    acc += p[r, q] * x[q, col]
                new[r, col] = acc
        # y_{i-m} is the initial chain's entry m - i (a unit state); y_{i-m+1} too, except
        # at the last step, where it is y_0
        new[:, n + m - i - 1] += w0
        if i < m - 1:
            new[:, n + m - i - 2] += w1
        else:
            for r in range(n):
                for col in range(size):
                    new[r, col] += w1[r] * y[0, col]
        x, new = new, x
    out = np.empty((size, size))
    out[:n] = x
    for j in range(1, m + 1):
        out[n + j - 1] = y[m - j]
    return out
