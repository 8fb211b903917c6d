"""Compiled Dormand–Prince 8(5,3) stepper with 7th-order dense output.

The tableau is the one scipy's ``DOP853`` uses (Hairer, Nørsett & Wanner,
*Solving ODEs I*, §II.5), copied from scipy (:mod:`.dop853_tableau`) so that
the compiled and the reference paths integrate with the same method. This module only steps and
interpolates: it knows nothing about guards, phases or resets.

The functions that evaluate the vector field take it, ``f(mode, t, y, p, dy)``,
as their first argument and are inlined into their caller (numba IR), so the
field is a call on a known function there: a function *value* would be lowered
as a process-specific address, and the caller's compiled code could not be
cached on disk (:mod:`.kernel_cache`).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from . import dop853_tableau as _c

N_STAGES = _c.N_STAGES  # 12
N_STAGES_EXTENDED = _c.N_STAGES_EXTENDED  # 16
INTERPOLATOR_POWER = _c.INTERPOLATOR_POWER  # 7
ORDER = 7  # order of the error estimator: err ~ h**(ORDER + 1)

A = np.ascontiguousarray(_c.A[:N_STAGES, :N_STAGES])
B = np.ascontiguousarray(_c.B)
C = np.ascontiguousarray(_c.C[:N_STAGES])
E3 = np.ascontiguousarray(_c.E3)
E5 = np.ascontiguousarray(_c.E5)
A_EXTRA = np.ascontiguousarray(_c.A[N_STAGES + 1 :])
C_EXTRA = np.ascontiguousarray(_c.C[N_STAGES + 1 :])
D = np.ascontiguousarray(_c.D)


def _sparse_rows(M: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """CSR form (row start, column, value) of a tableau: DOP853's coefficient
    matrices are a quarter zeros, and skipping them is what the stage loops
    spend their time on."""
    start, col, val = [0], [], []
    for row in M:
        nz = np.flatnonzero(row)
        col.extend(nz)
        val.extend(row[nz])
        start.append(len(col))
    return np.array(start, np.int64), np.array(col, np.int64), np.array(val)


A_START, A_COL, A_VAL = _sparse_rows(A)
X_START, X_COL, X_VAL = _sparse_rows(A_EXTRA)
B_COL = np.flatnonzero(B)
B_VAL = B[B_COL]

SAFETY = 0.9
MIN_FACTOR = 0.2
MAX_FACTOR = 10.0


@njit(cache=True, error_model="numpy")
def _rms(v: np.ndarray) -> float:
    return np.sqrt(np.mean(v * v))


@njit(inline="always", error_model="numpy")
def initial_step(f, mode, t0, y0, f0, p, t_bound, h_max, rtol, atol, work):
    """Starting step size of Hairer, Nørsett & Wanner §II.4 (as scipy's
    ``select_initial_step``); called after every reset so that step-size
    control restarts at each event."""
    interval = abs(t_bound - t0)
    if interval == 0.0:
        return 0.0
    scale = atol + np.abs(y0) * rtol
    d0 = _rms(y0 / scale)
    d1 = _rms(f0 / scale)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, interval)
    y1 = y0 + h0 * f0
    f(mode, t0 + h0, y1, p, work)
    d2 = _rms((work - f0) / scale) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / (ORDER + 1))
    return min(100.0 * h0, h1, interval, h_max)


@njit(inline="always", error_model="numpy")
def _combine(start, col, val, row, K, y, h, out):
    """out = y + h Σ_j M[row, j] K[j] over the nonzero coefficients of row."""
    n = y.shape[0]
    for i in range(n):
        out[i] = 0.0
    for jj in range(start[row], start[row + 1]):
        a = val[jj]
        j = col[jj]
        for i in range(n):
            out[i] += a * K[j, i]
    for i in range(n):
        out[i] = y[i] + h * out[i]


@njit(inline="always", error_model="numpy")
def rk_step(f, mode, t, y, f_old, h, p, K, y_new, dy):
    """One DOP853 step of size ``h`` from (t, y): the stages into ``K`` (the
    last row holds f(t + h, y_new)) and the 8th-order solution into ``y_new``;
    ``dy`` is work space of length 2n."""
    n = y.shape[0]
    y_s = dy[:n]  # stage state
    k_s = dy[n:]  # stage derivative, copied into K: no array views inside the loop
    for i in range(n):
        K[0, i] = f_old[i]
    for s in range(1, N_STAGES):
        _combine(A_START, A_COL, A_VAL, s, K, y, h, y_s)
        f(mode, t + C[s] * h, y_s, p, k_s)
        for i in range(n):
            K[s, i] = k_s[i]
    for i in range(n):
        acc = 0.0
        for jj in range(B_COL.shape[0]):
            acc += B_VAL[jj] * K[B_COL[jj], i]
        y_new[i] = y[i] + h * acc
    f(mode, t + h, y_new, p, k_s)
    for i in range(n):
        K[N_STAGES, i] = k_s[i]


@njit(error_model="numpy")
def error_norm(K, h, y, y_new, rtol, atol):
    """Scaled error norm of the DOP853 embedded estimate (scipy's
    ``_estimate_error_norm``)."""
    n = y.shape[0]
    e5 = 0.0
    e3 = 0.0
    for i in range(n):
        sc = atol + max(abs(y[i]), abs(y_new[i])) * rtol
        a5 = 0.0
        a3 = 0.0
        for j in range(N_STAGES + 1):
            a5 += E5[j] * K[j, i]
            a3 += E3[j] * K[j, i]
        e5 += (a5 / sc) ** 2
        e3 += (a3 / sc) ** 2
    if e5 == 0.0 and e3 == 0.0:
        return 0.0
    return abs(h) * e5 / np.sqrt((e5 + 0.01 * e3) * n)


@njit(inline="always", error_model="numpy")
def dense_coefficients(f, mode, t_old, h, y_old, y_new, f_new, p, K, F, dy):
    """Fill ``F`` (INTERPOLATOR_POWER × n) with the dense-output coefficients of
    the step just taken (three extra stages, as scipy's ``_dense_output_impl``);
    ``dy`` is work space."""
    n = y_old.shape[0]
    for e in range(A_EXTRA.shape[0]):
        _combine(X_START, X_COL, X_VAL, e, K, y_old, h, dy)
        f(mode, t_old + C_EXTRA[e] * h, dy, p, K[N_STAGES + 1 + e])
    for i in range(n):
        delta = y_new[i] - y_old[i]
        F[0, i] = delta
        F[1, i] = h * K[0, i] - delta
        F[2, i] = 2.0 * delta - h * (f_new[i] + K[0, i])
        for r in range(INTERPOLATOR_POWER - 3):
            acc = 0.0
            for j in range(N_STAGES_EXTENDED):
                acc += D[r, j] * K[j, i]
            F[3 + r, i] = h * acc


@njit(cache=True, inline="always", error_model="numpy")
def dense_eval(F, t_old, h, y_old, t, out):
    """Evaluate the DOP853 interpolant of one step at time ``t`` into ``out``."""
    x = (t - t_old) / h
    n = y_old.shape[0]
    m = F.shape[0]
    for i in range(n):
        acc = 0.0
        for k in range(m):
            acc += F[m - 1 - k, i]
            if k % 2 == 0:
                acc *= x
            else:
                acc *= 1.0 - x
        out[i] = acc + y_old[i]
