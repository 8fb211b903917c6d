"""Static figures of a simulated run (Stivala 2023 style).

Every function takes a :class:`~hopsim.hybrid.trajectory.Trajectory` and returns
a :class:`matplotlib.figure.Figure`. Figures are built on ``Figure`` directly
(no pyplot, no global state) and render with the Agg canvas, so this works
headless and in threads. :func:`save_all` writes all of them as PNG.

All functions cope with short or failed runs: no events, a fall in the first
stance, a run sampled at its events only (``dt_sample=0``) or no samples at all.
"""

from __future__ import annotations

import math
import textwrap
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import PolyCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch
from matplotlib.ticker import MaxNLocator

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from ..hybrid.trajectory import Trajectory

DPI = 120
STANCE_SHADE = "0.87"
GROUND_COLOR = "0.80"
PHASE_COLORS = {"flight": "tab:blue", "stance": "tab:red"}
EXTRA_COLORS = ("tab:green", "tab:purple", "tab:brown", "tab:olive", "tab:cyan")
ORBIT_COLOR = "red"  # the last stride in the phase planes (S Fig. 68)
RUN_BEHIND_COLOR = "0.62"  # the run behind it

# event kind -> (legend label, marker, colour, use the state after the event)
EVENT_STYLE: dict[str, tuple[str, str, str, bool]] = {
    "touchdown": (r"TD$^+$", "v", "tab:green", True),
    "liftoff": (r"LO$^-$", "^", "tab:orange", False),
    "apex": ("AP", "o", "tab:purple", False),
    "bottom": ("BOT", "s", "tab:brown", False),
    "fall": ("fall", "X", "black", False),
    "contact_lost": ("contact lost", "X", "tab:pink", False),
}

_GREEK = {"alpha", "beta", "gamma", "delta", "theta", "phi", "psi", "varphi", "omega", "eta", "tau"}
_ANGLES = {"alpha", "beta", "gamma", "theta", "phi", "psi", "varphi", "eta"}
_OBS_LABELS = {
    "x_foot": r"$x_f$ [m]",
    "z_foot": r"$z_f$ [m]",
    "E_kin_trans": r"$E_\mathrm{kin,trans}$",
    "E_kin_rot": r"$E_\mathrm{kin,rot}$",
    "E_grav": r"$E_\mathrm{grav}$",
    "E_spring": r"$E_\mathrm{spring}$",
    "E_total": r"$E_\mathrm{total}$",
    "F_x": r"$F_x$ [N]",
    "F_z": r"$F_z$ [N]",
    "l_f": r"$l_f$ [kg m$^2$/s]",
    "f": r"$f$ [N]",
    "tau": r"$\tau$ [N m]",
}
ENERGY_PARTS = ("E_kin_trans", "E_kin_rot", "E_grav", "E_spring")
ENERGY_COLORS = {
    "E_kin_trans": "tab:blue",
    "E_kin_rot": "tab:cyan",
    "E_grav": "tab:green",
    "E_spring": "tab:orange",
}
PHASE_PLANES = (("z_c", "zd_c"), ("alpha", "alphad"), ("r", "rd"), ("z_c", "xd_c"))


# --------------------------------------------------------------------------- labels


def _split_state_name(name: str, names: tuple[str, ...]) -> tuple[str, str, int]:
    """``(base, subscript, derivative order)``: ``xd_c`` -> ("x", "c", 1) when
    ``x_c`` is a state too, ``alphad`` -> ("alpha", "", 1)."""
    base, _, sub = name.partition("_")
    order = 0
    while base.endswith("d") and order < 2:
        candidate = base[:-1] + (f"_{sub}" if sub else "")
        if candidate in names or base[:-1] in _GREEK:
            base, order = base[:-1], order + 1
        else:
            break
    return base, sub, order


def state_label(name: str, names: tuple[str, ...] = (), units: dict | None = None) -> str:
    """LaTeX-ish axis label with unit for a state coordinate, e.g.
    ``xd_c`` -> ``$\\dot{x}_c$ [m/s]``, ``alpha`` -> ``$\\alpha$ [rad]``."""
    base, sub, order = _split_state_name(name, names)
    if not base:
        return name
    sym = f"\\{base}" if base in _GREEK else base
    sym = {0: sym, 1: f"\\dot{{{sym}}}", 2: f"\\ddot{{{sym}}}"}[order]
    if sub:
        sym = f"{sym}_{{{sub}}}"
    if units and name in units:
        unit = units[name]
    else:
        unit = "rad" if base in _ANGLES else "m"
        unit += {0: "", 1: "/s", 2: "/s$^2$"}[order]
    return f"${sym}$ [{unit}]"


