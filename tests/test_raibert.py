"""Raibert's controller for the planar one-legged robot, Stivala (2023) §5.2,
eq. (60)–(68), Tables 8–9, and its two scenarios (hopsim.control.raibert)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hopsim import simulate
from hopsim.control import CONTROLLERS, close_loop
from hopsim.control.raibert import (
    RaibertController,
    desired_speed,
    foot_offset,
    touchdown_angle,
)
from hopsim.metrics import evaluate
from hopsim.models import get_model
from hopsim.models.monopod import Monopod, touchdown_loss
from hopsim.params import ParameterError
from hopsim.scenarios import load

# S Table 6 with K_h = 0 (S §5.2)
M, G, K_R, R0, J_L = 1.007, 9.81, 2000.0, 0.23124, 0.002
TABLE_9 = {"alpha": 0.1672, "alphad": -4.2451, "phi": -0.2363, "phid": -0.0023, "rd": -1.3493}
TABLE_9_DIGIT = 5e-5  # half a unit of Table 9's fourth decimal: its printed precision
# The test_regression_* pins (and the counts in test_summaries) are values of our
# own runs, hopsim as of the commit that added E_v,des = m g z_c,des + (m g)²/(2 K_r)
# (eq. (62), hopsim.control.raibert), not thesis values.


@pytest.fixture(scope="module")
def plant() -> Monopod:
    return Monopod(K_h=0.0)


def loop_of(plant: Monopod, **gains: float):
    return close_loop(plant, RaibertController.for_plant(plant, **gains))


def inputs_at(loop, y: np.ndarray, mode: int, z: np.ndarray | None = None) -> np.ndarray:
    """The inputs at state ``y`` with discrete state ``z`` (the start's by default)."""
    z = loop.discrete_state(y) if z is None else z
    return loop.inputs(y[None, :], np.array([mode]), z=z[None, :])[0]


def scenario_run(name: str, t_end: float | None = None, **changes: float):
    """The closed loop of a scenario as hopsim.runs.control.run builds
    it (the controller from its table by ``for_plant``), started in the
    scenario's phase, with ``changes`` to the controller's parameters."""
    sc = load(name)
    model = sc.build_model()
    cfg = {k: v for k, v in sc.controller.items() if k != "type"}
    loop = close_loop(model, RaibertController.for_plant(model, **{**cfg, **changes}))
    y0 = loop.state(**model.named(sc.initial_state(model)))
    run = {**sc.run, **({} if t_end is None else {"t_end": t_end})}
    return loop, simulate(loop, y0, phase=sc.phase, **run)


@pytest.fixture(scope="module")
def reports(scenario_report):
    """Both scenarios through the command line's runner (closed and open loop)."""
    names = ("raibert-constant-speed", "raibert-a-to-b")
    return {n: scenario_report(n) for n in names}


@pytest.fixture(scope="module")
def constant_speed(reports):
    tr = reports["raibert-constant-speed"].trajectory
    return tr.model, tr


@pytest.fixture(scope="module")
def a_to_b(reports):
    tr = reports["raibert-a-to-b"].trajectory
    return tr.model, tr


def at(loop, event, name: str, after: bool = False) -> float:
    """State or discrete state ``name`` before or after ``event``."""
    if name in loop.discrete_names:
        z = event.z_after if after else event.z_before
        return float(z[loop.discrete_names.index(name)])
    y = event.y_after if after else event.y_before
    return float(y[loop.state_names.index(name)])


# --------------------------------------------------------------------------- the law by hand


def test_stance_law_by_hand(plant):
    """Eq. (60)–(63) at a stance state, against numbers computed by hand."""
    loop = loop_of(plant)
    al, dal, ph, dph, r, dr = 0.1, -1.0, -0.2, 0.5, 0.225, 0.5
    y = loop.state(**plant.named(plant.stance_state(al, dal, ph, dph, dr, r=r)))
    z, dz = r * math.cos(al), dr * math.cos(al) - r * dal * math.sin(al)
    E_v = M * G * z + 0.5 * M * dz**2 + 0.5 * K_R * (r - R0 - M * G / K_R) ** 2  # eq. (61)
    # eq. (62): E_v (61) at the desired apex z_c,des = 0.3 (ż_c = 0, r = r0)
    E_v_des = M * G * 0.3 + 0.5 * K_R * (M * G / K_R) ** 2
    f = -30.0 * (E_v - E_v_des) * dr  # eq. (60): γ_E = 30
    tau = 6.0 * (0.0 - ph) - 0.9 * dph  # eq. (63): K_φ = 6, K_φ̇ = 0.9
    assert f > 0.0  # E_v < E_v,des while the leg extends: the leg pushes
    np.testing.assert_allclose(inputs_at(loop, y, 1), [tau, f, 0.0], rtol=1e-13, atol=1e-13)
    # the same state while the leg compresses: eq. (60) would pull, the saturation holds 0
    y_in = loop.state(**plant.named(plant.stance_state(al, dal, ph, dph, -dr, r=r)))
    dz_in = -dr * math.cos(al) - r * dal * math.sin(al)
    E_in = M * G * z + 0.5 * M * dz_in**2 + 0.5 * K_R * (r - R0 - M * G / K_R) ** 2
    f_in = -30.0 * (E_in - E_v_des) * (-dr)
    assert f_in < -1.0
    assert inputs_at(loop, y_in, 1)[1] == 0.0
    plain = loop_of(plant, saturated=False)
    assert inputs_at(plain, y_in, 1)[1] == pytest.approx(f_in, rel=1e-13)
    # the printed eq. (62), E_v,des = m g z_c,des
    printed = loop_of(plant, E_v_des_preload=False)
    f_printed = -30.0 * (E_v - M * G * 0.3) * dr
    assert inputs_at(printed, y, 1)[1] == pytest.approx(f_printed, rel=1e-13)


def test_flight_law_by_hand(plant):
    """Eq. (67) in flight: τ = −(K_α (α_TD,des − α) − K_α̇ α̇) (sign corrected),
    f = 0, ΔK_h = 0; ``sign_alpha = +1`` gives the printed torque."""
    al, dal, al_des = -0.15, 2.0, 0.17
    for sign, loop in ((-1.0, loop_of(plant)), (1.0, loop_of(plant, sign_alpha=1.0))):
        y = loop.state(z_c=0.3, alpha=al, alphad=dal)
        z = loop.discrete_state(y, alpha_des=al_des)
        tau = sign * (50.0 * (al_des - al) - 3.0 * dal)
        np.testing.assert_allclose(inputs_at(loop, y, 0, z), [tau, 0.0, 0.0], rtol=1e-13)


def test_foot_placement_and_speed_by_hand():
    """Eq. (64)–(66) and (68) with the clips."""
    # eq. (64)–(65): K_ẋ (ẋ − ẋ_des) + ½ ẋ T_s
    assert foot_offset(1.2, 1.3, 0.066, 0.008) == pytest.approx(0.008 * -0.1 + 0.5 * 1.2 * 0.066)
    assert touchdown_angle(0.04, R0) == pytest.approx(math.asin(0.04 / R0))  # eq. (66)
    assert touchdown_angle(0.3, R0) == pytest.approx(math.pi / 2)  # argument clipped to 1
    assert touchdown_angle(-0.3, R0) == pytest.approx(-math.pi / 2)
    # eq. (68): K_x = 0 keeps the constant set point
    assert desired_speed(5.0, 1.3, 0.0, 1.0, 1.0, 1.0) == 1.3
    # corrected: clip(K_x (x_des − x_c), −ẋ_max, ẋ_max)
    assert desired_speed(0.0, 0.0, 0.2, 1.0, 1.0, 1.0) == pytest.approx(0.2)
    assert desired_speed(1.5, 0.0, 0.2, 1.0, 1.0, 1.0) == pytest.approx(-0.1)
    assert desired_speed(-20.0, 0.0, 0.2, 1.0, 1.0, 1.0) == 1.0
    assert desired_speed(20.0, 0.0, 0.2, 1.0, 1.0, 1.0) == -1.0
    # as printed: min(K_x (x_c − x_des), ẋ_max) points away from the target, unbounded below
    assert desired_speed(0.0, 0.0, 0.2, 1.0, 1.0, -1.0) == pytest.approx(-0.2)
    assert desired_speed(-20.0, 0.0, 0.2, 1.0, 1.0, -1.0) == pytest.approx(-4.2)


def test_initial_memory_of_a_flight_start(plant):
    """Before the first lift-off T_s is T_s0 = π sqrt(m/K_r) (half a leg-spring
    period) and α_TD,des follows from eq. (64)–(66) with it."""
    loop = loop_of(plant)
    y = loop.state(xd_c=1.0, z_c=0.3)
    named = dict(zip(loop.discrete_names, loop.discrete_state(y), strict=True))
    T_s = math.pi * math.sqrt(M / K_R)
    assert named["T_s"] == pytest.approx(T_s)
    assert named["t_TD"] == 0.0 and named["z_des"] == 0.3 and named["xd_des"] == 1.3
    assert named["alpha_des"] == pytest.approx(math.asin((0.008 * -0.3 + 0.5 * T_s) / R0))


# --------------------------------------------------------------------------- eq. (67) sign


def swing_error(t: np.ndarray, e0: float, printed: bool) -> np.ndarray:
    """e = α − α_TD,des of the leg alone in flight (K_h = 0, body free), from
    e(0) = e0, ė(0) = 0: J_l ë = −τ, so the corrected τ = K_α e + K_α̇ ė gives
    J_l ë + K_α̇ ė + K_α e = 0 and the printed τ = −(K_α e + K_α̇ ė) gives
    J_l ë − K_α̇ ė − K_α e = 0."""
    s = -1.0 if printed else 1.0
    l1, l2 = np.roots([J_L, s * 3.0, s * 50.0]).real
    return e0 * (l2 * np.exp(l1 * t) - l1 * np.exp(l2 * t)) / (l2 - l1)


@pytest.mark.parametrize(("printed", "t_end"), [(False, 0.05), (True, 0.008)])
def test_flight_pd_against_closed_form(plant, printed, t_end):
    """S eq. (67) sign erratum. The hip torque acts +τ on the body and −τ on the
    leg (S eq. (53)/(93): J_b φ̈ + K_h (φ − α) = τ, J_l α̈ = −J_b φ̈), so the
    printed τ = K_α (α_des − α) − K_α̇ α̇ is positive feedback on the leg angle:
    its error grows like e^{1516 t} (from rest with weight 1 %: 2000-fold in
    8 ms), while the corrected τ = −(K_α (α_des − α) − K_α̇ α̇) makes it decay
    (slow pole ≈ −K_α/K_α̇ = −17 1/s). Both against the closed form; the body
    takes the opposite momentum."""
    loop = loop_of(plant, sign_alpha=1.0 if printed else -1.0)
    e0 = -0.17
    y0 = loop.state(z_c=0.6, zd_c=-0.01, alpha=0.0)
    z0 = loop.discrete_state(y0, alpha_des=0.17)
    tr = simulate(loop, y0, z0=z0, phase="flight", t_end=t_end, dt_sample=1e-4)
    e = tr.x("alpha") - 0.17
    want = swing_error(tr.t, e0, printed)
    np.testing.assert_allclose(e, want, rtol=1e-7, atol=1e-9)
    # angular momentum in flight: J_l α̇ + J_b φ̇ stays 0
    assert np.max(np.abs(J_L * tr.x("alphad") + 0.008 * tr.x("phid"))) < 1e-9
    if printed:
        assert abs(e[-1]) > 1000 * abs(e0)
    else:
        assert abs(e[-1]) < 0.5 * abs(e0)


def test_printed_eq_67_loses_the_robot(plant):
    """From the Table 9 start the printed sign swings the leg away in the first
    flight (α diverges until the integrator gives up, before the next
    touchdown); the corrected run completes (test_constant_speed_*)."""
    _, tr = scenario_run("raibert-constant-speed", t_end=0.5, sign_alpha=1.0)
    assert not tr.outcome.ok
    assert not tr.events_of("touchdown")
    assert abs(tr.x("alpha")[-1]) > math.pi


# --------------------------------------------------------------------------- updates


def test_stance_time_is_the_measured_stance_duration(constant_speed):
    """The controller's T_s (eq. (65)) after each lift-off equals the stance
    duration read off the trajectory; t_TD holds the touchdown time."""
    loop, tr = constant_speed
    stances = tr.phase_intervals("stance")
    lift = tr.events_of("liftoff")
    assert len(lift) >= 30
    for (t0, t1), e in zip(stances, lift, strict=False):
        assert e.t == t1
        assert at(loop, e, "T_s", after=True) == pytest.approx(t1 - t0, abs=1e-12)
    for e in tr.events_of("touchdown"):
        assert at(loop, e, "t_TD", after=True) == e.t


def test_touchdown_angle_is_set_at_liftoff(constant_speed):
    """α_TD,des after each lift-off = arcsin((K_ẋ (ẋ⁺ − 1.3) + ½ ẋ⁺ T_s)/r0),
    eq. (64)–(66), from the post-lift-off ẋ_c (constant in flight)."""
    loop, tr = constant_speed
    for e in tr.events_of("liftoff"):
        xd, T_s = at(loop, e, "xd_c", True), at(loop, e, "T_s", True)
        want = math.asin((0.008 * (xd - 1.3) + 0.5 * xd * T_s) / R0)
        assert at(loop, e, "alpha_des", True) == pytest.approx(want, rel=1e-12)


# --------------------------------------------------------------------------- constant speed


def touchdowns_plus(loop, tr) -> list[dict[str, float]]:
    """The Table 9 coordinates of every TD⁺ state of a run."""
    return [{k: at(loop, e, k, after=True) for k in TABLE_9} for e in tr.events_of("touchdown")]


def test_constant_speed_settles_on_table_9(constant_speed):
    """Thesis check, S §5.2.2.1 and Table 9: the start "was initialized to be
    already on a converged closed-loop gait", so Table 9 (r = r0, ṙ < 0) is the
    converged gait's TD⁺ state. Our settled TD⁺ state equals every entry to
    Table 9's printed four decimals (|Δ| ≤ 5e-5). This needs E_v,des of eq. (62)
    to count the spring energy kept at the apex (hopsim.control.raibert)."""
    loop, tr = constant_speed
    assert tr.outcome.ok
    last = touchdowns_plus(loop, tr)[-1]
    for name, want in TABLE_9.items():
        assert abs(last[name] - want) <= TABLE_9_DIGIT, (name, last[name], want)


def test_constant_speed_starts_on_the_converged_gait(constant_speed):
    """Thesis check, S §5.2.2.1, Fig. 50–51: from the Table 9 start the gait is
    periodic from the first step on ("the angles remain at fixed points"). The
    touchdown (TD⁺) and lift-off (LO⁻) angles α and φ of every step, and the
    apex height and speed, stay within Table 9's printed precision (1e-4) over
    the whole run."""
    loop, tr = constant_speed
    td, lo, apexes = (tr.events_of(k) for k in ("touchdown", "liftoff", "apex"))
    for name in ("alpha", "phi"):
        for events, after in ((td, True), (lo, False)):
            assert np.ptp([at(loop, e, name, after) for e in events]) < 2 * TABLE_9_DIGIT
    for name in ("z_c", "xd_c"):
        assert np.ptp([at(loop, e, name) for e in apexes]) < 2 * TABLE_9_DIGIT


def test_constant_speed_reaches_the_apex_height(constant_speed):
    """Thesis check, S §5.2.2.1 and Fig. 49: "the desired apex height of
    z_c,des = 0.3 m ... [is] reached", at the printed precision of 0.3 m (one
    decimal). Ours is 3.3 mm short of the set point (the stance exchanges
    vertical for horizontal and rotational motion, which E_v (61) leaves out);
    the regression test pins the value."""
    loop, tr = constant_speed
    assert round(at(loop, tr.events_of("apex")[-1], "z_c"), 1) == 0.3


@pytest.mark.xfail(
    strict=True,
    reason="S §5.2.2.1 says 1.3 m/s is reached; on the gait of its own Table 9 "
    "(which ours reproduces) the apex speed is 1.229 m/s: Table 9's TD⁺ state "
    "needs 1.220–1.237 m/s before the impact (test_table_9_implies_the_apex_speed)",
)
def test_constant_speed_reaches_the_speed(constant_speed):
    """Thesis claim, S §5.2.2.1 and Fig. 49: "forward velocity ẋ_c,des = 1.3 m/s
    [is] reached", at the printed precision (one decimal)."""
    loop, tr = constant_speed
    assert round(at(loop, tr.events_of("apex")[-1], "xd_c"), 1) == 1.3


def test_table_9_implies_the_apex_speed():
    """S contradicts itself: Table 9 is not a TD⁺ state of a gait at 1.3 m/s.
    The touchdown map (56)–(57) (with J_l, CONVENTIONS.md) changes the flight
    state by μ_TD (J_l cos α, J_l sin α, m r0)/(J_l + m r0²) in (ẋ_c, ż_c, α̇),
    so the state before the impact is Table 9's plus that vector times μ_TD,
    and ẋ_c⁻ = ẋ_c⁺ + J_l cos α (α̇⁻ − α̇⁺)/(m r0). An apex speed of 1.3 m/s needs
    α̇⁻ ≈ 8.4 rad/s, a leg swinging fast through α_TD,des at touchdown, where
    the overdamped flight PD (67) has settled it (|α̇⁻| ≤ 1 rad/s gives
    1.220–1.237 m/s; our run lands with α̇⁻ = 0.11 rad/s). The apex height that
    goes with it is 0.2967 m."""
    al, dal, rd = TABLE_9["alpha"], TABLE_9["alphad"], TABLE_9["rd"]
    c, s = math.cos(al), math.sin(al)
    xd_plus = -rd * s - R0 * dal * c  # the stance kinematics, S eq. (56)

    def pre_impact(dal_minus: float) -> tuple[float, float]:
        mu = (dal_minus - dal) * (J_L + M * R0**2) / (M * R0)
        xd = xd_plus + J_L * c * mu / (J_L + M * R0**2)
        zd = rd * c - R0 * dal * s + J_L * s * mu / (J_L + M * R0**2)
        return xd, R0 * c + zd**2 / (2 * G)  # apex speed and height

    dal_for_1_3 = dal + (1.3 - xd_plus) * M * R0 / (J_L * c)
    assert dal_for_1_3 > 8.0
    assert pre_impact(-1.0)[0] == pytest.approx(1.2200, abs=1e-4)
    assert pre_impact(1.0)[0] == pytest.approx(1.2369, abs=1e-4)
    xd, z = pre_impact(0.11)
    assert xd == pytest.approx(1.2294, abs=2e-4) and z == pytest.approx(0.2967, abs=2e-4)


def test_constant_speed_figures_49_and_52(constant_speed):
    """Thesis checks, S Fig. 49 and 52: the body attitude "does not reach the
    desired set-point of zero but remains negative" (φ < 0 in every sample);
    the velocities jump at every touchdown, μ_TD ≠ 0 (eq. (58): energy is lost);
    f ≥ 0 ("limited to positive values through a saturation") and f acts; the
    torque peaks at "up to 30 N m" (S §5.4), at its printed precision (two
    digits)."""
    loop, tr = constant_speed
    assert np.all(tr.x("phi") < 0.0)
    p = loop.plant.pack()
    n = len(loop.plant.state_names)
    assert all(touchdown_loss(e.y_before[:n], p) > 0.0 for e in tr.events_of("touchdown"))
    obs = tr.observables
    stance = tr.mode == 1
    assert np.min(obs["f"]) == 0.0 and np.max(obs["f"]) > 1.0
    assert np.all(obs["f"][~stance] == 0.0) and np.all(obs["dK_h"] == 0.0)
    assert round(np.max(np.abs(obs["tau"]))) == 30


@pytest.mark.xfail(
    strict=True,
    reason="S Fig. 52 puts the torque peaks in stance ('the body attitude controller "
    "requires high peaks at the beginning and ending of each stance phase'); ours "
    "are the swing torque (67) in the first milliseconds after each lift-off, and "
    "the attitude torque (63) stays below 1.5 N m in stance",
)
def test_constant_speed_torque_peaks_in_stance(constant_speed):
    """Thesis claim, S §5.2.2.1 and Fig. 52: "high peaks in the torque control
    during stance": the run's largest |τ| falls in a stance phase."""
    _, tr = constant_speed
    assert tr.mode[np.argmax(np.abs(tr.observables["tau"]))] == 1


def test_printed_eq_62_settles_short_of_table_9():
    """S eq. (62) as printed (E_v,des = m g z_c,des, without the spring energy
    that E_v (61) counts at every apex) aims the apex 2.5 mm low: from the same
    start the gait drifts off Table 9 (by 3–4 mrad in the touchdown angles) and
    settles outside its printed precision in every entry."""
    loop, tr = scenario_run("raibert-constant-speed", E_v_des_preload=False)
    assert tr.outcome.ok
    last = touchdowns_plus(loop, tr)[-1]
    for name, want in TABLE_9.items():
        assert abs(last[name] - want) > TABLE_9_DIGIT, name
    td = tr.events_of("touchdown")
    assert np.ptp([at(loop, e, "alpha", True) for e in td]) > 20 * TABLE_9_DIGIT


def test_regression_constant_speed(constant_speed):
    """Regression: our own run (the note at the top), not thesis values. Apex
    z_c = 0.2967 m, ẋ_c = 1.2294 m/s, T_s = 65.9 ms (a little less than the
    half leg-spring period π sqrt(m/K_r) = 70.5 ms), 33 steps in 10 s, peak
    |τ| = 30.27 N m, the swing torque just after the last lift-off; the attitude
    torque in stance peaks at 1.42 N m; the smallest normal force is 10.67 N."""
    loop, tr = constant_speed
    last = tr.events_of("apex")[-1]
    assert at(loop, last, "z_c") == pytest.approx(0.29670, abs=5e-6)
    assert at(loop, last, "xd_c") == pytest.approx(1.22940, abs=5e-6)
    assert at(loop, tr.events_of("liftoff")[-1], "T_s", True) == pytest.approx(0.06592, abs=5e-6)
    assert len(tr.events_of("liftoff")) == 33
    obs = tr.observables
    stance = tr.mode == 1
    peak = np.max(np.abs(obs["tau"]))
    assert peak == pytest.approx(30.27, abs=5e-3)
    assert evaluate(tr, "event:liftoff:-1:after:tau") == pytest.approx(-peak, rel=1e-3)
    assert np.max(np.abs(obs["tau"][stance])) == pytest.approx(1.420, abs=5e-4)
    assert np.min(obs["F_z"][stance]) == pytest.approx(10.67, abs=5e-3)


def test_regression_printed_eq_62():
    """Regression: our own run (the note at the top) with the printed eq. (62), not thesis
    values; the gait hopsim settled on before E_v,des counted the apex spring
    energy: apex z_c = 0.2942 m, ẋ_c = 1.2466 m/s, TD⁺ α = 0.1692 rad,
    α̇ = −4.3186 rad/s, φ = −0.2400 rad, φ̇ = −0.0043 rad/s, ṙ = −1.3337 m/s,
    34 steps in 10 s, peak |τ| = 30.73 N m."""
    loop, tr = scenario_run("raibert-constant-speed", E_v_des_preload=False)
    last = tr.events_of("apex")[-1]
    assert at(loop, last, "z_c") == pytest.approx(0.29418, abs=5e-6)
    assert at(loop, last, "xd_c") == pytest.approx(1.24656, abs=5e-6)
    want = {"alpha": 0.1692, "alphad": -4.3186, "phi": -0.2400, "phid": -0.0043, "rd": -1.3337}
    got = touchdowns_plus(loop, tr)[-1]
    for name, value in want.items():
        assert got[name] == pytest.approx(value, abs=TABLE_9_DIGIT), name
    assert len(tr.events_of("liftoff")) == 34
    assert np.max(np.abs(tr.observables["tau"])) == pytest.approx(30.73, abs=5e-3)


def test_metrics_negative_index(constant_speed):
    """hopsim.metrics: I = −1 is the last event, −2 the one before."""
    loop, tr = constant_speed
    apexes = tr.events_of("apex")
    assert evaluate(tr, "event:apex:-1:before:z_c") == at(loop, apexes[-1], "z_c")
    assert evaluate(tr, "event:apex:-2:before:z_c") == at(loop, apexes[-2], "z_c")
    assert evaluate(tr, f"event:apex:{-len(apexes) - 1}:before:z_c") is None


# --------------------------------------------------------------------------- point to point


def test_a_to_b_stops_at_the_target(a_to_b):
    """Thesis checks, S §5.2.2.2, Fig. 55–58: the robot "accelerates till
    reaching a velocity of about 0.13 m/s" (printed precision: two decimals),
    "decelerates to stop at x = 1 m, where it keeps hopping vertically" with
    α, φ → 0 (Fig. 57), "f converges to zero", and "the hip torque reaches values
    of more than 3 Nm during movement". The thresholds 1 cm, 1e-3 and 1e-4 N
    are ours (the thesis shows plots)."""
    loop, tr = a_to_b
    assert tr.outcome.ok
    apexes = tr.events_of("apex")
    last = apexes[-1]
    assert abs(at(loop, last, "x_c") - 1.0) < 0.01
    assert abs(at(loop, last, "xd_c")) < 1e-3
    assert abs(at(loop, last, "alpha")) < 1e-3 and abs(at(loop, last, "phi")) < 1e-3
    assert round(max(at(loop, e, "xd_c") for e in apexes), 2) == 0.13
    obs = tr.observables
    late = tr.t > tr.t[-1] - 2.0
    assert np.max(obs["f"][late]) < 1e-4
    assert np.max(np.abs(obs["tau"])) > 3.0


def test_regression_a_to_b(a_to_b):
    """Regression: our own run (the note at the top), not thesis values. Peak apex speed
    0.1330 m/s at apex 13, overshoot to x = 1.0226 m, x = 0.99978 m at the last
    apex after 30 s, 99 steps, peak |τ| = 3.408 N m."""
    loop, tr = a_to_b
    apexes = tr.events_of("apex")
    speeds = [at(loop, e, "xd_c") for e in apexes]
    assert max(speeds) == pytest.approx(0.13302, abs=5e-6)
    assert int(np.argmax(speeds)) + 1 == 13
    assert np.max(tr.x("x_c")) == pytest.approx(1.02261, abs=5e-6)
    assert at(loop, apexes[-1], "x_c") == pytest.approx(0.99978, abs=5e-6)
    assert len(tr.events_of("liftoff")) == 99
    assert np.max(np.abs(tr.observables["tau"])) == pytest.approx(3.408, abs=5e-4)


def test_a_to_b_speed_target_at_liftoff(a_to_b):
    """ẋ_c,des = clip(K_x (x_c,des − x_c), ±1) (eq. (68) corrected) is sampled
    at every lift-off, from x_c there."""
    loop, tr = a_to_b
    for e in tr.events_of("liftoff"):
        want = min(max(0.2 * (1.0 - at(loop, e, "x_c", True)), -1.0), 1.0)
        assert at(loop, e, "xd_des", True) == pytest.approx(want, rel=1e-12, abs=1e-15)


def test_printed_eq_68_runs_away():
    """S eq. (68) erratum: the printed ẋ_c,des = min(K_x (x_c − x_c,des), ẋ_max)
    sends the robot backwards, away from x_c,des = 1 m, ever faster."""
    loop, tr = scenario_run("raibert-a-to-b", t_end=8.0, sign_x=-1.0)
    apexes = tr.events_of("apex")
    x = [at(loop, e, "x_c") for e in apexes]
    xd = [at(loop, e, "xd_c") for e in apexes]
    assert x[-1] < -1.0
    assert xd[-1] < xd[len(xd) // 2] < -0.1  # and accelerating


def test_summaries(reports):
    """Every compare row of both scenarios finds its value; the open loop of the
    Table 9 start falls within half a second (the body hits the ground), the
    crouched start hops in place passively; the leg never pulls on the ground.
    The peak torque and the step counts are regression values of our own run
    (the note at the top), not thesis values."""
    cs = reports["raibert-constant-speed"].summary
    ab = reports["raibert-a-to-b"].summary
    for s in (cs, ab):
        assert s["outcome_as_thesis"] and s["controller"]["controller"] == "raibert"
        assert all(row["ours"] is not None for row in s["comparison"]), s["comparison"]
        assert s["metrics"]["min_normal_force"] > 9.0
    assert cs["open_loop_outcome"]["status"] == "fell"
    assert ab["open_loop_outcome"]["status"] == "completed"
    rows = {r["quantity"]: r for r in cs["comparison"]}
    assert rows["peak |tau| over the run [N m]"]["ours"] == pytest.approx(30.27, abs=5e-3)
    assert cs["controller"]["mode"] == "constant speed"
    assert ab["controller"]["mode"] == "point to point"
    assert cs["steps"] == 33 and ab["steps"] == 99


# --------------------------------------------------------------------------- parameters


def test_registry_and_description(plant):
    assert CONTROLLERS["raibert"] is RaibertController
    d = RaibertController.for_plant(plant).describe()
    assert d["mode"] == "constant speed" and d["xd_c_des"] == 1.3 and d["saturated"] is True
    assert d["eq_67"].startswith("corrected")
    assert "(m g)^2/(2 K_r)" in d["eq_62"]
    assert (
        RaibertController.for_plant(plant, E_v_des_preload=False)
        .describe()["eq_62"]
        .startswith("as printed")
    )
    d = RaibertController.for_plant(plant, K_x=0.2, x_c_des=1.0).describe()
    assert d["mode"] == "point to point" and d["x_c_des"] == 1.0 and "xd_c_des" not in d
    assert RaibertController.state_units["T_s"] == "s"
    assert RaibertController.target_of["xd_des"] == "xd_c"


@pytest.mark.parametrize(
    ("gains", "message"),
    [
        ({"gamma_E": -1.0}, "gains must be >= 0.*gamma_E = -1"),
        ({"K_alpha": -50.0, "K_xd": -0.1}, "K_xd = -0.1, K_alpha = -50"),
        ({"K_phi": math.nan}, "K_phi must be finite"),
        ({"xd_c_des": math.inf}, "xd_c_des must be finite"),
        ({"z_c_des": 0.0}, "z_c_des must be > 0"),
        ({"K_x": 0.2, "xd_c_max": 0.0}, r"point-to-point mode \(K_x > 0\) needs xd_c_max > 0"),
        ({"sign_alpha": 0.5}, r"sign_alpha must be -1 or \+1"),
        ({"sign_x": 2.0}, r"sign_x must be -1 or \+1"),
        ({"saturated": 0.5}, "saturated must be true/false"),
        ({"E_v_des_preload": 2.0}, "E_v_des_preload must be true/false"),
        ({"T_s0": -0.1}, "T_s0 must be >= 0"),
        ({"K_z": 1.0}, "unknown parameter.*K_z; known: gamma_E"),
    ],
)
def test_bad_parameters(plant, gains, message):
    with pytest.raises(ParameterError, match=message):
        RaibertController.for_plant(plant, **gains)


def test_only_for_the_monopod():
    with pytest.raises(ParameterError, match="drives the monopod"):
        RaibertController.for_plant(get_model("hopper1d")())


def test_compiled_path_matches_the_reference():
    """The compiled closed loop against the scipy reference path (both at
    rtol 1e-11): the same events at the same times and states, over 1 s."""
    sc = load("raibert-constant-speed")
    model = sc.build_model()
    cfg = {k: v for k, v in sc.controller.items() if k != "type"}
    loop = close_loop(model, RaibertController.for_plant(model, **cfg))
    y0 = loop.state(**model.named(sc.initial_state(model)))
    runs = [
        simulate(loop, y0, phase="stance", t_end=1.0, dt_sample=0.0, backend=b)
        for b in ("compiled", "reference")
    ]
    ev_c, ev_r = (r.events for r in runs)
    assert [e.guard for e in ev_c] == [e.guard for e in ev_r] and len(ev_c) >= 10
    # The two paths choose their steps differently; in this sensitive loop they
    # drift apart by ~1e-8 over a few strides (2e-8 in 1 s here, 2e-8 to 7e-7 over
    # 3 s of either scenario, with or without the targets in the integrated state).
    for a, b in zip(ev_c, ev_r, strict=True):
        assert abs(a.t - b.t) < 1e-9
        np.testing.assert_allclose(a.y_after, b.y_after, rtol=1e-7, atol=5e-8)
        np.testing.assert_allclose(a.z_after, b.z_after, rtol=1e-7, atol=5e-8)
