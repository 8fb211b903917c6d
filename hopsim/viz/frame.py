"""The drawing kit of hopsim's figures: a run's samples made safe for plotting
(:class:`RunData`), new figures on the Agg canvas, titles with the outcome,
event markers, stance shading and legends; public for every figure module."""

from __future__ import annotations

import math
import textwrap
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import PolyCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from ..hybrid.trajectory import Trajectory
from .style import (
    DPI,
    EVENT_STYLE,
    EXTRA_COLORS,
    PHASE_COLORS,
    STANCE_SHADE,
)

# --------------------------------------------------------------------------- data


@dataclass
class RunData:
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


def run_data(traj: Trajectory) -> RunData:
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
    return RunData(t, y, mode, dict(obs), phases, events_only, z)


def event_kind(e) -> str:
    if e.kind in EVENT_STYLE:
        return e.kind
    return e.guard if e.guard in EVENT_STYLE else e.kind


def event_groups(traj: Trajectory) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """kind -> (times, states) of the events, using the state after the event
    for touchdown (TD+) and before it otherwise (LO-, AP, BOT, fall)."""
    groups: dict[str, tuple[list, list]] = {}
    for e in traj.events:
        kind = event_kind(e)
        after = EVENT_STYLE.get(kind, ("", "", "", False))[3]
        ts, ys = groups.setdefault(kind, ([], []))
        ts.append(e.t)
        ys.append(np.asarray(e.y_after if after else e.y_before, float))
    return {k: (np.array(ts), np.array(ys)) for k, (ts, ys) in groups.items()}


def event_handle(kind: str) -> Line2D:
    label, marker, color, _ = EVENT_STYLE.get(kind, (kind, "d", "0.3", False))
    return Line2D([], [], ls="none", marker=marker, ms=5, mfc=color, mec="k", mew=0.4, label=label)


def plot_events(ax: Axes, kind: str, xs: np.ndarray, ys: np.ndarray) -> None:
    if xs.size == 0:
        return
    h = event_handle(kind)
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


def phase_color(phases: list[str], k: int) -> str:
    name = phases[k] if 0 <= k < len(phases) else str(k)
    return PHASE_COLORS.get(name, EXTRA_COLORS[k % len(EXTRA_COLORS)])


# --------------------------------------------------------------------------- figure helpers


def new_figure(figsize: tuple[float, float]) -> Figure:
    fig = Figure(figsize=figsize, dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def outcome_note(traj: Trajectory, d: RunData | None = None) -> str:
    notes = []
    if not traj.outcome.ok:
        notes.append(traj.outcome.reason.split(";")[0])
    if d is not None and d.events_only:
        notes.append("event states only (dt_sample = 0)")
    return "; ".join(notes)


def put_title(fig: Figure, traj: Trajectory, what: str, d: RunData | None = None) -> None:
    # a closed loop's long title goes on two lines rather than off the figure
    width = 12 * fig.get_figwidth()  # characters that fit at fontsize 11
    text = "\n".join(textwrap.wrap(f"{traj.model.title}: {what}", int(width)))
    note = outcome_note(traj, d)
    if note:
        text += f"\n({note})"
    fig.suptitle(text, fontsize=11)


def put_message(ax: Axes, text: str) -> None:
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", color="0.4")


def bands(
    ax: Axes, intervals: list[tuple[float, float]], color: str, alpha: float = 1.0, zorder=0
) -> None:
    """Full-height bands over the time ``intervals``: one collection, as a patch
    per band (``axvspan``) costs more than the rest of a long run's figure."""
    if intervals:
        rects = [[(a, 0.0), (a, 1.0), (b, 1.0), (b, 0.0)] for a, b in intervals]
        bands = PolyCollection(rects, facecolors=color, alpha=alpha, lw=0, zorder=zorder)
        bands.set_transform(ax.get_xaxis_transform())
        ax.add_collection(bands, autolim=False)


def shade_phase(ax: Axes, d: RunData, phase: str = "stance") -> None:
    spans = d.intervals(phase)
    bands(ax, [(a, b) for a, b in spans if b > a], STANCE_SHADE)
    for a, b in spans:
        if b <= a:
            ax.axvline(a, color=STANCE_SHADE, lw=1.0, zorder=0)


def fig_legend(fig: Figure, handles: list) -> None:
    """A legend below the plots, in as many rows as the figure width needs."""
    per_row = max(1, int(fig.get_figwidth() / 1.75))
    ncol = math.ceil(len(handles) / math.ceil(len(handles) / per_row))
    fig.legend(handles=handles, loc="outside lower center", ncol=ncol, fontsize=9)


def stance_handle() -> Patch:
    return Patch(facecolor=STANCE_SHADE, edgecolor="none", label="stance")


def time_xlim(ax: Axes, d: RunData) -> None:
    if d.t.size and d.t[-1] > d.t[0]:
        ax.set_xlim(d.t[0], d.t[-1])


def wrap_angle(a: np.ndarray) -> np.ndarray:
    return (np.asarray(a) + math.pi) % (2.0 * math.pi) - math.pi


def leg_scale(traj: Trajectory, points: list[dict[str, np.ndarray]]) -> float:
    r0 = getattr(traj.model.params, "r0", None)
    if r0:
        return float(r0)
    lengths = [np.hypot(*(p["com"] - p["foot"])) for p in points if "foot" in p and "com" in p]
    lengths = [v for v in lengths if v > 0]
    return float(np.median(lengths)) if lengths else 0.25
