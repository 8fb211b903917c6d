"""Animation of a simulated run: GIF (Pillow), plus MP4 when ffmpeg is found.

Frames are taken at real-time speed from the samples of the run (linear
interpolation between samples; the phase of the sample interval); a long run is
sped up so that the animation keeps at most ``max_frames`` frames (and at most
``max_seconds`` of playing time).

The figure is drawn once without its moving parts (leg, body, COM trail; and
the ground's marks and the x ticks when the camera follows the model); each
frame restores that background and draws only the moving parts (blitting).
The texts that change (the caption, moving tick labels) are drawn by Pillow
with matplotlib's fonts, and the GIF's frames share one palette
(:mod:`hopsim.viz.movie`), so a frame costs a few milliseconds instead of a
full figure draw and a palette search.
"""

from __future__ import annotations

import math
import shutil
import textwrap
import warnings
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib import rcParams
from matplotlib.artist import Artist
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.font_manager import FontProperties, findfont
from matplotlib.patches import Circle
from PIL import Image, ImageDraw, ImageFont

from . import movie
from .frame import RunData, leg_scale, new_figure, phase_color, run_data
from .style import GROUND_COLOR

if TYPE_CHECKING:
    from ..hybrid.trajectory import Trajectory

FPS = 25  # GIF frame delays are whole centiseconds: 30 fps would play at 33.3
MAX_FRAMES = 250  # 10 s of playing at FPS; a longer run is sped up
TRAIL_STEPS = 8  # COM trail points per frame interval
PALETTE_FRAMES = 6  # frames (besides the first of each phase) the GIF's palette is taken from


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


@dataclass(frozen=True)
class _Text:
    """A text drawn onto a frame's image with Pillow (a matplotlib text would
    cost more than the rest of the frame): ``xy`` in pixels from the top left,
    ``anchor`` as Pillow's (e.g. ``"lt"``: left, top)."""

    xy: tuple[float, float]
    text: str
    anchor: str
    font: ImageFont.FreeTypeFont


@dataclass
class _Scene:
    """An animation's figure: ``update(k)`` sets the ``moving`` artists to frame
    ``k`` and returns the texts and the tick marks (pixel segments) of that
    frame; everything else is the same in every frame. ``modes``: the phase
    of each frame."""

    fig: Figure
    moving: list[Artist]
    update: Callable[[int], tuple[list[_Text], list[tuple[float, float, float, float]]]]
    modes: np.ndarray
    artists: dict[str, Artist]  # the moving artists by name: leg, joints, body, com, trail


def skeleton(model, points: dict[str, np.ndarray]) -> tuple[tuple[str, ...], ...]:
    """The chains of named points a frame draws (:attr:`Model.skeleton`): the
    first the leg, from the foot; the others the body. A model that declares
    none gets the leg from the foot to the COM and a line from the COM to each
    other point."""
    declared = tuple(getattr(model, "skeleton", ()))
    if declared:
        missing = sorted({n for chain in declared for n in chain} - set(points))
        if missing:
            raise ValueError(
                f"{model.name}'s skeleton names {', '.join(missing)}, which its drawing() "
                f"does not give (it gives {', '.join(points)})"
            )
        return declared
    leg = ("foot", "com") if "foot" in points else ()
    return (leg, *(("com", k) for k in points if k not in ("com", "foot")))


def _polyline(points: dict[str, np.ndarray], chains: tuple[tuple[str, ...], ...]):
    """x and y of ``chains`` as one line, broken by NaN between chains."""
    xy = [v for chain in chains for v in (*(points[n] for n in chain), (np.nan, np.nan))]
    return [float(v[0]) for v in xy[:-1]], [float(v[1]) for v in xy[:-1]]


def _font(props: FontProperties, dpi: int) -> ImageFont.FreeTypeFont:
    """matplotlib's font ``props`` for Pillow at ``dpi``."""
    return ImageFont.truetype(findfont(props), round(props.get_size_in_points() * dpi / 72))


def _pixel(fig: Figure, ax, xy: tuple[float, float]) -> tuple[float, float]:
    """Data point ``xy`` of ``ax`` as a pixel of the frame image (from the top left)."""
    x, y = ax.transData.transform(xy)
    return float(x), float(fig.bbox.height - y)


