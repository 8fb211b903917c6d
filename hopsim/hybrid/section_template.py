"""Template of a first-return map: one kernel run up to a section event.

Rendered by :func:`hopsim.hybrid.compiled.build_section_map` (see
:mod:`.kernel_cache`). Bound names: ``KERNEL`` (a rendered
:mod:`.kernel_template` kernel), ``CAP`` (event log length), ``N`` (state
size), ``N_Z`` (discrete states at the end of ``p``), ``CACHE``. The
section's guard ``stop`` and the guards watched, ``enabled``, are
arguments: one compiled map serves every section of a system.
"""

import numpy as np
from numba import njit

from hopsim.hybrid.outcomes import Status

_NO_RETURN = int(Status.NO_RETURN)

# --- bindings (placeholders; rendering replaces this block)
KERNEL = None
CAP = N = N_Z = 0
CACHE = False
# --- end of bindings


@njit(cache=CACHE, error_model="numpy")
def section_map(y0, mode0, p, t_max, rtol, atol, stop, enabled):
    """(status, return time, state before, state after the section event
    ``stop``), watching the guards ``enabled``."""
    # the integer arguments as int64, not literals: numba would compile the
    # kernel again for a signature of literals (Literal[int](1), ...), ~15 s
    stop_count, max_steps, chatter_n = np.int64(1), np.int64(100000), np.int64(10)
    s_t, s_y, s_mode = np.empty(1), np.empty((1, N)), np.empty(1, np.int64)
    e_t, e_k = np.empty(CAP), np.empty(CAP, np.int64)
    e_yb, e_ya, y1 = np.empty((CAP, N)), np.empty((CAP, N)), np.empty(N)
    s_z, e_z = np.empty((1, N_Z)), np.empty((CAP, 2 * N_Z))
    status, k_end, _, n_e, t, _ = KERNEL(
        0.0,
        y0,
        mode0,
        p,
        t_max,
        CAP - 2,
        stop,
        stop_count,
        enabled,
        rtol,
        atol,
        max_steps,
        0.0,
        chatter_n,
        1e-4,
        s_t,
        s_y,
        s_mode,
        s_z,
        e_t,
        e_k,
        e_yb,
        e_ya,
        e_z,
        y1,
    )
    if status == 0 and k_end != stop:
        status = _NO_RETURN
    y_before = e_yb[n_e - 1].copy() if n_e > 0 else y1.copy()
    return status, t, y_before, y1
