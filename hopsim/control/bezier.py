"""Bézier polynomials of order M for virtual constraints, Poulakakis (2009)
App. A eq. (A.1)–(A.3) (the rigid target model, :mod:`.rtm`; Thumper's
controller uses order 6 too):

    b(s) = Σ_{j=0}^{M} C(M, j) s^j (1 − s)^{M−j} α_j,

so b(0) = α0, b(1) = α_M (A.2), b'(0) = M (α1 − α0), b'(1) = M (α_M − α_{M−1})
(A.3). The derivatives are again Bézier polynomials, of the forward
differences: b'(s) = M Σ_{j<M} (α_{j+1} − α_j) B_{j,M−1}(s) and
b''(s) = M (M − 1) Σ_{j<M−1} (α_{j+2} − 2 α_{j+1} + α_j) B_{j,M−2}(s).
:func:`bezier` evaluates all three with de Casteljau's recursion (stable on
[0, 1], a polynomial everywhere: s slightly outside [0, 1] extrapolates).
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, inline="always", error_model="numpy")
def _casteljau(c, n, s):
    """The Bézier polynomial of the first ``n`` + 1 entries of ``c`` at s,
    overwriting them."""
    for r in range(n):
        for j in range(n - r):
            c[j] = (1.0 - s) * c[j] + s * c[j + 1]
    return c[0]


@njit(cache=True, error_model="numpy")
def bezier(alpha, s):
    """(b(s), b'(s), b''(s)) of the coefficients ``alpha`` (length M + 1 ≥ 1),
    P (A.1)."""
    M = alpha.shape[0] - 1
    c = alpha.copy()
    d1 = np.zeros(max(M, 1))
    d2 = np.zeros(max(M - 1, 1))
    for j in range(M):
        d1[j] = M * (alpha[j + 1] - alpha[j])
    for j in range(M - 1):
        d2[j] = M * (M - 1) * (alpha[j + 2] - 2.0 * alpha[j + 1] + alpha[j])
    b0 = _casteljau(c, M, s)
    b1 = _casteljau(d1, M - 1, s) if M >= 1 else 0.0
    b2 = _casteljau(d2, M - 2, s) if M >= 2 else 0.0
    return b0, b1, b2
