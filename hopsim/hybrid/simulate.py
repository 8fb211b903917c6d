"""One entry point for both engines: :func:`simulate` returns a Trajectory."""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

import numpy as np

from ..params import ParameterError
from .compiled import build_kernel
from .outcomes import REMEDY, Outcome, Status
from .raw import RawRun, RunOptions
from .trajectory import Event, Trajectory
from .validation import (
    MAX_SAMPLES,
    check_dt_sample,
    check_sample_budget,
    check_state,
    check_times,
    check_tolerances,
)

if TYPE_CHECKING:
    from ..models.base import Model

Backend = Literal["compiled", "reference"]
BACKENDS = ("compiled", "reference")
INITIAL_SAMPLES = 1 << 17  # first sample buffer; a longer run grows it (x4 per retry)


def _sample_capacity(o: RunOptions, cap_e: int) -> int:
    """Samples a run can store at most with fewer than ``cap_e`` events: the
    uniform grid plus two per event and the end (1 without sampling)."""
    if o.dt_sample <= 0.0:
        return 1
    return int((o.t_end - o.t0) / o.dt_sample) + 2 * cap_e + 16


def _run_compiled(system, y0: np.ndarray, mode0: int, p: np.ndarray, o: RunOptions) -> RawRun:
    kernel = build_kernel(system)
    n, n_z = y0.shape[0], system.n_discrete
    cap_e = min(o.max_events, 4096) + 2
    cap_s = min(_sample_capacity(o, cap_e), INITIAL_SAMPLES)
    while True:
        s_t, s_y, s_mode = np.empty(cap_s), np.empty((cap_s, n)), np.empty(cap_s, np.int64)
        e_t, e_k = np.empty(cap_e), np.empty(cap_e, np.int64)
        e_yb, e_ya, y_final = np.empty((cap_e, n)), np.empty((cap_e, n)), np.empty(n)
        s_z, e_z = np.empty((cap_s, n_z)), np.empty((cap_e, 2 * n_z))
        p_run = p.copy()  # updates write the discrete state: every attempt starts afresh
        status, k_end, n_s, n_e, t, mode = kernel(
            o.t0, y0, mode0, p_run, o.t_end, o.max_events, o.stop_guard, o.stop_count,
            o.enabled, o.rtol, o.atol, o.max_steps, o.dt_sample, o.chatter_n,
            o.chatter_window, s_t, s_y, s_mode, s_z, e_t, e_k, e_yb, e_ya, e_z, y_final,
        )  # fmt: skip
        if status != Status.BUFFER_FULL:
            break
        # run again from the start with the full buffer enlarged
        if n_e >= cap_e - 1:
            cap_e *= 2
        if n_s >= cap_s - 2:
            cap_s = min(4 * cap_s, _sample_capacity(o, cap_e))
    p[:] = p_run
    run = RawRun(sampling=o.dt_sample > 0.0, z=p[len(p) - n_z :])
    run.s_t, run.s_y, run.s_mode = list(s_t[:n_s]), list(s_y[:n_s]), list(s_mode[:n_s])
    run.s_z = list(s_z[:n_s])
    run.e_t, run.e_k = list(e_t[:n_e]), [int(k) for k in e_k[:n_e]]
    run.e_yb, run.e_ya = list(e_yb[:n_e]), list(e_ya[:n_e])
    run.e_zb, run.e_za = list(e_z[:n_e, :n_z]), list(e_z[:n_e, n_z:])
    return run.finish(Status(status), int(k_end), t, y_final, int(mode))


def _outcome(system, run: RawRun) -> Outcome:
    status = run.status
    where = f"at t = {run.t:.6g} s"
    if status == Status.COMPLETED:
        return Outcome(status, f"completed {where}")
    if run.k_end >= 0:
        g = system.guards[run.k_end]
        what = g.description or g.name
        if (
            g.start_violation is not None
            and status == g.start_violation
            and (not run.e_k or run.e_k[-1] != run.k_end or run.e_t[-1] != run.t)
        ):
            what = f"{what} already at the start of {g.phase}"
        return Outcome(status, f"{status.name.lower()}: {what} {where}; {g.remedy_for(status)}")
    return Outcome(status, f"{status.name.lower()} {where}; {REMEDY[status]}")


