"""Planar one-legged robot with body and hip (Stivala 2023 §5.1, eq. (53)–(58),
Table 6; approximate passive gaits §5.3.1, eq. (69)–(78)).

Independent symbolic re-derivation (hopsim.mechanics) of the flight and stance
equations and of the touchdown impact map, compared with the hand-written
functions of hopsim.models.monopod; runs of the approximate passive gait on both
engines; bad input.

Erratum (CONVENTIONS.md): S eq. (56) prints J_b in the three velocity jumps;
the impact map (angular momentum about the foot conserved, φ̇ unchanged) has
J_l, the leg inertia, as does the loss (58). The tests use J_l and check that
the printed J_b does not conserve the momentum.
"""

from __future__ import annotations

import math
from functools import partial
from types import SimpleNamespace

import checks
import numpy as np
import pytest
import sympy as sp
from checks import is_zero
from scipy.optimize import minimize_scalar
from sympy.physics.mechanics import dynamicsymbols

from hopsim import ParameterError, Status, simulate
from hopsim.analysis.return_map import ReturnMap
from hopsim.mechanics import contact_jacobian, euler_lagrange, impact_map, lambdify_expr
from hopsim.models import MODELS
from hopsim.models import monopod as mp
from hopsim.models.monopod import Monopod

# parameter symbols in the order of the flat array, then the inputs (τ, f)
PARAMS = sp.symbols("m J_l J_b K_r K_h r0 g C_h C_r l_b")
m, J_l, J_b, K_r, K_h, r0, g, C_h, C_r, l_b = PARAMS
tau, f = sp.symbols("tau f")
ARGS = (*PARAMS, tau, f)
x_f = sp.Symbol("x_f")

MODELS_UNDER_TEST = {
    "passive": Monopod(),
    "damped": Monopod(C_h=0.05, C_r=0.3, K_h=2.5),
}
N_STATES = 40
RTOL = 1e-10
TD_IDX = [mp.DXC, mp.DZC, mp.AL, mp.DAL, mp.PH, mp.DPH]  # S Fig. 60 state norm


assert_close = partial(checks.assert_close, rtol=RTOL)


def test_layout_and_registry():
    assert mp.STATE_NAMES == (
        "x_c",
        "xd_c",
        "z_c",
        "zd_c",
        "alpha",
        "alphad",
        "phi",
        "phid",
        "r",
        "rd",
    )
    assert len(Monopod().pack()) == len(PARAMS)
    assert MODELS["monopod"] is Monopod
    assert Monopod.input_names == ("tau", "f", "dK_h")
    assert [gd.name for gd in mp.GUARDS].index("contact_lost") == mp.CONTACT_LOST
    assert [gd.name for gd in mp.GUARDS].index("liftoff") == mp.LIFTOFF


# ------------------------------------------------------------------ derivations


def hip_torque_sym(dal, dph, al, ph):
    """Net hip torque on the body (the leg gets its opposite)."""
    return tau - C_h * (dph - dal) - K_h * (ph - al)


@pytest.fixture(scope="module")
def stance():
    """Lagrangian about the fixed foot in (α, φ, r): T = ½m(ṙ² + r²α̇²) +
    ½J_l α̇² + ½J_b φ̇², V = m g r cos α + ½K_r(r − r0 − m g/K_r)² + ½K_h(φ − α)²;
    generalized forces of the motor and the dampers, Q = (−τ_d, τ_d, f − C_r ṙ)
    with τ_d = τ − C_h(φ̇ − α̇) (virtual work τ_d (δφ − δα) + (f − C_r ṙ) δr)."""
    al_t, ph_t, r_t = dynamicsymbols("alpha phi r")
    dal_t, dph_t, dr_t = al_t.diff(), ph_t.diff(), r_t.diff()
    T = (m * (dr_t**2 + r_t**2 * dal_t**2) + J_l * dal_t**2 + J_b * dph_t**2) / 2
    V = (
        m * g * r_t * sp.cos(al_t)
        + K_r * (r_t - r0 - m * g / K_r) ** 2 / 2
        + K_h * (ph_t - al_t) ** 2 / 2
    )
    td = tau - C_h * (dph_t - dal_t)
    form = euler_lagrange([al_t, ph_t, r_t], T, V, Q=[-td, td, f - C_r * dr_t])
    (al, ph, r), (dal, dph, dr) = form.q, form.qd
    plain = {dal_t: dal, dph_t: dph, dr_t: dr, al_t: al, ph_t: ph, r_t: r}
    acc = form.accelerations()
    xc, zc = x_f - r * sp.sin(al), r * sp.cos(al)
    kin = [form.time_derivative(e, order=k, accelerations=acc) for e in (xc, zc) for k in (1, 2)]
    return SimpleNamespace(
        form=form,
        q=form.q,
        qd=form.qd,
        acc=acc,
        E=(T + V).subs(plain),
        kin=kin,
        acc_fn=lambdify_expr(acc, form, ARGS),
        kin_fn=lambdify_expr(sp.Matrix(kin), form, ARGS),
        E_fn=lambdify_expr((T + V).subs(plain), form, ARGS),
    )