def _labels(traj: Trajectory) -> dict[str, str]:
    names = tuple(traj.state_names)
    units = getattr(traj.model, "state_units", None)
    return {n: state_label(n, names, units) for n in names}


# --------------------------------------------------------------------------- data


@dataclass
class _Data:
    """Samples of a run, made safe for plotting."""

    t: np.ndarray
    y: np.ndarray
    mode: np.ndarray
    obs: dict[str, np.ndarray]
    phases: list[str]
    events_only: bool
    z: np.ndarray  # the discrete states at each sample

    @property
    def empty(self) -> bool:
        return self.t.size == 0

    def intervals(self, phase: str) -> list[tuple[float, float]]:
        """(start, end) of every contiguous run of samples in ``phase``. The
        samples hold the states just before and after each event at the event
        time, so these are the exact phase intervals."""
        if phase not in self.phases or self.empty:
            return []
        inside = self.mode == self.phases.index(phase)
        edges = np.flatnonzero(np.diff(inside.astype(np.int8)))
        starts = [0, *(edges + 1).tolist()]
        out = []
        for a, b in zip(starts, [*edges.tolist(), inside.size - 1], strict=True):
            if inside[a]:
                out.append((float(self.t[a]), float(self.t[b])))
        return out

    def segments(self, extra_breaks: np.ndarray | None = None) -> list[np.ndarray]:
        """Index runs without jumps: a break between samples i and i+1 at every
        phase change, every jump (two samples at one time) and where
        ``extra_breaks[i]`` is set."""
        if self.empty:
            return []
        brk = (np.diff(self.mode) != 0) | (np.diff(self.t) <= 0.0)
        if extra_breaks is not None:
            brk |= extra_breaks
        cuts = np.flatnonzero(brk) + 1
        return [s for s in np.split(np.arange(self.t.size), cuts) if s.size]


def _data(traj: Trajectory) -> _Data:
    phases = list(traj.phase_names)
    t, y, mode = np.asarray(traj.t, float), np.asarray(traj.y, float), np.asarray(traj.mode)
    z = np.asarray(traj.z, float)
    events_only = False
    if t.size == 0 and traj.events:  # dt_sample = 0: draw the event states
        events_only = True
        t = np.repeat([e.t for e in traj.events], 2)
        y = np.array([v for e in traj.events for v in (e.y_before, e.y_after)])
        z = np.array([v for e in traj.events for v in (e.z_before, e.z_after)])
        mode = np.array(
            [
                phases.index(p) if p in phases else 0
                for e in traj.events
                for p in (e.phase_before, e.phase_after)
            ],
            dtype=np.int64,
        )
    if t.size == 0:
        y = np.zeros((0, len(traj.state_names)))
        z = np.zeros((0, len(traj.discrete_names)))
        mode = np.zeros(0, dtype=np.int64)
        obs: dict[str, np.ndarray] = {}
    else:
        mode = mode.astype(np.int64)
        obs = traj.observables if not events_only else traj.model.observe(y, mode, t, z)
    return _Data(t, y, mode, dict(obs), phases, events_only, z)


def _event_kind(e) -> str:
    if e.kind in EVENT_STYLE:
        return e.kind
    return e.guard if e.guard in EVENT_STYLE else e.kind


def _event_groups(traj: Trajectory) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """kind -> (times, states) of the events, using the state after the event
    for touchdown (TD+) and before it otherwise (LO-, AP, BOT, fall)."""
    groups: dict[str, tuple[list, list]] = {}
    for e in traj.events:
        kind = _event_kind(e)
        after = EVENT_STYLE.get(kind, ("", "", "", False))[3]
        ts, ys = groups.setdefault(kind, ([], []))
        ts.append(e.t)
        ys.append(np.asarray(e.y_after if after else e.y_before, float))
    return {k: (np.array(ts), np.array(ys)) for k, (ts, ys) in groups.items()}


def _event_handle(kind: str) -> Line2D:
    label, marker, color, _ = EVENT_STYLE.get(kind, (kind, "d", "0.3", False))
    return Line2D([], [], ls="none", marker=marker, ms=5, mfc=color, mec="k", mew=0.4, label=label)


