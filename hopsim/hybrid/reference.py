"""The reference engine: scipy ``solve_ivp`` (DOP853) with terminal events.

Every phase, closed-form ones included, is integrated numerically, so this path
checks the compiled engine and the closed forms independently. The half-open
trigger rule of :mod:`.system` is enforced by wrapping each guard: until the
guard has been seen strictly on its pre-trigger side at a step end it reports a
post-side value, so scipy never sees a crossing at the phase start.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from .outcomes import Status
from .raw import RawRun, RunOptions
from .system import START_TOLERANCE, TIE_TIME, HybridSystem


class _Grazed(Exception):
    """Raised by a guard's event: terminal guard ``k``, on zero at the phase
    start, is past zero at the first step's end, so it is violated from the
    start (the trigger rule of :mod:`.system`)."""

    def __init__(self, k: int):
        super().__init__(k)
        self.k = k


def _armed_event(
    system: HybridSystem, k: int, p: np.ndarray, t_start: float, g0: float | None, closed: bool
):
    """Guard ``k`` as a scipy event under the trigger rule of :mod:`.system`;
    ``g0``: its value (direction applied) at the phase start, ``None`` if it is
    disarmed there (it produced the phase's event); ``closed``: the phase has a
    closed form (the kernel's flow: no grazing rule there)."""
    d = float(system.guards[k].direction)
    grazing = (
        not closed
        and g0 is not None
        and system.guards[k].target is None
        and abs(g0) <= START_TOLERANCE
    )
    state = {"armed": g0 is not None and g0 < 0.0, "grazing": grazing}

    def event(t: float, y: np.ndarray) -> float:
        v = d * system.guard(k, t, y, p)
        if state["grazing"] and t > t_start:  # the first step's end
            state["grazing"] = False
            if not state["armed"] and v > START_TOLERANCE:
                raise _Grazed(k)
        if state["armed"]:
            return v
        if v < 0.0 and t > t_start:
            state["armed"] = True
            return v
        return 1.0

    event.state = state
    event.terminal = True
    event.direction = 1.0
    return event


def _tie_winner(system, p, ks, i, events, sol, t_ev):
    """Apply the tie rule of :mod:`.system`: scipy stops at the numerically first
    root, but a guard declared earlier whose root lies within ``TIE_TIME`` of it
    wins (e.g. lift-off over contact loss when both forces vanish at r = r0)."""
    t_lo = float(sol.t[-2]) if len(sol.t) > 1 else float(sol.t[0])
    t_hi = t_ev + TIE_TIME
    for j in range(i):
        k = ks[j]
        d = float(system.guards[k].direction)

        def value(s: float, k: int = k, d: float = d) -> float:
            return d * system.guard(k, s, sol.sol(s), p)

        if events[j].state["armed"] and value(t_lo) < 0.0 <= value(t_hi):
            t_j = brentq(value, t_lo, t_hi, xtol=1e-15, rtol=4 * np.finfo(float).eps)
            return k, float(t_j), sol.sol(t_j).copy()
    return ks[i], t_ev, sol.y_events[i][0].copy()


def _terminal(
    run: RawRun, system: HybridSystem, k: int, t: float, y: np.ndarray, mode: int, z: np.ndarray
) -> RawRun:
    """End ``run`` at terminal guard ``k``'s event (t, y)."""
    run.event(t, k, y, y, mode, mode, z.copy())
    return run.finish(system.guards[k].outcome, k, t, y, mode)


EVALUATIONS_PER_STEP = 12  # DOP853's stages of one step


class _StepBudgetSpent(Exception):
    """Raised by the field when a phase has spent its step budget."""


def run_reference(
    system: HybridSystem, y0: np.ndarray, mode0: int, p: np.ndarray, o: RunOptions
) -> RawRun:
    """Same contract as the compiled kernel, returned as a :class:`RawRun`
    (``o.max_steps`` bounds each phase as in the kernel, counted as
    :data:`EVALUATIONS_PER_STEP` evaluations of the field per step: scipy has no
    step budget of its own, and a stiff start could run it for hours)."""
    t0, t_end, dt_sample, enabled = o.t0, o.t_end, o.dt_sample, o.enabled
    z = p[len(p) - system.n_discrete :]  # the discrete state, updated in place
    run = RawRun.start(t0, y0, mode0, sampling=dt_sample > 0.0, z=z)
    t, y, mode = t0, np.array(y0, dtype=float), mode0
    j_sample, hits, just_fired = 1, 0, -1
    while True:
        if not np.all(np.isfinite(y)):  # as the kernel: checked at every phase start
            return run.finish(Status.NON_FINITE, -1, t, y, mode)
        ks = [k for k in system.guards_of(mode) if enabled[k]]
        for k in ks:
            g = system.guards[k]
            if g.start_violation is not None and (
                g.direction * system.guard(k, t, y, p) > START_TOLERANCE
            ):
                return run.finish(g.start_violation, k, t, y, mode)
        phase = system.phases[mode]
        t_phase_end = min(t_end, t + phase.max_duration)

        evaluations = [0]

        def fun(tt: float, yy: np.ndarray, mode: int = mode, evaluations=evaluations) -> np.ndarray:
            evaluations[0] += 1
            if evaluations[0] > EVALUATIONS_PER_STEP * o.max_steps:
                raise _StepBudgetSpent
            dy = np.empty_like(yy)
            system.vector_field(mode, tt, yy, p, dy)
            return dy

        events = [
            _armed_event(
                system,
                k,
                p,
                t,
                None if k == just_fired else system.guards[k].direction * system.guard(k, t, y, p),
                phase.closed_form,
            )
            for k in ks
        ]
        max_step = np.inf if system.max_step is None else system.max_step(mode, y, p)
        try:
            sol = solve_ivp(
                fun,
                (t, t_phase_end),
                y,
                method="DOP853",
                rtol=o.rtol,
                atol=o.atol,
                events=events,
                dense_output=True,
                max_step=max_step,
            )
        except ValueError as err:  # brentq on a guard of a dense output gone NaN
            if "NaN" not in str(err):
                raise
            return run.finish(Status.NON_FINITE, -1, t, y, mode)
        except _StepBudgetSpent:  # as the kernel; the run ends at the phase start
            return run.finish(Status.STEP_LIMIT, -1, t, y, mode)
        except _Grazed as hit:  # as the kernel; the run ends at the phase start
            return _terminal(run, system, hit.k, t, y, mode, z)
        if sol.status == -1:
            return run.finish(Status.STEP_FAILED, -1, float(sol.t[-1]), sol.y[:, -1], mode)
        fired = [(te[0], i) for i, te in enumerate(sol.t_events) if len(te)]
        t_stop = min(fired)[0] if fired else float(sol.t[-1])
        if dt_sample > 0.0:
            while t0 + j_sample * dt_sample < t_stop:
                ts = t0 + j_sample * dt_sample
                y_s = sol.sol(ts)
                if not np.all(np.isfinite(y_s)):  # as the kernel: a dense output gone non-finite
                    return run.finish(Status.NON_FINITE, -1, t, y, mode)
                run.sample(ts, y_s, mode)
                j_sample += 1
        if not fired:
            t, y = float(sol.t[-1]), sol.y[:, -1].copy()
            status = Status.COMPLETED if t >= t_end else phase.overrun
            return run.finish(status, -1, t, y, mode)
        t_ev, i = min(fired)
        k, t_hit, y_ev = _tie_winner(system, p, ks, i, events, sol, float(t_ev))
        if not np.all(np.isfinite(y_ev)):  # as the kernel
            return run.finish(Status.NON_FINITE, -1, t, y, mode)
        t = t_hit
        g = system.guards[k]
        if g.target is None:
            return _terminal(run, system, k, t, y_ev, mode, z)
        z_before = z.copy()
        y = np.empty_like(y_ev)
        system.reset(k, t, y_ev, p, y)
        system.on_event(k, t, y, p)
        new_mode = system.phase_index(g.target)
        run.event(t, k, y_ev, y, mode, new_mode, z_before)
        mode, just_fired = new_mode, k
        if k == o.stop_guard:
            hits += 1
            if hits >= o.stop_count:
                return run.finish(Status.COMPLETED, k, t, y, mode)
        n_e = len(run.e_t)
        if n_e >= o.max_events:
            return run.finish(Status.COMPLETED, -1, t, y, mode)
        if n_e >= o.chatter_n and t - run.e_t[n_e - o.chatter_n] < o.chatter_window:
            return run.finish(Status.CHATTERING, k, t, y, mode)