@pytest.fixture(scope="module")
def flight():
    """Flight Lagrangian in (x_c, z_c, α, φ) with r = r0 and the massless foot:
    T = ½m(ẋ² + ż²) + ½J_l α̇² + ½J_b φ̇², V = m g z + ½K_h(φ − α)² (+ the
    constant preload energy of the leg spring)."""
    x_t, z_t, al_t, ph_t = dynamicsymbols("x z alpha phi")
    d = [v.diff() for v in (x_t, z_t, al_t, ph_t)]
    T = (m * (d[0] ** 2 + d[1] ** 2) + J_l * d[2] ** 2 + J_b * d[3] ** 2) / 2
    V = m * g * z_t + K_h * (ph_t - al_t) ** 2 / 2 + (m * g) ** 2 / (2 * K_r)
    td = tau - C_h * (d[3] - d[2])
    form = euler_lagrange([x_t, z_t, al_t, ph_t], T, V, Q=[0, 0, -td, td])
    plain = dict(zip(d, form.qd, strict=True)) | dict(
        zip((x_t, z_t, al_t, ph_t), form.q, strict=True)
    )
    acc = form.accelerations()
    return SimpleNamespace(
        form=form,
        acc=acc,
        E=(T + V).subs(plain),
        acc_fn=lambdify_expr(acc, form, ARGS),
        E_fn=lambdify_expr((T + V).subs(plain), form, ARGS),
    )


def test_stance_is_eq54(stance):
    """Without damping the Lagrange rows combine to S eq. (54): the α-row of (54)
    is the Lagrange α-row plus the φ-row."""
    form = stance.form
    al, ph, r = form.q
    dal, _, dr = form.qd
    ddal, ddph, ddr = form.qdd
    rows = (form.mass_matrix * sp.Matrix(form.qdd) - form.forcing).subs({C_h: 0, C_r: 0})
    eq54 = sp.Matrix(
        [
            m * ddr + K_r * (r - r0) - m * r * dal**2 - f - m * g * (1 - sp.cos(al)),
            (J_l + m * r**2) * ddal + J_b * ddph + 2 * m * r * dr * dal - r * m * g * sp.sin(al),
            J_b * ddph + K_h * (ph - al) - tau,
        ]
    )
    assert is_zero(rows[2] - eq54[0])
    assert is_zero(rows[0] + rows[1] - eq54[1])
    assert is_zero(rows[1] - eq54[2])


def test_flight_is_eq53(flight):
    form = flight.form
    al, ph = form.q[2:]
    ddx, ddz, ddal, ddph = form.qdd
    rows = (form.mass_matrix * sp.Matrix(form.qdd) - form.forcing).subs({C_h: 0})
    assert is_zero(rows[0] - m * ddx)
    assert is_zero(rows[1] - m * (ddz + g))
    assert is_zero(rows[2] + rows[3] - (J_l * ddal + J_b * ddph))
    assert is_zero(rows[3] - (J_b * ddph + K_h * (ph - al) - tau))


def random_inputs(rng):
    return np.array([rng.uniform(-0.5, 0.5), rng.uniform(-20.0, 20.0)])


def stance_states(rng, p, n=N_STATES, r_range=(0.3, 1.0), extending=False):
    """Random stance states, COM slots from the kinematics about a foot x_f."""
    Y = np.empty((n, 10))
    for i in range(n):
        al, dal = rng.uniform(-1.2, 1.2), rng.uniform(-30.0, 30.0)
        ph, dph = rng.uniform(-1.0, 1.0), rng.uniform(-30.0, 30.0)
        r = p[mp.P_R0] * rng.uniform(*r_range)
        dr = rng.uniform(0.0 if extending else -3.0, 3.0)
        s, c = math.sin(al), math.cos(al)
        xf = rng.uniform(-2.0, 2.0)
        Y[i, :4] = [xf - r * s, -dr * s - r * dal * c, r * c, dr * c - r * dal * s]
        Y[i, 4:] = [al, dal, ph, dph, r, dr]
    return Y


