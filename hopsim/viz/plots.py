"""Static figures of a simulated run (Stivala 2023 style).

Every function takes a :class:`~hopsim.hybrid.trajectory.Trajectory` and returns
a :class:`matplotlib.figure.Figure`. Figures are built on ``Figure`` directly
(no pyplot, no global state) and render with the Agg canvas, so this works
headless and in threads. :mod:`.figures` writes all of them as PNG.

All functions cope with short or failed runs: no events, a fall in the first
stance, a run sampled at its events only (``dt_sample=0``) or no samples at all.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch
from matplotlib.ticker import MaxNLocator

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from ..hybrid.trajectory import Trajectory

from .frame import (
    RunData,
    bands,
    event_groups,
    event_handle,
    event_kind,
    fig_legend,
    leg_scale,
    new_figure,
    phase_color,
    plot_events,
    put_message,
    put_title,
    run_data,
    shade_phase,
    stance_handle,
    time_xlim,
    wrap_angle,
)
from .style import (
    ANGLE_NAMES,
    ENERGY_COLORS,
    ENERGY_PARTS,
    EVENT_STYLE,
    GROUND_COLOR,
    OBS_LABELS,
    ORBIT_COLOR,
    PHASE_PLANES,
    RUN_BEHIND_COLOR,
    labels_of,
    split_state_name,
    state_label,
)

# --------------------------------------------------------------------------- 1. states


def plot_states(traj: Trajectory) -> Figure:
    """Every state coordinate against time, stance shaded, events marked
    (S Fig. 12/20/25)."""
    d = run_data(traj)
    names = list(traj.state_names)
    labels = labels_of(traj)
    n = max(len(names), 1)
    ncols = 2 if n > 3 else 1
    nrows = math.ceil(n / ncols)
    fig = new_figure((11.0 if ncols == 2 else 7.0, 1.0 + 1.75 * nrows))
    axes = fig.subplots(nrows, ncols, sharex=True, squeeze=False).ravel()
    groups = event_groups(traj)
    for i, ax in enumerate(axes):
        if i >= len(names):
            ax.set_visible(False)
            continue
        shade_phase(ax, d)
        if not d.empty:
            ax.plot(d.t, d.y[:, i], color="k", lw=1.0, ls=":" if d.events_only else "-")
        for kind, (ts, ys) in groups.items():
            plot_events(ax, kind, ts, ys[:, i])
        ax.set_ylabel(labels[names[i]])
        ax.grid(alpha=0.3, lw=0.5)
        time_xlim(ax, d)
        if d.empty:
            put_message(ax, "no samples")
    for i, ax in enumerate(axes[: len(names)]):
        if i + ncols >= len(names):  # lowest visible plot of its column
            ax.xaxis.set_tick_params(labelbottom=True)
            ax.set_xlabel("$t$ [s]")
    handles = [stance_handle()] + [event_handle(k) for k in EVENT_STYLE if k in groups]
    fig_legend(fig, handles)
    put_title(fig, traj, "state trajectories", d)
    return fig


# --------------------------------------------------------------------------- 2. phase planes


def _phase_plane_pairs(names: tuple[str, ...]) -> list[tuple[str, str]]:
    pairs = [(a, b) for a, b in PHASE_PLANES if a in names and b in names]
    if pairs:
        return pairs
    out = []
    for n in names:  # generic: every coordinate with its rate, but not x
        base, sub, order = split_state_name(n, names)
        if order == 1:
            q = base + (f"_{sub}" if sub else "")
            if q in names and not q.startswith("x"):
                out.append((q, n))
    return out[:4]


def last_stride(traj: Trajectory, d: RunData) -> tuple[int, int] | None:
    """Sample indices (first, last) of the last stride: from the state just after
    the last-but-one touchdown to the state just before the last one; None with
    fewer than two touchdowns."""
    tds = [e.t for e in traj.events if event_kind(e) == "touchdown"]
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
    d = run_data(traj)
    stride = last_stride(traj, d)
    names = tuple(traj.state_names)
    labels = labels_of(traj)
    pairs = _phase_plane_pairs(names)
    n = max(len(pairs), 1)
    ncols = 2 if n > 1 else 1
    nrows = math.ceil(n / ncols)
    fig = new_figure((5.0 * ncols + 0.6, 1.0 + 3.6 * nrows))
    axes = fig.subplots(nrows, ncols, squeeze=False).ravel()
    groups = event_groups(traj)
    used_phases: set[int] = set()
    for ax in axes[len(pairs) :]:
        ax.set_visible(False)
    if not pairs:
        axes[0].set_visible(True)
        put_message(axes[0], "no phase planes for this model")
    for ax, (qa, qb) in zip(axes, pairs, strict=False):
        ia, ib = names.index(qa), names.index(qb)
        xa, yb = d.y[:, ia].copy(), d.y[:, ib]
        wrap = False
        if split_state_name(qa, names)[0] in ANGLE_NAMES and xa.size and np.ptp(xa) > 2 * math.pi:
            wrap = True
            xa = wrap_angle(xa)
        breaks = np.abs(np.diff(xa)) > math.pi if wrap else None
        segments = d.segments(breaks)
        phases = [int(d.mode[seg[0]]) for seg in segments]
        used_phases.update(phases)
        colors = [RUN_BEHIND_COLOR if stride else phase_color(d.phases, k) for k in phases]
        _plot_runs(ax, xa, yb, segments, colors, lw=0.9)
        if stride:
            parts = [seg[(seg >= stride[0]) & (seg <= stride[1])] for seg in segments]
            parts = [part for part in parts if part.size]
            _plot_runs(ax, xa, yb, parts, [ORBIT_COLOR] * len(parts), lw=1.6, zorder=4)
        for kind, (_, ys) in groups.items():
            ex = wrap_angle(ys[:, ia]) if wrap else ys[:, ia]
            plot_events(ax, kind, ex, ys[:, ib])
        ax.set_xlabel(labels[qa].replace("$ [", "$ (wrapped) [") if wrap else labels[qa])
        ax.set_ylabel(labels[qb])
        ax.grid(alpha=0.3, lw=0.5)
        if d.empty:
            put_message(ax, "no samples")
    if stride:
        handles = [
            Line2D([], [], color=RUN_BEHIND_COLOR, label="run"),
            Line2D([], [], color=ORBIT_COLOR, lw=1.6, label="last stride"),
        ]
    else:
        handles = [
            Line2D([], [], color=phase_color(d.phases, k), label=d.phases[k])
            for k in sorted(used_phases)
            if k < len(d.phases)
        ]
    handles += [event_handle(k) for k in EVENT_STYLE if k in groups]
    if handles:
        fig_legend(fig, handles)
    put_title(fig, traj, "phase planes", d)
    return fig


# --------------------------------------------------------------------------- 3. ground forces


def _plot_observables(traj: Trajectory, keys: list[str], what: str) -> Figure:
    """Observables ``keys`` against time, one panel each, stance shaded; keys
    the model does not provide are left out (all kept if it provides none)."""
    d = run_data(traj)
    keys = [k for k in keys if k in d.obs] or keys
    fig = new_figure((9.0, 1.3 + 2.3 * len(keys)))
    axes = fig.subplots(len(keys), 1, sharex=True, squeeze=False).ravel()
    for ax, key in zip(axes, keys, strict=True):
        shade_phase(ax, d)
        if key in d.obs and not d.empty:
            ax.plot(d.t, d.obs[key], color="k", lw=1.0)
        else:
            put_message(ax, "no samples" if d.empty else f"{key} not provided by this model")
        ax.axhline(0.0, color="0.5", lw=0.6)
        ax.set_ylabel(OBS_LABELS.get(key, key))
        ax.grid(alpha=0.3, lw=0.5)
        time_xlim(ax, d)
    axes[-1].set_xlabel("$t$ [s]")
    fig_legend(fig, [stance_handle()])
    put_title(fig, traj, what, d)
    return fig


def plot_ground_forces(traj: Trajectory) -> Figure:
    """Ground reaction forces F_x and F_z against time, stance shaded (S Fig. 14)."""
    return _plot_observables(traj, ["F_x", "F_z"], "ground reaction forces")


def plot_targets(traj: Trajectory) -> Figure:
    """Each controlled quantity beside its target (S Fig. 9: apex height vs z_des,
    Fig. 10: energy vs E_des), from the controller's ``target_of`` map."""
    d = run_data(traj)
    pairs = list(traj.model.controller.target_of.items())
    fig = new_figure((9.0, 1.3 + 2.3 * len(pairs)))
    axes = fig.subplots(len(pairs), 1, sharex=True, squeeze=False).ravel()
    for ax, (target, quantity) in zip(axes, pairs, strict=True):
        shade_phase(ax, d)
        if d.empty:
            put_message(ax, "no samples")
            continue
        if quantity in d.obs:
            value, label = d.obs[quantity], OBS_LABELS.get(quantity, quantity)
        else:
            value, label = traj.x(quantity), state_label(quantity, traj.state_names)
        ax.plot(d.t, value, color="k", lw=1.0, label=label)
        ax.plot(d.t, traj.x(target), color="tab:red", lw=1.2, ls="--", label=f"target {target}")
        ax.set_ylabel(label)
        ax.legend(loc="lower right", fontsize=8)
        ax.grid(alpha=0.3, lw=0.5)
        time_xlim(ax, d)
    axes[-1].set_xlabel("$t$ [s]")
    put_title(fig, traj, "controlled quantities and their targets", d)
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
    d = run_data(traj)
    fig = new_figure((9.0, 5.6))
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
    bands(ax, d.intervals("stance"), "0.35", alpha=0.2, zorder=3)  # on the areas, translucent
    shade_phase(ax_d, d)
    if parts:
        ax.stackplot(
            d.t,
            *[d.obs[k] for k in parts],
            labels=[OBS_LABELS[k] for k in parts],
            colors=[ENERGY_COLORS[k] for k in parts],
            alpha=0.75,
            lw=0,
        )
    if finite.size:
        ax.plot(d.t, total, color="k", lw=1.3, label=OBS_LABELS["E_total"])
        ax_d.plot(d.t, total - finite[0], color="k", lw=1.0)
        lo, hi = min(0.0, float(finite.min())), float(finite.max())
        ax.set_ylim(lo, hi + 0.08 * (hi - lo) if hi > lo else lo + 1.0)
    else:
        put_message(ax, "no samples" if d.empty else "no energies provided by this model")
    ax.set_ylabel("energy [J]")
    ax_d.set_ylabel(r"$E_\mathrm{total} - E_\mathrm{total}(0)$ [J]", fontsize=8)
    ax_d.set_xlabel("$t$ [s]")
    for a in (ax, ax_d):
        a.grid(alpha=0.3, lw=0.5)
        time_xlim(a, d)
    handles, _ = ax.get_legend_handles_labels()
    if d.intervals("stance"):
        handles.append(Patch(facecolor="0.35", alpha=0.2, edgecolor="none", label="stance"))
    if handles:
        ax.legend(handles=handles, loc="lower right", fontsize=8, ncol=3, framealpha=0.9)
    put_title(fig, traj, "energy", d)
    return fig


