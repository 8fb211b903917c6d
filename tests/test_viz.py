"""The plotting room: every figure and the animation for the three SLIP models,
short and failed runs included."""

from __future__ import annotations

import ast
import dataclasses
import math
import os
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest
from matplotlib.collections import PolyCollection
from PIL import Image, ImageSequence

from hopsim import SLIP, BodySLIP, PitchingSLIP, Status, simulate
from hopsim.viz import FIGURES, animate, save_all, state_label
from hopsim.viz.animate import frame_times, sample_at

DT = 2e-3  # float times only: an int t_end would compile a second kernel (~3 s)
STARTS = {
    "slip": (SLIP, {"xd_c": 3.0, "z_c": 0.26, "zd_c": 0.0, "alpha": 0.35}),
    "pitching-slip": (
        PitchingSLIP,
        {"xd_c": 3.992, "z_c": 0.572, "zd_c": 0.0, "alpha": math.pi, "alphad": -9.648},
    ),
    "body-slip": (BodySLIP, {"xd_c": 8.637, "z_c": 0.2303, "alpha": math.pi, "alphad": -28.98}),
}
EXPECTED = {f"{name}.png" for name in FIGURES}


def run(name: str, t_end: float = 1.0, **kw):
    cls, start = STARTS[name]
    m = cls()
    return simulate(m, m.state(**start), t_end=t_end, dt_sample=kw.pop("dt_sample", DT), **kw)


@pytest.fixture(scope="module", params=list(STARTS))
def traj(request):
    return run(request.param)


def check_pngs(paths, folder, min_bytes=8_000):
    assert {p.name for p in paths} == EXPECTED
    for p in paths:
        assert p.parent == folder and p.is_file()
        assert p.stat().st_size > min_bytes, p
        with Image.open(p) as im:
            im.verify()
        with Image.open(p) as im:
            assert im.format == "PNG"
            assert min(im.size) > 300


def test_save_all_three_models(traj, tmp_path):
    folder = tmp_path / "figs" / traj.model.name  # created by save_all
    paths = save_all(traj, folder)
    check_pngs(paths, folder)


def test_figures_have_titles_and_labels(traj):
    for name, make in FIGURES.items():
        fig = make(traj)
        assert traj.model.title in fig.get_suptitle(), name
        visible = [ax for ax in fig.axes if ax.get_visible()]
        assert visible, name
        assert any(ax.get_xlabel() for ax in visible), name
        assert all(ax.get_ylabel() for ax in visible), name


def test_states_figure_labels_events_and_shading():
    tr = run("slip", t_end=0.5)
    fig = FIGURES["states"](tr)
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert len(axes) == len(tr.state_names)
    assert axes[1].get_ylabel() == r"$\dot{x}_{c}$ [m/s]"
    legend = {t.get_text() for t in fig.legends[0].get_texts()}
    assert {"stance", r"TD$^+$", r"LO$^-$", "AP", "BOT"} <= legend
    n_stance = len(tr.phase_intervals("stance"))
    (bands,) = [c for c in axes[0].collections if isinstance(c, PolyCollection)]
    assert n_stance >= 2 and len(bands.get_paths()) == n_stance  # one grey band each


def test_energy_skips_zero_parts():
    fig = FIGURES["energy"](run("slip", t_end=0.3))  # SLIP: no leg inertia
    labels = {t.get_text() for t in fig.axes[0].get_legend().get_texts()}
    assert r"$E_\mathrm{kin,rot}$" not in labels and r"$E_\mathrm{spring}$" in labels
    fig = FIGURES["energy"](run("body-slip", t_end=0.3))
    labels = {t.get_text() for t in fig.axes[0].get_legend().get_texts()}
    assert r"$E_\mathrm{kin,rot}$" in labels


def test_fall_run_still_plots(tmp_path):
    tr = run("pitching-slip", t_end=5.0)
    assert tr.outcome.status == Status.FELL
    check_pngs(save_all(tr, tmp_path), tmp_path)
    assert "fell" in FIGURES["path"](tr).get_suptitle()


def _short_runs():
    m, steep = SLIP(), SLIP(alpha_TD=1.2)
    y = m.state(xd_c=3.0, z_c=0.26, alpha=0.35)
    yield "no event", m, y, {"t_end": 0.05}
    yield "one event", m, y, {"t_end": 0.1}
    yield "fall in first stance", steep, steep.state(xd_c=0.5, z_c=0.3, alpha=1.2), {"t_end": 2.0}
    yield "events only", m, y, {"t_end": 0.4, "dt_sample": 0.0}
    yield "nothing at all", m, y, {"t_end": 0.05, "dt_sample": 0.0}
    yield "two samples", m, y, {"t_end": 1e-4}
    al, r, rd = 0.1, 0.2, -1.0  # foot on the ground: COM from the stance kinematics
    y_st = m.state(
        x_c=0.0,
        xd_c=-rd * math.sin(al),
        z_c=r * math.cos(al),
        zd_c=rd * math.cos(al),
        alpha=al,
        r=r,
        rd=rd,
    )
    yield "stance start", m, y_st, {"t_end": 0.3, "phase": "stance"}


@pytest.mark.parametrize("case", list(_short_runs()), ids=lambda c: c[0])
def test_short_and_odd_runs_plot(case, tmp_path):
    _, model, y0, kw = case
    kw = {"dt_sample": DT, **kw}
    tr = simulate(model, y0, **kw)
    paths = save_all(tr, tmp_path, dpi=50)  # low resolution: only "does it draw"
    assert {p.name for p in paths} == EXPECTED
    for p in paths:
        with Image.open(p) as im:
            im.verify()


