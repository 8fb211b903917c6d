"""Numbers read off a trajectory, by name, for scenario comparisons.

Expressions (the ``ours`` field of a scenario's ``[[compare]]`` rows):

``steps``
    completed steps (lift-offs) before the run ended.
``t_final``
    the time the run ended (a fall, the final time ...).
``energy``
    total energy E at the start.
``event:KIND:I:before|after:NAME``
    state coordinate, discrete state or observable NAME just before/after the I-th event of KIND;
    I counts from 1, a negative I from the end (−1: the last event).
``apex_change:NAME:N``
    largest change of NAME between the last N apexes.
``spread:KIND:before|after:NAME:N[:STEP]``
    max − min of NAME over the last N events of KIND, every STEP-th counted
    back from the last (STEP = 2 tests a two-periodic gait).
``max_abs:KIND:before|after:NAME:N``
    largest |NAME| over the last N events of KIND.
``change:KIND:before|after:NAME:T0:T1``
    NAME at the last event of KIND before time T1 minus NAME at the first one
    after T0 (how much a schedule moved it).
``abs_change:KIND:before|after:NAME:T0:T1``
    the same for |NAME| (how much an effort grew, whatever its sign).
``settle_time:KIND:before|after:NAME:TOL``
    the time of the first event of KIND from which on NAME stays within TOL of
    its value at the last one (how fast an adaptation converged).
``step_spread:T_s|T_f:N``
    max − min of the stance or flight time over the last N complete steps (the
    last stance of a run that ends in stance is cut short and left out).
``touchdown_loss:I``
    energy lost at the I-th touchdown, E⁻ − E⁺.
``jump:KIND:I:NAME``
    NAME just after the I-th event of KIND minus just before it (what a reset
    changes, e.g. a velocity an impact must keep).
``peak:NAME``
    largest |NAME| over the samples of the run (a state coordinate or an
    observable, e.g. a closed loop's input).
``phase_spread:NAME:PHASE``
    largest max − min of NAME over one stretch of consecutive samples in
    PHASE (a quantity a phase conserves: the energy of a passive model, a
    flight's angular momentum), :func:`phase_spread`.
"""

from __future__ import annotations

import numpy as np

from .hybrid.trajectory import Event, Trajectory
from .params import ParameterError


def event_value(traj: Trajectory, event: Event, name: str, after: bool) -> float:
    """A state coordinate, discrete state or observable at one side of an event."""
    if traj.has(name):
        return traj.event_value(event, name, after)
    y = event.y_after if after else event.y_before
    z = event.z_after if after else event.z_before
    phase = event.phase_after if after else event.phase_before
    mode = np.array([traj.phase_names.index(phase)], dtype=np.int64)
    obs = traj.model.observe(y[None, :], mode, np.array([event.t]), z[None, :])
    if name not in obs:
        known = ", ".join([*traj.state_names, *traj.discrete_names, *obs])
        raise ParameterError(f"unknown quantity {name!r}; known: {known}")
    return float(obs[name][0])


def phase_spread(values: np.ndarray, mode: np.ndarray, phase: int) -> float | None:
    """The largest max − min of ``values`` over one stretch of consecutive
    samples whose ``mode`` is ``phase`` (None if no stretch has two samples)."""
    inside = np.concatenate([[False], np.asarray(mode) == phase, [False]])
    edges = np.flatnonzero(np.diff(inside.astype(np.int8)))
    spreads = [np.ptp(values[a:b]) for a, b in zip(edges[::2], edges[1::2], strict=True)
               if b - a >= 2]  # fmt: skip
    return float(max(spreads)) if spreads else None


def _samples(traj: Trajectory, name: str, form: str) -> np.ndarray:
    """A state coordinate or an observable at every sample of ``traj``."""
    values = traj.x(name) if name in traj.state_names else traj.observables.get(name)
    if values is None:
        known = ", ".join([*traj.state_names, *traj.observables])
        raise ParameterError(f"{form}: unknown quantity {name!r}; known: {known}")
    return values


