"""Comparisons shared by the tests that hold numerics against sympy derivations."""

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
