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
from hopsim.models.monopod import Monopod
from hopsim.params import ParameterError
from hopsim.report import run_scenario
from hopsim.scenarios import load

# S Table 6 with K_h = 0 (S §5.2)
M, G, K_R, R0, J_L = 1.007, 9.81, 2000.0, 0.23124, 0.002
TABLE_9 = {"alpha": 0.1672, "alphad": -4.2451, "phi": -0.2363, "phid": -0.0023, "rd": -1.3493}


@pytest.fixture(scope="module")
def plant() -> Monopod:
    return Monopod(K_h=0.0)


def loop_of(plant: Monopod, **gains: float):
    return close_loop(plant, RaibertController.for_plant(plant, **gains))


def inputs_at(loop, y: np.ndarray, mode: int) -> np.ndarray:
    return loop.inputs(y[None, :], np.array([mode]))[0]


def scenario_run(name: str, t_end: float | None = None, **changes: float):
    """The closed loop of a scenario as hopsim.report.run_control_scenario builds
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
def reports(tmp_path_factory):
    """Both scenarios through the command line's runner (closed and open loop)."""
    names = ("raibert-constant-speed", "raibert-a-to-b")
    return {n: run_scenario(load(n), tmp_path_factory.mktemp(n), figures=False,
                            animation=False) for n in names}  # fmt: skip


@pytest.fixture(scope="module")
def constant_speed(reports):
    tr = reports["raibert-constant-speed"].trajectory
    return tr.model, tr


@pytest.fixture(scope="module")
def a_to_b(reports):
    tr = reports["raibert-a-to-b"].trajectory
    return tr.model, tr


def at(loop, event, name: str, after: bool = False) -> float:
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
    f = -30.0 * (E_v - M * G * 0.3) * dr  # eq. (60), (62): γ_E = 30, z_c,des = 0.3
    tau = 6.0 * (0.0 - ph) - 0.9 * dph  # eq. (63): K_φ = 6, K_φ̇ = 0.9
    assert f > 0.0  # E_v < E_v,des while the leg extends: the leg pushes
    np.testing.assert_allclose(inputs_at(loop, y, 1), [tau, f, 0.0], rtol=1e-13, atol=1e-13)
    # the same state while the leg compresses: eq. (60) would pull, the saturation holds 0
    y_in = loop.state(**plant.named(plant.stance_state(al, dal, ph, dph, -dr, r=r)))
    dz_in = -dr * math.cos(al) - r * dal * math.sin(al)
    E_in = M * G * z + 0.5 * M * dz_in**2 + 0.5 * K_R * (r - R0 - M * G / K_R) ** 2
    f_in = -30.0 * (E_in - M * G * 0.3) * (-dr)
    assert f_in < -1.0
    assert inputs_at(loop, y_in, 1)[1] == 0.0
    plain = loop_of(plant, saturated=False)
    assert inputs_at(plain, y_in, 1)[1] == pytest.approx(f_in, rel=1e-13)


def test_flight_law_by_hand(plant):
    """Eq. (67) in flight: τ = −(K_α (α_TD,des − α) − K_α̇ α̇) (sign corrected),
    f = 0, ΔK_h = 0; ``sign_alpha = +1`` gives the printed torque."""
    al, dal, al_des = -0.15, 2.0, 0.17
    for sign, loop in ((-1.0, loop_of(plant)), (1.0, loop_of(plant, sign_alpha=1.0))):
        y = loop.state(z_c=0.3, alpha=al, alphad=dal, alpha_des=al_des)
        tau = sign * (50.0 * (al_des - al) - 3.0 * dal)
        np.testing.assert_allclose(inputs_at(loop, y, 0), [tau, 0.0, 0.0], rtol=1e-13)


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
    named = loop.named(loop.state(xd_c=1.0, z_c=0.3))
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
    y0 = loop.state(z_c=0.6, zd_c=-0.01, alpha=0.0, alpha_des=0.17)
    tr = simulate(loop, y0, phase="flight", t_end=t_end, dt_sample=1e-4)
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
    # a stance of the converged gait lasts 65.7 ms, a little more than the
    # half leg-spring period π sqrt(m/K_r) = 70.5 ms minus the flight's share
    assert at(loop, lift[-1], "T_s", after=True) == pytest.approx(0.0657, abs=2e-4)