def flight_states(rng, p, n=N_STATES, mu_zero=False):
    """Pre-touchdown flight states: r = r0, foot on the ground (some somersaults)."""
    r0v = p[mp.P_R0]
    Y = np.empty((n, 10))
    for i in range(n):
        al = rng.uniform(-1.2, 1.2) + (2.0 * math.pi * rng.choice([-1, 1]) if i % 4 == 0 else 0.0)
        dx, dz = rng.uniform(-5.0, 5.0), rng.uniform(-4.0, 2.0)
        dal = rng.uniform(-30.0, 30.0)
        if mu_zero:
            dal = -(math.cos(al) * dx + math.sin(al) * dz) / r0v
        ph, dph = rng.uniform(-1.0, 1.0), rng.uniform(-30.0, 30.0)
        Y[i] = [rng.uniform(-1, 1), dx, r0v * math.cos(al), dz, al, dal, ph, dph, r0v, 0.0]
    return Y


@pytest.mark.parametrize("name", MODELS_UNDER_TEST)
def test_stance_dynamics(stance, name):
    """All ten stance slots, with random inputs (τ, f), and the ground force."""
    model = MODELS_UNDER_TEST[name]
    p = model.pack()
    rng = np.random.default_rng(1)
    dy = np.empty(10)
    for y in stance_states(rng, p):
        u = random_inputs(rng)
        pu = np.concatenate([p, u])
        q, qd = y[[mp.AL, mp.PH, mp.R]], y[[mp.DAL, mp.DPH, mp.DR]]
        acc = stance.acc_fn(q, qd, pu).ravel()
        dxc, ddxc, dzc, ddzc = stance.kin_fn(q, qd, pu).ravel()
        mp.dynamics(mp.STANCE, 0.0, y, p, (u[0], u[1], 0.0), dy)
        assert_close(dy, [dxc, ddxc, dzc, ddzc, qd[0], acc[0], qd[1], acc[1], qd[2], acc[2]])
        F_N = mp.actuated_guard(mp.CONTACT_LOST, 0.0, y, p, (u[0], u[1], 0.0))
        assert_close(F_N, p[mp.P_M] * (ddzc + p[mp.P_G]))
        obs = model.observables(y[None], np.array([mp.STANCE]), np.append(u, 0.0)[None])
        assert_close([obs["F_x"][0], obs["F_z"][0]], [p[mp.P_M] * ddxc, F_N])
        assert_close(obs["E_total"][0], stance.E_fn(q, qd, pu))
    # the passive field is the dynamics with u = 0
    y = stance_states(rng, p, n=1)[0]
    dy0 = np.empty(10)
    mp.vector_field(mp.STANCE, 0.0, y, p, dy0)
    mp.dynamics(mp.STANCE, 0.0, y, p, (0.0, 0.0, 0.0), dy)
    assert np.array_equal(dy, dy0)


@pytest.mark.parametrize("name", MODELS_UNDER_TEST)
def test_flight_dynamics(flight, name):
    model = MODELS_UNDER_TEST[name]
    p = model.pack()
    rng = np.random.default_rng(2)
    dy = np.empty(10)
    for y in flight_states(rng, p):
        y[mp.ZC] += rng.uniform(0.0, 1.0)
        u = random_inputs(rng)
        pu = np.concatenate([p, u])
        q, qd = y[[mp.XC, mp.ZC, mp.AL, mp.PH]], y[[mp.DXC, mp.DZC, mp.DAL, mp.DPH]]
        acc = flight.acc_fn(q, qd, pu).ravel()
        mp.dynamics(mp.FLIGHT, 0.0, y, p, (u[0], u[1], 0.0), dy)
        expect = [qd[0], acc[0], qd[1], acc[1], qd[2], acc[2], qd[3], acc[3], 0.0, 0.0]
        assert_close(dy, expect)
        obs = model.observables(y[None], np.array([mp.FLIGHT]), np.append(u, 0.0)[None])
        assert_close(obs["E_total"][0], flight.E_fn(q, qd, pu))
        assert obs["F_x"][0] == 0.0 and obs["F_z"][0] == 0.0


def test_variable_hip_stiffness_input():
    """The input ΔK_h acts as a hip spring of stiffness K_h + ΔK_h (S eq. (89)
    adapts K_h) in both phases, in the ground force and in the hip energy."""
    rng = np.random.default_rng(5)
    base, stiffer = Monopod(K_h=1.0, C_h=0.05), Monopod(K_h=1.37, C_h=0.05)
    p, q = base.pack(), stiffer.pack()
    dy, dy_ref = np.empty(10), np.empty(10)
    for mode, states in (
        (mp.STANCE, stance_states(rng, p, n=5)),
        (mp.FLIGHT, flight_states(rng, p, n=5)),
    ):
        for y in states:
            tau_, f_ = rng.uniform(-1, 1), rng.uniform(-5, 5)
            mp.dynamics(mode, 0.0, y, p, (tau_, f_, 0.37), dy)
            mp.dynamics(mode, 0.0, y, q, (tau_, f_, 0.0), dy_ref)
            assert_close(dy, dy_ref)
            u = np.array([[tau_, f_, 0.37]])
            got = base.observables(y[None], np.array([mode]), u)
            ref = stiffer.observables(y[None], np.array([mode]), u * [1, 1, 0])
            for name in ("E_hip", "E_total", "F_z", "hip_torque"):
                assert_close(got[name], ref[name])


