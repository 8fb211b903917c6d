"""Figures of Thumper under the compliant HZD controller, like Poulakakis
(2009) Figs. 6.7–6.16: one column per run, stance shaded; torso pitch and
forward speed, the spring deflection θ_B, the ground reaction (F^N and
|F^T|/F^N against the friction coefficient) and the motor torques against
their limits; the virtual constraints beside their desired values and the
phase variables (Figs. 6.7, 6.8, 6.13); and the pitch and speed errors at
every touchdown (Fig. 6.12)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.ticker import MaxNLocator

from ..control.compliant_hzd.samples import constraints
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


CONSTRAINT_ROWS = (  # (name, unit, scale) of plot_constraints' rows, Fig. 6.7 then Fig. 6.8
    ("q_Tor", r"$q_{Tor}$ [deg]", RAD),
    ("q_mLS", r"$q_{mLS}$ [rad]", 1.0),
    ("toe_x_rel", r"$p^h_{toe} - x_{cm}$ [m]", 1.0),
    ("q_LS", r"$q_{LS}$ [deg]", RAD),
)
NOMINAL_BETA = {"q_Tor": "beta_Tor", "q_mLS": "beta_mLS"}  # Fig. 6.13's dashed lift-off values


def plot_constraints(runs: dict[str, Trajectory], title: str) -> Figure:
    """Six rows per run: the stance constraints on q_Tor and q_mLS (6.4),
    (6.7), the flight constraints on p_toe^h − x_cm and q_LS (6.16), each
    solid with its desired value dashed (Fig. 6.7; Fig. 6.13 in a
    recovery, with the nominal β̄_s,Tor and β̄_s,mLS dotted), then the
    stance phase variables s_Tor, s_mLS (Fig. 6.8) and the flight's s_f
    (:func:`hopsim.control.compliant_hzd.samples.constraints`)."""
    fig = new_figure((max(6.4, 4.4 * len(runs)), 11.0))
    axes = fig.subplots(6, len(runs), sharex="col", squeeze=False)
    for j, (label, traj) in enumerate(runs.items()):
        c, t = constraints(traj), traj.t
        beta_bar = traj.model.controller.params
        axes[0, j].set_title(label, fontsize="small")
        for ax in axes[:, j]:
            shade_phase(ax, run_data(traj))
            ax.grid(alpha=0.3, lw=0.5)
        for ax, (name, unit, scale) in zip(axes[:4, j], CONSTRAINT_ROWS, strict=True):
            ax.plot(t, c[name] * scale, lw=1.0, color="C0")
            ax.plot(t, c[f"{name}_d"] * scale, lw=1.0, ls="--", color="k")
            if name in NOMINAL_BETA:
                ax.axhline(beta_bar[NOMINAL_BETA[name]] * scale, lw=0.7, ls=":", color="0.4")
            ax.set_ylabel(unit)
        for name, color in (("s_Tor", "C0"), ("s_mLS", "C2")):
            axes[4, j].plot(t, c[name], lw=1.0, color=color)
        axes[4, j].set_ylabel("$s$ in stance")
        axes[5, j].plot(t, c["s_f"], lw=1.0, color="C3")
        axes[5, j].set_ylabel("$s_f$ in flight")
        for ax in axes[4:, j]:
            for level in (0.0, 1.0):
                ax.axhline(level, lw=0.6, color="0.3")
        axes[5, j].set_xlabel("$t$ [s]")
    handles = [
        Line2D([], [], color="C0", lw=1.0, label="controlled variable"),
        Line2D([], [], color="k", ls="--", lw=1.0, label="desired (the constraint)"),
        Line2D([], [], color="0.4", ls=":", lw=0.7, label=r"nominal $\bar\beta$"),
    ]
    axes[0, 0].legend(handles=handles, fontsize="x-small", loc="upper right")
    axes[4, 0].legend(handles=[Line2D([], [], color="C0", label="$s_{Tor}$ (6.6)"),
                               Line2D([], [], color="C2", label="$s_{mLS}$ (6.8)")],
                      fontsize="x-small", loc="upper left")  # fmt: skip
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
