"""Template of the basin's point × stride loop around a section map (see
:mod:`hopsim.hybrid.kernel_cache`).

Rendered by :func:`hopsim.studies.slip_basin.iterate_section_map`. Bound names:
``SECTION_MAP`` (a system's compiled :mod:`hopsim.hybrid.section_template`
map, called with the section's guard ``stop`` and the guards ``enabled``)
and ``CACHE``.
"""

import math

import numpy as np
from numba import njit

TWO_PI = 2.0 * math.pi

# --- bindings (placeholders; rendering replaces this block)
SECTION_MAP = None
CACHE = False
# --- end of bindings


@njit(cache=CACHE)
def loop(
    Y0,
    mode0,
    stop,
    enabled,
    P,
    idx,
    is_angle,
    use_after,
    max_strides,
    tol,
    t_max,
    rtol,
    atol,
    X,
    st,
    ns,
    conv,
    delta,
    T,
):
    """Iterate the section map from every row of ``Y0`` (see
    :func:`hopsim.studies.slip_basin.iterate_section_map`)."""
    n_pts, d = Y0.shape[0], idx.shape[0]
    for i in range(n_pts):
        y = Y0[i].copy()
        st[i], ns[i], conv[i], delta[i], T[i] = 0, 0, False, np.nan, np.nan
        k = 0
        while k < max_strides[i]:
            status, t, y_before, y_after = SECTION_MAP(
                y, mode0, P[i].copy(), t_max[i], rtol[i], atol[i], stop, enabled
            )
            if status != 0:
                st[i] = status
                break
            ye = y_after if use_after else y_before
            k += 1
            T[i] = t
            step = 0.0
            for j in range(d):
                c = idx[j]
                v = ye[c]
                if is_angle[j]:
                    v -= TWO_PI * round((v - y[c]) / TWO_PI)
                step = max(step, abs(v - y[c]))
                y[c] = v
            delta[i] = step
            if step <= tol[i]:
                conv[i] = True
                break
        ns[i] = k
        for j in range(d):
            X[i, j] = y[idx[j]]
