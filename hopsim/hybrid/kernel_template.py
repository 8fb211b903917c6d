"""Template of the compiled event loop: phase flow, event location, reset, repeat.

Not imported to run: :func:`hopsim.hybrid.compiled.build_kernel` renders it
with a binding block (:mod:`.kernel_cache`) into a module per system and
imports that. The loop runs a whole simulation without returning to Python:
DOP853 steps (:mod:`.dop853`) with restarted step-size control after every
reset, guards checked at each accepted step, event times found on the dense
output by Brent's method, closed-form phases jumped over exactly. The trigger
rule is the half-open one of :mod:`.system`.

Bound names: the system's functions ``VF`` (vector field), ``GUARD``,
``RESET``, ``UPDATE`` (event update), ``FLOW``, ``EVENT_TIME``, ``MAX_STEP``;
its phase and guard tables (:meth:`.system.HybridSystem.tables`, upper case),
``N_GUARDS`` and ``N_Z`` (discrete states: the last ``N_Z`` entries of ``p``,
written only by ``UPDATE``); ``CACHE`` (whether numba caches the compiled code
on disk).

Every sample records the discrete state beside the state (``s_z``), and every
event its value before and after the update (``e_z``: the first ``N_Z``
columns before, the last ``N_Z`` after).
"""

import numpy as np
from numba import njit

from hopsim.hybrid import dop853 as rk
from hopsim.hybrid.outcomes import Status
from hopsim.hybrid.system import START_TOLERANCE, TIE_TIME

_COMPLETED = int(Status.COMPLETED)
_CHATTERING = int(Status.CHATTERING)
_STEP_FAILED = int(Status.STEP_FAILED)
_STEP_LIMIT = int(Status.STEP_LIMIT)
_BUFFER_FULL = int(Status.BUFFER_FULL)
_NON_FINITE = int(Status.NON_FINITE)

# --- bindings (placeholders; rendering replaces this block)
VF = GUARD = RESET = UPDATE = FLOW = EVENT_TIME = MAX_STEP = None
G_PHASE = G_DIR = G_TARGET = G_OUTCOME = G_VIOLATION = None
PH_CLOSED = PH_MAX_DURATION = PH_OVERRUN = None
N_GUARDS = N_Z = 0
CACHE = False
# --- end of bindings


@njit(error_model="numpy")
def all_finite(y):
    """No NaN or infinity in ``y`` (a loop: no temporary array in the step loop)."""
    for v in y:  # noqa: SIM110 - all() over a generator does not compile in numba
        if not np.isfinite(v):
            return False
    return True


@njit(error_model="numpy")
def guard_on_interpolant(k, F, t_a, h, y_a, t, p, buf):
    rk.dense_eval(F, t_a, h, y_a, t, buf)
    return G_DIR[k] * GUARD(k, t, buf, p)


@njit(error_model="numpy")
def locate(k, F, t_a, h, y_a, ga, t_b, gb, p, buf):
    """Root of guard k in (t_a, t_b] with ga < 0 <= gb (direction applied).

    Brent's method (inverse quadratic interpolation, secant, bisection) on
    the step's interpolant, with the tightest bracket lo < root <= hi kept
    alongside; returns hi, the post-trigger end (half-open rule)."""
    if gb == 0.0:
        return t_b
    a, fa, b, fb = t_a, ga, t_b, gb
    lo, hi = t_a, t_b
    c, fc = a, fa
    d = b - a
    e = d
    for _ in range(100):
        if (fb >= 0.0) == (fc >= 0.0):
            c, fc = a, fa
            d = b - a
            e = d
        if abs(fc) < abs(fb):
            a, b, c = b, c, b
            fa, fb, fc = fb, fc, fb
        tol = 2.0 * 2.220446049250313e-16 * max(abs(b), 1.0)
        m = 0.5 * (c - b)
        if abs(m) <= tol or fb == 0.0 or hi - lo <= 2.0 * tol:
            break
        if abs(e) >= tol and abs(fa) > abs(fb):
            s = fb / fa
            if a == c:
                pp = 2.0 * m * s
                q = 1.0 - s
            else:
                q = fa / fc
                r = fb / fc
                pp = s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0))
                q = (q - 1.0) * (r - 1.0) * (s - 1.0)
            if pp > 0.0:
                q = -q
            else:
                pp = -pp
            if 2.0 * pp < min(3.0 * m * q - abs(tol * q), abs(e * q)):
                e = d
                d = pp / q
            else:
                d = m
                e = m
        else:
            d = m
            e = m
        a, fa = b, fb
        if abs(d) > tol:
            b += d
        else:
            b += tol if m > 0.0 else -tol
        fb = guard_on_interpolant(k, F, t_a, h, y_a, b, p, buf)
        if fb >= 0.0:
            hi = min(hi, b)
        else:
            lo = max(lo, b)
    return hi


