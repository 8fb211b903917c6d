"""Figures of Thumper under the compliant HZD controller, like Poulakakis
(2009) Figs. 6.7–6.16: one column per run, stance shaded; torso pitch and
forward speed, the spring deflection θ_B, the ground reaction (F^N and
|F^T|/F^N against the friction coefficient) and the motor torques against
their limits; and the pitch and speed errors at every touchdown (Fig. 6.12)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.ticker import MaxNLocator

from .frame import fig_legend, new_figure, run_data, shade_phase, stance_handle
from .style import DPI

if TYPE_CHECKING:
    from ..hybrid.trajectory import Trajectory

RAD = 180.0 / np.pi
LIMITS = {"u_LA": 32.781, "u_LS": 62.130}  # N m, P §6.6
FRICTION = 0.7  # P §6.6


def plot_run(runs: dict[str, Trajectory], title: str) -> Figure:
    """Five rows per run: q_Tor [deg], ẋ_cm, θ_B, F^N with |F^T|/F^N, and
    u_LA, u_LS with their limits (dashed)."""
    fig = new_figure((max(6.4, 4.4 * len(runs)), 9.0))
    axes = fig.subplots(5, len(runs), sharex="col", squeeze=False)
    for j, (label, traj) in enumerate(runs.items()):
        axes[0, j].set_title(label, fontsize="small")
        obs, t = traj.observables, traj.t
        stance = traj.mode == traj.model.system.phase_index("stance")
        for ax in axes[:, j]:
            shade_phase(ax, run_data(traj))
            ax.grid(alpha=0.3, lw=0.5)
        axes[0, j].plot(t, traj.x("q_Tor") * RAD, lw=1.0)
        axes[0, j].set_ylabel(r"$q_{Tor}$ [deg]")
        axes[1, j].plot(t, traj.x("x_cmd"), lw=1.0)
        axes[1, j].set_ylabel(r"$\dot x_{cm}$ [m/s]")
        axes[2, j].plot(t, obs["theta_B"] * RAD, lw=1.0)
        axes[2, j].set_ylabel(r"$\theta_B$ [deg]")
        f_n = np.where(stance, obs["F_N"], np.nan)
        axes[3, j].plot(t, f_n, lw=1.0)
        ratio = axes[3, j].twinx()
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio.plot(t, np.where(stance, np.abs(obs["F_T"]) / obs["F_N"], np.nan), lw=0.8,
                       color="C1")  # fmt: skip
        ratio.axhline(FRICTION, ls="--", lw=0.8, color="C1")
        ratio.set_ylim(0.0, 2.0 * FRICTION)
        axes[3, j].set_ylabel("$F^N$ [N]")
        for name, color in (("u_LA", "C0"), ("u_LS", "C2")):
            axes[4, j].plot(t, obs[name], lw=1.0, color=color)
            for sign in (1.0, -1.0):
                axes[4, j].axhline(sign * LIMITS[name], ls="--", lw=0.7, color=color)
        axes[4, j].set_ylabel("torque [N m]")
        axes[4, j].set_xlabel("$t$ [s]")
    h_fn, h_ratio, h_la, h_ls = (
        Line2D([], [], color=c, lw=1.0, label=t)
        for c, t in (("C0", "$F^N$"), ("C1", "$|F^T|/F^N$ (dashed: 0.7)"),
                     ("C0", "$u_{LA}$"), ("C2", "$u_{LS}$ (dashed: motor limits)"))
    )  # fmt: skip
    axes[3, 0].legend(handles=[h_fn, h_ratio], fontsize="x-small", loc="upper right")
    axes[4, 0].legend(handles=[h_la, h_ls], fontsize="x-small", loc="upper right")
    fig_legend(fig, [stance_handle()])
    fig.suptitle(title, fontsize="medium")
    return fig


def plot_touchdown_errors(errors: dict[str, dict[str, np.ndarray]], title: str) -> Figure:
    """Pitch [deg] and speed errors just before each touchdown against the
    stride (Fig. 6.12), one line per run."""
    fig = new_figure((6.4, 4.6))
    ax_p, ax_s = fig.subplots(2, 1, sharex=True)
    for label, e in errors.items():
        k = np.arange(1, len(e["pitch"]) + 1)
        ax_p.plot(k, e["pitch"] * RAD, "o-", ms=3, lw=1.0, label=label)
        ax_s.plot(k, e["speed"], "o-", ms=3, lw=1.0, label=label)
    ax_p.set_ylabel(r"$\delta q_{Tor}$ at touchdown [deg]")
    ax_s.set_ylabel(r"$\delta \dot x_{cm}$ at touchdown [m/s]")
    ax_s.set_xlabel("touchdown after the perturbation")
    ax_s.xaxis.set_major_locator(MaxNLocator(integer=True))
    for ax in (ax_p, ax_s):
        ax.axhline(0.0, lw=0.6, color="0.3")
        ax.grid(alpha=0.3, lw=0.5)
    ax_p.legend(fontsize="small")
    fig.suptitle(title, fontsize="medium")
    return fig


def save(fig: Figure, folder: Path, name: str) -> Path:
    """``fig`` as ``folder/NAME.png``."""
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{name}.png"
    fig.savefig(path, dpi=DPI)
    return path