def simulate(
    model: Model,
    y0: np.ndarray | None = None,
    *,
    z0: np.ndarray | None = None,
    phase: str | None = None,
    t0: float = 0.0,
    t_end: float = 10.0,
    max_events: int = 1_000_000,
    stop_at: str | None = None,
    stop_count: int = 1,
    disable: tuple[str, ...] = (),
    backend: Backend = "compiled",
    rtol: float = 1e-11,
    atol: float = 1e-12,
    dt_sample: float = 1e-3,
    chatter_n: int = 10,
    chatter_window: float = 1e-4,
    max_steps: int = 1_000_000,
    max_samples: int = MAX_SAMPLES,
    check_start: bool = True,
) -> Trajectory:
    """Run ``model`` from ``y0`` until ``t_end``, ``max_events`` events, the
    ``stop_count``-th event of guard ``stop_at``, or a terminal outcome.

    ``z0`` is the discrete state at the start (a controller's event-held
    values, :mod:`.system`); by default ``model.discrete_state(y0)``.
    ``dt_sample`` is the spacing of the uniform sample grid (0: events only);
    ``disable`` names guards to ignore (e.g. ``("bottom",)`` for return maps).
    A run whose uniform samples would exceed ``max_samples`` is refused up front.
    ``check_start=False`` skips the model's own checks of ``y0``
    (``validate_state``), as a return map does for the points it lifts: a
    shooting method perturbs a lift-off point whose toe is on the ground.
    Physics outcomes are reported in ``Trajectory.outcome``; misuse (a non-finite
    or absurd state, time or tolerance; see :mod:`.validation`) raises
    :class:`~hopsim.params.ParameterError`.
    """
    system = model.system
    # plain Python/NumPy scalars: an int where a float is expected would make
    # numba compile the kernel a second time
    t0, t_end, rtol, atol = float(t0), float(t_end), float(rtol), float(atol)
    dt_sample, chatter_window = float(dt_sample), float(chatter_window)
    max_events, stop_count, chatter_n, max_steps, max_samples = (
        int(max_events),
        int(stop_count),
        int(chatter_n),
        int(max_steps),
        int(max_samples),
    )
    if backend not in BACKENDS:
        raise ParameterError(f"backend must be one of {', '.join(BACKENDS)}, got {backend!r}")
    mode0 = system.phase_index(phase or model.initial_phase)
    y0 = model.state() if y0 is None else np.array(y0, dtype=float)
    if y0.shape != (system.n,):
        raise ParameterError(f"y0 must have shape ({system.n},) for {model.name}, got {y0.shape}")
    check_state(y0, system.state_names)
    if check_start:
        model.validate_state(y0, mode0)
    check_times(t0, t_end)
    check_tolerances(rtol, atol)
    check_dt_sample(dt_sample)
    check_sample_budget(t0, t_end, dt_sample, max_samples)
    if max_events < 1 or stop_count < 1:
        raise ParameterError("max_events and stop_count must be at least 1")
    stop_guard = -1 if stop_at is None else _guard_by_name_or_kind(system, stop_at)
    enabled = np.ones(len(system.guards), dtype=np.bool_)
    for name in disable:
        enabled[system.guard_index(name)] = False
    z0 = model.discrete_state(y0) if z0 is None else np.array(z0, dtype=float)
    if z0.shape != (system.n_discrete,):
        raise ParameterError(
            f"z0 must have shape ({system.n_discrete},) for {model.name} "
            f"({', '.join(system.discrete_names) or 'no discrete states'}), got {z0.shape}"
        )
    check_state(z0, system.discrete_names, "discrete state z0")
    p = np.concatenate([model.pack(), z0])  # the discrete state ends p (see .system)
    options = RunOptions(
        t0=t0, t_end=t_end, max_events=max_events, stop_guard=stop_guard,
        stop_count=stop_count, enabled=enabled, rtol=rtol, atol=atol, max_steps=max_steps,
        dt_sample=dt_sample, chatter_n=chatter_n, chatter_window=chatter_window,
    )  # fmt: skip
    if backend == "compiled":
        engine = _run_compiled
    else:  # scipy's solve_ivp: imported only when asked for (it costs a process ~0.3 s)
        from .reference import run_reference

        engine = run_reference
    run = engine(system, y0, mode0, p, options)
    events = [
        Event(
            t=float(t),
            guard=system.guards[k].name,
            kind=system.guards[k].kind,
            phase_before=system.guards[k].phase,
            phase_after=system.guards[k].target or system.guards[k].phase,
            y_before=np.asarray(yb),
            y_after=np.asarray(ya),
            z_before=np.asarray(zb),
            z_after=np.asarray(za),
        )
        for t, k, yb, ya, zb, za in zip(
            run.e_t, run.e_k, run.e_yb, run.e_ya, run.e_zb, run.e_za, strict=True
        )
    ]
    y = np.array(run.s_y) if run.s_y else np.zeros((0, system.n))
    z = np.array(run.s_z) if run.s_z else np.zeros((0, system.n_discrete))
    traj = Trajectory(
        model=model,
        t=np.array(run.s_t),
        y=y,
        mode=np.array(run.s_mode, dtype=np.int64),
        z=z,
        events=events,
        outcome=_outcome(system, run),
        backend=backend,
        t_start=t0,
        phase_start=mode0,
        t_final=run.t,
        y_start=y0,
        params=p,
    )
    _check_finite(traj)
    return traj


def _guard_by_name_or_kind(system, name: str) -> int:
    for k, g in enumerate(system.guards):
        if g.name == name:
            return k
    return system.guard_index(name)  # raises with the list of known guards


def _check_finite(traj: Trajectory) -> None:
    """No NaN reaches a report silently: a non-finite sample is a bug or a
    singularity, and the run says so; the samples end before it (e.g. a stance
    integrated at rtol = atol = 0.5 that blows up, found by the fuzz suite)."""
    if traj.y.size and not np.all(np.isfinite(traj.y)):
        first = int(np.argmax(~np.all(np.isfinite(traj.y), axis=1)))
        traj.outcome = Outcome(
            Status.NON_FINITE,
            f"non-finite state at t = {traj.t[first]:.6g} s; {REMEDY[Status.NON_FINITE]}",
        )
        traj.t, traj.y, traj.mode = traj.t[:first], traj.y[:first], traj.mode[:first]
        traj.z = traj.z[:first]
