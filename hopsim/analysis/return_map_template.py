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
section's lift is done in Python because it completes coordinates), ``CACHE``.
"""

import math

import numpy as np  # noqa: F401 - the bound arrays are rendered as np.array(...)
from numba import njit

TWO_PI = 2.0 * math.pi

# --- bindings (placeholders; rendering replaces this block)
SECTION_MAP = None
MODE0 = 0
IDX = IS_ANGLE = None
AFTER = LIFT = False
CACHE = False
# --- end of bindings


@njit(cache=CACHE, error_model="numpy")
def batch_map(X, Y_lift, p, t_max, rtol, atol, X1, T, ST, Y):
    """P of every row of ``X`` (reduced points) into the rows of ``X1`` (next
    reduced points), ``T`` (return times), ``ST`` (status codes) and ``Y``
    (states on the section). ``Y_lift``: the lift of each point, or one row
    shared by all (the section's fixed values); with ``LIFT`` its reduced
    coordinates are overwritten by the point's."""
    d, shared = IDX.shape[0], Y_lift.shape[0] == 1
    for i in range(X.shape[0]):
        y0 = Y_lift[0 if shared else i].copy()
        if LIFT:
            for j in range(d):
                y0[IDX[j]] = X[i, j]
        status, t, y_before, y_after = SECTION_MAP(y0, MODE0, p.copy(), t_max, rtol, atol)
        y = y_after if AFTER else y_before
        for j in range(d):
            v = y[IDX[j]]
            if IS_ANGLE[j] and math.isfinite(v):  # whole turns nearest X[i] (Section.reduce)
                v -= TWO_PI * round((v - X[i, j]) / TWO_PI)
            X1[i, j] = v
        ST[i], T[i] = status, t
        Y[i] = y