def test_power_balance(stance, flight):
    """dE/dt = τ(φ̇ − α̇) + f ṙ − C_h(φ̇ − α̇)² − C_r ṙ² (the last two: S §5.3.6)."""
    for form, E, acc in ((stance.form, stance.E, stance.acc), (flight.form, flight.E, flight.acc)):
        dal, dph = (form.qd[0], form.qd[1]) if len(form.q) == 3 else form.qd[2:]
        dr = form.qd[2] if len(form.q) == 3 else 0
        dE = form.time_derivative(E, accelerations=acc)
        hip = dph - dal
        assert is_zero(dE - (tau * hip + f * dr - C_h * hip**2 - C_r * dr**2))


# ------------------------------------------------------------------ touchdown


@pytest.fixture(scope="module")
def impact():
    """The foot (massless, at r = r0) becomes a pivot: the velocity of the foot
    across the leg vanishes, M(q̇⁺ − q̇⁻) = Jᵀ Λ in flight coordinates
    (x_c, z_c, α, φ), M = diag(m, m, J_l, J_b); the radial part becomes ṙ."""
    x, z, al, ph = sp.symbols("x z alpha phi")
    q = [x, z, al, ph]
    M = sp.diag(m, m, J_l, J_b)
    leg = sp.Matrix([sp.sin(al), -sp.cos(al)])
    normal = leg.diff(al)
    J_foot = contact_jacobian(sp.Matrix([x, z]) + r0 * leg, q)
    return SimpleNamespace(
        map=impact_map(M, normal.T * J_foot, q, PARAMS),
        radial=sp.lambdify([q, PARAMS], leg.T * J_foot, modules="numpy"),
    )


def printed_eq56(y, p):
    """S eq. (56) as printed, with J_b (the erratum)."""
    m_, J, r = p[mp.P_M], p[mp.P_JB], p[mp.P_R0]
    al = y[mp.AL]
    mu = mp.mu_td(y, p)
    return np.array(
        [
            y[mp.DXC] - J * math.cos(al) / (J + m_ * r**2) * mu,
            y[mp.DZC] - J * math.sin(al) / (J + m_ * r**2) * mu,
            y[mp.DAL] - m_ * r / (J + m_ * r**2) * mu,
        ]
    )


@pytest.mark.parametrize("name", MODELS_UNDER_TEST)
def test_touchdown_reset(impact, name):
    model = MODELS_UNDER_TEST[name]
    p = model.pack()
    m_, Jl, r = p[mp.P_M], p[mp.P_JL], p[mp.P_R0]
    out = np.empty(10)
    Y = flight_states(np.random.default_rng(5), p)
    Yp = np.empty_like(Y)
    for i, y in enumerate(Y):
        mp.reset(mp.TOUCHDOWN, 0.0, y, p, out)
        Yp[i] = out
        cfg = [mp.XC, mp.ZC, mp.AL, mp.PH, mp.R]
        assert np.array_equal(out[cfg], y[cfg])
        q, qd = y[[mp.XC, mp.ZC, mp.AL, mp.PH]], y[[mp.DXC, mp.DZC, mp.DAL, mp.DPH]]
        qd_plus, _ = impact.map(q, qd, p)
        dr_plus = -(np.asarray(impact.radial(q, p), float) @ qd_plus)[0]
        assert_close(out[[mp.DXC, mp.DZC, mp.DAL, mp.DPH, mp.DR]], [*qd_plus, dr_plus])
        assert out[mp.DPH] == y[mp.DPH]
        # S eq. (56) as printed (J_b) is not the impact map where μ_TD ≠ 0
        mu = mp.mu_td(y, p)
        if abs(mu) > 1e-3:
            assert np.max(np.abs(printed_eq56(y, p) - qd_plus[:3])) > 1e-6
    obs_m = model.observables(Y, np.full(len(Y), mp.FLIGHT))
    obs_p = model.observables(Yp, np.full(len(Y), mp.STANCE))
    # angular momentum about the foot is conserved; the stance state is on the ground
    assert_close(obs_p["l_f"], obs_m["l_f"])
    assert np.max(np.abs(obs_p["z_foot"])) < 1e-15
    assert_close(obs_p["mu_TD"], 0.0)
    # energy loss, eq. (58) (with r = r0)
    mu = obs_m["mu_TD"]
    eq58 = m_ * Jl / (2.0 * (Jl + m_ * r**2)) * mu**2
    loss = obs_m["E_total"] - obs_p["E_total"]
    assert np.max(np.abs(loss - eq58)) <= 1e-12 * np.max(obs_m["E_total"])
    assert_close([mp.touchdown_loss(y, p) for y in Y], eq58, rtol=1e-12)
    assert np.all(eq58 > 0.0)
    # the printed J_b map would not conserve l_f
    l_printed = []
    for y in Y:
        v = printed_eq56(y, p)
        l_printed.append((Jl + m_ * r**2) * v[2] + p[mp.P_JB] * y[mp.DPH])
    assert np.max(np.abs(np.array(l_printed) - obs_m["l_f"])) > 1e-3


