"""Template of a return map on a section's reduced coordinates, S eq. (2):
lift each point, run the section map, reduce the state found there; N points
in one call from Python.

Rendered by :class:`hopsim.analysis.return_map.ReturnMap` (see
:mod:`hopsim.hybrid.kernel_cache`). It does in compiled code what
:meth:`hopsim.hybrid.sections.Section.lift` (for a section without a
``complete`` function) and :meth:`~hopsim.hybrid.sections.Section.reduce` do,
with the same arithmetic, so its results equal theirs bit for bit.

Bound names (one set per system): ``SECTION_MAP`` (the system's compiled
:mod:`hopsim.hybrid.section_template` map), ``UPDATE`` and ``RESET`` (its
event update and reset), ``EVENT_UPDATE`` (the model updates at events),
``N`` (state size), ``BOUND`` (largest |reduced coordinate|), ``CACHE``.

The section is an argument, ``plan`` = (mode0, stop, enabled, idx,
is_angle, set_p, set_y, tie_y, tie_p, after, lift), so every section of a
system and every set of inputs share one compiled map: ``mode0`` (the phase
a stride starts in), ``stop`` (the section's guard) and ``enabled`` (the
guards watched), ``idx`` (state index of each reduced coordinate),
``is_angle`` (which of them are angles, compared modulo 2π), ``set_p`` and
``set_y`` (per event input, the parameter slot or the state coordinate it
sets; −1 for none), ``tie_y`` and ``tie_p`` (tied coordinates: the state
slot set from the parameter slot), ``after`` (the section holds the state
after the event's reset), ``lift`` (write the reduced point into the lifted
state: false when the section's lift is done in Python because it completes
coordinates). With ``EVENT_UPDATE`` the lift applies the update of the
section event ``stop`` and the stride ends on the state after the event's
``RESET`` but before that update.
"""

import math

import numpy as np
from numba import njit

TWO_PI = 2.0 * math.pi

# --- bindings (placeholders; rendering replaces this block)
SECTION_MAP = UPDATE = RESET = None
N = 0
EVENT_UPDATE = False
BOUND = 0.0
CACHE = False
# --- end of bindings


@njit(cache=CACHE, error_model="numpy")
def batch_map(X, B, Y_lift, P, t_max, rtol, atol, X1, T, ST, Y, plan):
    """P of every row of ``X`` (reduced points) with the event inputs of the
    row of ``B`` into the rows of ``X1`` (next reduced points), ``T`` (return
    times), ``ST`` (status codes) and ``Y`` (states on the section).
    ``Y_lift``: the lift of each point, or one row shared by all (the
    section's fixed values); with ``lift`` its reduced coordinates are
    overwritten by the point's. ``P``: the parameter array (one row shared
    by all, or one per point; the inputs overwrite their slots).

    Returns −1, or the first row with a coordinate not finite or beyond
    ±``BOUND`` (then no stride runs)."""
    mode0, stop, enabled, idx, is_angle, set_p, set_y, tie_y, tie_p, after, lift = plan
    d, shared, shared_p = idx.shape[0], Y_lift.shape[0] == 1, P.shape[0] == 1
    for i in range(X.shape[0]):
        for j in range(d):
            if not abs(X[i, j]) <= BOUND:  # also NaN
                return i
    for i in range(X.shape[0]):
        y0 = Y_lift[0 if shared else i].copy()
        q = P[0 if shared_p else i].copy()
        if lift:
            for j in range(d):
                y0[idx[j]] = X[i, j]
        for j in range(set_p.shape[0]):
            if set_p[j] >= 0:
                q[set_p[j]] = B[i, j]
        for j in range(tie_y.shape[0]):
            y0[tie_y[j]] = q[tie_p[j]]
        for j in range(set_y.shape[0]):
            if set_y[j] >= 0:
                y0[set_y[j]] = B[i, j]
        if EVENT_UPDATE:  # the point is the state at the section event before the update
            UPDATE(stop, 0.0, y0, q)
        status, t, y_before, y_after = SECTION_MAP(
            y0, mode0, q.copy(), t_max, rtol, atol, stop, enabled
        )
        if EVENT_UPDATE and after and status == 0:
            y = np.empty(N)
            RESET(stop, t, y_before, q, y)  # after the reset, before the update
        else:
            y = y_after if after else y_before
        for j in range(d):
            v = y[idx[j]]
            if is_angle[j] and math.isfinite(v):  # whole turns nearest X[i] (Section.reduce)
                v -= TWO_PI * round((v - X[i, j]) / TWO_PI)
            X1[i, j] = v
        ST[i], T[i] = status, t
        Y[i] = y
    return -1