def test_touchdown_angle_is_set_at_liftoff(constant_speed):
    """α_TD,des after each lift-off = arcsin((K_ẋ (ẋ⁺ − 1.3) + ½ ẋ⁺ T_s)/r0),
    eq. (64)–(66), from the post-lift-off ẋ_c (constant in flight)."""
    loop, tr = constant_speed
    for e in tr.events_of("liftoff"):
        xd, T_s = at(loop, e, "xd_c", True), at(loop, e, "T_s", True)
        want = math.asin((0.008 * (xd - 1.3) + 0.5 * xd * T_s) / R0)
        assert at(loop, e, "alpha_des", True) == pytest.approx(want, rel=1e-12)


# --------------------------------------------------------------------------- constant speed


def test_constant_speed_reaches_height_and_speed(constant_speed):
    """S §5.2.2.1: 'the desired apex height of 0.3 m and forward velocity
    1.3 m/s are reached'. Measured: apex z_c = 0.2942 m, ẋ_c = 1.2466 m/s.
    E_v (61) counts the preload energy (m g)²/(2 K_r) in flight and E_v,des (62)
    does not, so the apex aims 2.5 mm low; the stance's exchange between
    vertical and horizontal motion costs about 3 mm more. The speed settles 4 %
    short: with K_ẋ = 0.008 s, 0.4 mm of neutral-point error is 5 cm/s."""
    loop, tr = constant_speed
    assert tr.outcome.ok
    last = tr.events_of("apex")[-1]
    assert at(loop, last, "z_c") == pytest.approx(0.2942, abs=5e-4)
    assert abs(at(loop, last, "z_c") - 0.3) < 0.01
    assert at(loop, last, "xd_c") == pytest.approx(1.2466, abs=1e-3)
    assert abs(at(loop, last, "xd_c") - 1.3) < 0.06
    assert len(tr.events_of("liftoff")) == 34


def test_constant_speed_gait_is_periodic_and_near_table_9(constant_speed):
    """S Fig. 50–51: the touchdown and lift-off angles stay at fixed points;
    the thesis starts on its converged gait (Table 9 = its TD⁺ state), and our
    fixed point lies within 2 % of it in α, α̇, φ and ṙ. The body stays tilted
    (φ < 0 throughout stance, S Fig. 49)."""
    loop, tr = constant_speed
    td = tr.events_of("touchdown")[-5:]
    lo = tr.events_of("liftoff")[-5:]
    for name in ("alpha", "phi"):
        for events, after in ((td, True), (lo, False)):
            vals = [at(loop, e, name, after) for e in events]
            assert np.ptp(vals) < 5e-5
    last = td[-1]
    for name in ("alpha", "alphad", "phi", "rd"):
        assert at(loop, last, name, True) == pytest.approx(TABLE_9[name], rel=0.02)
    assert abs(at(loop, last, "phid", True)) < 0.01  # Table 9: −0.0023
    stance = tr.mode == 1
    assert np.max(tr.x("phi")[stance]) < -0.15