# --------------------------------------------------------------------------- 5. step durations


def _step_rows(traj: Trajectory, d: RunData) -> list[dict[str, float]]:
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
    d = run_data(traj)
    fig = new_figure((8.0, 4.2))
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
        put_message(ax, "no complete step (flight followed by stance) in this run")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("step number")
    ax.set_ylabel("duration [s]")
    ax.grid(alpha=0.3, lw=0.5)
    put_title(fig, traj, "step durations", d)
    return fig


# --------------------------------------------------------------------------- 6. path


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
    d = run_data(traj)
    model = traj.model
    pts = [model.drawing(d.y[i], int(d.mode[i])) for i in range(d.t.size)]
    com = np.array([p["com"] for p in pts]) if pts else np.zeros((0, 2))
    foot = np.array([p["foot"] for p in pts if "foot" in p]) if pts else np.zeros((0, 2))
    if foot.shape[0] != com.shape[0]:
        foot = np.zeros((0, 2))
    L = leg_scale(traj, pts)
    radius = 0.1 * L

    snaps: list[tuple[dict, str, float]] = []  # (points, colour, alpha)
    if d.t.size and n_snapshots > 0:
        times = np.linspace(d.t[0], d.t[-1], max(n_snapshots, 1))
        idx = np.unique(np.clip(np.searchsorted(d.t, times, side="left"), 0, d.t.size - 1))
        for j, i in enumerate(idx):
            shade = 0.45 + 0.55 * (j + 1) / len(idx)
            snaps.append((pts[i], "0.35", shade))
    td_events = [e for e in traj.events if event_kind(e) == "touchdown"][:n_touchdowns]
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
    fig = new_figure((ax_w + 1.0, nrows * (ax_h + 0.5) + 1.1))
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
            put_message(ax, "no samples")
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
        fig_legend(fig, handles)
    put_title(fig, traj, "COM path and snapshots", d)
    return fig
