"""Per-step figures (S Fig. 51, 69, 70, 83) and the last stride in the phase
planes (S Fig. 68): the files are written and the plotted numbers are the
event log's."""

from __future__ import annotations

import numpy as np
import pytest

from hopsim import simulate
from hopsim.control import close_loop
from hopsim.control.energy import EnergyRegulator
from hopsim.models import Hopper1D
from hopsim.models.monopod import Monopod
from hopsim.viz import save_all
from hopsim.viz.plots import ORBIT_COLOR, plot_phase_planes
from hopsim.viz.steps import (
    plot_step_angles,
    plot_step_states,
    plot_time_states,
    step_figures,
)

DT = 2e-3


@pytest.fixture(scope="module")
def monopod_run():
    """Four strides of the S §5.3.1 numerical gait (1.530, 0.202, −0.946), from TD⁺."""
    m = Monopod()
    y0 = m.approximate_passive_gait(1.530, 0.202, -0.946)
    return simulate(m, y0, phase="stance", t_end=1.2, dt_sample=DT)


@pytest.fixture(scope="module")
def hopper_loop_run():
    """The hopper under the energy regulator (scenario hopper-controlled), short."""
    plant = Hopper1D()
    ctrl = EnergyRegulator.for_plant(plant, gamma_E=100.0, targets=[0.35, 0.30, 0.40])
    loop = close_loop(plant, ctrl)
    return simulate(loop, loop.state(z_b=0.34), t_end=1.5, dt_sample=DT)


def _lines(ax, label):
    return [ln for ln in ax.get_lines() if ln.get_label() == label]


def test_angle_images_are_the_event_angles(monopod_run):
    """S Fig. 69: α and φ after every touchdown and before every lift-off."""
    tr = monopod_run
    assert len(tr.events_of("touchdown")) >= 3
    fig = plot_step_angles(tr)
    axes = fig.axes
    assert [ax.get_ylabel() for ax in axes] == [r"$\alpha$ [rad]", r"$\phi$ [rad]"]
    assert axes[-1].get_xlabel() == "step number"
    assert "Poincaré" in fig.get_suptitle()
    for ax, name in zip(axes, ("alpha", "phi"), strict=True):
        i = tr.state_names.index(name)
        for label, kind, after in ((r"TD$^+$", "touchdown", True), (r"LO$^-$", "liftoff", False)):
            (line,) = _lines(ax, label)
            want = [e.y_after[i] if after else e.y_before[i] for e in tr.events_of(kind)]
            np.testing.assert_array_equal(line.get_xdata(), np.arange(1, len(want) + 1))
            np.testing.assert_array_equal(line.get_ydata(), want)


def test_last_stride_is_red(monopod_run):
    """S Fig. 68: the red orbit runs from TD⁺ of the last-but-one touchdown to
    TD⁻ of the last, over the whole (grey) run."""
    tr = monopod_run
    fig = plot_phase_planes(tr)
    ax = fig.axes[0]  # (z_c, ż_c)
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("$z_{c}$ [m]", r"$\dot{z}_{c}$ [m/s]")
    (red,) = [ln for ln in ax.get_lines() if ln.get_color() == ORBIT_COLOR]
    x, y = np.asarray(red.get_xdata()), np.asarray(red.get_ydata())
    assert np.isnan(x).sum() >= 1  # stance and flight: the lift-off is a gap in the line
    x, y = x[~np.isnan(x)], y[~np.isnan(y)]
    iz, izd = tr.state_names.index("z_c"), tr.state_names.index("zd_c")
    *_, before_last, last = tr.events_of("touchdown")
    assert (x[0], y[0]) == (before_last.y_after[iz], before_last.y_after[izd])
    assert (x[-1], y[-1]) == (last.y_before[iz], last.y_before[izd])
    inside = (tr.t > before_last.t) & (tr.t < last.t)
    # every sample strictly inside the stride, plus its two ends (LO⁻ and LO⁺ both)
    assert x.size == inside.sum() + 2
    legend = {t.get_text() for t in fig.legends[0].get_texts()}
    assert {"run", "last stride"} <= legend


def test_no_red_orbit_before_two_touchdowns():
    m = Monopod()
    tr = simulate(m, m.approximate_passive_gait(1.53, 0.202, -0.946), phase="stance", t_end=0.4)
    assert len(tr.events_of("touchdown")) == 1
    ax = plot_phase_planes(tr).axes[0]
    assert not [ln for ln in ax.get_lines() if ln.get_color() == ORBIT_COLOR]


def test_save_all_writes_the_angle_images(monopod_run, tmp_path):
    paths = {p.name: p for p in save_all(monopod_run, tmp_path, dpi=60)}
    assert "step_angles.png" in paths and paths["step_angles.png"].stat().st_size > 5_000
    assert not {"step_states.png", "time_states.png"} & set(paths)  # passive: no controller


def test_controller_without_declarations_gets_no_step_figures(hopper_loop_run):
    assert step_figures(hopper_loop_run) == {}  # no leg angle, no declarations


def test_controller_step_and_time_states(hopper_loop_run, tmp_path, monkeypatch):
    """A controller that declares ``step_states`` gets their value after each
    lift-off per step (S Fig. 70), ``time_states`` a staircase in time (S Fig. 83)."""
    monkeypatch.setattr(EnergyRegulator, "step_states", ("E_des", "z_des"), raising=False)
    monkeypatch.setattr(EnergyRegulator, "time_states", ("z_des",), raising=False)
    tr = hopper_loop_run
    lifts = tr.events_of("liftoff")
    assert len(lifts) >= 3

    fig = plot_step_states(tr)
    assert [ax.get_ylabel() for ax in fig.axes] == ["$E_{des}$ [J]", "$z_{des}$ [m]"]
    for ax, name in zip(fig.axes, ("E_des", "z_des"), strict=True):
        (line,) = ax.get_lines()
        want = [tr.event_value(e, name, after=True) for e in lifts]
        np.testing.assert_array_equal(line.get_xdata(), np.arange(1, len(lifts) + 1))
        np.testing.assert_array_equal(line.get_ydata(), want)

    fig = plot_time_states(tr)
    (ax,) = fig.axes
    (line,) = ax.get_lines()
    np.testing.assert_array_equal(line.get_xdata(), tr.t)
    np.testing.assert_array_equal(line.get_ydata(), tr.x("z_des"))
    # a staircase: the target changes only at apex events
    z = tr.x("z_des")
    jumps = np.flatnonzero(np.diff(z) != 0.0)
    apex_times = {e.t for e in tr.events_of("apex")}
    assert jumps.size and all(tr.t[j] in apex_times for j in jumps)

    assert set(step_figures(tr)) == {"step_states", "time_states"}
    paths = {p.name: p for p in save_all(tr, tmp_path, dpi=40)}
    assert "step_angles.png" not in paths  # the hopper has no leg angle
    for name in ("step_states.png", "time_states.png"):
        assert paths[name].stat().st_size > 2_000