def test_fall_in_first_stance_is_a_fall():
    steep = SLIP(alpha_TD=1.2)
    tr = simulate(steep, steep.state(xd_c=0.5, z_c=0.3, alpha=1.2), t_end=2.0, dt_sample=DT)
    assert tr.outcome.status == Status.FELL
    assert [e.kind for e in tr.events][-1] == "fall"
    assert len(tr.phase_intervals("stance")) == 1


def test_animate_gif(tmp_path):
    tr = run("slip", t_end=0.6)
    paths = animate(tr, tmp_path / "anim" / "slip.gif", fps=30, max_seconds=0.5)
    gif = tmp_path / "anim" / "slip.gif"
    assert paths[0] == gif and gif.is_file()
    with Image.open(gif) as im:
        assert im.format == "GIF" and im.info["loop"] == 0
        images = [np.asarray(f.convert("RGB")) for f in ImageSequence.Iterator(im)]
    # 0.5 s at 30 fps: the run is sped up to fit, one frame per frame time
    assert len(images) == frame_times(tr.t[0], tr.t[-1], fps=30, max_seconds=0.5)[0].size == 16
    assert all(f.shape == images[0].shape for f in images)
    assert not np.array_equal(images[0], images[len(images) // 2])  # the model moves
    if shutil.which("ffmpeg"):
        assert paths[1] == gif.with_suffix(".mp4") and paths[1].stat().st_size > 0
    else:
        assert paths == [gif]


def test_animate_fall_and_suffix(tmp_path):
    tr = run("body-slip", t_end=3.0, dt_sample=5e-3)
    assert tr.outcome.status == Status.FELL
    paths = animate(tr, tmp_path / "body", fps=10, max_seconds=1.5)
    assert paths[0] == tmp_path / "body.gif"
    with Image.open(paths[0]) as im:
        assert sum(1 for _ in ImageSequence.Iterator(im)) == 16


def test_frame_times_real_time_and_caps():
    times, speed = frame_times(0.0, 2.0, fps=30)
    assert times.size == 61 and speed == pytest.approx(1.0)
    times, speed = frame_times(0.0, 20.0, fps=30, max_frames=300)
    assert times.size == 300 and speed == pytest.approx(20.0 / (299 / 30))
    times, speed = frame_times(0.0, 2.0, fps=30, max_seconds=0.5)
    assert times.size == 16 and speed == pytest.approx(4.0)
    times, _ = frame_times(1.0, 1.0, fps=30)
    assert times.size == 2


def test_sample_at_takes_the_phase_of_the_interval():
    t = np.array([0.0, 1.0, 1.0, 2.0])  # an event at t = 1: before / after
    y = np.array([[0.0], [1.0], [5.0], [6.0]])
    mode = np.array([0, 0, 1, 1])
    ys, modes = sample_at(t, y, mode, np.array([0.5, 1.0, 1.5, 2.0, 3.0]))
    assert ys[:, 0].tolist() == [0.5, 5.0, 5.5, 6.0, 6.0]
    assert modes.tolist() == [0, 1, 1, 1, 1]


def test_state_labels():
    names = ("x_c", "xd_c", "z_c", "zd_c", "alpha", "alphad", "r", "rd")
    labels = [state_label(n, names) for n in names]
    assert labels == [
        "$x_{c}$ [m]",
        r"$\dot{x}_{c}$ [m/s]",
        "$z_{c}$ [m]",
        r"$\dot{z}_{c}$ [m/s]",
        r"$\alpha$ [rad]",
        r"$\dot{\alpha}$ [rad/s]",
        "$r$ [m]",
        r"$\dot{r}$ [m/s]",
    ]


def test_viz_uses_no_pyplot():
    """Figures are built on Figure + Agg: no pyplot, no global backend state."""
    import hopsim.viz

    for path in Path(hopsim.viz.__file__).parent.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                names = [node.module or ""] + [f"{node.module}.{a.name}" for a in node.names]
            else:
                continue
            assert not any(n.startswith("matplotlib.pyplot") for n in names), path


def test_non_finite_samples_still_plot(tmp_path):
    """A run whose last samples are NaN (outcome step_failed) draws what is finite."""
    tr = run("slip", t_end=0.3)
    y = tr.y.copy()
    y[-3:] = np.nan
    bad = dataclasses.replace(tr, y=y)
    assert {p.name for p in save_all(bad, tmp_path, dpi=50)} == EXPECTED
    assert animate(bad, tmp_path / "nan.gif", max_seconds=0.2)[0].is_file()


def _fake_ffmpeg(folder: Path, exit_code: int) -> None:
    """An ``ffmpeg`` on the PATH that writes the byte count of its input to its
    last argument (the output file) and exits with ``exit_code``."""
    script = folder / "ffmpeg"
    script.write_text(
        f"#!{sys.executable}\n"
        "import sys\n"
        "n = len(sys.stdin.buffer.read())\n"
        "open(sys.argv[-1], 'w').write(str(n))\n"
        f"sys.exit({exit_code})\n"
    )
    script.chmod(0o755)


def test_animate_pipes_raw_frames_to_ffmpeg(tmp_path, monkeypatch):
    tr = run("slip", t_end=0.3)
    _fake_ffmpeg(tmp_path, 0)
    monkeypatch.setenv("PATH", f"{tmp_path}{os.pathsep}{os.environ['PATH']}")
    gif, mp4 = animate(tr, tmp_path / "a.gif", fps=10)
    with Image.open(gif) as im:
        w, h = im.size
        n = im.n_frames
    assert int(mp4.read_text()) == n * w * h * 3  # every frame, RGB
    _fake_ffmpeg(tmp_path, 1)
    with pytest.warns(RuntimeWarning, match="could not write"):
        assert animate(tr, tmp_path / "b.gif", fps=10) == [tmp_path / "b.gif"]
