"""Template of a return map on a section's reduced coordinates, S eq. (2):
lift each point, run the section map, reduce the state found there; N points
in one call from Python.

Rendered by :class:`hopsim.analysis.return_map.ReturnMap` (see
:mod:`hopsim.hybrid.kernel_cache`). It does in compiled code what
:meth:`hopsim.hybrid.sections.Section.lift` (for a section without a
``complete`` function) and :meth:`~hopsim.hybrid.sections.Section.reduce` do,
with the same arithmetic, so its results equal theirs bit for bit.

Bound names: ``SECTION_MAP`` (a rendered :mod:`hopsim.hybrid.section_template`
map), ``MODE0`` (the phase a stride starts in), ``IDX`` (state index of each
reduced coordinate), ``IS_ANGLE`` (which of them are angles, compared modulo
2π), ``AFTER`` (the section holds the state after the event's reset),
``LIFT`` (write the reduced point into the lifted state: false when the
section's lift is done in Python because it completes coordinates),
``SET_P`` and ``SET_Y`` (per event input, the parameter slot or the state
coordinate it sets; −1 for none), ``TIE_Y`` and ``TIE_P`` (tied coordinates:
the state slot set from the parameter slot), ``EVENT_UPDATE`` (the model
updates at events: the lift applies the update of the section event ``STOP``
— the ``UPDATE`` function — and the stride ends on the state after the
event's ``RESET`` but before that update), ``N`` (state size), ``BOUND``
(largest |reduced coordinate|), ``CACHE``.
"""

import math

import numpy as np
from numba import njit

TWO_PI = 2.0 * math.pi

# --- bindings (placeholders; rendering replaces this block)
SECTION_MAP = UPDATE = RESET = None
MODE0 = STOP = N = 0
IDX = IS_ANGLE = SET_P = SET_Y = TIE_Y = TIE_P = None
AFTER = LIFT = EVENT_UPDATE = False
BOUND = 0.0
CACHE = False
# --- end of bindings


@njit(cache=CACHE, error_model="numpy")
def batch_map(X, B, Y_lift, P, t_max, rtol, atol, X1, T, ST, Y):
    """P of every row of ``X`` (reduced points) with the event inputs of the
    row of ``B`` into the rows of ``X1`` (next reduced points), ``T`` (return
    times), ``ST`` (status codes) and ``Y`` (states on the section).
    ``Y_lift``: the lift of each point, or one row shared by all (the
    section's fixed values); with ``LIFT`` its reduced coordinates are
    overwritten by the point's. ``P``: the parameter array (one row shared
    by all, or one per point; the inputs overwrite their slots).

    Returns −1, or the first row with a coordinate not finite or beyond
    ±``BOUND`` (then no stride runs)."""
    d, shared, shared_p = IDX.shape[0], Y_lift.shape[0] == 1, P.shape[0] == 1
    for i in range(X.shape[0]):
        for j in range(d):
            if not abs(X[i, j]) <= BOUND:  # also NaN
                return i
    for i in range(X.shape[0]):
        y0 = Y_lift[0 if shared else i].copy()
        q = P[0 if shared_p else i].copy()
        if LIFT:
            for j in range(d):
                y0[IDX[j]] = X[i, j]
        for j in range(SET_P.shape[0]):
            if SET_P[j] >= 0:
                q[SET_P[j]] = B[i, j]
        for j in range(TIE_Y.shape[0]):
            y0[TIE_Y[j]] = q[TIE_P[j]]
        for j in range(SET_Y.shape[0]):
            if SET_Y[j] >= 0:
                y0[SET_Y[j]] = B[i, j]
        if EVENT_UPDATE:  # the point is the state at the section event before the update
            UPDATE(STOP, 0.0, y0, q)
        status, t, y_before, y_after = SECTION_MAP(y0, MODE0, q.copy(), t_max, rtol, atol)
        if EVENT_UPDATE and AFTER and status == 0:
            y = np.empty(N)
            RESET(STOP, t, y_before, q, y)  # after the reset, before the update
        else:
            y = y_after if AFTER else y_before
        for j in range(d):
            v = y[IDX[j]]
            if IS_ANGLE[j] and math.isfinite(v):  # whole turns nearest X[i] (Section.reduce)
                v -= TWO_PI * round((v - X[i, j]) / TWO_PI)
            X1[i, j] = v
        ST[i], T[i] = status, t
        Y[i] = y
    return -1