def _scene(traj: Trajectory, d: RunData, times: np.ndarray, speed: float, dpi: int) -> _Scene:
    """The model at ``times`` (leg, COM, ground, trailing COM path, time and
    phase): a fixed view of the whole run, or a camera following the COM in x
    when the run is wider than the view."""
    model = traj.model
    ys, modes = sample_at(d.t, d.y, d.mode, times)
    frames = [model.drawing(ys[k], int(modes[k])) for k in range(times.size)]
    trail_t = np.linspace(times[0], times[-1], TRAIL_STEPS * (times.size - 1) + 1)
    trail_y, trail_modes = sample_at(d.t, d.y, d.mode, trail_t)
    trail_pts = [model.drawing(trail_y[i], int(trail_modes[i])) for i in range(trail_t.size)]
    com_path = np.array([p["com"] for p in trail_pts])
    L = leg_scale(traj, trail_pts)
    declared = bool(getattr(model, "skeleton", ()))
    radius = (0.05 if declared else 0.08) * L  # smaller on a drawn torso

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
    fig = new_figure((fig_w, fig_w * height / width + 0.55))
    fig.set_dpi(dpi)
    ax = fig.subplots()
    ax.set_aspect("equal", adjustable="box")
    ax.set_ylim(z0, z1)
    if not follow:
        mid = 0.5 * (x_lo + x_hi)
        ax.set_xlim(mid - width / 2, mid + width / 2)
    ax.set_xlabel("$x$ [m]")
    ax.set_ylabel("$z$ [m]")
    # a closed loop's long title on two lines rather than off the frame
    fig.suptitle("\n".join(textwrap.wrap(model.title, int(13 * fig_w))), fontsize=10)

    # ground with tick marks so that motion shows when the camera follows
    g0, g1 = x_lo - width, x_hi + width
    ax.axhspan(z0 - L, 0.0, color=GROUND_COLOR, lw=0, zorder=0)
    ax.axhline(0.0, color="k", lw=1.0, zorder=1)
    xs = np.arange(math.floor(g0 / (0.5 * L)), math.ceil(g1 / (0.5 * L)) + 1) * 0.5 * L
    hatch = np.array([[(x, 0.0), (x - 0.12 * L, -0.12 * L)] for x in xs])
    ground = ax.add_collection(LineCollection(hatch, colors="0.45", lw=0.7, zorder=1))

    chains = skeleton(model, frames[0])
    leg_chain, body_chains = chains[0], chains[1:]
    (trail,) = ax.plot([], [], color="tab:blue", lw=1.0, alpha=0.7, zorder=2)
    (leg,) = ax.plot([], [], color="k", lw=2.0, solid_capstyle="round", zorder=4)
    (joints,) = ax.plot([], [], "o", color="k", ms=3, zorder=5)
    # a declared body (a torso) is a thick bar under the COM; else thin lines
    (body,) = ax.plot([], [], color="0.25" if declared else "0.3", lw=4.0 if declared else 1.2,
                      solid_capstyle="round", zorder=3 if declared else 4)  # fmt: skip
    com = Circle((0.0, 0.0), radius, facecolor="tab:blue", edgecolor="k", lw=0.6, zorder=6)
    ax.add_patch(com)
    speed_note = f"  (×{speed:.2g} speed)" if speed > 1.01 else ""
    fell = not traj.outcome.ok

    def caption(k: int) -> str:
        phase = d.phases[int(modes[k])] if int(modes[k]) < len(d.phases) else str(modes[k])
        if fell and k == times.size - 1:
            phase += " - fell"
        return f"t = {times[k]:6.3f} s  {phase}{speed_note}"

    # the caption's box, drawn once around the widest caption (its text by Pillow)
    box = {"facecolor": "w", "alpha": 0.8, "lw": 0}
    widest = max((caption(k) for k in range(times.size)), key=len)
    ax.text(0.02, 0.96, widest, transform=ax.transAxes, ha="left", va="top", fontsize=9,
            family="monospace", color="none", bbox=box)  # fmt: skip
    caption_font = _font(FontProperties(family=["monospace"], size=9), dpi)
    tick_font = _font(FontProperties(size=rcParams["xtick.labelsize"]), dpi)
    tick_length = rcParams["xtick.major.size"] * dpi / 72
    tick_pad = tick_length + rcParams["xtick.major.pad"] * dpi / 72
    ticks = ax.xaxis.get_major_locator()
    labels = ax.xaxis.get_major_formatter()

    def update(k: int) -> tuple[list[_Text], list[tuple[float, float, float, float]]]:
        p = frames[k]
        c = p["com"]
        color = phase_color(d.phases, int(modes[k]))
        if leg_chain:
            leg.set_data(*_polyline(p, (leg_chain,)))
            ends = [n for n in leg_chain if n != "com"]  # the foot and the joints
            joints.set_data([p[n][0] for n in ends], [p[n][1] for n in ends])
        leg.set_color(color)
        if body_chains:
            body.set_data(*_polyline(p, body_chains))
        com.center = (c[0], c[1])
        com.set_facecolor(color)
        m = TRAIL_STEPS * k + 1
        trail.set_data(com_path[:m, 0], com_path[:m, 1])
        left, top = ax.transAxes.transform((0.02, 0.96))  # the caption's corner
        texts = [_Text((left, fig.bbox.height - top), caption(k), "lt", caption_font)]
        if not follow:
            return texts, []
        # the camera follows: the x axis (ticks by Pillow) and the ground's marks move
        lo, hi = c[0] - width / 2, c[0] + width / 2
        ax.set_xlim(lo, hi)
        i, j = np.searchsorted(xs, [lo - L, hi + L])
        ground.set_segments(hatch[i:j])
        values = [v for v in ticks.tick_values(lo, hi) if lo <= v <= hi]
        marks = []
        for v, text in zip(values, labels.format_ticks(values), strict=True):
            x, y = _pixel(fig, ax, (v, z0))
            marks.append((x, y, x, y + tick_length))
            texts.append(_Text((x, y + tick_pad), text, "mt", tick_font))
        return texts, marks

    artists: dict[str, Artist] = {"trail": trail, "leg": leg, "joints": joints, "body": body,
                                  "com": com}  # fmt: skip
    moving: list[Artist] = list(artists.values())
    if follow:
        moving.append(ground)
    for a in moving:
        a.set_animated(True)
    # lay out once (at the last frame), then freeze: a layout per frame would
    # cost more than drawing it
    update(times.size - 1)
    fig.canvas.draw()
    fig.set_layout_engine("none")
    if follow:  # keep the axis label where the layout put it; ticks come per frame
        label = ax.xaxis.label.get_window_extent(fig.canvas.get_renderer())
        ax.xaxis.set_label_coords(0.5, ax.transAxes.inverted().transform((0, label.y1))[1])
        ax.xaxis.label.set_va("top")
        ax.tick_params(axis="x", bottom=False, labelbottom=False)
    return _Scene(fig, sorted(moving, key=lambda a: a.get_zorder()), update, modes, artists)


