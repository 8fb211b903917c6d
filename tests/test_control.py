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


def fall_time(loop, y0):
    """Time of the fall from y0 within 10 s (None if the run completes)."""
    tr = simulate(loop, y0, t_end=10.0, dt_sample=0.0, disable=("contact_lost",))
    if tr.outcome.ok:
        return None
    assert tr.outcome.status == Status.FELL, tr.outcome.reason
    return tr.t_final


def test_sign_of_eq_41(gait):
    """Stivala (2023) eq. (41) as printed, τ = +D_l (l_f − l_f,des), makes the
    momentum error grow (l̇_f = m g r sin α + τ, eq. (40)); the corrected
    τ = −D_l (l_f − l_f,des) regulates. From the same exact fixed point of Table
    12 (unstable, so rounding alone lets it drift): the corrected sign runs the
    full 10 s; the printed sign falls at 3.06 s, far sooner than with no momentum
    term at all (D_l = 0: 8.57 s) or than the bare plant (9.26 s). The factor 0.5
    leaves room on both sides (3.06 against 4.28 and 4.63 s) and fails if the
    printed-sign branch did nothing (it would then run as D_l = 0 or complete)."""
    model, stride = gait

    def loop(**gains):
        ctrl = EnergyMomentumController.for_gait(model, stride, **{"gamma_E": 3.0, **gains})
        return close_loop(model, ctrl)

    corrected, printed, no_dl = loop(D_l=6.0), loop(D_l=6.0, sign=1.0), loop(D_l=0.0)
    y0 = disturbed_start(corrected, stride, 0.0)
    t_printed = fall_time(printed, y0)
    t_no_dl = fall_time(no_dl, y0)
    bare = simulate(model, stride.y[0], t_end=10.0, dt_sample=0.0, disable=("contact_lost",))
    assert bare.outcome.status == Status.FELL
    assert fall_time(corrected, y0) is None
    assert t_printed is not None and t_no_dl is not None
    assert t_printed < 0.5 * t_no_dl
    assert t_printed < 0.5 * bare.t_final


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_momentum_error_evolves_as_exp_of_sign_D_l_t_in_stance(gait, sign):
    """With the tracked set point l_f,des(t̃) = l_f,nom + ∫ m g r sin α dt̃
    (Stivala (2023) eq. (45)–(47)) the error e = l_f − l_f,des obeys
    ė = l̇_f − m g r sin α = τ (eq. (40)) = sign · D_l · e, so over a stance
    e(t) = e(t₀) e^{sign D_l (t − t₀)}: it grows with the printed sign of eq. (41)
    (+1) and decays with the corrected one (−1). l_f comes from the plant's
    observables, so this checks the plant's eq. (40) as well as the sign. rel 1e-8:
    the integrator's rtol is 1e-11 (observed ≤ 2e-10)."""
    model, stride = gait
    D_l = 6.0
    ctrl = EnergyMomentumController.for_gait(
        model, stride, gamma_E=3.0, D_l=D_l, sign=sign, tracking=True
    )
    loop = close_loop(model, ctrl)
    tr = simulate(
        loop,
        disturbed_start(loop, stride, -0.3),
        t_end=0.3,
        dt_sample=1e-4,
        disable=("contact_lost",),
    )
    t_td, t_lo = tr.events_of("touchdown")[0].t, tr.events_of("liftoff")[0].t
    st = (tr.t > t_td) & (tr.t < t_lo) & (tr.mode == 1)
    t = tr.t[st]
    e = tr.observables["l_f"][st] - ctrl.params["l_f_des"] - tr.x("l_int")[st]
    assert abs(e[0]) > 1e-2  # the disturbance gives a momentum error to act on
    np.testing.assert_allclose(e / e[0], np.exp(sign * D_l * (t - t[0])), rtol=1e-8)
    assert (abs(e[-1]) > abs(e[0])) == (sign > 0)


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
def control_reports(scenario_report):
    names = [
        "pitching-slip-closed-loop",
        "pitching-slip-disturbed",
        "pitching-slip-tracking",
        "body-slip-closed-loop-1",
        "body-slip-closed-loop-2",
    ]
    return {n: scenario_report(n).summary for n in names}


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


def test_readme_normal_force_down_to_minus_77_n(control_reports):
    """README ("What reproducing the theses turned up"): the energy and
    angular-momentum controller of Stivala (2023) §4.2.4 pulls on the ground,
    "normal force down to −77 N after the −0.3 m/s disturbance" (the smallest
    F_z over the stance samples the scenario reports). −77 is an integer, so the
    value must round to it: −77.5 < F_z,min ≤ −76.5 (ours −76.62 N)."""
    m = control_reports["pitching-slip-disturbed"]["metrics"]
    assert -77.5 < m["min_normal_force"] <= -76.5


def test_readme_residual_with_table_15_set_points(control_reports, tmp_path):
    """README: in the body-SLIP closed loop of Stivala (2023) §4.3.3.1, with the
    exact fixed point's set points the effort vanishes, "with Table 15's values a
    residual of about 3 N remains". Run with E_des = 40.2824 J, l_f,des = −1.5896
    kg m²/s (Table 15, as the scenario's description says): the peak |f| of each
    of the last five steps rounds to 3 N (2.5–3.5; ours 3.04 N); and it stays,
    where the exact set points bring it below 1e-6 N."""
    scenario = load("body-slip-closed-loop-1").with_settings(
        {"E_des": "40.2824", "l_f_des": "-1.5896"}
    )
    s = run_scenario(scenario, tmp_path, figures=False, animation=False).summary
    assert s["outcome"]["status"] == "completed"
    last = [r["peak_abs_f"] for r in s["per_step"][-5:]]
    assert all(2.5 <= p < 3.5 for p in last), last
    exact = control_reports["body-slip-closed-loop-1"]["per_step"][-1]["peak_abs_f"]
    assert exact < 1e-6
