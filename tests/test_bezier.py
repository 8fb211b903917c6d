"""Bézier polynomials of P (A.1)–(A.3) (hopsim.control.bezier): value against
the Bernstein sum, derivatives against the differentiated closed form and
central differences, the end-point properties (A.2)–(A.3)."""

from __future__ import annotations

from math import comb

import numpy as np
import pytest

from hopsim.control.bezier import bezier


def bernstein(alpha, s):
    """(b, b', b'') from the power form of (A.1), differentiated term by term."""
    M = len(alpha) - 1
    b = d1 = d2 = 0.0
    for j, a in enumerate(alpha):
        c = comb(M, j) * a
        # s^j (1 − s)^(M−j) and its derivatives
        f = s**j * (1 - s) ** (M - j)
        fp = (j * s ** (j - 1) if j else 0.0) * (1 - s) ** (M - j) - (
            (M - j) * (1 - s) ** (M - j - 1) if M - j else 0.0
        ) * s**j
        jj = j * (j - 1) * s ** (j - 2) if j >= 2 else 0.0
        kk = (M - j) * (M - j - 1) * (1 - s) ** (M - j - 2) if M - j >= 2 else 0.0
        jk = (j * s ** (j - 1) if j else 0.0) * ((M - j) * (1 - s) ** (M - j - 1) if M - j else 0.0)
        fpp = jj * (1 - s) ** (M - j) - 2.0 * jk + kk * s**j
        b, d1, d2 = b + c * f, d1 + c * fp, d2 + c * fpp
    return b, d1, d2


@pytest.mark.parametrize("M", [1, 2, 3, 6])
def test_bezier_matches_bernstein_form(M):
    rng = np.random.default_rng(M)
    alpha = rng.normal(size=M + 1)
    for s in (0.0, 0.13, 0.5, 0.77, 1.0, -0.05, 1.04):
        assert np.allclose(bezier(alpha, s), bernstein(alpha, s), rtol=1e-12, atol=1e-12)


def test_bezier_derivatives_by_central_differences():
    alpha = np.array([0.9, 0.83, 0.77, 0.768, 0.77, 0.833, 0.9])
    h = 1e-5
    for s in np.linspace(0.0, 1.0, 7):
        b, d1, d2 = bezier(alpha, s)
        bp, d1p, _ = bezier(alpha, s + h)
        bm, d1m, _ = bezier(alpha, s - h)
        assert d1 == pytest.approx((bp - bm) / (2 * h), abs=1e-8)
        assert d2 == pytest.approx((d1p - d1m) / (2 * h), abs=1e-7)
        assert d2 == pytest.approx((bp - 2 * b + bm) / h**2, abs=1e-4)


def test_end_points_a2_a3():
    alpha = np.array([1.0, 2.0, -1.0, 0.5, 3.0, 0.2, -0.7])
    M = 6
    b0, d0, _ = bezier(alpha, 0.0)
    b1, d1, _ = bezier(alpha, 1.0)
    assert (b0, b1) == pytest.approx((alpha[0], alpha[M]), abs=1e-14)  # (A.2)
    assert d0 == pytest.approx(M * (alpha[1] - alpha[0]), abs=1e-13)  # (A.3)
    assert d1 == pytest.approx(M * (alpha[M] - alpha[M - 1]), abs=1e-13)


def test_constant_polynomial():
    assert bezier(np.array([0.3]), 0.4) == (0.3, 0.0, 0.0)


def test_bezier_of_a_tuple_equals_that_of_the_array():
    """A controller's law passes its coefficients as a tuple (no array to
    create): the same numbers as from the array."""
    alpha = np.array([0.9, 0.83, 0.77, 0.768, 0.77, 0.833, 0.9])
    for s in (0.0, 0.3, 1.0, 1.02):
        assert bezier(tuple(alpha), s) == bezier(alpha, s)
