"""Numbers read off a trajectory, by name, for scenario comparisons.

Expressions (the ``ours`` field of a scenario's ``[[compare]]`` rows):

``steps``
    completed steps (lift-offs) before the run ended.
``energy``
    total energy E at the start.
``event:KIND:I:before|after:NAME``
    state coordinate or observable NAME just before/after the I-th event of KIND.
``apex_change:NAME:N``
    largest change of NAME between the last N apexes.
``touchdown_loss:I``
    energy lost at the I-th touchdown, E⁻ − E⁺.
"""

from __future__ import annotations

import numpy as np

from .hybrid.trajectory import Event, Trajectory
from .params import ParameterError


def event_value(traj: Trajectory, event: Event, name: str, after: bool) -> float:
    """A state coordinate or an observable at one side of an event."""
    y = event.y_after if after else event.y_before
    if name in traj.state_names:
        return float(y[traj.state_names.index(name)])
    phase = event.phase_after if after else event.phase_before
    mode = np.array([traj.phase_names.index(phase)], dtype=np.int64)
    obs = traj.model.observables(y[None, :], mode)
    if name not in obs:
        known = ", ".join([*traj.state_names, *obs])
        raise ParameterError(f"unknown quantity {name!r}; known: {known}")
    return float(obs[name][0])


def _nth(traj: Trajectory, kind: str, index: str) -> Event | None:
    events = traj.events_of(kind)
    i = int(index)
    return events[i - 1] if 0 < i <= len(events) else None


def evaluate(traj: Trajectory, expr: str) -> float | None:
    """Value of ``expr`` on ``traj``; None when the run has no such event."""
    head, *args = expr.split(":")
    if head == "steps" and not args:
        return float(len(traj.events_of("liftoff")))
    if head == "energy" and not args:
        return float(traj.observables["E_total"][0])
    if head == "event" and len(args) == 4 and args[2] in ("before", "after"):
        ev = _nth(traj, args[0], args[1])
        return None if ev is None else event_value(traj, ev, args[3], args[2] == "after")
    if head == "apex_change" and len(args) == 2:
        apexes = traj.events_of("apex")[-int(args[1]) :]
        if len(apexes) < 2:
            return None
        vals = [event_value(traj, e, args[0], after=False) for e in apexes]
        return float(np.max(vals) - np.min(vals))
    if head == "touchdown_loss" and len(args) == 1:
        ev = _nth(traj, "touchdown", args[0])
        if ev is None:
            return None
        return event_value(traj, ev, "E_total", False) - event_value(traj, ev, "E_total", True)
    raise ParameterError(f"cannot read metric {expr!r}; see hopsim.metrics for the forms")