def test_constant_speed_inputs(constant_speed):
    """S Fig. 52: f ≥ 0 (saturated) and f acts; the torque peaks at about
    30 N m (S §5.4), the swing torque right after each lift-off (α_LO ≈ −α_TD
    against α_TD,des = 0.176); the attitude torque in stance stays below
    1.5 N m. The leg never pulls on the ground (F_z > 10 N in stance)."""
    _, tr = constant_speed
    obs = tr.observables
    stance = tr.mode == 1
    assert np.min(obs["f"]) == 0.0 and np.max(obs["f"]) > 1.0
    assert np.all(obs["f"][~stance] == 0.0) and np.all(obs["dK_h"] == 0.0)
    assert np.max(np.abs(obs["tau"])) == pytest.approx(30.7, abs=0.3)
    assert np.max(np.abs(obs["tau"][stance])) < 1.5
    tau_lo = evaluate(tr, "event:liftoff:-1:after:tau")
    assert tau_lo == pytest.approx(-np.max(np.abs(obs["tau"])), rel=1e-3)
    assert np.min(obs["F_z"][stance]) > 10.0


def test_metrics_negative_index(constant_speed):
    """hopsim.metrics: I = −1 is the last event, −2 the one before."""
    loop, tr = constant_speed
    apexes = tr.events_of("apex")
    assert evaluate(tr, "event:apex:-1:before:z_c") == at(loop, apexes[-1], "z_c")
    assert evaluate(tr, "event:apex:-2:before:z_c") == at(loop, apexes[-2], "z_c")
    assert evaluate(tr, f"event:apex:{-len(apexes) - 1}:before:z_c") is None


# --------------------------------------------------------------------------- point to point


def test_a_to_b_stops_at_the_target(a_to_b):
    """S §5.2.2.2: from a crouched stand the robot accelerates to about
    0.13 m/s, stops at x = 1 m and hops in place with α, φ → 0 and f → 0.
    Measured: peak 0.134 m/s, overshoot to 1.026 m, x = 0.9995 m after 30 s."""
    loop, tr = a_to_b
    assert tr.outcome.ok
    apexes = tr.events_of("apex")
    last = apexes[-1]
    assert abs(at(loop, last, "x_c") - 1.0) < 0.01
    assert abs(at(loop, last, "xd_c")) < 1e-3
    assert abs(at(loop, last, "alpha")) < 1e-3 and abs(at(loop, last, "phi")) < 1e-3
    speeds = [at(loop, e, "xd_c") for e in apexes]
    assert max(speeds) == pytest.approx(0.134, abs=0.005)
    assert np.max(tr.x("x_c")) < 1.03
    obs = tr.observables
    late = tr.t > tr.t[-1] - 2.0
    assert np.max(obs["f"][late]) < 1e-4
    assert 3.0 < np.max(np.abs(obs["tau"])) < 4.0  # 'more than 3 N m during movement'
    assert len(tr.events_of("liftoff")) == 100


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
    crouched start hops in place passively; the leg never pulls on the ground."""
    cs = reports["raibert-constant-speed"].summary
    ab = reports["raibert-a-to-b"].summary
    for s in (cs, ab):
        assert s["outcome_as_thesis"] and s["controller"]["controller"] == "raibert"
        assert all(row["ours"] is not None for row in s["comparison"]), s["comparison"]
        assert s["metrics"]["min_normal_force"] > 9.0
    assert cs["open_loop_outcome"]["status"] == "fell"
    assert ab["open_loop_outcome"]["status"] == "completed"
    rows = {r["quantity"]: r for r in cs["comparison"]}
    assert rows["peak |tau| over the run [N m]"]["ours"] == pytest.approx(30.73, abs=0.05)
    assert cs["controller"]["mode"] == "constant speed"
    assert ab["controller"]["mode"] == "point to point"
    assert cs["steps"] == 34 and ab["steps"] == 100


# --------------------------------------------------------------------------- parameters


def test_registry_and_description(plant):
    assert CONTROLLERS["raibert"] is RaibertController
    d = RaibertController.for_plant(plant).describe()
    assert d["mode"] == "constant speed" and d["xd_c_des"] == 1.3 and d["saturated"] is True
    assert d["eq_67"].startswith("corrected")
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
    for a, b in zip(ev_c, ev_r, strict=True):
        assert abs(a.t - b.t) < 1e-9
        np.testing.assert_allclose(a.y_after, b.y_after, rtol=1e-7, atol=1e-8)
