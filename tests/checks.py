"""Comparisons shared by the tests that hold numerics against sympy derivations
or against finite differences."""

from __future__ import annotations

import numpy as np
import sympy as sp


def assert_close(actual, expected, rtol: float) -> None:
    """rtol on every entry, with an absolute floor at rtol × the largest entry."""
    actual, expected = np.asarray(actual, float), np.asarray(expected, float)
    scale = max(1.0, float(np.max(np.abs(expected))))
    np.testing.assert_allclose(actual, expected, rtol=rtol, atol=rtol * scale)


def is_zero(expr) -> bool:
    """A sympy expression or matrix that simplifies to zero."""
    e = sp.Matrix([expr]) if not isinstance(expr, sp.MatrixBase) else expr
    return sp.simplify(e) == sp.zeros(*e.shape)


def central(fun, x, h: float = 1e-6) -> np.ndarray:
    """∂fun/∂x by central differences, column by column, the step h scaled by
    max(1, |x_j|); ``fun`` may return a number, a tuple or an array."""
    x = np.asarray(x, dtype=float)
    cols = []
    for j in range(x.size):
        e = np.zeros(x.size)
        e[j] = h * max(1.0, abs(x[j]))
        cols.append(
            (
                np.atleast_1d(np.asarray(fun(x + e), float))
                - np.atleast_1d(np.asarray(fun(x - e), float))
            )
            / (2.0 * e[j])
        )
    return np.array(cols).T