def test_touchdown_without_loss_when_mu_is_zero():
    model = Monopod()
    p = model.pack()
    Y = flight_states(np.random.default_rng(6), p, mu_zero=True)
    out = np.empty(10)
    for y in Y:
        assert abs(mp.mu_td(y, p)) < 1e-12
        mp.reset(mp.TOUCHDOWN, 0.0, y, p, out)
        assert_close(out[[mp.DXC, mp.DZC, mp.DAL, mp.DPH]], y[[mp.DXC, mp.DZC, mp.DAL, mp.DPH]])
        assert mp.touchdown_loss(y, p) < 1e-24
        E = [
            model.observables(v[None], np.array([md]))["E_total"][0]
            for v, md in ((y, mp.FLIGHT), (out, mp.STANCE))
        ]
        assert abs(E[1] - E[0]) <= 1e-12 * E[0]


def test_liftoff_reset():
    """S eq. (55): ṙ⁺ = 0, COM velocity and angles continuous, energy continuous."""
    model = Monopod()
    p = model.pack()
    Y = stance_states(np.random.default_rng(7), p, r_range=(1.0, 1.0), extending=True)
    out = np.empty(10)
    Yp = np.empty_like(Y)
    for i, y in enumerate(Y):
        mp.reset(mp.LIFTOFF, 0.0, y, p, out)
        Yp[i] = out
        assert out[mp.R] == p[mp.P_R0] and out[mp.DR] == 0.0
        assert_close(out[:8], y[:8])
    E_minus = model.observables(Y, np.full(len(Y), mp.STANCE))["E_total"]
    E_plus = model.observables(Yp, np.full(len(Y), mp.FLIGHT))["E_total"]
    assert_close(E_plus, E_minus, rtol=1e-12)


# ------------------------------------------------------------------ runs


def phase_segments(tr):
    """(phase, samples) between events, with the states after/before them."""
    segs, start, ph = [], tr.y[0], tr.model.system.phases[int(tr.mode[0])].name
    t_a = tr.t[0]
    for e in [*tr.events, None]:
        t_b = e.t if e is not None else tr.t[-1]
        inside = (tr.t > t_a) & (tr.t < t_b)
        ys = [start, *tr.y[inside]] + ([e.y_before] if e is not None else [])
        segs.append((ph, np.array(ys)))
        if e is not None:
            start, ph, t_a = e.y_after, e.phase_after, e.t
    return segs


@pytest.fixture(scope="module")
def gait_runs():
    """The approximate passive gait of S Fig. 61 (ẋ0 = 1.520 m/s, α0 = 0.213 rad)
    from TD⁺, until it falls, on both engines."""
    model = Monopod()
    y0 = model.approximate_passive_gait(1.520, 0.213)
    return {
        b: simulate(model, y0, phase="stance", t_end=20.0, dt_sample=2e-3, backend=b)
        for b in ("compiled", "reference")
    }


def test_approximate_gait_falls_after_a_few_steps(gait_runs):
    """S §5.3.1: the approximate gait is not periodic and falls after a few steps
    (S: five; here the leg would have to pull on the ground after 7 touchdowns)."""
    for tr in gait_runs.values():
        n = len(tr.events_of("touchdown"))
        print(f"{tr.backend}: {tr.outcome.status.name} after {n} touchdowns, t = {tr.t_final:.4f}")
        assert tr.outcome.status in (Status.FELL, Status.CONTACT_LOST)
        assert 3 <= n <= 15


