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

from ..jit import njit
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


SAFETY = 0.9
MIN_FACTOR = 0.2
MAX_FACTOR = 10.0


@njit(inline="always", error_model="numpy")
def initial_step(f, mode, t0, y0, f0, p, t_bound, h_max, rtol, atol, work):
    """Starting step size of Hairer, Nørsett & Wanner §II.4 (as scipy's
    ``select_initial_step``, its norms as root-mean-square sums in order);
    called after every reset so that step-size control restarts at each event."""
    interval = abs(t_bound - t0)
    if interval == 0.0:
        return 0.0
    n = y0.shape[0]
    s0 = s1 = 0.0
    for i in range(n):
        scale = atol + abs(y0[i]) * rtol
        s0 += (y0[i] / scale) ** 2
        s1 += (f0[i] / scale) ** 2
    d0, d1 = np.sqrt(s0 / n), np.sqrt(s1 / n)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, interval)
    y1 = np.empty(n)
    for i in range(n):
        y1[i] = y0[i] + h0 * f0[i]
    f(mode, t0 + h0, y1, p, work)
    s2 = 0.0
    for i in range(n):
        s2 += ((work[i] - f0[i]) / (atol + abs(y0[i]) * rtol)) ** 2
    d2 = np.sqrt(s2 / n) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / (ORDER + 1))
    return min(100.0 * h0, h1, interval, h_max)


def _weighted(coefficients: np.ndarray) -> str:
    """Python source of Σ_j c_j K[j, i] over the nonzero c_j, the numbers
    written out (0.0 for an all-zero row)."""
    terms = [f"{float(c)!r} * K[{j}, i]" for j, c in enumerate(coefficients) if c != 0.0]
    return " + ".join(terms) or "0.0"


def _stepper_source() -> str:
    """Source of :func:`rk_step`, :func:`error_norm` and
    :func:`dense_coefficients` with the tableau's
    nonzero coefficients written out as numbers: each stage state is then one
    loop over the state's entries, y + h (a_s0 K_0 + ...), which the compiler
    vectorises; looping over a coefficient table instead costs about twice as
    much per step. The sums run in the table's order, so the results are the
    same bit for bit."""
    lines = [
        "def rk_step(f, mode, t, y, f_old, h, p, K, y_new, dy):",
        '    """One DOP853 step of size ``h`` from (t, y): the stages into ``K`` (the',
        "    last row holds f(t + h, y_new)) and the 8th-order solution into ``y_new``;",
        '    ``dy`` is work space of length 2n."""',
        "    n = y.shape[0]",
        "    y_s = dy[:n]  # stage state",
        "    k_s = dy[n:]  # stage derivative, copied into K: no array views inside the loop",
        "    for i in range(n):",
        "        K[0, i] = f_old[i]",
    ]
    for s in range(1, N_STAGES):
        lines += [
            "    for i in range(n):",
            f"        y_s[i] = y[i] + h * ({_weighted(A[s])})",
            f"    f(mode, t + {float(C[s])!r} * h, y_s, p, k_s)",
            "    for i in range(n):",
            f"        K[{s}, i] = k_s[i]",
        ]
    lines += [
        "    for i in range(n):",
        f"        y_new[i] = y[i] + h * ({_weighted(B)})",
        "    f(mode, t + h, y_new, p, k_s)",
        "    for i in range(n):",
        f"        K[{N_STAGES}, i] = k_s[i]",
        "",
        "",
        "def error_norm(K, h, y, y_new, rtol, atol):",
        '    """Scaled error norm of the DOP853 embedded estimate (scipy\'s',
        '    ``_estimate_error_norm``)."""',
        "    n = y.shape[0]",
        "    e5 = 0.0",
        "    e3 = 0.0",
        "    for i in range(n):",
        "        sc = atol + max(abs(y[i]), abs(y_new[i])) * rtol",
        f"        e5 += (({_weighted(E5)}) / sc) ** 2",
        f"        e3 += (({_weighted(E3)}) / sc) ** 2",
        "    if e5 == 0.0 and e3 == 0.0:",
        "        return 0.0",
        "    return abs(h) * e5 / np.sqrt((e5 + 0.01 * e3) * n)",
        "",
        "",
        "def dense_coefficients(f, mode, t_old, h, y_old, y_new, f_new, p, K, F, dy):",
        '    """Fill ``F`` (INTERPOLATOR_POWER × n) with the dense-output coefficients of',
        "    the step just taken (three extra stages, as scipy's ``_dense_output_impl``);",
        '    ``dy`` is work space of length ≥ n."""',
        "    n = y_old.shape[0]",
        "    y_s = dy[:n]",
    ]
    for e in range(A_EXTRA.shape[0]):
        lines += [
            "    for i in range(n):",
            f"        y_s[i] = y_old[i] + h * ({_weighted(A_EXTRA[e])})",
            f"    f(mode, t_old + {float(C_EXTRA[e])!r} * h, y_s, p, K[{N_STAGES + 1 + e}])",
        ]
    lines += [
        "    for i in range(n):",
        "        delta = y_new[i] - y_old[i]",
        "        F[0, i] = delta",
        "        F[1, i] = h * K[0, i] - delta",
        "        F[2, i] = 2.0 * delta - h * (f_new[i] + K[0, i])",
    ]
    lines += [f"        F[{3 + r}, i] = h * ({_weighted(D[r])})" for r in range(len(D))]
    return "\n".join(lines) + "\n"


_stepper: dict[str, object] = {"np": np}
exec(compile(_stepper_source(), f"<{__name__} stepper>", "exec"), _stepper)
rk_step = njit(inline="always", error_model="numpy")(_stepper["rk_step"])
error_norm = njit(error_model="numpy")(_stepper["error_norm"])
dense_coefficients = njit(inline="always", error_model="numpy")(_stepper["dense_coefficients"])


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