def _plot_events(ax: Axes, kind: str, xs: np.ndarray, ys: np.ndarray) -> None:
    if xs.size == 0:
        return
    h = _event_handle(kind)
    ax.plot(
        xs,
        ys,
        ls="none",
        marker=h.get_marker(),
        ms=4.5,
        mfc=h.get_markerfacecolor(),
        mec="k",
        mew=0.4,
        zorder=5,
    )


def _phase_color(phases: list[str], k: int) -> str:
    name = phases[k] if 0 <= k < len(phases) else str(k)
    return PHASE_COLORS.get(name, EXTRA_COLORS[k % len(EXTRA_COLORS)])


# --------------------------------------------------------------------------- figure helpers


def _figure(figsize: tuple[float, float]) -> Figure:
    fig = Figure(figsize=figsize, dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _outcome_note(traj: Trajectory, d: _Data | None = None) -> str:
    notes = []
    if not traj.outcome.ok:
        notes.append(traj.outcome.reason.split(";")[0])
    if d is not None and d.events_only:
        notes.append("event states only (dt_sample = 0)")
    return "; ".join(notes)


def _title(fig: Figure, traj: Trajectory, what: str, d: _Data | None = None) -> None:
    # a closed loop's long title goes on two lines rather than off the figure
    width = 12 * fig.get_figwidth()  # characters that fit at fontsize 11
    text = "\n".join(textwrap.wrap(f"{traj.model.title}: {what}", int(width)))
    note = _outcome_note(traj, d)
    if note:
        text += f"\n({note})"
    fig.suptitle(text, fontsize=11)


def _message(ax: Axes, text: str) -> None:
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", color="0.4")


def _bands(
    ax: Axes, intervals: list[tuple[float, float]], color: str, alpha: float = 1.0, zorder=0
) -> None:
    """Full-height bands over the time ``intervals``: one collection, as a patch
    per band (``axvspan``) costs more than the rest of a long run's figure."""
    if intervals:
        rects = [[(a, 0.0), (a, 1.0), (b, 1.0), (b, 0.0)] for a, b in intervals]
        bands = PolyCollection(rects, facecolors=color, alpha=alpha, lw=0, zorder=zorder)
        bands.set_transform(ax.get_xaxis_transform())
        ax.add_collection(bands, autolim=False)


def _shade(ax: Axes, d: _Data, phase: str = "stance") -> None:
    spans = d.intervals(phase)
    _bands(ax, [(a, b) for a, b in spans if b > a], STANCE_SHADE)
    for a, b in spans:
        if b <= a:
            ax.axvline(a, color=STANCE_SHADE, lw=1.0, zorder=0)


def _fig_legend(fig: Figure, handles: list) -> None:
    """A legend below the plots, in as many rows as the figure width needs."""
    per_row = max(1, int(fig.get_figwidth() / 1.75))
    ncol = math.ceil(len(handles) / math.ceil(len(handles) / per_row))
    fig.legend(handles=handles, loc="outside lower center", ncol=ncol, fontsize=9)


def _stance_handle() -> Patch:
    return Patch(facecolor=STANCE_SHADE, edgecolor="none", label="stance")


def _time_xlim(ax: Axes, d: _Data) -> None:
    if d.t.size and d.t[-1] > d.t[0]:
        ax.set_xlim(d.t[0], d.t[-1])


def _wrap(a: np.ndarray) -> np.ndarray:
    return (np.asarray(a) + math.pi) % (2.0 * math.pi) - math.pi


# --------------------------------------------------------------------------- 1. states


def plot_states(traj: Trajectory) -> Figure:
    """Every state coordinate against time, stance shaded, events marked
    (S Fig. 12/20/25)."""
    d = _data(traj)
    names = list(traj.state_names)
    labels = _labels(traj)
    n = max(len(names), 1)
    ncols = 2 if n > 3 else 1
    nrows = math.ceil(n / ncols)
    fig = _figure((11.0 if ncols == 2 else 7.0, 1.0 + 1.75 * nrows))
    axes = fig.subplots(nrows, ncols, sharex=True, squeeze=False).ravel()
    groups = _event_groups(traj)
    for i, ax in enumerate(axes):
        if i >= len(names):
            ax.set_visible(False)
            continue
        _shade(ax, d)
        if not d.empty:
            ax.plot(d.t, d.y[:, i], color="k", lw=1.0, ls=":" if d.events_only else "-")
        for kind, (ts, ys) in groups.items():
            _plot_events(ax, kind, ts, ys[:, i])
        ax.set_ylabel(labels[names[i]])
        ax.grid(alpha=0.3, lw=0.5)
        _time_xlim(ax, d)
        if d.empty:
            _message(ax, "no samples")
    for i, ax in enumerate(axes[: len(names)]):
        if i + ncols >= len(names):  # lowest visible plot of its column
            ax.xaxis.set_tick_params(labelbottom=True)
            ax.set_xlabel("$t$ [s]")
    handles = [_stance_handle()] + [_event_handle(k) for k in EVENT_STYLE if k in groups]
    _fig_legend(fig, handles)
    _title(fig, traj, "state trajectories", d)
    return fig


# --------------------------------------------------------------------------- 2. phase planes


def _phase_plane_pairs(names: tuple[str, ...]) -> list[tuple[str, str]]:
    pairs = [(a, b) for a, b in PHASE_PLANES if a in names and b in names]
    if pairs:
        return pairs
    out = []
    for n in names:  # generic: every coordinate with its rate, but not x
        base, sub, order = _split_state_name(n, names)
        if order == 1:
            q = base + (f"_{sub}" if sub else "")
            if q in names and not q.startswith("x"):
                out.append((q, n))
    return out[:4]


def last_stride(traj: Trajectory, d: _Data) -> tuple[int, int] | None:
    """Sample indices (first, last) of the last stride: from the state just after
    the last-but-one touchdown to the state just before the last one; None with
    fewer than two touchdowns."""
    tds = [e.t for e in traj.events if _event_kind(e) == "touchdown"]
    if len(tds) < 2 or d.empty:
        return None
    at_a, at_b = np.flatnonzero(d.t == tds[-2]), np.flatnonzero(d.t == tds[-1])
    if not (at_a.size and at_b.size):
        return None
    return int(at_a[-1]), int(at_b[0])


def _plot_runs(ax, x: np.ndarray, y: np.ndarray, runs: list[np.ndarray], colors: list, **style):
    """Draw the index runs of (x, y) as one line per colour, the runs joined by
    NaN gaps: the picture of one line per run, with far fewer artists (a long
    run has hundreds of phases)."""
    by_color: dict = {}
    for run, color in zip(runs, colors, strict=True):
        by_color.setdefault(color, []).append(run)
    for color, group in by_color.items():
        xs = np.concatenate([np.append(x[run], np.nan) for run in group])
        ys = np.concatenate([np.append(y[run], np.nan) for run in group])
        ax.plot(xs[:-1], ys[:-1], color=color, **style)


def plot_phase_planes(traj: Trajectory) -> Figure:
    """Phase planes (z_c, ż_c), (α, α̇), (r, ṙ) and (z_c, ẋ_c), coloured by phase,
    with TD+/LO-/AP/BOT markers (S Fig. 13/19/24). A somersaulting α is
    wrapped to [-π, π). With two touchdowns or more the run is grey and its
    last stride (:func:`last_stride`) red (S Fig. 68: "The red lines indicate
    the orbits after convergence")."""
    d = _data(traj)
    stride = last_stride(traj, d)
    names = tuple(traj.state_names)
    labels = _labels(traj)
    pairs = _phase_plane_pairs(names)
    n = max(len(pairs), 1)
    ncols = 2 if n > 1 else 1
    nrows = math.ceil(n / ncols)
    fig = _figure((5.0 * ncols + 0.6, 1.0 + 3.6 * nrows))
    axes = fig.subplots(nrows, ncols, squeeze=False).ravel()
    groups = _event_groups(traj)
    used_phases: set[int] = set()
    for ax in axes[len(pairs) :]:
        ax.set_visible(False)
    if not pairs:
        axes[0].set_visible(True)
        _message(axes[0], "no phase planes for this model")
    for ax, (qa, qb) in zip(axes, pairs, strict=False):
        ia, ib = names.index(qa), names.index(qb)
        xa, yb = d.y[:, ia].copy(), d.y[:, ib]
        wrap = False
        if _split_state_name(qa, names)[0] in _ANGLES and xa.size and np.ptp(xa) > 2 * math.pi:
            wrap = True
            xa = _wrap(xa)
        breaks = np.abs(np.diff(xa)) > math.pi if wrap else None
        segments = d.segments(breaks)
        phases = [int(d.mode[seg[0]]) for seg in segments]
        used_phases.update(phases)
        colors = [RUN_BEHIND_COLOR if stride else _phase_color(d.phases, k) for k in phases]
        _plot_runs(ax, xa, yb, segments, colors, lw=0.9)
        if stride:
            parts = [seg[(seg >= stride[0]) & (seg <= stride[1])] for seg in segments]
            parts = [part for part in parts if part.size]
            _plot_runs(ax, xa, yb, parts, [ORBIT_COLOR] * len(parts), lw=1.6, zorder=4)
        for kind, (_, ys) in groups.items():
            ex = _wrap(ys[:, ia]) if wrap else ys[:, ia]
            _plot_events(ax, kind, ex, ys[:, ib])
        ax.set_xlabel(labels[qa].replace("$ [", "$ (wrapped) [") if wrap else labels[qa])
        ax.set_ylabel(labels[qb])
        ax.grid(alpha=0.3, lw=0.5)
        if d.empty:
            _message(ax, "no samples")
    if stride:
        handles = [
            Line2D([], [], color=RUN_BEHIND_COLOR, label="run"),
            Line2D([], [], color=ORBIT_COLOR, lw=1.6, label="last stride"),
        ]
    else:
        handles = [
            Line2D([], [], color=_phase_color(d.phases, k), label=d.phases[k])
            for k in sorted(used_phases)
            if k < len(d.phases)
        ]
    handles += [_event_handle(k) for k in EVENT_STYLE if k in groups]
    if handles:
        _fig_legend(fig, handles)
    _title(fig, traj, "phase planes", d)
    return fig


# --------------------------------------------------------------------------- 3. ground forces


def _plot_observables(traj: Trajectory, keys: list[str], what: str) -> Figure:
    """Observables ``keys`` against time, one panel each, stance shaded; keys
    the model does not provide are left out (all kept if it provides none)."""
    d = _data(traj)
    keys = [k for k in keys if k in d.obs] or keys
    fig = _figure((9.0, 1.3 + 2.3 * len(keys)))
    axes = fig.subplots(len(keys), 1, sharex=True, squeeze=False).ravel()
    for ax, key in zip(axes, keys, strict=True):
        _shade(ax, d)
        if key in d.obs and not d.empty:
            ax.plot(d.t, d.obs[key], color="k", lw=1.0)
        else:
            _message(ax, "no samples" if d.empty else f"{key} not provided by this model")
        ax.axhline(0.0, color="0.5", lw=0.6)
        ax.set_ylabel(_OBS_LABELS.get(key, key))
        ax.grid(alpha=0.3, lw=0.5)
        _time_xlim(ax, d)
    axes[-1].set_xlabel("$t$ [s]")
    _fig_legend(fig, [_stance_handle()])
    _title(fig, traj, what, d)
    return fig


def plot_ground_forces(traj: Trajectory) -> Figure:
    """Ground reaction forces F_x and F_z against time, stance shaded (S Fig. 14)."""
    return _plot_observables(traj, ["F_x", "F_z"], "ground reaction forces")


def plot_targets(traj: Trajectory) -> Figure:
    """Each controlled quantity beside its target (S Fig. 9: apex height vs z_des,
    Fig. 10: energy vs E_des), from the controller's ``target_of`` map."""
    d = _data(traj)
    pairs = list(traj.model.controller.target_of.items())
    fig = _figure((9.0, 1.3 + 2.3 * len(pairs)))
    axes = fig.subplots(len(pairs), 1, sharex=True, squeeze=False).ravel()
    for ax, (target, quantity) in zip(axes, pairs, strict=True):
        _shade(ax, d)
        if d.empty:
            _message(ax, "no samples")
            continue
        if quantity in d.obs:
            value, label = d.obs[quantity], _OBS_LABELS.get(quantity, quantity)
        else:
            value, label = traj.x(quantity), state_label(quantity, traj.state_names)
        ax.plot(d.t, value, color="k", lw=1.0, label=label)
        ax.plot(d.t, traj.x(target), color="tab:red", lw=1.2, ls="--", label=f"target {target}")
        ax.set_ylabel(label)
        ax.legend(loc="lower right", fontsize=8)
        ax.grid(alpha=0.3, lw=0.5)
        _time_xlim(ax, d)
    axes[-1].set_xlabel("$t$ [s]")
    _title(fig, traj, "controlled quantities and their targets", d)
    return fig


def plot_inputs(traj: Trajectory) -> Figure:
    """Control inputs against time, stance shaded (S Fig. 34, 36, 38, 41)."""
    keys = list(traj.model.controller.input_names)
    return _plot_observables(traj, keys, "actuation effort")


# --------------------------------------------------------------------------- 4. energy


def plot_energy(traj: Trajectory) -> Figure:
    """Energy parts as a stacked area plot with the total as a line, and the
    change of the total since the start below it (S Fig. 4/54). Parts that are
    zero throughout are left out."""
    d = _data(traj)
    fig = _figure((9.0, 5.6))
    ax, ax_d = fig.subplots(2, 1, sharex=True, height_ratios=(3, 1))
    total = d.obs.get("E_total")
    finite = total[np.isfinite(total)] if total is not None else np.zeros(0)
    scale = float(np.max(np.abs(finite))) if finite.size else 1.0
    parts = [
        k
        for k in ENERGY_PARTS
        if k in d.obs
        and np.isfinite(d.obs[k]).any()
        and np.nanmax(np.abs(d.obs[k])) > 1e-12 * max(scale, 1.0)
    ]
    _bands(ax, d.intervals("stance"), "0.35", alpha=0.2, zorder=3)  # on the areas, translucent
    _shade(ax_d, d)
    if parts:
        ax.stackplot(
            d.t,
            *[d.obs[k] for k in parts],
            labels=[_OBS_LABELS[k] for k in parts],
            colors=[ENERGY_COLORS[k] for k in parts],
            alpha=0.75,
            lw=0,
        )
    if finite.size:
        ax.plot(d.t, total, color="k", lw=1.3, label=_OBS_LABELS["E_total"])
        ax_d.plot(d.t, total - finite[0], color="k", lw=1.0)
        lo, hi = min(0.0, float(finite.min())), float(finite.max())
        ax.set_ylim(lo, hi + 0.08 * (hi - lo) if hi > lo else lo + 1.0)
    else:
        _message(ax, "no samples" if d.empty else "no energies provided by this model")
    ax.set_ylabel("energy [J]")
    ax_d.set_ylabel(r"$E_\mathrm{total} - E_\mathrm{total}(0)$ [J]", fontsize=8)
    ax_d.set_xlabel("$t$ [s]")
    for a in (ax, ax_d):
        a.grid(alpha=0.3, lw=0.5)
        _time_xlim(a, d)
    handles, _ = ax.get_legend_handles_labels()
    if d.intervals("stance"):
        handles.append(Patch(facecolor="0.35", alpha=0.2, edgecolor="none", label="stance"))
    if handles:
        ax.legend(handles=handles, loc="lower right", fontsize=8, ncol=3, framealpha=0.9)
    _title(fig, traj, "energy", d)
    return fig


# --------------------------------------------------------------------------- 5. step durations


def _step_rows(traj: Trajectory, d: _Data) -> list[dict[str, float]]:
    """``traj.step_durations()``; for a run without samples the same rule
    (a flight followed by a stance) on the event states."""
    if traj.t.size:
        return traj.step_durations()
    flights, rows = d.intervals("flight"), []
    for i, (s0, s1) in enumerate(d.intervals("stance")):
        before = [f for f in flights if abs(f[1] - s0) < 1e-12]
        if before and s1 > s0:
            rows.append({"step": i + 1, "T_f": before[0][1] - before[0][0], "T_s": s1 - s0})
    return rows


def plot_step_durations(traj: Trajectory) -> Figure:
    """Flight time T_f and stance time T_s of each step against the step number
    (S Fig. 15). Hollow markers flag partial phases: the first flight when the
    run starts in mid-flight and a stance cut short by the end of the run."""
    d = _data(traj)
    fig = _figure((8.0, 4.2))
    ax = fig.subplots()
    rows = _step_rows(traj, d)
    if rows:
        steps = np.array([r["step"] for r in rows], dtype=float)
        tf = np.array([r["T_f"] for r in rows], dtype=float)
        ts = np.array([r["T_s"] for r in rows], dtype=float)
        first_partial = d.phases[int(d.mode[0])] == "flight" and not d.events_only
        last_partial = d.phases[int(d.mode[-1])] == "stance"
        ax.plot(steps, tf, "o-", color="tab:blue", ms=5, label="$T_f$ (flight)")
        ax.plot(steps, ts, "s-", color="tab:red", ms=5, label="$T_s$ (stance)")
        partial = []
        if first_partial:
            partial.append(ax.plot(steps[0], tf[0], "o", ms=9, mfc="w", mec="tab:blue")[0])
        if last_partial:
            partial.append(ax.plot(steps[-1], ts[-1], "s", ms=9, mfc="w", mec="tab:red")[0])
        handles, _ = ax.get_legend_handles_labels()
        if partial:
            handles.append(
                Line2D(
                    [],
                    [],
                    ls="none",
                    marker="o",
                    ms=8,
                    mfc="w",
                    mec="0.3",
                    label="partial phase (run start / end)",
                )
            )
        ax.legend(handles=handles, fontsize=9)
        ax.set_ylim(bottom=0.0)
    else:
        _message(ax, "no complete step (flight followed by stance) in this run")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("step number")
    ax.set_ylabel("duration [s]")
    ax.grid(alpha=0.3, lw=0.5)
    _title(fig, traj, "step durations", d)
    return fig


# --------------------------------------------------------------------------- 6. path


def _leg_scale(traj: Trajectory, points: list[dict[str, np.ndarray]]) -> float:
    r0 = getattr(traj.model.params, "r0", None)
    if r0:
        return float(r0)
    lengths = [np.hypot(*(p["com"] - p["foot"])) for p in points if "foot" in p and "com" in p]
    lengths = [v for v in lengths if v > 0]
    return float(np.median(lengths)) if lengths else 0.25


def _draw_model(ax: Axes, pts: dict[str, np.ndarray], radius: float, color: str, alpha=1.0):
    com = pts.get("com")
    if com is None:
        return
    if "foot" in pts:
        f = pts["foot"]
        ax.plot(
            [f[0], com[0]],
            [f[1], com[1]],
            color=color,
            lw=1.6,
            alpha=alpha,
            zorder=4,
            solid_capstyle="round",
        )
        ax.plot(f[0], f[1], "o", color=color, ms=2.5, alpha=alpha, zorder=4)
    for key, p in pts.items():  # other named points of richer models
        if key not in ("com", "foot"):
            ax.plot([com[0], p[0]], [com[1], p[1]], color=color, lw=1.0, alpha=alpha, zorder=4)
    ax.add_patch(
        Circle(tuple(com), radius, facecolor=color, edgecolor="k", lw=0.5, alpha=alpha, zorder=6)
    )


def plot_path(traj: Trajectory, n_snapshots: int = 8, n_touchdowns: int = 3) -> Figure:
    """COM path and foot path in the x–z plane with the ground and snapshots
    of the model: ``n_snapshots`` spread evenly over the run and one at each of
    the first ``n_touchdowns`` touchdowns (S Fig. 16/22/27). Equal aspect; a
    long flat run is split into several rows."""
    d = _data(traj)
    model = traj.model
    pts = [model.drawing(d.y[i], int(d.mode[i])) for i in range(d.t.size)]
    com = np.array([p["com"] for p in pts]) if pts else np.zeros((0, 2))
    foot = np.array([p["foot"] for p in pts if "foot" in p]) if pts else np.zeros((0, 2))
    if foot.shape[0] != com.shape[0]:
        foot = np.zeros((0, 2))
    L = _leg_scale(traj, pts)
    radius = 0.1 * L

    snaps: list[tuple[dict, str, float]] = []  # (points, colour, alpha)
    if d.t.size and n_snapshots > 0:
        times = np.linspace(d.t[0], d.t[-1], max(n_snapshots, 1))
        idx = np.unique(np.clip(np.searchsorted(d.t, times, side="left"), 0, d.t.size - 1))
        for j, i in enumerate(idx):
            shade = 0.45 + 0.55 * (j + 1) / len(idx)
            snaps.append((pts[i], "0.35", shade))
    td_events = [e for e in traj.events if _event_kind(e) == "touchdown"][:n_touchdowns]
    for e in td_events:
        k = d.phases.index(e.phase_after) if e.phase_after in d.phases else 0
        snaps.append((model.drawing(np.asarray(e.y_after), k), "tab:green", 0.9))

    # extent
    allpts = [com, foot] + [np.array(list(s[0].values())) for s in snaps]
    allpts = [a.reshape(-1, 2) for a in allpts if np.size(a)]
    xy = np.vstack(allpts) if allpts else np.zeros((0, 2))
    xy = xy[np.all(np.isfinite(xy), axis=1)]  # a failed run may end in NaN
    if xy.size:
        x0, x1 = float(xy[:, 0].min()) - 2 * radius, float(xy[:, 0].max()) + 2 * radius
        z0 = min(0.0, float(xy[:, 1].min())) - 0.25 * L
        z1 = max(float(xy[:, 1].max()), 0.0) + 2 * radius + 0.1 * L
    else:
        x0, x1, z0, z1 = -L, L, -0.25 * L, 1.5 * L
    if x1 - x0 < 2 * L:
        mid = 0.5 * (x0 + x1)
        x0, x1 = mid - L, mid + L
    height = z1 - z0
    ratio = (x1 - x0) / height
    nrows = int(np.clip(math.ceil(ratio / 5.0), 1, 4))
    width = (x1 - x0) / nrows
    pad = 0.5 * L if nrows > 1 else 0.0
    row_ratio = (width + 2 * pad) / height
    ax_w = float(np.clip(2.2 * row_ratio, 4.0, 11.0))
    ax_h = ax_w / row_ratio
    if ax_h > 6.0:
        ax_h = 6.0
        ax_w = ax_h * row_ratio
    fig = _figure((ax_w + 1.0, nrows * (ax_h + 0.5) + 1.1))
    axes = fig.subplots(nrows, 1, squeeze=False).ravel()
    for r, ax in enumerate(axes):
        ax.axhspan(z0 - L, 0.0, color=GROUND_COLOR, lw=0, zorder=0)
        ax.axhline(0.0, color="k", lw=1.0, zorder=1)
        if com.size:
            ax.plot(com[:, 0], com[:, 1], color="tab:blue", lw=1.2, zorder=3, label="COM path")
        if foot.size:
            ax.plot(
                foot[:, 0],
                foot[:, 1],
                color="tab:orange",
                lw=0.8,
                ls=":",
                zorder=2,
                label="foot path",
            )
        for p, color, alpha in snaps:
            _draw_model(ax, p, radius, color, alpha)
        if not traj.outcome.ok and com.size:
            ax.plot(com[-1, 0], com[-1, 1], "X", color="k", ms=9, zorder=7, label="end (fall)")
        ax.set_xlim(x0 + r * width - pad, x0 + (r + 1) * width + pad)
        ax.set_ylim(z0, z1)
        ax.set_aspect("equal", adjustable="box")
        ax.set_ylabel("$z$ [m]")
        ax.grid(alpha=0.3, lw=0.5)
        if d.empty:
            _message(ax, "no samples")
    axes[-1].set_xlabel("$x$ [m]")
    handles, _ = axes[0].get_legend_handles_labels()
    if snaps:
        handles.append(Line2D([], [], color="0.35", lw=1.6, marker="o", label="snapshots"))
    if td_events:
        handles.append(
            Line2D(
                [],
                [],
                color="tab:green",
                lw=1.6,
                marker="o",
                label=f"touchdown (first {len(td_events)})",
            )
        )
    if handles:
        _fig_legend(fig, handles)
    _title(fig, traj, "COM path and snapshots", d)
    return fig


# --------------------------------------------------------------------------- 7. per step


def plot_step_angles(traj: Trajectory) -> Figure:
    """Poincaré images of the leg and body angles at touchdown and lift-off
    (S Fig. 51, 69): :func:`hopsim.viz.steps.plot_step_angles` (imported when
    called: that module builds on the helpers here)."""
    from .steps import plot_step_angles as plot

    return plot(traj)


# --------------------------------------------------------------------------- all


FIGURES = {
    "states": plot_states,
    "phase_planes": plot_phase_planes,
    "ground_forces": plot_ground_forces,
    "energy": plot_energy,
    "step_durations": plot_step_durations,
    "path": plot_path,
    "step_angles": plot_step_angles,  # models with a leg angle alpha only
}


def save_all(traj: Trajectory, folder: str | Path, dpi: int = DPI) -> list[Path]:
    """Write every figure of :data:`FIGURES` that applies to ``traj`` as
    ``<name>.png`` into ``folder`` (created if needed), plus the controller's
    figures and the per-step ones of :func:`hopsim.viz.steps.step_figures`;
    returns the written paths."""
    from .steps import step_figures

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    figures = {k: v for k, v in FIGURES.items() if k != "step_angles"}
    controller = getattr(traj.model, "controller", None)
    if controller is not None:
        figures["inputs"] = plot_inputs
        if getattr(controller, "target_of", None):
            figures["targets"] = plot_targets
    figures.update(step_figures(traj))
    for name, make in figures.items():
        fig = make(traj)
        path = folder / f"{name}.png"
        fig.savefig(path, dpi=dpi)
        out.append(path)
    return out