@pytest.mark.parametrize("backend", ["compiled", "reference"])
def test_energy_constant_in_each_phase(gait_runs, backend):
    tr = gait_runs[backend]
    model, system = tr.model, tr.model.system
    E0 = model.observables(tr.y[:1], tr.mode[:1])["E_total"][0]
    n = 0
    worst = 0.0
    for ph, ys in phase_segments(tr):
        if len(ys) < 3:
            continue
        E = model.observables(ys, np.full(len(ys), system.phase_index(ph)))["E_total"]
        worst = max(worst, np.max(np.abs(E - E[0])) / E0)
        n += 1
    print(f"{backend}: E0 = {E0:.6f} J, worst in-phase drift {worst:.2e}")
    assert worst <= 1e-9
    assert n >= 12


@pytest.mark.parametrize("backend", ["compiled", "reference"])
def test_run_touchdown_losses_are_eq58(gait_runs, backend):
    tr = gait_runs[backend]
    model, p = tr.model, tr.model.pack()
    E0 = model.observables(tr.y[:1], tr.mode[:1])["E_total"][0]
    tds = tr.events_of("touchdown")
    assert len(tds) >= 3
    for e in tds:
        Eb = model.observables(e.y_before[None], np.array([mp.FLIGHT]))["E_total"][0]
        Ea = model.observables(e.y_after[None], np.array([mp.STANCE]))["E_total"][0]
        assert abs((Eb - Ea) - mp.touchdown_loss(e.y_before, p)) <= 1e-9 * E0
        assert abs(e.y_before[mp.ZC] - p[mp.P_R0] * math.cos(e.y_before[mp.AL])) < 1e-12


def test_backends_agree(gait_runs):
    a, b = gait_runs["compiled"], gait_runs["reference"]
    assert a.outcome.status == b.outcome.status
    assert [e.guard for e in a.events] == [e.guard for e in b.events]
    ta = np.array([e.t for e in a.events])
    tb = np.array([e.t for e in b.events])
    dt = np.max(np.abs(ta - tb))
    ya = np.array([e.y_after for e in a.events])
    yb = np.array([e.y_after for e in b.events])
    dy = np.max(np.abs(ya - yb) / (1.0 + np.abs(yb)))
    print(f"max event-time difference {dt:.2e} s, max state difference {dy:.2e}")
    assert dt <= 1e-9
    assert dy <= 1e-9


def test_damping_dissipates():
    """With the joint damping of S Table 10 the energy falls within every phase."""
    model = Monopod(C_h=0.001, C_r=0.01)
    y0 = model.approximate_passive_gait(1.263, 0.171, -0.940)
    tr = simulate(model, y0, phase="stance", t_end=1.0, dt_sample=1e-3)
    E0 = model.observables(tr.y[:1], tr.mode[:1])["E_total"][0]
    for ph, ys in phase_segments(tr):
        E = model.observables(ys, np.full(len(ys), model.system.phase_index(ph)))["E_total"]
        assert np.all(np.diff(E) <= 1e-12 * E0)
    assert tr.observables["E_total"][-1] < E0


def test_first_touchdown_with_fast_leg():
    """A fast-swinging leg in flight: the foot height is not monotone, the step
    bound keeps the engine on the earliest touchdown, on both engines."""
    model = Monopod()
    y0 = model.state(z_c=0.3, zd_c=1.0, alphad=25.0, phid=-6.0)
    runs = [
        simulate(model, y0, stop_at="touchdown", dt_sample=0.0, t_end=2.0, backend=b)
        for b in ("compiled", "reference")
    ]
    ts = [r.events_of("touchdown")[0].t for r in runs]
    assert abs(ts[0] - ts[1]) < 1e-9
    # brute force: the first sign change of the foot height on a fine grid
    p = model.pack()
    ev = runs[0].events_of("touchdown")[0]
    sample = simulate(model, y0, t_end=ev.t, dt_sample=1e-5, disable=("touchdown",))
    h = sample.y[:, mp.ZC] - p[mp.P_R0] * np.cos(sample.y[:, mp.AL])
    assert np.all(h[sample.t < ev.t - 1e-4] > 0.0)


# ------------------------------------------------------------------ §5.3.1


def test_approximate_initial_conditions():
    """Eq. (69)–(78): Ω_h = 25 rad/s, ż_c0 = −0.887 m/s (S Fig. 61), μ_TD = 0,
    zero flight angular momentum of body and leg (77)."""
    model = Monopod()
    assert abs(model.hip_frequency() - 25.0) < 1e-12
    assert abs(model.approximate_touchdown_speed() - (-0.887)) < 5e-4
    y0 = model.approximate_passive_gait(1.520, 0.213)
    p = model.pack()
    model.validate_state(y0, mp.STANCE)
    assert abs(mp.mu_td(y0, p)) < 1e-14
    assert abs(p[mp.P_JL] * y0[mp.DAL] + p[mp.P_JB] * y0[mp.DPH]) < 1e-15
    assert abs(p[mp.P_JL] * y0[mp.AL] + p[mp.P_JB] * y0[mp.PH]) < 1e-15


