"""Non-dissipative touchdown control of the monopod (Stivala 2023 §5.3.2–§5.3.6,
eq. (79)–(97), App. B): the flight-torque solve against the thesis's closed
forms, the commanded touchdown reached exactly, the touchdown rule (79), the
adaptation laws and the runs the thesis describes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hopsim import ParameterError, Status, simulate
from hopsim.control import HyonEmuraController, close_loop
from hopsim.control import flight_torque as ft
from hopsim.models import monopod as mp
from hopsim.models.monopod import Monopod
from hopsim.studies.monopod_passive_gaits import passive_gait

J_l, J_b = 0.002, 0.008  # S Table 6


def random_plans(n: int, seed: int = 0):
    """Lift-off angles, a touchdown target and a flight time, as in running."""
    rng = np.random.default_rng(seed)
    for _ in range(n):
        yield (
            rng.uniform(0.13, 0.25),  # T_f
            rng.uniform(-0.3, -0.1),  # α_lo
            rng.uniform(-6.0, -3.0),  # α̇_lo
            rng.uniform(-0.1, 0.1),  # φ_lo
            rng.uniform(-2.0, 2.0),  # φ̇_lo
            rng.uniform(0.1, 0.3),  # α_td,des
            rng.uniform(-6.0, -3.0),  # α̇_td,des
            rng.uniform(0.8, 1.3),  # K_h
        )


def thesis_b1(T, a, da, ph, dph, a_td, da_td, K_h):
    """S App. B.1, eq. (98)–(104), as printed."""
    W = math.sqrt(K_h * (1.0 / J_b + 1.0 / J_l))
    psi = np.array([a - ph, da - dph])  # ψ = α − φ (98)
    sigma = np.array([J_b * ph + J_l * a, J_b * dph + J_l * da])  # σ (99)
    A = np.array([[math.cos(W * T), math.sin(W * T) / W], [-W * math.sin(W * T), math.cos(W * T)]])
    h = W * T / 2.0
    B = (
        np.array(
            [
                [math.cos(W * T) - math.cos(h), math.cos(h) - 1.0],
                [W * math.sin(W * T) - W * math.sin(h), W * math.sin(h)],
            ]
        )
        / K_h
    )
    C = np.array([[1.0, T], [0.0, 1.0]])
    P = np.diag([1.0, -1.0])
    psi_bar = ((J_b + J_l) * np.array([a_td, da_td]) - C @ sigma) / J_b  # (101)
    return np.linalg.solve(B, P @ (psi_bar - A @ psi))  # (100)


def thesis_b2_tau_a(T, a, da, ph, dph, a_td, da_td, K_h):
    """S App. B.2, eq. (105) (τ_A of the triangular profile), as printed."""
    W = math.sqrt(K_h * (1.0 / J_b + 1.0 / J_l))
    c, s, S = math.cos(W * T / 4), math.sin(W * T / 4), math.sqrt(J_b + J_l)
    rk = math.sqrt(K_h)
    num = (
        J_b * S * K_h * c**3 * (ph - a)
        + math.sqrt(J_b**3 * J_l * K_h) * s * c**2 * (dph - da)
        + (
            -K_h * ((ph - a_td / 4 - 0.75 * a) * J_b - J_l / 4 * (a_td - a)) * S
            - 0.25 * W * T * rk * (math.sqrt(J_b**3 * J_l) * dph + math.sqrt(J_l**3 * J_b) * da)
        )
        * c
        + 0.25 * s * rk * (da - da_td) * (math.sqrt(J_l**3 * J_b) + math.sqrt(J_b**3 * J_l))
    )
    return W / S * T * num / (4 * J_b * c * s * (c - 1))


def thesis_b2_tau_b(T, a, da, ph, dph, a_td, da_td, K_h):
    """S App. B.2, eq. (106) (τ_B of the triangular profile), as printed."""
    W = math.sqrt(K_h * (1.0 / J_b + 1.0 / J_l))
    c, s, S = math.cos(W * T / 4), math.sin(W * T / 4), math.sqrt(J_b + J_l)
    rk = math.sqrt(K_h)
    b3l, l3b = math.sqrt(J_b**3 * J_l), math.sqrt(J_l**3 * J_b)
    num = (
        (K_h * ((ph - a_td) * J_b - J_l * (a_td - a)) * S + W * T * rk * (b3l * dph + l3b * da))
        * c**3
        - s * rk * (b3l * (dph - da_td) + l3b * (da - da_td)) * c**2
        + (
            -K_h * ((ph - 0.75 * a_td - a / 4) * J_b - 0.75 * J_l * (a_td - a)) * S
            - 0.75 * W * T * rk * (b3l * dph + l3b * da)
        )
        * c
        + 0.25 * s * rk * (da - da_td) * (l3b + b3l)
    )
    return W / S * T * num / (4 * J_b * c * s * (c - 1))


@pytest.mark.parametrize("plan", list(random_plans(6)))
def test_profile_solve_matches_the_closed_forms_of_appendix_b(plan):
    """Our exact linear solve gives Stivala (2023) App. B.1's (τ₁, τ₂) (eq.
    (100)–(104)) and App. B.2's τ_A and τ_B (eq. (105), (106), both coded as
    printed) to rounding (rel 1e-10: the two are algebraically the same, the
    largest observed relative difference is 2e-14)."""
    T, a, da, ph, dph, a_td, da_td, K_h = plan
    args = (T, a, da, ph, dph, a_td, da_td, J_l, J_b, K_h)
    np.testing.assert_allclose(
        ft.solve_profile(ft.CONSTANT, *args), thesis_b1(*plan), rtol=1e-10, atol=1e-13
    )
    tau_a, tau_b = ft.solve_profile(ft.TRIANGULAR, *args)
    assert tau_a == pytest.approx(thesis_b2_tau_a(*plan), rel=1e-10)
    assert tau_b == pytest.approx(thesis_b2_tau_b(*plan), rel=1e-10)
    # the Fourier profile (94) uses the constant profile's τ₁, τ₂
    assert ft.solve_profile(ft.FOURIER, *args) == ft.solve_profile(ft.CONSTANT, *args)


def test_profile_shapes():
    """Fig. 65 (piecewise constant), eq. (92) (triangles peaking at T/4, 3T/4),
    eq. (94) (square wave of order N); zero outside the flight."""
    T, c1, c2 = 0.2, 0.3, -0.5
    v = lambda kind, s, n=4: ft.profile_value(kind, c1, c2, T, s, n)  # noqa: E731
    assert v(ft.CONSTANT, 0.01) == c1 and v(ft.CONSTANT, 0.19) == c2
    assert v(ft.TRIANGULAR, 0.05) == pytest.approx(c1) and v(ft.TRIANGULAR, 0.15) == pytest.approx(
        c2
    )
    assert v(ft.TRIANGULAR, 0.025) == pytest.approx(c1 / 2) and v(ft.TRIANGULAR, 0.1) == 0.0
    assert v(ft.TRIANGULAR, 0.0) == 0.0 and v(ft.TRIANGULAR, T) == pytest.approx(0.0, abs=1e-15)
    for kind in (ft.CONSTANT, ft.TRIANGULAR, ft.FOURIER):
        assert v(kind, -1e-9) == 0.0 and v(kind, T + 1e-9) == 0.0
    # the Fourier series converges to the square wave away from its jumps
    assert v(ft.FOURIER, 0.05, 2000) == pytest.approx(c1, rel=1e-3)
    assert v(ft.FOURIER, 0.15, 2000) == pytest.approx(c2, rel=1e-3)
    # order 0: one sine per half, 4τ/π sin(2π t/T)
    assert v(ft.FOURIER, 0.05, 0) == pytest.approx(4 * c1 / math.pi)


# ------------------------------------------------------------------ closed loop


def run(controller: HyonEmuraController, y0, t_end: float, model=None, **kw):
    model = Monopod() if model is None else model
    loop = close_loop(model, controller)
    return simulate(
        loop,
        loop.state(**model.named(y0)),
        phase="stance",
        t_end=t_end,
        dt_sample=kw.pop("dt_sample", 0.0),
        **kw,
    )


def lift_offs(traj, name: str) -> np.ndarray:
    return traj.event_values("liftoff", name, after=True)


@pytest.mark.parametrize("profile", ["constant", "triangular"])
def test_flight_torques_reach_the_commanded_touchdown(profile):
    """S Done-when: B.1 and B.2 reach the commanded touchdown angle and rate to
    1e-9 in the undamped model; the touchdown comes at the planned T_f* of eq.
    (85)–(86) (asymmetric flights while p = 1 adapts), μ_TD vanishes (80) and
    with it the touchdown loss (58)."""
    start = Monopod().approximate_passive_gait(1.3, 0.155)
    traj = run(HyonEmuraController(p=1, profile=profile), start, 3.0, rtol=1e-13, atol=1e-14)
    assert traj.outcome.status is Status.COMPLETED
    p = traj.model.plant.pack()
    touchdowns = traj.events_of("touchdown")[1:]  # the first one follows a planned flight
    assert len(touchdowns) >= 10
    asymmetric = 0
    for e in touchdowns:
        y = e.y_before

        def before(name, e=e):
            return traj.event_value(e, name, after=False)

        assert abs(before("alpha") - before("alpha_td_des")) < 1e-9
        assert abs(before("alphad") - before("alphad_td_des")) < 1e-9
        assert abs(e.t - before("t_lo") - before("T_f")) < 1e-9
        assert abs(mp.mu_td(y[:10], p)) < 1e-8
        assert mp.touchdown_loss(y[:10], p) < 1e-15
        lo = [x for x in traj.events_of("liftoff") if x.t < e.t][-1]
        asymmetric += abs(traj.event_value(lo, "alpha", after=True) + before("alpha")) > 1e-3
    assert asymmetric >= 3  # eq. (86)'s Δt ≠ 0 was exercised


@pytest.mark.parametrize("profile", ["constant", "triangular", "fourier"])
def test_compiled_path_matches_the_reference(profile):
    """The compiled closed loop against the scipy reference path (both at
    rtol 1e-11): the same events at the same times and states, over 2 s with
    adaptation (bench/bench_hyon_emura.py: 6e-10 apart after 60 s)."""
    start = Monopod().approximate_passive_gait(1.3, 0.155)
    controller = HyonEmuraController(p=1, profile=profile, gamma_Omega=0.5)
    ev_c, ev_r = (run(controller, start, 2.0, backend=b).events for b in ("compiled", "reference"))
    assert [e.guard for e in ev_c] == [e.guard for e in ev_r] and len(ev_c) >= 20
    for a, b in zip(ev_c, ev_r, strict=True):
        assert abs(a.t - b.t) < 1e-9
        np.testing.assert_allclose(a.y_after, b.y_after, rtol=1e-7, atol=1e-8)
        np.testing.assert_allclose(a.z_after, b.z_after, rtol=1e-7, atol=1e-8)


@pytest.mark.parametrize("p_rule", [0, 1, 2])
def test_touchdown_angle_rule(p_rule):
    """Eq. (79): α_td,des(k) = −½(α_lo(k) + α_lo(k − p)) for k > p, else −α_lo(k)."""
    start = Monopod().approximate_passive_gait(1.5, 0.155)
    traj = run(HyonEmuraController(p=p_rule), start, 1.5)
    a_lo, a_des = lift_offs(traj, "alpha"), lift_offs(traj, "alpha_td_des")
    for k in range(1, len(a_lo) + 1):  # jump k, 1-based
        i = k - 1
        want = -0.5 * (a_lo[i] + a_lo[i - p_rule]) if k > p_rule else -a_lo[i]
        assert a_des[i] == pytest.approx(want, abs=1e-15)


@pytest.fixture(scope="module")
def adaptive():
    """S §5.3.3.3: p = 1, γ_Ω = 0.5, from the approximate gait (0.155, 1.3)."""
    start = Monopod().approximate_passive_gait(1.3, 0.155)
    return run(HyonEmuraController(p=1, gamma_Omega=0.5), start, 100.0, dt_sample=0.01)


def test_hip_stiffness_adaptation_reaches_a_passive_gait(adaptive):
    """Stivala (2023) §5.3.3.3, Fig. 83, 86: K_h converges to "about 1.11
    N m/rad" (within ±0.01), τ₁, τ₂ → 0 (last step below 1e-4 N m),
    the energy settles."""
    assert adaptive.outcome.status is Status.COMPLETED
    K = lift_offs(adaptive, "K_h")
    # S prints 1.11, i.e. two decimals: a value that rounds to 1.11 lies within
    # ±0.005, and "about" widens that to ±0.01 (1.10–1.12). A relative 3 % would
    # admit 1.077–1.143, values the thesis would have printed as 1.08 or 1.14.
    assert K[-1] == pytest.approx(1.11, abs=0.01)
    assert abs(K[-1] - K[-20]) < 1e-3 * K[-1]
    tau_1, tau_2 = lift_offs(adaptive, "tau_1"), lift_offs(adaptive, "tau_2")
    assert max(abs(tau_1[-1]), abs(tau_2[-1])) < 1e-4
    assert max(abs(tau_1[0]), abs(tau_2[0])) > 1e-2  # it did start actuated
    # eq. (89): Ω_h(k) = Ω_h(k − 1) + γ_Ω (τ₂(k − 1) − τ₁(k − 1))
    kappa = 1 / J_b + 1 / J_l
    omega = np.sqrt(K * kappa)
    np.testing.assert_allclose(np.diff(omega), 0.5 * (tau_2 - tau_1)[:-1], atol=1e-13)
    E = adaptive.observables["E_total"]
    late = adaptive.t > adaptive.t[-1] - 5.0
    assert np.ptp(E[late]) < 1e-3 * E[late].mean()


def test_without_adaptation_the_gait_stays_actuated():
    """S §5.3.3.1 (p = 1, K_h fixed): a periodic gait with non-zero τ₁, τ₂."""
    start = Monopod().approximate_passive_gait(1.3, 0.155)
    traj = run(HyonEmuraController(p=1), start, 40.0)
    tau_1, tau_2 = lift_offs(traj, "tau_1"), lift_offs(traj, "tau_2")
    assert np.all(lift_offs(traj, "K_h") == 1.0)
    assert min(abs(tau_1[-5:]).min(), abs(tau_2[-5:]).min()) > 0.01
    a_lo = lift_offs(traj, "alpha")
    assert np.ptp(a_lo[-10:]) < 2e-3 < np.ptp(a_lo[:10])


def test_p2_converges_to_a_two_periodic_gait():
    """S §5.3.3.2 (p = 2, ẋ0 = 1.5): lift-off angles and flight times alternate
    between two values (Fig. 76, 78)."""
    start = Monopod().approximate_passive_gait(1.5, 0.155)
    traj = run(HyonEmuraController(p=2), start, 40.0)
    assert traj.outcome.status is Status.COMPLETED
    for name, gap in (("alpha", 0.05), ("T_f", 0.01)):
        x = lift_offs(traj, name)[-12:]
        alternation = np.min(np.abs(x[1:] - x[:-1]))
        assert alternation > gap
        # measured at 40 s: the two-step change is 7e-4 of the alternation, still shrinking
        assert np.max(np.abs(x[2:] - x[:-2])) < 2e-3 * alternation


def test_leg_force_adaptation_is_eq_91():
    """Eq. (91): in the stance after jump k, f = γ_f |τ₂(k − 1) − τ₁(k − 1)|."""
    start = Monopod().approximate_passive_gait(1.3, 0.155)
    traj = run(HyonEmuraController(p=1, gamma_f=2.0), start, 2.0, dt_sample=1e-3)
    f_ad, t1, t2 = (lift_offs(traj, n) for n in ("f_adapt", "tau_1", "tau_2"))
    np.testing.assert_allclose(f_ad[1:], 2.0 * np.abs(t2 - t1)[:-1], atol=1e-15)
    assert f_ad[0] == 0.0
    stance = traj.mode == mp.STANCE
    later = stance & (traj.t > traj.events_of("liftoff")[1].t)
    f = traj.observables["f"]
    assert np.all(f[later] > 0.0) and np.all(traj.observables["tau"][stance] == 0.0)


def test_velocity_control_schedule():
    """S §5.3.5, eq. (95)–(96), triangular torques, γ_Ω = 0.5: α_err < 0
    accelerates, α_err > 0 decelerates, α_err = 0 holds the speed (Fig. 91)."""
    start = Monopod().approximate_passive_gait(1.3, 0.18)
    controller = HyonEmuraController(
        p=1,
        profile="triangular",
        gamma_Omega=0.5,
        alpha_err_times=[10.0, 20.0, 30.0, 40.0],
        alpha_err_values=[-0.001, 0.0, 0.001, 0.0],
    )
    traj = run(controller, start, 50.0)
    t = np.array([e.t for e in traj.events_of("liftoff")])
    xd, err = lift_offs(traj, "xd_c"), lift_offs(traj, "alpha_err")
    assert np.all(err[(t >= 10) & (t < 20)] == -0.001) and np.all(
        err[(t >= 30) & (t < 40)] == 0.001
    )
    speed = lambda a, b: xd[(t >= a) & (t < b)]  # noqa: E731
    assert speed(19, 20).mean() > speed(9, 10).mean() + 0.04  # accelerated
    assert np.ptp(speed(25, 30)) < 0.005  # held
    assert speed(39, 40).mean() < speed(29, 30).mean() - 0.04  # decelerated


DAMPING = {"C_h": 0.001, "C_r": 0.01}  # S §5.3.6, Table 10


@pytest.fixture(scope="module")
def damped_gait():
    """The exact undamped gait near S §5.3.6.1's (α0 = 0.171, ẋ0 = 1.263)."""
    return passive_gait(Monopod(**DAMPING), 0.171, 1.263, -0.940)