def _nth(traj: Trajectory, kind: str, index: str) -> Event | None:
    """The I-th event of ``kind`` (from 1; −1 the last, −2 the one before ...)."""
    events = traj.events_of(kind)
    i = int(index)
    if i < 0:
        i += len(events) + 1
    return events[i - 1] if 0 < i <= len(events) else None


def _last_values(
    traj: Trajectory, kind: str, side: str, name: str, n: int, step: int = 1
) -> list[float]:
    """NAME on ``side`` ("before"/"after") of the last ``n`` events of ``kind``,
    every ``step``-th counted back from the last one."""
    events = traj.events_of(kind)[::-1][::step][:n]
    return [event_value(traj, e, name, side == "after") for e in events]


def evaluate(traj: Trajectory, expr: str) -> float | None:
    """Value of ``expr`` on ``traj``; None when the run has no such event."""
    head, *args = expr.split(":")
    if head == "t_final" and not args:
        return float(traj.t_final)
    if head == "steps" and not args:
        return float(len(traj.events_of("liftoff")))
    if head == "energy" and not args:
        return float(traj.observables["E_total"][0])
    if head == "event" and len(args) == 4 and args[2] in ("before", "after"):
        ev = _nth(traj, args[0], args[1])
        return None if ev is None else event_value(traj, ev, args[3], args[2] == "after")
    if head == "apex_change" and len(args) == 2:
        vals = _last_values(traj, "apex", "before", args[0], int(args[1]))
        return float(np.ptp(vals)) if len(vals) >= 2 else None
    if head == "spread" and len(args) in (4, 5) and args[1] in ("before", "after"):
        step = int(args[4]) if len(args) == 5 else 1
        vals = _last_values(traj, args[0], args[1], args[2], int(args[3]), step)
        return float(np.ptp(vals)) if len(vals) >= 2 else None
    if head == "max_abs" and len(args) == 4 and args[1] in ("before", "after"):
        vals = _last_values(traj, args[0], args[1], args[2], int(args[3]))
        return float(np.max(np.abs(vals))) if vals else None
    if head in ("change", "abs_change") and len(args) == 5 and args[1] in ("before", "after"):
        t0, t1 = float(args[3]), float(args[4])
        inside = [e for e in traj.events_of(args[0]) if t0 <= e.t < t1]
        if len(inside) < 2:
            return None
        side = args[1] == "after"
        first, last = (event_value(traj, e, args[2], side) for e in (inside[0], inside[-1]))
        return abs(last) - abs(first) if head == "abs_change" else last - first
    if head == "settle_time" and len(args) == 4 and args[1] in ("before", "after"):
        events = traj.events_of(args[0])
        if len(events) < 2:
            return None
        vals = np.array([event_value(traj, e, args[2], args[1] == "after") for e in events])
        outside = np.flatnonzero(np.abs(vals - vals[-1]) > float(args[3]))
        return float(events[outside[-1] + 1 if outside.size else 0].t)
    if head == "step_spread" and len(args) == 2 and args[0] in ("T_s", "T_f"):
        rows = traj.step_durations()
        if rows and traj.phase_names[traj.mode[-1]] == "stance":
            rows = rows[:-1]
        vals = [r[args[0]] for r in rows[-int(args[1]) :]]
        return float(np.max(vals) - np.min(vals)) if len(vals) >= 2 else None
    if head == "touchdown_loss" and len(args) == 1:
        ev = _nth(traj, "touchdown", args[0])
        if ev is None:
            return None
        return event_value(traj, ev, "E_total", False) - event_value(traj, ev, "E_total", True)
    if head == "jump" and len(args) == 3:
        ev = _nth(traj, args[0], args[1])
        if ev is None:
            return None
        return event_value(traj, ev, args[2], True) - event_value(traj, ev, args[2], False)
    if head == "peak" and len(args) == 1:
        values = _samples(traj, args[0], head)
        return float(np.max(np.abs(values))) if len(values) else None
    if head == "phase_spread" and len(args) == 2:
        if args[1] not in traj.phase_names:
            raise ParameterError(f"phase_spread: no phase {args[1]!r}; phases: {traj.phase_names}")
        values = _samples(traj, args[0], head)
        return phase_spread(values, traj.mode, traj.phase_names.index(args[1]))
    raise ParameterError(f"cannot read metric {expr!r}; see hopsim.metrics for the forms")


