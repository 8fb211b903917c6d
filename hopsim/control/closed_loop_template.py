"""Template of a closed loop: a plant's dynamics and guards driven by a
controller's law (see :mod:`hopsim.hybrid.kernel_cache`).

Rendered by :class:`hopsim.control.closed_loop.ClosedLoop`. Bound names: the
plant's ``DYN`` (``dynamics(mode, t, y, p, u, dy)``), ``ACT_GUARD``
(``actuated_guard(k, t, y, p, u)``) and ``RESET``, the controller's ``LAW``,
``RATES``, ``UPDATE`` and ``CTRL_GUARD`` (:mod:`hopsim.control.base`),
``LAW_DYN`` and ``FUSED`` (its ``law_and_dynamics`` and whether it has one), ``AT``
(its layout resolved on the plant, :mod:`hopsim.control.layout`),
``GUARD_MODE`` (the phase each guard watches), ``GUARD_INPUT`` (whether a
plant's guard depends on the inputs, :attr:`hopsim.hybrid.system.Guard.uses_input`),
``NO_INPUT`` (u = 0), ``N_G`` (the plant's guards; the controller's own follow
them), ``N_U`` (inputs), ``N_Z`` (discrete states, the last entries of ``p``
in a run) and ``CACHE``.
"""

import numpy as np
from numba import njit

# --- bindings (placeholders; rendering replaces this block)
DYN = ACT_GUARD = RESET = LAW = LAW_DYN = RATES = UPDATE = CTRL_GUARD = None
FUSED = False
AT = (0,)
NO_INPUT = (0.0,)
GUARD_MODE = GUARD_INPUT = None
N_G = N_U = N_Z = 0
CACHE = False
# --- end of bindings


@njit(cache=CACHE)
def vector_field(mode, t, y, p, dy):
    """The plant under the law, with the controller's memory rates; with
    ``FUSED``, the controller's ``LAW_DYN`` writes the plant's rates along
    with its law (numba compiles only the branch taken)."""
    if FUSED:
        u = LAW_DYN(mode, t, y, p, dy, AT)
    else:
        u = LAW(mode, t, y, p, AT)
        DYN(mode, t, y, p, u, dy)
    RATES(mode, t, y, p, u, dy, AT)


@njit(cache=CACHE)
def guard(k, t, y, p):
    """Guard ``k``: a plant's with the inputs of the phase it watches (the
    ground force depends on them; the law is not evaluated for a guard that
    does not), else the controller's own."""
    if k >= N_G:
        return CTRL_GUARD(k - N_G, t, y, p, AT)
    if not GUARD_INPUT[k]:
        return ACT_GUARD(k, t, y, p, NO_INPUT)
    return ACT_GUARD(k, t, y, p, LAW(GUARD_MODE[k], t, y, p, AT))


@njit(cache=CACHE)
def reset(k, t, y, p, out):
    """The plant's jump at its guards; the identity at the controller's own."""
    if k >= N_G:
        out[:] = y
    else:
        RESET(k, t, y, p, out)


@njit(cache=CACHE)
def on_event(k, t, y, p):
    """The controller's update at event ``k``."""
    UPDATE(k, t, y, p, AT)


@njit(cache=CACHE)
def inputs(y, mode, t, z, p):
    """The inputs at every sample (rows of ``y``, phases ``mode``, times ``t``,
    discrete states ``z``); ``p`` without the discrete states."""
    n_p = p.shape[0]
    q = np.empty(n_p + N_Z)
    q[:n_p] = p
    out = np.empty((y.shape[0], N_U))
    for i in range(y.shape[0]):
        q[n_p:] = z[i]
        u = LAW(mode[i], t[i], y[i], q, AT)
        for j in range(N_U):
            out[i, j] = u[j]
    return out