def test_desired_energy_of_the_damped_gait():
    """S Table 10: E_des = 3.574 J for the gait of §5.3.6.1 (α0 = 0.171 rad,
    ẋ0 = 1.263 m/s, ż0 = −0.940 m/s), reproduced only with every energy part
    (leg spring with preload, hip spring; CONVENTIONS.md)."""
    model = Monopod()
    y0 = model.approximate_passive_gait(1.263, 0.171, -0.940)
    E = model.observables(y0[None], np.array([mp.STANCE]))["E_total"][0]
    print(f"E = {E:.5f} J")
    assert abs(E - 3.574) < 1e-3


def test_approximate_gait_angle_at_1520():
    """For ẋ0 = 1.520 m/s the α0 that minimises ‖ξ1 − ξ0‖ over one step (TD⁺
    section, S Fig. 60) is 0.213 rad (S Fig. 61)."""
    model = Monopod()

    def err(a):
        y0 = model.approximate_passive_gait(1.520, a)
        tr = simulate(model, y0, phase="stance", stop_at="touchdown", dt_sample=0.0, t_end=5.0)
        td = tr.events_of("touchdown")
        return float(np.linalg.norm(td[0].y_after[TD_IDX] - y0[TD_IDX])) if td else 10.0

    res = minimize_scalar(err, bounds=(0.19, 0.24), method="bounded", options={"xatol": 1e-4})
    print(f"alpha0 = {res.x:.4f} rad, step error {res.fun:.4f}")
    assert abs(res.x - 0.213) < 1e-3


# ------------------------------------------------------------------ sections, drawing


def test_sections_round_trip():
    model = Monopod()
    secs = model.sections()
    y0 = model.approximate_passive_gait(1.520, 0.213)
    td = secs["touchdown"]
    x = td.reduce(model.state_names, y0)
    assert_close(td.lift(model.state_names, x), y0, rtol=1e-14)
    ap = secs["apex"]
    ya = model.state(xd_c=1.5, z_c=0.3, alpha=0.2, alphad=-3.0, phi=0.1, phid=1.0)
    assert_close(ap.lift(model.state_names, ap.reduce(model.state_names, ya)), ya)


def test_drawing():
    model = Monopod()
    y = model.approximate_passive_gait(1.520, 0.213)
    d = model.drawing(y, mp.STANCE)
    assert abs(np.linalg.norm(d["foot"] - d["hip"]) - y[mp.R]) < 1e-15
    assert abs(d["foot"][1]) < 1e-15
    assert abs(np.linalg.norm(d["body_front"] - d["body_rear"]) - 2 * model.params.l_b) < 1e-15
    assert {"hip_spring_body", "hip_spring_leg", "com"} <= set(d)


# ------------------------------------------------------------------ bad input


@pytest.mark.parametrize(
    ("name", "value"),
    [("m", 0.0), ("J_l", 0.0), ("J_b", -1.0), ("K_r", 0.0), ("K_h", -1.0), ("C_h", -0.1)],
)
def test_bad_parameter_names_it(name, value):
    with pytest.raises(ParameterError, match=name):
        Monopod(**{name: value})


def test_unknown_parameter_and_bad_starts():
    with pytest.raises(ParameterError, match="J_c"):
        Monopod(J_c=0.1)
    with pytest.raises(ParameterError, match="K_h > 0"):
        Monopod(K_h=0.0).approximate_passive_gait(1.5, 0.2)
    model = Monopod()
    with pytest.raises(ParameterError, match="below the ground"):
        simulate(model, model.state(z_c=0.1))
    y0 = model.approximate_passive_gait(1.520, 0.213)
    y0[mp.DXC] += 0.1
    with pytest.raises(ParameterError, match="xd_c"):
        simulate(model, y0, phase="stance")


# ------------------------------------------------------------------ closed-form flight


@pytest.mark.parametrize(
    "changes",
    [
        {},  # S Table 6: under-damped hip (no damper)
        {"C_h": 0.05},  # damped oscillation
        {"C_h": 1.0},  # over-damped
        {"K_h": 0.0},  # Raibert's robot: no hip spring, free rotation
        {"K_h": 0.0, "C_h": 0.05},
    ],
)
def test_closed_form_flight_is_the_flow(changes):
    """The closed-form passive flight (ballistic COM, σ uniform, ψ a damped
    oscillator, S eq. (93)) against a tight scipy integration of eq. (53)."""
    from scipy.integrate import solve_ivp

    model = Monopod(**changes)
    p = model.pack()
    rng = np.random.default_rng(7)
    out = np.empty(10)
    for y0 in flight_states(rng, p, n=6):
        y0[mp.ZC] += 0.3

        def f(t, y):
            dy = np.empty(10)
            mp.vector_field(mp.FLIGHT, t, y, p, dy)
            return dy

        sol = solve_ivp(f, (0.0, 0.3), y0, method="DOP853", rtol=1e-13, atol=1e-14)
        mp.flow(mp.FLIGHT, 0.3, y0, p, out)
        assert_close(out, sol.y[:, -1], rtol=1e-9)