# --------------------------------------------------------------------------- controlled runs


def friction_needed(F_x: np.ndarray, F_z: np.ndarray) -> float:
    """The smallest friction coefficient μ that keeps the foot from slipping,
    max |F_x|/F_z over samples that press on the ground (F_z > 0); the friction
    cone |F_T| ≤ μ F_N of P (3.10)–(3.11). NaN when the foot never presses."""
    pressing = F_z > 0.0
    return float(np.max(np.abs(F_x[pressing]) / F_z[pressing])) if pressing.any() else np.nan


def step_metrics(traj: Trajectory) -> list[dict[str, float]]:
    """Per step of a controlled run — a stance phase with the flight before it
    (controllers act in both: Raibert's foot placement, Hyon–Emura's flight
    torques): peak |input|, in the whole step and in its flight; control work
    ∫ (f ṙ + τ (φ̇ − α̇) ...) dt over the step (S eq. (38); f q̇ for the hopper,
    eq. (14)); the smallest normal ground force in the stance and the friction it
    needs (:func:`friction_needed`); and μ_TD (eq. (52),
    (57)) at the touchdown where the plant defines it."""
    obs, names = traj.observables, traj.model.controller.input_names

    def rate(name: str):  # a state coordinate or an observable (e.g. a joint rate)
        return traj.x(name) if name in traj.state_names else obs[name]

    # inputs that do work on a rate (a stiffness change ΔK_h does not enter the power)
    rates = {u: rate(r) for u, r in traj.model.plant.input_rates.items() if u in names}
    power = sum(obs[u] * rates[u] for u in rates)
    mu = (
        {e.t: event_value(traj, e, "mu_TD", after=False) for e in traj.events_of("touchdown")}
        if "mu_TD" in obs
        else {}
    )
    rows = []
    previous_end = traj.t_start
    for i, (a, b) in enumerate(traj.phase_intervals("stance")):
        stance = (traj.t >= a) & (traj.t <= b) & (traj.mode == 1)
        step = (traj.t >= previous_end) & (traj.t <= b)
        flight = step & (traj.mode == 0)
        previous_end = b
        if stance.sum() < 2:
            continue
        row = {"step": i + 1, "t_touchdown": float(a)}
        for u in names:
            row[f"peak_abs_{u}"] = float(np.max(np.abs(obs[u][step])))
            row[f"peak_abs_{u}_flight"] = (
                float(np.max(np.abs(obs[u][flight]))) if flight.any() else 0.0
            )
        row["work"] = float(np.trapezoid(power[step], traj.t[step]))
        row["min_normal_force"] = float(np.min(obs["F_z"][stance]))
        F_x = obs.get("F_x", np.zeros_like(obs["F_z"]))  # a 1D hopper has no tangential force
        row["friction_needed"] = friction_needed(F_x[stance], obs["F_z"][stance])
        if a in mu:
            row["mu_TD"] = float(mu[a])
        rows.append(row)
    return rows


def apex_targets(traj: Trajectory) -> list[dict[str, float]]:
    """Each apex height z_c beside the target z_des the controller held for that
    jump (its state just before the apex update); empty without a ``z_des``."""
    if not traj.has("z_des"):
        return []
    rows = []
    for k, e in enumerate(traj.events_of("apex")):
        z = event_value(traj, e, "z_c", after=False)
        target = traj.event_value(e, "z_des", after=False)
        rows.append(
            {"jump": k + 1, "t": e.t, "z_c": z, "z_des": target, "rel_error": z / target - 1.0}
        )
    return rows