def test_damping_uncompensated_falls(damped_gait):
    """S §5.3.6.1: the unchanged controller speeds up, its effort grows and the
    robot falls after about nine seconds. The thesis's ground holds the foot;
    with the unilateral contact the foot would need a pull shortly before."""
    model = Monopod(**DAMPING)
    traj = run(HyonEmuraController(p=1), damped_gait, 20.0, model=model, disable=("contact_lost",))
    assert traj.outcome.status is Status.FELL
    assert 8.0 < traj.t_final < 10.0  # measured 9.07 s
    unilateral = run(HyonEmuraController(p=1), damped_gait, 20.0, model=model)
    assert unilateral.outcome.status is Status.CONTACT_LOST
    assert traj.t_final - 0.5 < unilateral.t_final < traj.t_final  # measured 8.95 s
    xd, tau_1 = lift_offs(traj, "xd_c"), lift_offs(traj, "tau_1")
    assert xd[-1] > xd[0] + 0.2 and abs(tau_1[-1]) > 20 * abs(tau_1[1])


def test_damping_compensated_runs(damped_gait):
    """S §5.3.6.2, Table 10: PI speed control (97) and the energy regulator (13)
    keep the damped robot running near ẋ_des = 1.263 m/s."""
    controller = HyonEmuraController(
        p=1,
        gamma_Omega=0.5,
        t_adapt=40.0,
        gamma_E=40.0,
        E_des=3.574,
        K_p_alpha=0.03,
        K_i_alpha=0.004,
        xd_des=1.263,
    )
    traj = run(controller, damped_gait, 100.0, model=Monopod(**DAMPING))
    assert traj.outcome.status is Status.COMPLETED
    t = np.array([e.t for e in traj.events_of("liftoff")])
    xd = lift_offs(traj, "xd_c")
    assert abs(xd[t > 90].mean() - 1.263) < 0.02
    assert np.all(lift_offs(traj, "K_h")[t < 40] == 1.0)  # adaptation from t = 40 s


