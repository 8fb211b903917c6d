"""Figures of ASLIP transients under several controllers from one perturbed
start, like Poulakakis (2009) Fig. 4.6 (pitch and forward speed, ten
strides, desired values dashed, the perturbation circled) and Fig. 4.7
(total leg force beside the spring force, and the leg actuator force u1ᵃ of
(4.79), the first four steps); stance shaded."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.figure import Figure

from .frame import fig_legend, new_figure, run_data, shade_phase, stance_handle
from .style import DPI

if TYPE_CHECKING:
    from ..hybrid.trajectory import Trajectory


def _columns(fig: Figure, rows: int, runs: dict[str, Trajectory]):
    axes = fig.subplots(rows, len(runs), sharex="col", squeeze=False)
    for j, (label, traj) in enumerate(runs.items()):
        axes[0, j].set_title(label, fontsize="small")
        for i in range(rows):
            shade_phase(axes[i, j], run_data(traj))
            axes[i, j].grid(alpha=0.3, lw=0.5)
        axes[-1, j].set_xlabel("$t$ [s] (0: the perturbed lift-off)")
    return axes


def plot_pitch_speed(runs: dict[str, Trajectory], desired: dict[str, dict[str, float]],
                     title: str) -> Figure:  # fmt: skip
    """θ (degrees) and ẋ_cm against time, one column per run (P Fig. 4.6);
    ``desired[label]`` holds the nominal ``theta`` and ``xd_cm`` (dashed)."""
    fig = new_figure((4.2 * len(runs), 5.4))
    axes = _columns(fig, 2, runs)
    for j, (label, traj) in enumerate(runs.items()):
        t = traj.t
        for i, (name, scale, unit) in enumerate(
            (("theta", 180.0 / np.pi, r"$\theta$ [deg]"), ("xd_cm", 1.0, r"$\dot x_{cm}$ [m/s]"))
        ):
            ax = axes[i, j]
            y = traj.x(name) * scale
            ax.plot(t, y, lw=1.0, color="C0")
            ax.axhline(desired[label][name] * scale, ls="--", lw=0.8, color="0.3")
            if t.size:
                ax.plot(t[:1], y[:1], "o", mfc="none", color="C3")
            ax.set_ylabel(unit)
    fig_legend(fig, [stance_handle()])
    fig.suptitle(title, fontsize="medium")
    return fig


def plot_leg_forces(runs: dict[str, Trajectory], steps: int, title: str) -> Figure:
    """Total leg force u1 with the spring force u1 − u1ᵃ = k_A (l_nat − l)
    (dashed) above, the leg actuator force u1ᵃ below, over the first
    ``steps`` stances of each run (P Fig. 4.7)."""
    fig = new_figure((4.2 * len(runs), 5.4))
    axes = _columns(fig, 2, runs)
    for j, traj in enumerate(runs.values()):
        ends = [e.t for e in traj.events if e.phase_before == "stance"]
        t_end = ends[steps - 1] if len(ends) >= steps else traj.t_final
        keep = traj.t <= t_end
        t, obs = traj.t[keep], {k: v[keep] for k, v in traj.observables.items()}
        stance = traj.mode[keep] == traj.model.system.phase_index("stance")
        u1 = np.where(stance, obs["u1"], np.nan)
        spring = np.where(stance, obs["u1"] - obs["u1a"], np.nan)
        axes[0, j].plot(t, u1, lw=1.0, color="C0", label="$u_1$")
        axes[0, j].plot(t, spring, ls="--", lw=0.9, color="0.3", label="spring")
        axes[1, j].plot(t, np.where(stance, obs["u1a"], np.nan), lw=1.0, color="C1")
        axes[0, j].set_ylabel("$u_1$ [N]")
        axes[1, j].set_ylabel("$u_1^a$ [N]")
        axes[0, j].set_xlim(0.0, t_end)
    fig_legend(fig, [*axes[0, 0].get_lines(), stance_handle()])
    fig.suptitle(title, fontsize="medium")
    return fig


def save_transient_figures(
    runs: dict[str, Trajectory],
    desired: dict[str, dict[str, float]],
    folder: Path,
    stem: str,
    title: str,
    steps: int = 4,
) -> list[Path]:
    """Both figures of ``runs`` as ``folder/STEM_pitch_speed.png`` and
    ``folder/STEM_leg_forces.png``."""
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    for name, fig in (("pitch_speed", plot_pitch_speed(runs, desired, title)),
                      ("leg_forces", plot_leg_forces(runs, steps, title))):  # fmt: skip
        path = folder / f"{stem}_{name}.png"
        fig.savefig(path, dpi=DPI)
        out.append(path)
    return out