@njit(cache=CACHE, error_model="numpy")
def kernel(
    t0,
    y0,
    mode0,
    p,
    t_end,
    max_events,
    stop_guard,
    stop_count,
    enabled,
    rtol,
    atol,
    max_steps,
    dt_sample,
    chatter_n,
    chatter_window,
    s_t,
    s_y,
    s_mode,
    s_z,
    e_t,
    e_k,
    e_yb,
    e_ya,
    e_z,
    y_final,
):
    n = y0.shape[0]
    z = p[p.shape[0] - N_Z :]  # the discrete state: a view of p
    sampling = dt_sample > 0.0
    cap_s = s_t.shape[0]
    cap_e = e_t.shape[0]
    y = y0.copy()
    t = t0
    mode = mode0
    n_s = 0
    n_e = 0
    hits = 0
    # "no guard" as an int64, not the literal -1: numba would compile RESET and
    # UPDATE once more for a guard index typed Literal[int](-1)
    no_guard = np.int64(-1)
    just_fired = no_guard
    j_sample = 1  # next sample index on the global grid t0 + j * dt_sample
    K = np.empty((rk.N_STAGES_EXTENDED, n))
    F = np.empty((rk.INTERPOLATOR_POWER, n))
    f_cur = np.empty(n)
    y_new = np.empty(n)
    y_ev = np.empty(n)
    buf = np.empty(n)
    work = np.empty(2 * n)
    armed = np.zeros(N_GUARDS, dtype=np.bool_)
    grazing = np.zeros(N_GUARDS, dtype=np.bool_)  # terminal guards on zero at the phase start
    status = _COMPLETED
    k_end = no_guard
    if sampling:
        s_t[0] = t
        s_y[0, :] = y
        s_mode[0] = mode
        s_z[0, :] = z
        n_s = 1
    while True:
        # --- phase start (after a reset or a closed-form flight too): a state
        # gone non-finite ends the run; a guard already strictly past zero is a violation
        if not all_finite(y):
            status = _NON_FINITE
            break
        violated = no_guard
        for k in range(N_GUARDS):
            if (
                G_PHASE[k] == mode
                and enabled[k]
                and G_VIOLATION[k] >= 0
                and G_DIR[k] * GUARD(k, t, y, p) > START_TOLERANCE
            ):
                violated = k
                break
        if violated >= 0:
            status = G_VIOLATION[violated]
            k_end = violated
            break
        t_phase_end = min(t_end, t + PH_MAX_DURATION[mode])
        k_hit = no_guard
        t_hit = np.inf
        if PH_CLOSED[mode]:
            for k in range(N_GUARDS):
                if G_PHASE[k] == mode and enabled[k] and k != just_fired:
                    tau = EVENT_TIME(k, y, p)
                    if t + tau < t_hit - TIE_TIME:
                        t_hit = t + tau
                        k_hit = k
            t_stop = min(t_hit, t_phase_end)
            if sampling:
                while t0 + j_sample * dt_sample < t_stop:
                    if n_s >= cap_s - 2:
                        return _BUFFER_FULL, -1, n_s, n_e, t, mode
                    ts = t0 + j_sample * dt_sample
                    FLOW(mode, ts - t, y, p, buf)
                    s_t[n_s] = ts
                    s_y[n_s, :] = buf
                    s_mode[n_s] = mode
                    s_z[n_s, :] = z
                    n_s += 1
                    j_sample += 1
            if t_hit > t_phase_end:
                FLOW(mode, t_phase_end - t, y, p, buf)
                y[:] = buf
                t = t_phase_end
                k_hit = no_guard
            else:
                FLOW(mode, t_hit - t, y, p, y_ev)
        else:
            h_max = MAX_STEP(mode, y, p)
            VF(mode, t, y, p, f_cur)
            h = rk.initial_step(VF, mode, t, y, f_cur, p, t_phase_end, h_max, rtol, atol, buf)
            for k in range(N_GUARDS):
                live = G_PHASE[k] == mode and enabled[k] and k != just_fired
                g0 = G_DIR[k] * GUARD(k, t, y, p) if live else 1.0
                armed[k] = g0 < 0.0
                grazing[k] = G_TARGET[k] < 0 and abs(g0) <= START_TOLERANCE
            steps = 0
            while True:
                # --- one accepted step
                min_step = 10.0 * abs(np.nextafter(t, np.inf) - t)
                h = min(h, h_max)
                rejected = False
                while True:
                    if not h >= min_step:  # a NaN step too: t must advance
                        status = _STEP_FAILED
                        break
                    t_new = t + h
                    if t_new > t_phase_end:
                        t_new = t_phase_end
                    h = t_new - t
                    rk.rk_step(VF, mode, t, y, f_cur, h, p, K, y_new, work)
                    err = rk.error_norm(K, h, y, y_new, rtol, atol)
                    if err < 1.0:
                        if err == 0.0:
                            factor = rk.MAX_FACTOR
                        else:
                            factor = min(rk.MAX_FACTOR, rk.SAFETY * err ** (-1.0 / 8.0))
                        if rejected:
                            factor = min(1.0, factor)
                        h_next = h * factor
                        break
                    h *= max(rk.MIN_FACTOR, rk.SAFETY * err ** (-1.0 / 8.0))
                    rejected = True
                if status != _COMPLETED:
                    break
                if not all_finite(y_new):
                    status = _NON_FINITE
                    break
                steps += 1
                dense = False
                # --- guards at the step end
                for k in range(N_GUARDS):
                    if G_PHASE[k] != mode or not enabled[k]:
                        continue
                    gb = G_DIR[k] * GUARD(k, t_new, y_new, p)
                    crossed = armed[k] and gb >= 0.0
                    # a terminal guard on zero at the phase start and past it after the
                    # first step is violated from the start (a touchdown that pulls)
                    grazed = grazing[k] and steps == 1 and gb > START_TOLERANCE
                    if crossed or grazed:
                        if not dense:
                            rk.dense_coefficients(
                                VF, mode, t, h, y, y_new, K[rk.N_STAGES], p, K, F, work
                            )
                            dense = True
                        tr = t
                        if crossed:
                            ga = G_DIR[k] * GUARD(k, t, y, p)
                            tr = locate(k, F, t, h, y, ga, t_new, gb, p, buf)
                        if tr < t_hit - TIE_TIME:
                            t_hit = tr
                            k_hit = k
                    armed[k] = gb < 0.0
                t_stop = min(t_hit, t_new)
                if sampling and t0 + j_sample * dt_sample < t_stop:
                    if not dense:
                        rk.dense_coefficients(
                            VF, mode, t, h, y, y_new, K[rk.N_STAGES], p, K, F, work
                        )
                        dense = True
                    while t0 + j_sample * dt_sample < t_stop:
                        if n_s >= cap_s - 2:
                            return _BUFFER_FULL, -1, n_s, n_e, t, mode
                        ts = t0 + j_sample * dt_sample
                        rk.dense_eval(F, t, h, y, ts, buf)
                        if not all_finite(buf):  # a dense output gone non-finite
                            status = _NON_FINITE
                            break
                        s_t[n_s] = ts
                        s_y[n_s, :] = buf
                        s_mode[n_s] = mode
                        s_z[n_s, :] = z
                        n_s += 1
                        j_sample += 1
                    if status != _COMPLETED:
                        break
                if k_hit >= 0:
                    rk.dense_eval(F, t, h, y, t_hit, y_ev)
                    break
                t = t_new
                y[:] = y_new
                f_cur[:] = K[rk.N_STAGES]
                h = h_next
                if t >= t_phase_end:
                    break
                if steps >= max_steps:
                    status = _STEP_LIMIT
                    break
            if status != _COMPLETED:
                break
        if k_hit < 0:
            # final time or phase overrun, no event
            if t < t_end:
                status = PH_OVERRUN[mode]
            break
        # --- the event: log, reset, update, checks
        if not all_finite(y_ev):  # located on a dense output (or a flow) gone non-finite
            status = _NON_FINITE
            break
        if n_e >= cap_e - 1 or (sampling and n_s >= cap_s - 2):
            return _BUFFER_FULL, -1, n_s, n_e, t, mode
        t = t_hit
        e_t[n_e] = t
        e_k[n_e] = k_hit
        e_yb[n_e, :] = y_ev
        e_z[n_e, :N_Z] = z
        if sampling:
            s_t[n_s] = t
            s_y[n_s, :] = y_ev
            s_mode[n_s] = mode
            s_z[n_s, :] = z
            n_s += 1
        if G_TARGET[k_hit] < 0:
            e_ya[n_e, :] = y_ev
            e_z[n_e, N_Z:] = z
            n_e += 1
            y[:] = y_ev
            status = G_OUTCOME[k_hit]
            k_end = k_hit
            break
        RESET(k_hit, t, y_ev, p, y)
        UPDATE(k_hit, t, y, p)
        e_ya[n_e, :] = y
        e_z[n_e, N_Z:] = z
        changed = mode != G_TARGET[k_hit]
        for i in range(n):
            changed = changed or y[i] != y_ev[i]
        for i in range(N_Z):
            changed = changed or z[i] != e_z[n_e, i]
        n_e += 1
        mode = G_TARGET[k_hit]
        just_fired = k_hit
        if sampling and changed:
            s_t[n_s] = t
            s_y[n_s, :] = y
            s_mode[n_s] = mode
            s_z[n_s, :] = z
            n_s += 1
        if k_hit == stop_guard:
            hits += 1
            if hits >= stop_count:
                k_end = k_hit
                break
        if n_e >= max_events:
            break
        if n_e >= chatter_n and t - e_t[n_e - chatter_n] < chatter_window:
            status = _CHATTERING
            k_end = k_hit
            break
    y_final[:] = y
    if sampling and status != _BUFFER_FULL and s_t[n_s - 1] < t:
        s_t[n_s] = t
        s_y[n_s, :] = y
        s_mode[n_s] = mode
        s_z[n_s, :] = z
        n_s += 1
    return status, k_end, n_s, n_e, t, mode
