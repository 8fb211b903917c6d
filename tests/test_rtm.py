"""The rigid target model controller, Poulakakis (2009) §4.5, App. A
(hopsim.control.rtm): the output error obeys ÿ = −K_P/ε² y − K_V/ε ẏ exactly
at any stance state (P_NOTES D1); the coefficient update (A.4) with q_u^min
re-set puts every touchdown on Z_α (P_NOTES D2); lift-off on l = l0, l̇ > 0
(4.72); compiled against reference engine; the lift-off point in P's
coordinates (φ, θ, l̇, φ̇, θ̇) maps back."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hopsim import ParameterError, simulate
from hopsim.control import CONTROLLERS, close_loop
from hopsim.control.bezier import bezier
from hopsim.control.rtm import RigidTargetModel, thesis_coordinates
from hopsim.models import aslip as a
from hopsim.models.aslip import ASLIP

# a nominal gait: α fitted (least squares) to the stance leg length l(q_u) of
# the SLIP-embedding orbit before (4.77) with α0 = α6 = l0 (the scenario
# rtm-nominal runs the orbit optimised by (4.77), tests/test_orbit_optimisation.py)
ALPHA = (0.9, 0.8327740257051288, 0.7696916121304083, 0.7684673613061064, 0.7696916121211251,
         0.8327740257099961, 0.9)  # fmt: skip
QU_MIN, QU_MAX = 1.3159692897169024, 1.8256233638713115
PHI_TD = -QU_MIN  # ψ^td = π/2 − q_u^min with θ = π/2
TIGHT = {"rtol": 1e-12, "atol": 1e-13}


def rtm(eps: float = 1.0, **gains: float):
    plant = ASLIP(unloaded_liftoff=0.0, extended_liftoff=1.0, l_td=0.9, phi_td=PHI_TD)
    ctrl = RigidTargetModel.for_plant(plant, alpha=ALPHA, qu_min=QU_MIN, qu_max=QU_MAX, eps=eps,
                                      **gains)  # fmt: skip
    return plant, ctrl, close_loop(plant, ctrl)


def apex(loop, xd=2.39365, yc=1.2, th=math.pi / 2, thd=0.0):
    return loop.state(x_cm=0.0, xd_cm=xd, y_cm=yc, yd_cm=0.0, theta=th, thetad=thd, l=0.9,
                      ld=0.0, phi=PHI_TD, phid=0.0)  # fmt: skip


def outputs(ctrl, y, z):
    """(y1, y2, ẏ1, ẏ2, s, l_d', l_d'', Δ) of (4.69) recomputed from the
    state and the discrete state z = (α0, α1, q_u^min, φ^td)."""
    pr = ctrl.params
    alpha = np.array([z[0], z[1], *ctrl.alpha()[2:]])
    delta = pr["qu_max"] - z[2]
    s = (math.pi / 2 - y[a.PHI] - y[a.TH] - z[2]) / delta
    sd = -(y[a.DPHI] + y[a.DTH]) / delta
    b, b1, b2 = bezier(alpha, s)
    return (y[a.LEG] - b, y[a.TH] - pr["theta_bar"], y[a.DLEG] - b1 * sd, y[a.DTH], s, b1, b2,
            delta)  # fmt: skip


def test_registered_and_misuse_raises():
    assert CONTROLLERS["rtm"] is RigidTargetModel
    qu = {"qu_min": QU_MIN, "qu_max": QU_MAX}
    with pytest.raises(ParameterError, match="extended_liftoff=1"):
        RigidTargetModel.for_plant(ASLIP(unloaded_liftoff=0.0, l_td=0.9), alpha=ALPHA, **qu)
    plant = ASLIP(unloaded_liftoff=0.0, extended_liftoff=1.0)
    with pytest.raises(ParameterError, match="l_td"):
        RigidTargetModel.for_plant(plant, alpha=ALPHA, **qu)
    plant = ASLIP(unloaded_liftoff=0.0, extended_liftoff=1.0, l_td=0.9)
    with pytest.raises(ParameterError, match="7 values"):
        RigidTargetModel.for_plant(plant, alpha=ALPHA[:6], **qu)
    with pytest.raises(ParameterError, match="unknown"):
        RigidTargetModel.for_plant(plant, alpha=ALPHA, K_zz=1.0, **qu)
    with pytest.raises(ParameterError, match="qu_min < qu_max"):
        RigidTargetModel.for_plant(plant, alpha=ALPHA, qu_min=QU_MAX, qu_max=QU_MIN)
    by_name = RigidTargetModel.for_plant(plant, **{f"alpha{j}": v for j, v in enumerate(ALPHA)},
                                         **qu)  # fmt: skip
    assert np.array_equal(by_name.alpha(), ALPHA)


@pytest.mark.parametrize("eps", [1.0, 0.5])
def test_output_error_obeys_linear_ode_at_any_state(eps):
    """P_NOTES D1: with the law's (u1ᵃ, u2) in the plant's stance dynamics
    (3.7), ÿ = −K_P/ε² y − K_V/ε ẏ to round-off, off Z as well."""
    plant, ctrl, loop = rtm(eps)
    rng = np.random.default_rng(7)
    p = plant.pack()
    kp, kv = 100.0 / eps**2, 20.0 / eps
    for _ in range(20):
        leg, phi = rng.uniform(0.75, 0.92), rng.uniform(-1.9, -1.2)
        th = math.pi / 2 + rng.uniform(-0.2, 0.2)
        y = plant.stance_state(leg, phi, th, *rng.uniform(-2.0, 2.0, 3))
        z = np.array([rng.uniform(0.85, 0.92), rng.uniform(0.8, 0.9), rng.uniform(1.2, 1.4),
                      PHI_TD])  # fmt: skip
        u = loop.inputs(y[None, :], np.array([a.STANCE]), np.zeros(1), z[None, :])[0]
        qdd = a.stance_accelerations(y, p, u[0], u[1])
        y1, y2, y1d, y2d, _, b1, b2, delta = outputs(ctrl, y, z)
        sd = -(y[a.DPHI] + y[a.DTH]) / delta
        sdd = -(qdd[1] + qdd[2]) / delta
        y1dd = qdd[0] - b2 * sd * sd - b1 * sdd
        assert y1dd == pytest.approx(-kp * y1 - kv * y1d, abs=1e-9 * (1 + abs(y1dd)))
        assert qdd[2] == pytest.approx(-kp * y2 - kv * y2d, abs=1e-9 * (1 + abs(qdd[2])))


def test_touchdown_update_puts_the_state_on_z_alpha():
    """(A.4) with q_u^min re-set: s⁺ = 0 and y1 = ẏ1 = 0 just after every
    touchdown, also off the nominal orbit (the pitch output is not reset:
    θ_d is a constant, P App. A); on the nominal orbit y2 = ẏ2 = 0 too."""
    _, ctrl, loop = rtm()
    for th0, thd0, xd in ((math.pi / 2, 0.0, 2.39365), (math.pi / 2 + 0.05, 0.3, 2.2)):
        tr = simulate(loop, apex(loop, xd=xd, th=th0, thd=thd0), phase="flight", t_end=2.0,
                      dt_sample=0.0, **TIGHT)  # fmt: skip
        tds = tr.events_of("touchdown")
        assert len(tds) >= 3, tr.outcome
        for e in tds:
            y1, y2, y1d, y2d, s, *_ = outputs(ctrl, e.y_after, e.z_after)
            assert abs(s) < 1e-14 and abs(y1) < 1e-12 and abs(y1d) < 1e-10
            if th0 == math.pi / 2:
                assert abs(y2) < 1e-12 and abs(y2d) < 1e-10
        for e in tr.events_of("extended"):  # (4.72): lift-off at l = l0 with l̇ > 0
            assert e.y_before[a.LEG] == pytest.approx(0.9, abs=1e-10)
            assert e.y_before[a.DLEG] > 0.0


def test_without_the_qu_min_reset_a4_misses_z_alpha():
    """P_NOTES D2: (A.4) as printed, q_u^min left at its nominal value, at a
    touchdown off the nominal orbit (q_u⁺ ≠ q_u^min, s⁺ ≠ 0) leaves the leg
    output non-zero; with the re-set (the controller's update) it is 0."""
    _, ctrl, loop = rtm()
    tr = simulate(loop, apex(loop, xd=2.2, th=math.pi / 2 + 0.05, thd=0.3), phase="flight",
                  stop_at="touchdown", stop_count=1, t_end=2.0, dt_sample=0.0)  # fmt: skip
    e = tr.events_of("touchdown")[-1]
    y = e.y_after
    qu = math.pi / 2 - y[a.PHI] - y[a.TH]
    assert abs(qu - QU_MIN) > 1e-2
    sd = -(y[a.DPHI] + y[a.DTH]) / (QU_MAX - QU_MIN)
    printed = np.array([y[a.LEG], y[a.LEG] + y[a.DLEG] / (6 * sd), QU_MIN, PHI_TD])
    y1, _, y1d, *_ = outputs(ctrl, y, printed)
    assert abs(y1) > 1e-4 and abs(y1d) > 1e-3
    y1, _, y1d, *_ = outputs(ctrl, y, e.z_after)
    assert abs(y1) < 1e-12 and abs(y1d) < 1e-10


def test_compiled_and_reference_agree():
    _, _, loop = rtm()
    y0 = apex(loop, xd=2.3, th=math.pi / 2 + 0.03, thd=0.2)
    kw = {"phase": "flight", "stop_at": "extended", "stop_count": 2, "t_end": 3.0,
          "dt_sample": 0.0, **TIGHT}  # fmt: skip
    c, r = simulate(loop, y0, **kw), simulate(loop, y0, backend="reference", **kw)
    assert [e.guard for e in c.events] == [e.guard for e in r.events]
    for e, f in zip(c.events, r.events, strict=True):
        assert abs(e.t - f.t) < 1e-9
        np.testing.assert_allclose(e.y_after, f.y_after, atol=1e-7)
        np.testing.assert_allclose(e.z_after, f.z_after, atol=1e-7)


def test_thesis_coordinates_invert_the_liftoff_map():
    """(φ, θ, l̇, φ̇, θ̇) at l = l0 from the flight state just after lift-off
    equal the stance state just before it."""
    plant, _, loop = rtm()
    tr = simulate(loop, apex(loop, th=math.pi / 2 + 0.02, thd=0.1), phase="flight",
                  stop_at="extended", stop_count=1, t_end=2.0, dt_sample=0.0)  # fmt: skip
    (e,) = tr.events_of("extended")
    x = e.y_after[[a.DX, a.Y, a.DY, a.TH, a.DTH]]
    want = e.y_before[[a.PHI, a.TH, a.DLEG, a.DPHI, a.DTH]]
    np.testing.assert_allclose(thesis_coordinates(plant, x), want, atol=1e-10)


def test_aslip_extended_liftoff_rule_switches_the_guards():
    """``extended_liftoff``: 0 (default) leaves stance at r = r0 (3.12) only,
    the guard l = l0 silent; 1 the other way round (P (4.72))."""
    y = ASLIP().stance_state(0.95, -1.2, math.pi / 2, 0.5)
    for flag in (0.0, 1.0):
        p = ASLIP(extended_liftoff=flag, r0=1.0).pack()
        r_guard, l_guard = a.guard(a.LIFTOFF, 0.0, y, p), a.guard(a.EXTENDED, 0.0, y, p)
        if flag:
            assert r_guard == -1.0 and l_guard == pytest.approx(0.95 - 0.9)
        else:
            assert l_guard == -1.0 and r_guard == pytest.approx(a.toe_to_com(y, p) - 1.0)


# the RTM fixed point on the lift-off section (4.72) of the nominal gait above,
# reduced to (ẋ_cm, y_cm, ẏ_cm, θ, θ̇) (hopsim.control.rtm.liftoff_section)
X_BAR = np.array([2.39365971855306, 1.1209362192855554, 1.2052901285819964, math.pi / 2, 0.0])
K_THESIS = np.array([0.1839, 0.4555, -0.0048, 0.0887, 0.1902])  # P §4.6.3, (φ, θ, l̇, φ̇, θ̇)?


@pytest.fixture(scope="module")
def lqr():
    from hopsim.analysis import ReturnMap
    from hopsim.analysis.event_lqr import design_event_lqr
    from hopsim.control.rtm import liftoff_section, thesis_lqr

    plant, ctrl, loop = rtm()
    rmap = ReturnMap(loop, liftoff_section(plant), inputs=("phi_td_bar",))
    design = design_event_lqr(rmap, X_BAR, method="fd")
    in_p, on_section = thesis_lqr(plant, design)
    return plant, ctrl, rmap, design, in_p, on_section


def test_rtm_fixed_point_and_neutral_zero_dynamics(lqr):
    """X_BAR returns to itself; without the LQR the map has a multiplier 1:
    our nominal Bézier is symmetric (α_j = α_{6−j}, q_u range centred on π/2),
    so every stance on Z is time-reversible and every speed is periodic — a
    family, as for a conservative model (CONVENTIONS.md). The other four are
    the pitch/leg output multipliers (K_P = 100, K_V = 20) and two ≈ 0."""
    _, _, rmap, design, _, _ = lqr
    r = rmap(X_BAR)
    assert r.ok and np.max(np.abs(r.x - X_BAR)) < 1e-9
    lam = np.abs(design.open_loop_multipliers)
    assert lam[0] == pytest.approx(1.0, abs=1e-6)
    assert np.all(lam[1:] < 0.35)


def test_fd_jacobians_agree_for_two_steps(lqr):
    """No exact input Jacobian for this closed loop (its update reads the
    state): central differences at two step sizes agree."""
    from hopsim.analysis.stability import input_jacobians

    _, _, rmap, design, _, _ = lqr
    A1, B1 = input_jacobians(rmap, X_BAR, step=1e-3)
    A2, B2 = input_jacobians(rmap, X_BAR, step=1e-5)
    assert np.max(np.abs(A1 - A2)) < 1e-4 and np.max(np.abs(B1 - B2)) < 1e-4
    assert np.max(np.abs(A2 - design.A)) < 1e-4 and np.max(np.abs(B2 - design.B)) < 1e-4


def test_lqr_on_the_touchdown_angle_makes_all_multipliers_smaller_than_one(lqr):
    """P (4.73)–(4.74): dlqr on (φ, θ, l̇, φ̇, θ̇) (P_NOTES D3's reading of
    P's coordinates), Q = I, R = 1. Ours beside P's printed K (different
    nominal orbit, P does not print its own; sign pattern the same — P's
    (4.74) is written with +K for MATLAB's u = −K x gain). The closed loop's
    own FD Jacobian (the gain applied in its lift-off update) is A − B K."""
    from hopsim.analysis import ReturnMap
    from hopsim.analysis.stability import input_jacobians
    from hopsim.control.rtm import liftoff_section

    plant, ctrl, _, design, in_p, on_section = lqr
    assert in_p.max_abs < 1.0 and on_section.max_abs == pytest.approx(in_p.max_abs, abs=1e-9)
    assert np.array_equal(np.sign(in_p.K[0]), np.sign(K_THESIS))
    loop = close_loop(plant, ctrl.with_lqr(on_section))
    closed = ReturnMap(loop, liftoff_section(plant))
    A_cl, _ = input_jacobians(closed, X_BAR, step=1e-5)
    assert np.max(np.abs(A_cl - (design.A - design.B @ on_section.K))) < 1e-4


def test_lqr_brings_a_speed_error_back(lqr):
    """From the fixed point with ẋ − 0.05 m/s: with the LQR the lift-off
    speed returns to x̄ (|λ| < 0.48 per stride); without it it stays on the
    family (neutral multiplier)."""
    from hopsim.analysis import ReturnMap
    from hopsim.control.rtm import liftoff_section

    plant, ctrl, _, _, _, on_section = lqr
    x = X_BAR + np.array([-0.05, 0.0, 0.0, 0.0, 0.0])
    errors = {}
    for label, c in (("lqr", ctrl.with_lqr(on_section)), ("open", ctrl)):
        rmap = ReturnMap(close_loop(plant, c), liftoff_section(plant))
        xi = x.copy()
        for _ in range(8):
            r = rmap(xi)
            assert r.ok, r.outcome
            xi = r.x
        errors[label] = abs(xi[0] - X_BAR[0])
    assert errors["lqr"] < 1e-3 < errors["open"]
