"""Animation of a simulated run: GIF (Pillow), plus MP4 when ffmpeg is found.

Frames are taken at real-time speed from the samples of the run (linear
interpolation between samples; the phase of the sample interval); a long run is
sped up so that the animation keeps at most ``max_frames`` frames (and at most
``max_seconds`` of playing time).
"""

from __future__ import annotations

import math
import shutil
import warnings
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.animation import AbstractMovieWriter, FFMpegWriter, PillowWriter
from matplotlib.collections import LineCollection
from matplotlib.patches import Circle

from .plots import GROUND_COLOR, _data, _figure, _leg_scale, _phase_color

if TYPE_CHECKING:
    from ..hybrid.trajectory import Trajectory

MAX_FRAMES = 300


def frame_times(
    t0: float,
    t1: float,
    fps: float,
    max_seconds: float | None = None,
    max_frames: int = MAX_FRAMES,
) -> tuple[np.ndarray, float]:
    """Frame times covering [t0, t1] at real time, or faster if that would take
    more than ``max_frames`` frames or ``max_seconds`` of playing time; returns
    the times and the speed-up factor (1 = real time)."""
    duration = max(t1 - t0, 0.0)
    n = math.floor(duration * fps + 1e-9) + 1
    cap = max_frames
    if max_seconds is not None:
        cap = min(cap, math.floor(max_seconds * fps) + 1)
    n = max(min(n, cap), 2)
    times = np.linspace(t0, t1, n)
    speed = duration / ((n - 1) / fps) if duration > 0 else 1.0
    return times, max(speed, 1.0)


def sample_at(t: np.ndarray, y: np.ndarray, mode: np.ndarray, times: np.ndarray):
    """States at ``times`` by linear interpolation of the samples, and the
    phase of each: the one of the sample interval containing the time. Samples
    at an event come in before/after pairs at one time, so every interval of
    positive length lies inside one phase."""
    i = np.clip(np.searchsorted(t, times, side="right") - 1, 0, t.size - 1)
    j = np.minimum(i + 1, t.size - 1)
    dt = t[j] - t[i]
    w = np.where(dt > 0, (times - t[i]) / np.where(dt > 0, dt, 1.0), 0.0)
    w = np.clip(w, 0.0, 1.0)[:, None]
    return (1.0 - w) * y[i] + w * y[j], mode[i]


def _gif_path(traj: Trajectory, path: str | Path) -> Path:
    path = Path(path)
    if path.is_dir():
        return path / f"{traj.model.name}.gif"
    return path if path.suffix.lower() == ".gif" else path.with_suffix(".gif")


