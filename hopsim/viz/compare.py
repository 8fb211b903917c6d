"""Figures of a comparison scenario: one quantity of several runs against time
(S Fig. 89: K_h of three flight-torque profiles; Fig. 90: their torques)."""

from __future__ import annotations

from pathlib import Path

from matplotlib.figure import Figure

from ..hybrid.trajectory import Trajectory
from .frame import new_figure
from .style import DPI, state_label


def _series(traj: Trajectory, name: str):
    if traj.has(name):
        return traj.x(name)
    obs = traj.observables
    if name not in obs:
        raise KeyError(name)
    return obs[name]


def plot_overlay(runs: dict[str, Trajectory], name: str, title: str) -> Figure:
    """``name`` (a state or observable) against time, one line per run."""
    fig = new_figure((8.0, 3.6))
    ax = fig.subplots()
    first = next(iter(runs.values()))
    units = getattr(getattr(first.model, "controller", None), "state_units", {})
    for label, traj in runs.items():
        try:
            ax.plot(traj.t, _series(traj, name), lw=1.0, label=label)
        except KeyError:
            continue  # this run has no such quantity (another controller)
    ax.set_xlabel("$t$ [s]")
    ax.set_ylabel(state_label(name, tuple(first.state_names), units))
    ax.grid(alpha=0.3, lw=0.5)
    ax.legend(loc="best", fontsize="small")
    fig.suptitle(title, fontsize="medium")
    return fig


def save_overlays(
    runs: dict[str, Trajectory], names: list[str], folder: Path, title: str
) -> list[Path]:
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    for name in names:
        fig = plot_overlay(runs, name, title)
        path = folder / f"overlay_{name}.png"
        fig.savefig(path, dpi=DPI)
        out.append(path)
    return out
