"""Energy and angular-momentum control of the pitching- and body-SLIP,
Stivala (2023) §4.2.4 and §4.3.3, and the closed-loop machinery."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hopsim import PitchingSLIP, Status, simulate
from hopsim.analysis import ReturnMap, find_fixed_point
from hopsim.control import EnergyMomentumController, close_loop
from hopsim.params import ParameterError
from hopsim.report import run_scenario
from hopsim.scenarios import load

TABLE_12 = {"xd_c": 13.1966, "z_c": 0.2003, "alpha": math.pi, "alphad": -44.1199}


@pytest.fixture(scope="module")
def gait():
    model = PitchingSLIP()
    rmap = ReturnMap(model, "apex")
    fp = find_fixed_point(rmap, TABLE_12, hold=("xd_c",))
    stride = simulate(model, rmap.lift(fp.x), stop_at="apex", t_end=5.0, dt_sample=1e-3)
    return model, stride


def closed(gait, **gains):
    model, stride = gait
    ctrl = EnergyMomentumController.for_gait(model, stride, **{"gamma_E": 3.0, "D_l": 6.0, **gains})
    return close_loop(model, ctrl)


def disturbed_start(loop, stride, dx):
    y = stride.y[0].copy()
    y[1] += dx
    return loop.state(**loop.plant.named(y))


def test_energy_rate_is_the_input_power(gait):
    """S eq. (38): in stance Ė = α̇ τ + ṙ f, checked on the closed-loop samples."""
    loop = closed(gait, tracking=True)
    tr = simulate(
        loop,
        disturbed_start(loop, gait[1], -0.3),
        t_end=0.6,
        dt_sample=1e-5,
        disable=("contact_lost",),
    )
    keep = np.r_[True, np.diff(tr.t) > 0]  # one sample per time (events repeat theirs)
    obs = {k: v[keep] for k, v in tr.observables.items()}
    t, mode = tr.t[keep], tr.mode[keep]
    power = obs["tau"] * tr.x("alphad")[keep] + obs["f"] * tr.x("rd")[keep]
    dE = np.gradient(obs["E_total"], t)
    stance = mode == 1
    inner = stance & np.roll(stance, 1) & np.roll(stance, -1)  # away from the jumps
    scale = np.max(np.abs(power[inner]))
    assert scale > 1.0  # the controller works here
    assert np.max(np.abs(dE[inner] - power[inner])) < 1e-3 * scale
    # in flight no input acts and the energy stays put
    assert np.max(np.abs(obs["f"][~stance])) == 0.0 and np.max(np.abs(obs["tau"][~stance])) == 0.0


def test_sign_of_eq_41(gait):
    """τ = −D_l (l_f − l_f,des) regulates; the printed +D_l makes the momentum
    error grow (l̇_f = m g r sin α + τ, eq. (40)) and the robot falls."""
    model, stride = gait
    good = closed(gait)
    bad = close_loop(model, EnergyMomentumController.for_gait(
        model, stride, gamma_E=3.0, D_l=6.0, sign=1.0))  # fmt: skip
    y0 = disturbed_start(good, stride, 0.0)
    assert simulate(good, y0, t_end=10.0, dt_sample=0.0, disable=("contact_lost",)).outcome.ok
    fell = simulate(bad, y0, t_end=10.0, dt_sample=0.0, disable=("contact_lost",))
    assert fell.outcome.status == Status.FELL


def test_memory_integral_is_reset_at_touchdown(gait):
    """The controller state ∫ m g r sin α dt̃ (eq. (46)) restarts at every TD and,
    on the passive gait, returns to 0 at lift-off (l_f^TD+ = l_f^LO−)."""
    loop = closed(gait, tracking=True)
    tr = simulate(
        loop,
        disturbed_start(loop, gait[1], 0.0),
        t_end=1.0,
        dt_sample=0.0,
        disable=("contact_lost",),
    )
    i = loop.state_names.index("l_int")
    for e in tr.events_of("touchdown"):
        assert e.y_after[i] == 0.0
    for e in tr.events_of("liftoff"):
        assert abs(e.y_before[i]) < 1e-8


def test_controller_bad_input():
    with pytest.raises(ParameterError, match="gamma_E and D_l must be >= 0"):
        EnergyMomentumController(gamma_E=-1, D_l=1, E_des=1, l_f_des=0)
    with pytest.raises(ParameterError, match="sign must be"):
        EnergyMomentumController(gamma_E=1, D_l=1, E_des=1, l_f_des=0, sign=0.5)


@pytest.fixture(scope="module")
def control_reports(tmp_path_factory):
    names = [
        "pitching-slip-closed-loop",
        "pitching-slip-disturbed",
        "pitching-slip-tracking",
        "body-slip-closed-loop-1",
        "body-slip-closed-loop-2",
    ]
    return {n: run_scenario(load(n), tmp_path_factory.mktemp(n), figures=False,
                            animation=False).summary for n in names}  # fmt: skip


def test_pitching_closed_loop(control_reports):
    """S §4.2.4.2: the open loop falls after 24 steps from the printed start; the
    closed loop converges with a small residual effort (Fig. 33–34)."""
    s = control_reports["pitching-slip-closed-loop"]
    assert s["outcome"]["status"] == "completed"
    assert s["metrics"]["open_loop_steps"] == 24
    last = s["per_step"][-1]
    assert 1e-3 < last["peak_abs_tau"] < 0.1 and last["peak_abs_f"] < 1.0
    prev = s["per_step"][-2]
    assert abs(last["peak_abs_tau"] - prev["peak_abs_tau"]) < 1e-6  # converged, not zero


def test_pitching_disturbed_returns_near_the_gait(control_reports):
    s = control_reports["pitching-slip-disturbed"]
    assert s["outcome"]["status"] == "completed"
    d = s["distance_to_gait_per_apex"]
    assert d[0] > 0.2 and d[-1] < 1e-2


def test_tracking_effort_goes_to_zero(control_reports):
    """S §4.2.4.3: with the time-varying set point the effort converges to zero:
    the last step's peak is below 1e-3 of the first step's."""
    s = control_reports["pitching-slip-tracking"]
    assert s["outcome"]["status"] == "completed"
    assert s["metrics"]["effort_ratio_tau"] < 1e-3 and s["metrics"]["effort_ratio_f"] < 1e-3
    assert s["distance_to_gait_per_apex"][-1] < 1e-6


@pytest.mark.parametrize("name", ["body-slip-closed-loop-1", "body-slip-closed-loop-2"])
def test_body_slip_closed_loops_stay_up(control_reports, name):
    """S §4.3.3: ≥ 100 steps with bounded effort, while the open loop falls."""
    s = control_reports[name]
    assert s["outcome"]["status"] == "completed" and s["steps"] >= 100
    assert s["open_loop_outcome"]["status"] == "fell"
    peaks = [r["peak_abs_f"] for r in s["per_step"]]
    assert max(peaks) < 100.0 and peaks[-1] < 1e-6
