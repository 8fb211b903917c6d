"""Per-step figures of a run (Stivala 2023 style).

* :func:`plot_step_angles`: the Poincaré images of the leg and body angles, α
  and φ just after every touchdown (TD⁺) and just before every lift-off (LO⁻)
  against the step number (S Fig. 51, 57, 69, 76, 85), for any model whose
  state has ``alpha`` (and ``phi`` if present).
* :func:`plot_step_states`: controller quantities that hold for one step, the
  value just after each lift-off (S Fig. 70, 77, 86: the Hyon–Emura torques
  τ1, τ2), from the controller's ``step_states``.
* :func:`plot_time_states`: controller states against time, a staircase where
  they change at events (S Fig. 83, 89, 92, 104: the hip stiffness K_h), from
  the controller's ``time_states``.

A controller declares the two tuples as class attributes (``ClassVar[tuple[str,
...]]``) and gives units in ``state_units`` (name → unit); a controller that
declares neither gets no figure. The data of each figure come from small
functions (:func:`step_angles`, :func:`step_values`) so tests can hold the
plotted numbers against the event log.

The n-th touchdown and the n-th lift-off of the run are step n (a run started
in stance lifts off before its first touchdown).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.ticker import MaxNLocator

from .frame import (
    event_handle,
    fig_legend,
    new_figure,
    put_message,
    put_title,
    run_data,
    shade_phase,
    stance_handle,
    time_xlim,
    wrap_angle,
)
from .style import EVENT_STYLE, state_label

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..hybrid.trajectory import Trajectory

ANGLES = ("alpha", "phi")  # leg and body angle (S Table 7)
# the Poincaré sections of the angle images: (event kind, use the state after it)
ANGLE_EVENTS = (("touchdown", True), ("liftoff", False))


# --------------------------------------------------------------------------- data


def angle_names(traj: Trajectory) -> tuple[str, ...]:
    """The leg and body angles the model's state has (empty without ``alpha``)."""
    names = traj.state_names
    return tuple(n for n in ANGLES if n in names) if "alpha" in names else ()


def event_values(traj: Trajectory, kind: str, name: str, after: bool) -> np.ndarray:
    """State or discrete state ``name`` at every event of ``kind``, after or
    before its reset and update."""
    return traj.event_values(kind, name, after)


def step_angles(traj: Trajectory, name: str, kind: str, after: bool) -> tuple[np.ndarray, ...]:
    """(step numbers 1, 2, ..., angle ``name`` at each event ``kind``); angles
    beyond ±π (a somersault, CONVENTIONS.md) are wrapped to [−π, π)."""
    v = event_values(traj, kind, name, after)
    v = np.where(np.abs(v) > math.pi, wrap_angle(v), v)
    return np.arange(1, v.size + 1), v


def controller_of(traj: Trajectory):
    """The controller of a closed-loop run, None for a passive one."""
    return getattr(traj.model, "controller", None)


def declared(traj: Trajectory, attribute: str) -> tuple[str, ...]:
    """The controller's ``step_states`` or ``time_states`` (empty if it declares
    none, or for a passive run), restricted to states the run has."""
    names = getattr(controller_of(traj), attribute, ())
    return tuple(n for n in names if traj.has(n))


def step_values(traj: Trajectory, name: str) -> tuple[np.ndarray, np.ndarray]:
    """(step numbers, controller state ``name`` just after each lift-off): the
    value the controller set for the coming flight (S Fig. 70: τ1, τ2)."""
    v = event_values(traj, "liftoff", name, after=True)
    return np.arange(1, v.size + 1), v


def _column(traj: Trajectory, d, name: str) -> np.ndarray:
    """State or discrete state ``name`` at the plotted samples ``d``."""
    if name in traj.discrete_names:
        return d.z[:, traj.discrete_names.index(name)]
    return d.y[:, traj.state_names.index(name)]


def _label(traj: Trajectory, name: str) -> str:
    units = getattr(controller_of(traj), "state_units", None) or getattr(
        traj.model, "state_units", None
    )
    names = (*traj.state_names, *traj.discrete_names)
    return state_label(name, names, {name: (units or {}).get(name, "-")})