def _render(scene: _Scene, indices: Iterable[int]) -> Iterator[np.ndarray]:
    """RGB images of the frames ``indices``: the background (the figure without
    its moving artists) is drawn once, each frame restores it and draws the
    moving artists on top."""
    canvas = scene.fig.canvas
    canvas.draw()
    background = canvas.copy_from_bbox(scene.fig.bbox)
    for k in indices:
        canvas.restore_region(background)
        texts, marks = scene.update(k)
        for artist in scene.moving:
            scene.fig.draw_artist(artist)
        image = Image.fromarray(np.asarray(canvas.buffer_rgba())[..., :3])
        draw = ImageDraw.Draw(image)
        for mark in marks:
            draw.line(mark, fill="black", width=1)
        for t in texts:
            draw.text(t.xy, t.text, fill="black", font=t.font, anchor=t.anchor)
        yield np.asarray(image)


def animate(
    traj: Trajectory,
    path: str | Path,
    fps: int = FPS,
    max_seconds: float | None = None,
    *,
    max_frames: int = MAX_FRAMES,
    dpi: int = 80,
) -> list[Path]:
    """Write an animated GIF of the model moving (leg, COM, ground, trailing COM
    path, time and phase) to ``path`` (``.gif`` added if missing; a folder gets
    ``<model>.gif``) and an MP4 next to it when ffmpeg is on the PATH. Returns
    the written paths."""
    d = run_data(traj)
    if d.empty:
        raise ValueError("the trajectory has no samples to animate")
    gif = _gif_path(traj, path)
    gif.parent.mkdir(parents=True, exist_ok=True)
    times, speed = frame_times(float(d.t[0]), float(d.t[-1]), fps, max_seconds, max_frames)
    scene = _scene(traj, d, times, speed, dpi)
    n = times.size
    first_of_each_phase = [int(np.argmax(scene.modes == m)) for m in np.unique(scene.modes)]
    samples = sorted({*np.linspace(0, n - 1, PALETTE_FRAMES).astype(int), *first_of_each_phase})
    palette = movie.palette(list(_render(scene, samples)))
    movie.write_gif(_render(scene, range(n)), palette, gif, fps)
    written = [gif]
    if shutil.which("ffmpeg"):
        mp4 = gif.with_suffix(".mp4")
        try:
            movie.write_mp4(_render(scene, range(n)), mp4, fps)
            written.append(mp4)
        except Exception as exc:  # ffmpeg present but unusable: keep the GIF
            warnings.warn(f"could not write {mp4}: {exc}", RuntimeWarning, stacklevel=2)
    return written