def animate(
    traj: Trajectory,
    path: str | Path,
    fps: int = 30,
    max_seconds: float | None = None,
    *,
    max_frames: int = MAX_FRAMES,
    dpi: int = 80,
) -> list[Path]:
    """Write an animated GIF of the model moving (leg, COM, ground, trailing COM
    path, time and phase) to ``path`` (``.gif`` added if missing; a folder gets
    ``<model>.gif``) and an MP4 next to it when ffmpeg is on the PATH. Returns
    the written paths."""
    d = _data(traj)
    if d.empty:
        raise ValueError("the trajectory has no samples to animate")
    gif = _gif_path(traj, path)
    gif.parent.mkdir(parents=True, exist_ok=True)
    model = traj.model

    times, speed = frame_times(float(d.t[0]), float(d.t[-1]), fps, max_seconds, max_frames)
    ys, modes = sample_at(d.t, d.y, d.mode, times)
    frames = [model.drawing(ys[k], int(modes[k])) for k in range(times.size)]
    all_pts = [model.drawing(d.y[i], int(d.mode[i])) for i in range(d.t.size)]
    com_path = np.array([p["com"] for p in all_pts])
    L = _leg_scale(traj, all_pts)
    radius = 0.08 * L

    # view: fixed height over the whole run; the camera follows the COM in x
    xy = np.vstack([np.array(list(p.values())).reshape(-1, 2) for p in frames] + [com_path])
    xy = xy[np.all(np.isfinite(xy), axis=1)]  # a failed run may end in NaN
    if xy.size == 0:
        raise ValueError("the trajectory has no finite states to animate")
    z0 = min(0.0, float(xy[:, 1].min())) - 0.2 * L
    z1 = max(float(xy[:, 1].max()), L) + 2 * radius + 0.15 * L
    height = z1 - z0
    width = max(1.8 * height, 5.0 * L)
    x_lo, x_hi = float(xy[:, 0].min()) - 2 * radius, float(xy[:, 0].max()) + 2 * radius
    follow = x_hi - x_lo > width
    fig_w = 6.4
    fig = _figure((fig_w, fig_w * height / width + 0.55))
    ax = fig.subplots()
    ax.set_aspect("equal", adjustable="box")
    ax.set_ylim(z0, z1)
    if not follow:
        mid = 0.5 * (x_lo + x_hi)
        ax.set_xlim(mid - width / 2, mid + width / 2)
    ax.set_xlabel("$x$ [m]")
    ax.set_ylabel("$z$ [m]")
    fig.suptitle(model.title, fontsize=10)

    # ground with tick marks so that motion shows when the camera follows
    g0, g1 = x_lo - width, x_hi + width
    ax.axhspan(z0 - L, 0.0, color=GROUND_COLOR, lw=0, zorder=0)
    ax.axhline(0.0, color="k", lw=1.0, zorder=1)
    xs = np.arange(math.floor(g0 / (0.5 * L)), math.ceil(g1 / (0.5 * L)) + 1) * 0.5 * L
    hatch = [[(x, 0.0), (x - 0.12 * L, -0.12 * L)] for x in xs]
    ax.add_collection(LineCollection(hatch, colors="0.45", lw=0.7, zorder=1))

    (trail,) = ax.plot([], [], color="tab:blue", lw=1.0, alpha=0.7, zorder=2)
    (leg,) = ax.plot([], [], color="k", lw=2.0, solid_capstyle="round", zorder=4)
    (foot,) = ax.plot([], [], "o", color="k", ms=3, zorder=4)
    (extra,) = ax.plot([], [], color="0.3", lw=1.2, zorder=4)
    body = Circle((0.0, 0.0), radius, facecolor="tab:blue", edgecolor="k", lw=0.6, zorder=6)
    ax.add_patch(body)
    label = ax.text(
        0.02,
        0.96,
        "",
        transform=ax.transAxes,
        ha="left",
        va="top",
        fontsize=9,
        family="monospace",
        bbox={"facecolor": "w", "alpha": 0.8, "lw": 0},
    )
    speed_note = f"  (×{speed:.2g} speed)" if speed > 1.01 else ""
    n_trail = np.searchsorted(d.t, times, side="right")
    fell = not traj.outcome.ok

    def update(k: int):
        p = frames[k]
        c = p["com"]
        color = _phase_color(d.phases, int(modes[k]))
        if "foot" in p:
            leg.set_data([p["foot"][0], c[0]], [p["foot"][1], c[1]])
            foot.set_data([p["foot"][0]], [p["foot"][1]])
        leg.set_color(color)
        others = [v for key, v in p.items() if key not in ("com", "foot")]
        if others:
            ex = [v for o in others for v in (c, o, (np.nan, np.nan))]
            extra.set_data([e[0] for e in ex], [e[1] for e in ex])
        body.center = (c[0], c[1])
        body.set_facecolor(color)
        m = int(n_trail[k])
        trail.set_data(com_path[:m, 0], com_path[:m, 1])
        if follow:
            ax.set_xlim(c[0] - width / 2, c[0] + width / 2)
        phase = d.phases[int(modes[k])] if int(modes[k]) < len(d.phases) else str(modes[k])
        if fell and k == times.size - 1:
            phase += " - fell"
        label.set_text(f"t = {times[k]:6.3f} s  {phase}{speed_note}")
        return trail, leg, foot, extra, body, label

    # lay out once (with the widest label), then freeze: a layout per frame
    # would cost more than drawing it
    update(int(np.argmax(np.abs(times))))
    fig.canvas.draw()
    fig.set_layout_engine("none")

    def write(writer: AbstractMovieWriter, out: Path) -> None:
        with writer.saving(fig, str(out), dpi):
            for k in range(times.size):
                update(k)
                writer.grab_frame()

    write(PillowWriter(fps=fps), gif)
    written = [gif]
    if shutil.which("ffmpeg"):
        mp4 = gif.with_suffix(".mp4")
        try:
            write(FFMpegWriter(fps=fps, codec="h264"), mp4)
            written.append(mp4)
        except Exception as exc:  # ffmpeg present but unusable: keep the GIF
            warnings.warn(f"could not write {mp4}: {exc}", RuntimeWarning, stacklevel=2)
    return written
