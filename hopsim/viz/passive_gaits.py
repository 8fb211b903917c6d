"""Figures of the monopod's passive gaits, Stivala (2023) §5.3.1.

* :func:`plot_gait_sets` – S Fig. 60: the touchdown angle α0 (and ż0) of the
  approximate (blue), three-parameter (red) and exact (black) gaits against the
  speed ẋ0, and below the error after one step ‖ξ1 − ξ0‖ on a log scale;
* :func:`plot_root_loci` – S Fig. 62: the multipliers of the exact gaits over the
  speed window in the complex plane, coloured by speed, with the unit circle,
  and their moduli against the speed;
* :func:`plot_departure` – S Fig. 61 in numbers: how far each passive flight's
  touchdowns are from its start, step by step, until it falls;
* :func:`save_passive_gait_figures` writes these and the paths of the two
  printed gaits (S Fig. 61, :func:`hopsim.viz.plots.plot_path`).

Reads :class:`~hopsim.studies.monopod_passive_gaits.PassiveGaits`; Figure + Agg, no
pyplot, like the rest of :mod:`hopsim.viz`.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.cm import ScalarMappable
from matplotlib.colors import Normalize
from matplotlib.lines import Line2D

from .frame import new_figure
from .gaits import TRIVIAL_COLOR, split_trivial, unit_circle
from .plots import plot_path
from .style import DPI

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from ..studies.monopod_passive_gaits import PassiveGaits

SET_STYLE = {  # S Fig. 60: blue approximate, red three-parameter; ours black
    "approximate": ("tab:blue", "o", "approximate, eq. (69)–(78), ż0 from (74)"),
    "three-parameter": (
        "tab:red",
        "s",
        r"three parameters: ($\dot{x}_0$, $\alpha_0$, $\dot{z}_0$)",
    ),
    "exact": ("black", "^", "exact fixed points (ours)"),
}
FLIGHT_COLORS = {"approximate": "tab:blue", "numerical": "tab:red", "exact": "black"}
SPEED_CMAP = "viridis"
XD_LABEL = r"$\dot{x}_{c0}$ [m/s]"


def _column(res: PassiveGaits, kind: str, name: str) -> tuple[np.ndarray, np.ndarray]:
    rows = [r for r in res.sets[kind] if r.converged]
    return np.array([r.xd_c for r in rows]), np.array([getattr(r, name) for r in rows])


def plot_gait_sets(res: PassiveGaits) -> Figure:
    """S Fig. 60: α0 and ż0 of the three sets against ẋ0 and, below, the error
    after one step (log scale); the starts printed in S Fig. 61 are starred."""
    fig = new_figure((9.0, 9.0))
    ax_a, ax_z, ax_e = fig.subplots(3, 1, sharex=True, height_ratios=(3, 2, 3))
    for kind, (color, marker, label) in SET_STYLE.items():
        for ax, name in ((ax_a, "alpha"), (ax_z, "zd_c"), (ax_e, "error")):
            xd, v = _column(res, kind, name)
            ax.plot(xd, v, color=color, marker=marker, ms=3.5, lw=1.1, label=label)
    opts = res.options
    for (xd, alpha, zd), color, what in (
        (opts.approximate_gait, "tab:blue", "S: approximate gait"),
        (opts.numerical_gait, "tab:red", "S: numerical gait"),
    ):
        for ax, v in ((ax_a, alpha), (ax_z, zd)):
            ax.plot(xd, v, "*", ms=13, mfc=color, mec="k", mew=0.6, zorder=5, label=what)
    ax_e.set_yscale("log")
    ax_a.set_ylabel(r"$\alpha_0$ [rad]")
    ax_z.set_ylabel(r"$\dot{z}_{c0}$ [m/s]")
    ax_e.set_ylabel(r"$\|\xi_1 - \xi_0\|$")
    ax_e.set_xlabel(XD_LABEL)
    for ax in (ax_a, ax_z, ax_e):
        ax.grid(alpha=0.3, lw=0.5, which="both" if ax is ax_e else "major")
    handles, labels = ax_a.get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=3, fontsize=8)
    fig.suptitle(
        f"{res.model.title}: passive gaits at touchdown (TD$^+$) against speed\n"
        r"(S Fig. 60; $\xi = (\dot{x}_c, \dot{z}_c, \alpha, \dot{\alpha}, \phi, \dot{\phi})$)",
        fontsize=11,
    )
    return fig


def plot_root_loci(res: PassiveGaits) -> Figure:
    """S Fig. 62: the multipliers of the exact gaits with ẋ0 in the speed
    window, coloured by ẋ0, with the unit circle (the family's multiplier 1 in
    grey); right: their moduli against ẋ0."""
    fam, speeds = res.family, res.family_speeds
    top = max(res.options.speeds)
    fig = new_figure((12.0, 5.6))
    ax_c, ax_m = fig.subplots(1, 2, width_ratios=(1.1, 1))
    unit_circle(ax_c)
    inside = (speeds >= -1e-9) & (speeds <= top + 1e-9)
    if not np.any(inside):
        ax_c.text(0.5, 0.5, "no gaits", transform=ax_c.transAxes, ha="center", color="0.4")
        return fig
    lam, triv = split_trivial(fam)
    lam, v = lam[inside], speeds[inside]
    norm = Normalize(0.0, top)
    every = np.repeat(v, lam.shape[1])
    ax_c.scatter(lam.real.ravel(), lam.imag.ravel(), c=every, cmap=SPEED_CMAP, norm=norm, s=9)
    ax_m.scatter(np.tile(v[:, None], lam.shape[1]).ravel(), np.abs(lam).ravel(), c=every,
                 cmap=SPEED_CMAP, norm=norm, s=9)  # fmt: skip
    if triv is not None:
        ax_c.plot(triv[inside].real, triv[inside].imag, "s", color=TRIVIAL_COLOR, ms=5)
        ax_m.plot(v, np.abs(triv[inside]), "s", color=TRIVIAL_COLOR, ms=3)
    ax_m.plot(v, fam.max_abs[inside], color="tab:red", lw=1.2)
    ax_m.axhline(1.0, color="0.3", ls="--", lw=1.0)
    ax_m.set_yscale("log")
    ax_m.set_xlabel(XD_LABEL)
    ax_m.set_ylabel(r"$|\lambda_i|$")
    ax_m.grid(alpha=0.3, lw=0.5, which="both")
    fig.colorbar(ScalarMappable(norm, SPEED_CMAP), ax=ax_m, label=XD_LABEL)
    handles = [
        Line2D([], [], ls="", marker="o", color="tab:cyan", label="multipliers (colour: speed)"),
        Line2D([], [], ls="", marker="s", color=TRIVIAL_COLOR, label="trivial (1, the family)"),
        Line2D([], [], color="tab:red", label=r"max $|\lambda|$ without it"),
        Line2D([], [], ls="--", color="0.3", label="unit circle / $|\\lambda| = 1$"),
    ]
    fig.legend(handles=handles, loc="outside lower center", ncol=4, fontsize=9)
    n, lo = int(np.sum(inside)), float(np.nanmin(fam.max_abs[inside]))
    fig.suptitle(
        f"{res.model.title}: multipliers of {n} exact passive gaits, "
        f"$\\dot{{x}}_{{c0}}$ from 0 to {top:g} m/s (S Fig. 62)\n"
        f"smallest max $|\\lambda|$ = {lo:.4g}: every gait is unstable",
        fontsize=11,
    )
    return fig


def plot_departure(res: PassiveGaits) -> Figure:
    """S Fig. 61 in numbers: ‖ξ_k − ξ_0‖ at the k-th touchdown of each passive
    flight (log scale), with its step count before it ended."""
    fig = new_figure((9.0, 4.8))
    ax = fig.subplots()
    for label, flight in res.flights.items():
        d = flight.distances
        k = np.arange(1, d.size + 1)
        end = "fell" if flight.fell else "still running"
        ax.plot(k, np.maximum(d, 1e-16), marker=".", ms=4, lw=1.0,
                color=FLIGHT_COLORS.get(label, "tab:green"),
                label=f"{label}: {flight.steps} steps, {end}")  # fmt: skip
    ax.set_yscale("log")
    ax.set_xlabel("touchdown number $k$")
    ax.set_ylabel(r"$\|\xi_k - \xi_0\|$")
    ax.grid(alpha=0.3, lw=0.5, which="both")
    ax.legend(fontsize=9)
    fig.suptitle(f"{res.model.title}: passive flights leaving their start (S Fig. 61)", fontsize=11)
    return fig


def plot_flight_path(res: PassiveGaits, label: str) -> Figure:
    """S Fig. 61: the COM path of one passive flight with the robot drawn at
    every touchdown (:func:`hopsim.viz.plots.plot_path`)."""
    flight = res.flights[label]
    fig = plot_path(flight.traj, n_snapshots=0, n_touchdowns=flight.steps + 1)
    start = ", ".join(f"{k} = {v:.4g}" for k, v in flight.start.items())
    end = "falls" if flight.fell else "still runs"
    fig.suptitle(
        f"{res.model.title}: the {label} gait ({start})\n{end} after {flight.steps} "
        "steps (S Fig. 61)",
        fontsize=11,
    )
    return fig


def save_passive_gait_figures(res: PassiveGaits, folder: str | Path, dpi: int = DPI) -> list[Path]:
    """Write ``gait_sets.png`` (S Fig. 60), ``root_loci.png`` (Fig. 62),
    ``departure.png`` and ``path_<flight>.png`` (Fig. 61) for the flights that
    were sampled into ``folder``."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    figs = {
        "gait_sets": plot_gait_sets(res),
        "root_loci": plot_root_loci(res),
        "departure": plot_departure(res),
    }
    for label, flight in res.flights.items():
        if flight.traj.t.size:
            figs[f"path_{label}"] = plot_flight_path(res, label)
    out = []
    for name, fig in figs.items():
        path = folder / f"{name}.png"
        fig.savefig(path, dpi=dpi)
        out.append(path)
    return out
