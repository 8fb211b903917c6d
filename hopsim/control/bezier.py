"""Bézier polynomials of order M for virtual constraints, Poulakakis (2009)
App. A eq. (A.1)–(A.3) (the rigid target model, :mod:`.rtm`; Thumper's
controller uses order 6 too):

    b(s) = Σ_{j=0}^{M} C(M, j) s^j (1 − s)^{M−j} α_j,

so b(0) = α0, b(1) = α_M (A.2), b'(0) = M (α1 − α0), b'(1) = M (α_M − α_{M−1})
(A.3). The derivatives are again Bézier polynomials, of the forward
differences: b'(s) = M Σ_{j<M} (α_{j+1} − α_j) B_{j,M−1}(s) and
b''(s) = M (M − 1) Σ_{j<M−1} (α_{j+2} − 2 α_{j+1} + α_j) B_{j,M−2}(s).
:func:`bezier` evaluates all three as Bernstein sums (stable on [0, 1], a
polynomial everywhere: s slightly outside [0, 1] extrapolates).
"""

from __future__ import annotations

from ..jit import njit


@njit(cache=True, inline="always", error_model="numpy")
def _bernstein(n, s, j):
    """B_{j,n}(s) = C(n, j) s^j (1 − s)^(n−j)."""
    c = 1.0
    for i in range(j):
        c = c * (n - i) / (i + 1)
    return c * s**j * (1.0 - s) ** (n - j)


@njit(cache=True, error_model="numpy")
def bezier(alpha, s):
    """(b(s), b'(s), b''(s)) of the coefficients ``alpha`` (length M + 1 ≥ 1,
    an array or a tuple), P (A.1): the Bernstein sums of the coefficients and
    of their first and second forward differences; no array is created (a
    controller's law may be compiled without reference counting)."""
    M = len(alpha) - 1
    b = d1 = d2 = 0.0
    for j in range(M + 1):
        b += alpha[j] * _bernstein(M, s, j)
    for j in range(M):
        d1 += (alpha[j + 1] - alpha[j]) * _bernstein(M - 1, s, j)
    for j in range(M - 1):
        d2 += (alpha[j + 2] - 2.0 * alpha[j + 1] + alpha[j]) * _bernstein(M - 2, s, j)
    return b, M * d1, M * (M - 1) * d2