def test_set_points_default_to_the_start():
    model = Monopod()
    y0 = model.approximate_passive_gait(1.3, 0.155)
    loop = close_loop(model, HyonEmuraController())
    z = loop.discrete_state(loop.state(**model.named(y0)))
    named = dict(zip(loop.discrete_names, z, strict=True))
    assert named["E_des"] == pytest.approx(mp.energy(mp.STANCE, y0, model.pack()), rel=1e-14)
    assert named["xd_des"] == y0[mp.DXC] and named["K_h"] == model.params.K_h


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"p": 3}, "p must be 0, 1 or 2"),
        ({"profile": "sine"}, "profile must be one of"),
        ({"gamma_Omega": -1.0}, "gamma_Omega must be >= 0"),
        ({"order": 2.5}, "order"),
        ({"alpha_err_times": [1.0, 2.0], "alpha_err_values": [0.1]}, "one value per time"),
        ({"alpha_err_times": [2.0, 1.0], "alpha_err_values": [0.1, 0.2]}, "increasing"),
        ({"E_des": float("nan")}, "E_des must be finite"),
    ],
)
def test_bad_settings_raise(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        HyonEmuraController(**kwargs)


def test_observables_need_the_sample_times():
    """The flight torque depends on the time since lift-off: observables of a
    Hyon–Emura loop without sample times would silently read τ = 0, so they
    raise; with the times they reproduce the planned profile."""
    start = Monopod().approximate_passive_gait(1.3, 0.155)
    traj = run(HyonEmuraController(p=1), start, 0.5, dt_sample=1e-3)
    flight = traj.mode == mp.FLIGHT
    with pytest.raises(ParameterError, match="pass the sample times"):
        traj.model.observables(traj.y, traj.mode)
    tau_1, tau_2, T_f, t_lo = (traj.x(n)[flight] for n in ("tau_1", "tau_2", "T_f", "t_lo"))
    want = [
        ft.profile_value(ft.CONSTANT, *row, t - t0, 4)
        for *row, t0, t in zip(tau_1, tau_2, T_f, t_lo, traj.t[flight], strict=True)
    ]
    np.testing.assert_allclose(traj.observables["tau"][flight], want, rtol=0, atol=1e-15)
    assert np.any(np.abs(want) > 1e-3)