# --------------------------------------------------------------------------- figures


def _steps_axis(ax: Axes) -> None:
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.grid(alpha=0.3, lw=0.5)


def _marker_kw(kind: str) -> dict:
    _, marker, color, _ = EVENT_STYLE[kind]
    return {"ls": "none", "marker": marker, "ms": 5, "mfc": color, "mec": "k", "mew": 0.4}


def plot_step_angles(traj: Trajectory) -> Figure:
    """α and φ just after each touchdown (TD⁺) and just before each lift-off
    (LO⁻) against the step number, one panel per angle (S Fig. 51, 69: "Poincaré
    maps of the robot angles at the events of touchdown and lift-off")."""
    names = angle_names(traj) or ("alpha",)
    fig = new_figure((9.0, 1.4 + 2.5 * len(names)))
    axes = fig.subplots(len(names), 1, sharex=True, squeeze=False).ravel()
    found = False
    for ax, name in zip(axes, names, strict=True):
        if name in traj.state_names:
            for kind, after in ANGLE_EVENTS:
                steps, v = step_angles(traj, name, kind, after)
                found |= v.size > 0
                ax.plot(steps, v, label=EVENT_STYLE[kind][0], **_marker_kw(kind))
        ax.set_ylabel(state_label(name, traj.state_names))
        _steps_axis(ax)
    if not found:
        put_message(axes[0], "no touchdown or lift-off in this run")
    axes[-1].set_xlabel("step number")
    fig_legend(fig, [event_handle(kind) for kind, _ in ANGLE_EVENTS])
    put_title(fig, traj, "Poincaré images of the angles at touchdown and lift-off")
    return fig


def plot_step_states(traj: Trajectory) -> Figure:
    """Each of the controller's ``step_states`` just after every lift-off, the
    value for the coming step, against the step number (S Fig. 70, 77, 86)."""
    names = declared(traj, "step_states")
    fig = new_figure((9.0, 1.4 + 2.3 * max(len(names), 1)))
    axes = fig.subplots(max(len(names), 1), 1, sharex=True, squeeze=False).ravel()
    for ax, name in zip(axes, names, strict=False):
        steps, v = step_values(traj, name)
        ax.plot(steps, v, "o-", color="k", ms=4.5, lw=0.8)
        if not v.size:
            put_message(ax, "no lift-off in this run")
        ax.set_ylabel(_label(traj, name))
        _steps_axis(ax)
    axes[-1].set_xlabel("step number")
    put_title(fig, traj, "controller values per step")
    return fig


def plot_time_states(traj: Trajectory) -> Figure:
    """Each of the controller's ``time_states`` against time, stance shaded: a
    staircase for a state the controller changes at events (S Fig. 83, 92)."""
    names = declared(traj, "time_states")
    d = run_data(traj)
    fig = new_figure((9.0, 1.4 + 2.3 * max(len(names), 1)))
    axes = fig.subplots(max(len(names), 1), 1, sharex=True, squeeze=False).ravel()
    for ax, name in zip(axes, names, strict=False):
        shade_phase(ax, d)
        if d.empty:
            put_message(ax, "no samples")
        else:
            ax.plot(d.t, _column(traj, d, name), color="k", lw=1.2)
        ax.set_ylabel(_label(traj, name))
        ax.grid(alpha=0.3, lw=0.5)
        time_xlim(ax, d)
    axes[-1].set_xlabel("$t$ [s]")
    fig_legend(fig, [stance_handle()])
    put_title(fig, traj, "controller states", d)
    return fig


def step_figures(traj: Trajectory) -> dict[str, Callable[[Trajectory], Figure]]:
    """The per-step figures that apply to ``traj`` by name (for
    :func:`hopsim.viz.figures.save_all`)."""
    out: dict[str, Callable[[Trajectory], Figure]] = {}
    if angle_names(traj):
        out["step_angles"] = plot_step_angles
    if declared(traj, "step_states"):
        out["step_states"] = plot_step_states
    if declared(traj, "time_states"):
        out["time_states"] = plot_time_states
    return out