@pytest.mark.parametrize("c", [12.0, 1e2, 1e5, 1e8])  # all over-damped: c > 2 w
def test_hip_oscillator_heavily_damped_is_finite_and_exact(c):
    """Over-damped, e^{−cτ/2} cosh βτ overflows into inf · 0 for a large damping
    c (the fuzz suite found NaN with C_h = 1e6); the closed form written with
    the slow root stays exact: against cosh/sinh at 50 digits (mpmath)."""
    import mpmath

    mpmath.mp.dps = 50
    w2, psi0, dpsi0 = 25.0, 0.3, -2.0
    for tau in (1e-6, 1e-3, 0.05, 0.3):
        b = mpmath.sqrt(mpmath.mpf(c) ** 2 / 4 - w2)
        e = mpmath.exp(-mpmath.mpf(c) * tau / 2)
        C, S = mpmath.cosh(b * tau), mpmath.sinh(b * tau) / b
        psi = e * (psi0 * C + (dpsi0 + c / 2 * psi0) * S)
        dpsi = e * (dpsi0 * C - (w2 * psi0 + c / 2 * dpsi0) * S)
        got = mp._hip_oscillator(tau, psi0, dpsi0, c, w2)
        assert np.all(np.isfinite(got))
        assert got[0] == pytest.approx(float(psi), rel=1e-12, abs=1e-300)
        assert got[1] == pytest.approx(float(dpsi), rel=1e-12, abs=1e-13 * abs(dpsi0))


def test_heavily_damped_apex_map_is_finite():
    """The fuzz suite's reproducer: C_h = 1e6 N m s/rad, an apex at rest. The
    overflow made the flight NaN and the run "fall"; it hops in place and
    returns to the apex, as it does undamped."""
    res = ReturnMap(Monopod(C_h=1e6), "apex")(np.array([0.0, 0.277488, 0.0, 0.0, 0.0, 0.0]))
    assert res.outcome.status == Status.COMPLETED
    assert np.all(np.isfinite(res.x)) and np.all(np.isfinite(res.y))


def test_closed_form_touchdown_is_the_earliest_root():
    """A fast leg swing makes the foot height non-monotone; the event time is
    its first downward zero, as a fine scan of the closed form finds it."""
    model = Monopod(C_h=0.02)
    p = model.pack()
    rng = np.random.default_rng(11)
    checked = 0
    for _ in range(40):
        y0 = model.state(
            x_c=0.0, xd_c=1.0, z_c=rng.uniform(0.23, 0.35), zd_c=rng.uniform(-0.5, 1.5),
            alpha=rng.uniform(-0.5, 0.5), alphad=rng.uniform(-40, 40), phi=0.0,
            phid=rng.uniform(-5, 5), r=p[mp.P_R0], rd=0.0,
        )  # fmt: skip
        if mp._foot_height(0.0, y0, p)[0] <= 0.0:
            continue
        tau = mp.event_time(mp.TOUCHDOWN, y0, p)
        grid = np.linspace(0.0, min(tau, 2.0) * (1 - 1e-9), 20001)
        assert all(mp._foot_height(s, y0, p)[0] > 0.0 for s in grid)
        assert mp._foot_height(tau, y0, p)[0] <= 0.0
        checked += 1
    assert checked >= 20
    # the body end: its clearance z_c − l_b |sin φ| first reaches zero there
    y0 = model.state(x_c=0.0, xd_c=0.0, z_c=0.3, zd_c=0.0, alpha=2.0, alphad=0.0,
                     phi=0.2, phid=15.0, r=p[mp.P_R0], rd=0.0)  # fmt: skip
    tau = mp.event_time(mp.BODY_GROUND, y0, p)
    out = np.empty(10)
    mp.flow(mp.FLIGHT, tau, y0, p, out)
    assert abs(mp.body_clearance(out, p)) < 1e-12
    for s in np.linspace(0.0, tau * (1 - 1e-9), 5001):
        mp.flow(mp.FLIGHT, s, y0, p, out)
        assert mp.body_clearance(out, p) > 0.0
