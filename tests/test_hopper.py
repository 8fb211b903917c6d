"""The 1D hopper of Stivala (2023) §3 and its energy regulator: the equations
against a symbolic derivation, the impact loss (12), conservation in stance,
the uncontrolled run (§3.3.2), the closed-loop energy law (15), the apex
targets (§3.3.3), the variants (20)–(22), false landings and chattering."""

from __future__ import annotations

import math
from functools import partial
from types import SimpleNamespace

import checks
import numpy as np
import pytest
import sympy as sp
from checks import is_zero
from conftest import max_event_difference
from sympy.physics.mechanics import dynamicsymbols

from hopsim import ParameterError, Status, simulate
from hopsim.control import EnergyRegulator, close_loop
from hopsim.mechanics import euler_lagrange, impact_map, lambdify_expr, lambdify_rhs
from hopsim.models import hopper1d as H
from hopsim.models.hopper1d import DQ, DZB, FLIGHT, STANCE, ZB, Hopper1D, Q

# parameter symbols in the order of the flat array p = model.pack()
PARAMS = sp.symbols("m0 m1 m2 K_r C_q r0 l g")
m0, m1, m2, K_r, C_q, r0, ell, g = PARAMS
f = sp.Symbol("f")
TARGETS = (0.35, 0.35, 0.30, 0.40)  # S §3.3.3: two jumps at 0.35 m, one at 0.30 m, then 0.40 m
RTOL = 1e-12


assert_close = partial(checks.assert_close, rtol=RTOL)


def random_states(rng, n=40):
    return np.column_stack(
        [
            rng.uniform(0.15, 0.5, n),
            rng.uniform(-3.0, 3.0, n),
            rng.uniform(-0.05, 0.02, n),
            rng.uniform(-3.0, 3.0, n),
        ]
    )


def apex_heights(tr):
    """(z_c, z_des) at every apex; z_des is the target of the jump that ended there."""
    loop = tr.model
    flight = np.array([FLIGHT])
    return [
        (
            float(loop.observables(e.y_before[None], flight, z=e.z_before[None])["z_c"][0]),
            tr.event_value(e, "z_des", after=False),
        )
        for e in tr.events_of("apex")
    ]


def one_per_time(tr):
    keep = np.r_[True, np.diff(tr.t) > 0]  # events repeat their time (before/after)
    return keep


# --------------------------------------------------------------------------- symbolic


@pytest.fixture(scope="module")
def lagrange():
    """Three point masses: m0 at z_b, m1 at z_b − l/2, m2 at z_b − q − 3l/2
    (eq. (6)); the foot at z_b − q − 2l (eq. (7)); the spring on r = z_c − z_f;
    the damper and the actuator on q."""
    zb_t, q_t = dynamicsymbols("z_b q")
    heights = [zb_t, zb_t - ell / 2, zb_t - q_t - 3 * ell / 2]
    masses = [m0, m1, m2]
    m = m0 + m1 + m2
    z_c = sum(mi * zi for mi, zi in zip(masses, heights, strict=True)) / m
    z_f = zb_t - q_t - 2 * ell
    r = z_c - z_f
    t = dynamicsymbols._t
    T = sum(mi * zi.diff(t) ** 2 / 2 for mi, zi in zip(masses, heights, strict=True))
    V = m * g * z_c + K_r * (r - r0) ** 2 / 2
    form = euler_lagrange([zb_t, q_t], T, V, Q=[0, f - C_q * q_t.diff(t)])
    (zb, q), (zbd, qd) = form.q, form.qd
    plain = {zb_t.diff(t): zbd, q_t.diff(t): qd, zb_t: zb, q_t: q}
    return SimpleNamespace(
        form=form,
        zb=zb,
        q=q,
        zbd=zbd,
        qd=qd,
        z_c=z_c.subs(plain),
        z_f=z_f.subs(plain),
        r=r.subs(plain),
        E=(T + V).subs(plain),
        m=m,
    )


def test_flight_equations_from_the_lagrangian(lagrange):
    """The flight mass matrix is [[m, −m2], [−m2, m2]] and the second row has
    −m2 g: eq. (5) as printed (+m2, +m2 g) contradicts eq. (6)–(7) and (9)–(10)
    (erratum, see hopsim.models.hopper1d). J_rq = ∂r/∂q (eq. (8)) and (6)."""
    L = lagrange
    m = L.m
    assert is_zero(L.form.mass_matrix - sp.Matrix([[m, -m2], [-m2, m2]]))
    J_rq = (m0 + m1) / m
    assert is_zero(sp.diff(L.r, L.q) - J_rq) and is_zero(sp.diff(L.r, L.zb))
    assert is_zero(L.z_c - (L.zb - (ell * m1 / 2 + (3 * ell / 2 + L.q) * m2) / m))
    F_el = J_rq * K_r * (L.r - r0)
    assert is_zero(L.form.forcing - sp.Matrix([-m * g, m2 * g - F_el - C_q * L.qd + f]))
    rhs = lambdify_rhs(L.form, (*PARAMS, f))
    p = Hopper1D(m1=0.1, C_q=7.0).pack()
    dy = np.empty(4)
    for y in random_states(np.random.default_rng(0)):
        for u in (0.0, 3.7):
            H.dynamics(FLIGHT, 0.0, y, p, (u,), dy)
            acc = rhs(y[[ZB, Q]], y[[DZB, DQ]], [*p, u])
            assert_close(dy, [y[DZB], acc[0], y[DQ], acc[1]])


def test_stance_equation_and_ground_force(lagrange):
    """With the foot held on the ground (z_f = 0, so z_b = q + 2l) the
    Lagrangian gives eq. (9) with C_q = 0, and the constraint force of the
    flight equations under z̈_f = 0 is eq. (10), N_z = m2 g − F_el + f."""
    L = lagrange
    m = L.m
    J_rq = (m0 + m1) / m
    F_el = J_rq * K_r * (L.r - r0)
    # reduced: z_b = q + 2l, shank at rest
    on_ground = {L.zb: L.q + 2 * ell, L.zbd: L.qd}
    T_s = (m0 + m1) * L.qd**2 / 2
    V_s = (m * g * L.z_c + K_r * (L.r - r0) ** 2 / 2).subs(on_ground)
    stance = euler_lagrange([L.q], T_s, V_s, Q=[f], qd=[L.qd])
    eq9 = ((f - (m0 + m1) * g - F_el) / (m0 + m1)).subs(on_ground)
    assert is_zero(stance.accelerations()[0] - eq9)
    # full coordinates with the contact force N_z on the foot (∂z_f/∂(z_b, q) = (1, −1))
    a_zb, a_q, N = sp.symbols("a_zb a_q N")
    M, F = L.form.mass_matrix, L.form.forcing.subs(C_q, 0)
    sol = sp.solve(
        [*(M * sp.Matrix([a_zb, a_q]) - F - sp.Matrix([N, -N])), a_zb - a_q], [a_zb, a_q, N]
    )
    assert is_zero(sol[N] - (m2 * g - F_el + f))
    N_num = lambdify_expr(sp.Matrix([sol[N]]), L.form, (*PARAMS, f))
    p = Hopper1D(m1=0.1).pack()
    dy = np.empty(4)
    for y in random_states(np.random.default_rng(1)):
        y[ZB] = y[Q] + 2 * p[H.P_L]  # foot on the ground, at rest
        y[DZB] = y[DQ]
        H.dynamics(STANCE, 0.0, y, p, (2.5,), dy)
        qdd = float(eq9.subs(dict(zip((*PARAMS, f, L.q), (*p, 2.5, y[Q]), strict=True))))
        assert_close(dy, [y[DQ], qdd, y[DQ], qdd])
        N_ref = N_num(y[[ZB, Q]], y[[DZB, DQ]], [*p, 2.5]).ravel()[0]
        assert_close(H.ground_force(y, p, 2.5), N_ref)
        assert_close(H.actuated_guard(H.LIFTOFF, 0.0, y, p, (2.5,)), N_ref)


def test_energy_and_its_rate(lagrange):
    """E_total = T + m g z_c + ½K_r(r − r0)²; along the vector field
    Ė = f q̇ − C_q q̇² in flight and Ė = f q̇ in stance (eq. (14), no damping)."""
    L = lagrange
    ys = (L.zb, L.zbd, L.q, L.qd)
    E_num = sp.lambdify([ys, PARAMS], L.E, modules="numpy")
    grad = sp.lambdify([ys, PARAMS], sp.Matrix([L.E]).jacobian(ys), modules="numpy")
    model = Hopper1D(m1=0.1)
    p = model.pack()
    dy = np.empty(4)
    for y in random_states(np.random.default_rng(2)):
        for mode in (FLIGHT, STANCE):
            u = 1.9
            if mode == STANCE:
                y = y.copy()
                y[ZB], y[DZB] = y[Q] + 2 * p[H.P_L], y[DQ]
            obs = model.observables(y[None], np.array([mode]), np.array([[u]]))
            assert_close(obs["E_total"][0], E_num(y, p))
            H.dynamics(mode, 0.0, y, p, (u,), dy)
            rate = float(np.asarray(grad(y, p), float).ravel() @ dy)
            expected = u * y[DQ] - (p[H.P_CQ] * y[DQ] ** 2 if mode == FLIGHT else 0.0)
            assert abs(rate - expected) <= 1e-11 * (1.0 + abs(expected))


def test_touchdown_reset_is_the_impact_map_and_loses_eq_12(lagrange):
    """Eq. (11) is the plastic impact of the foot (J = ∂z_f/∂(z_b, q) = (1, −1)):
    ż_f⁺ = 0, ż_b unchanged; the energy lost is ½ m2 (q̇⁻ − ż_b⁻)² (eq. (12))."""
    L = lagrange
    jac = sp.Matrix([[sp.diff(L.z_f, L.zb), sp.diff(L.z_f, L.q)]])
    impact = impact_map(L.form.mass_matrix, jac, L.form.q, PARAMS)
    model = Hopper1D()
    p = model.pack()
    out = np.empty(4)
    for y in random_states(np.random.default_rng(3)):
        H.reset(H.TOUCHDOWN, 0.0, y, p, out)
        qd_plus, _ = impact(y[[ZB, Q]], y[[DZB, DQ]], p)
        assert_close(out[[DZB, DQ]], qd_plus)
        assert out[DQ] == y[DZB] and out[DZB] == y[DZB] and out[ZB] == y[ZB] and out[Q] == y[Q]
        E = model.observables(np.array([y, out]), np.array([FLIGHT, STANCE]))["E_total"]
        assert_close(E[0] - E[1], H.impact_loss(y, p))
        assert_close(H.impact_loss(y, p), 0.5 * p[H.P_M2] * (y[DQ] - y[DZB]) ** 2)


def test_desired_energy_eq_16():
    """Eq. (16)–(18) from the lift-off state: foot on the ground with N_z = 0
    (eq. (10), f = 0), ż_b = q̇ = v, the COM rising ballistically to z_des with
    ż_c = J_rq v; the energy at lift-off is E_des."""
    model = Hopper1D(m1=0.2)
    p = model.pack()
    m0_, m1_, m2_, K, r0_, l_, g_ = (p[i] for i in (0, 1, 2, 3, 5, 6, 7))
    m = m0_ + m1_ + m2_
    J_rq = (m0_ + m1_) / m
    for z_des in (0.3, 0.35, 0.4):
        r_lo = r0_ + m2_ * g_ / (J_rq * K)  # N_z = 0
        q_lo = (r_lo - 2 * l_ + (0.5 * l_ * m1_ + 1.5 * l_ * m2_) / m) / J_rq
        y = np.array([q_lo + 2 * l_, 0.0, q_lo, 0.0])
        z_c = model.observables(y[None], np.array([STANCE]))["z_c"][0]
        v = math.sqrt(2 * g_ * (z_des - z_c)) / J_rq
        y[DZB] = y[DQ] = v
        assert abs(H.ground_force(y, p, 0.0)) < 1e-12
        E_lo = model.observables(y[None], np.array([STANCE]))["E_total"][0]
        assert_close(model.desired_energy(z_des), E_lo)


# --------------------------------------------------------------------------- uncontrolled


@pytest.fixture(scope="module")
def damped():
    """S §3.3.2: released at rest with z_b = 0.34 m, q = 0, no input."""
    model = Hopper1D()
    return simulate(model, model.state(), t_end=20.0, dt_sample=1e-3)


def test_damped_energy_decreases_monotonically(damped):
    """S Fig. 4: the energy only decreases (impacts, flight damper), with every
    touchdown loss given by eq. (12), and stays constant in each stance."""
    tr = damped
    assert tr.outcome.status == Status.COMPLETED
    p = tr.model.pack()
    E = tr.observables["E_total"]
    assert np.all(np.diff(E) <= 1e-9 * E[0])
    for e in tr.events_of("touchdown"):
        E_b, E_a = tr.model.observables(np.array([e.y_before, e.y_after]),
                                        np.array([FLIGHT, STANCE]))["E_total"]  # fmt: skip
        assert abs((E_b - E_a) - H.impact_loss(e.y_before, p)) < 1e-12
    stance = tr.mode == STANCE
    for a, b in tr.phase_intervals("stance"):
        inside = stance & (tr.t >= a) & (tr.t <= b)
        assert np.ptp(E[inside]) <= 1e-9 * E[0]
    heights = [tr.model.observables(e.y_before[None], np.array([FLIGHT]))["z_c"][0]
               for e in tr.events_of("apex")]  # fmt: skip
    assert np.all(np.diff(heights) < 0)


def test_damped_ends_in_stance_with_a_residual_oscillation(damped):
    """S §3.3.2: the bounces stop, the hopper stays in stance for good and q
    keeps oscillating (no damping in stance) at constant energy. The exact
    model would go on with ever smaller hops; the run resolves them down to its
    step length, so the last stance's ground force may dip a little below 0."""
    tr = damped
    last_lo = tr.events_of("liftoff")[-1].t
    assert len(tr.events_of("liftoff")) > 20 and last_lo < 17.0
    tail = tr.t > last_lo + 0.1
    assert np.all(tr.mode[tail] == STANCE)
    q = tr.x("q")[tail]
    assert np.ptp(q) > 5e-3  # the residual oscillation: ~1 cm peak to peak
    assert np.ptp(tr.observables["E_total"][tail]) < 1e-9
    assert tr.observables["N_z"][tail].min() > -0.02 * tr.model.params.m2 * tr.model.params.g


# --------------------------------------------------------------------------- closed loop


def regulated(variant="saturated", targets=TARGETS, beta=0.0, gamma_E=100.0):
    model = Hopper1D()
    ctrl = EnergyRegulator.for_plant(model, gamma_E, targets, variant=variant, beta=beta)
    return close_loop(model, ctrl)


def run_loop(loop, backend="compiled", t_end=3.0, dt_sample=1e-4):
    y0 = loop.state(**loop.plant.default_state())
    return simulate(loop, y0, t_end=t_end, dt_sample=dt_sample, backend=backend)


@pytest.fixture(scope="module")
def saturated():
    return run_loop(regulated())


def test_apex_heights_reach_their_targets(saturated):
    """S §3.3.3, Fig. 9: within 1 % of every target after the transient. The
    thesis itself misses the third jump (target 0.30 m: the saturated law could
    not dissipate enough in the stance before); ours is high there too."""
    tr = saturated
    assert tr.outcome.status == Status.COMPLETED
    rows = apex_heights(tr)
    assert len(rows) == 7
    assert [z for _, z in rows] == [0.35, 0.35, 0.30, 0.40, 0.40, 0.40, 0.40]
    rel = np.array([z / target - 1.0 for z, target in rows])
    print("apex heights", [round(z, 5) for z, _ in rows], "relative errors", rel)
    assert np.all(np.abs(rel) < 1e-2)
    assert rel[2] > 1e-3  # the jump the thesis misses: too high (too little dissipated)
    assert np.all(np.abs(rel[4:]) < 1e-4)  # converged


def test_saturated_never_pulls(saturated):
    """Eq. (20)–(21): f ≥ 0, so N_z ≥ 0 in stance; f = 0 in flight; the energy
    set point changes at the apexes only, in flight (S Fig. 10)."""
    tr = saturated
    f_, N = tr.observables["f"], tr.observables["N_z"]
    assert f_.min() == 0.0 and f_.max() > 10.0
    assert np.all(f_[tr.mode == FLIGHT] == 0.0)
    assert N[tr.mode == STANCE].min() > -1e-9
    jumps = np.flatnonzero(np.diff(tr.x("E_des")) != 0)
    apex_t = [e.t for e in tr.events_of("apex")]
    assert all(np.isclose(tr.t[j], apex_t).any() and tr.mode[j] == FLIGHT for j in jumps)


def test_closed_loop_energy_law_15(saturated):
    """Eq. (15): Ė = −γ_E q̇² (E − E_des) along the trajectory where the law is
    not saturated; where it is (f = 0), Ė = 0. Checked on the plain law (13) in
    its first stance too (E above E_des there, so no false landing)."""
    plain = run_loop(regulated("plain", targets=(0.30,)), t_end=0.3, dt_sample=1e-5)
    assert len(plain.events_of("liftoff")) == 1
    runs = {"saturated": saturated, "plain": plain}
    for name, tr in runs.items():
        if name == "saturated":  # re-run finely over the first four stances
            tr = run_loop(tr.model, t_end=1.35, dt_sample=1e-5)
        keep = one_per_time(tr)
        t, mode = tr.t[keep], tr.mode[keep]
        obs = {k: v[keep] for k, v in tr.observables.items()}
        E, qd = obs["E_total"], tr.x("qd")[keep]
        E_des = tr.x("E_des")[keep]
        dE = np.gradient(E, t)
        stance = mode == STANCE
        inner = stance & np.roll(stance, 1) & np.roll(stance, -1)
        law = -100.0 * qd**2 * (E - E_des)
        active = inner & (obs["f"] > 0.0) if name == "saturated" else inner
        scale = np.max(np.abs(law[active]))
        assert scale > 1.0
        assert np.max(np.abs(dE[active] - law[active])) < 2e-3 * scale, name
        if name == "saturated":
            idle = inner & (obs["f"] == 0.0)
            idle &= np.roll(idle, 1) & np.roll(idle, -1)
            assert np.max(np.abs(dE[idle])) < 2e-3 * scale


def test_force_margin_keeps_the_ground_force(saturated):
    """Eq. (22) with β = 0.5: the leg may pull, but N_z stays at least
    (1 − β)(m2 g − F_el); β = 0 is the saturated law (eq. (20))."""
    beta = 0.5
    tr = run_loop(regulated("force-margin", beta=beta))
    assert tr.outcome.status == Status.COMPLETED
    obs, stance = tr.observables, tr.mode == STANCE
    pr = tr.model.params
    margin = (1.0 - beta) * (pr.m2 * pr.g - obs["F_el"])
    assert obs["f"][stance].min() < -1.0  # it does pull
    assert np.all(obs["N_z"][stance] >= margin[stance] - 1e-9)
    rows = apex_heights(tr)
    assert all(abs(z / target - 1.0) < 1e-2 for z, target in rows)
    same = run_loop(regulated("force-margin", beta=0.0))
    assert max_event_difference(same, saturated) == (0.0, 0.0)


@pytest.mark.parametrize("backend", ["compiled", "reference"])
def test_unsaturated_law_chatters(backend):
    """S §3.2: with the plain law (13) and a higher next target, the controller
    pulls (q̇ < 0, E < E_des) as the foot lands; N_z⁺ < 0 (eq. (19)) is a false
    landing and the run ends as chattering, at the first touchdown."""
    tr = run_loop(regulated("plain"), backend=backend, t_end=1.0, dt_sample=1e-3)
    assert tr.outcome.status == Status.CHATTERING
    assert "false landing" in tr.outcome.reason and "eq. (19)" in tr.outcome.reason
    (td,) = tr.events
    assert td.guard == "touchdown"
    u = tr.model.inputs(td.y_after[None], np.array([STANCE]), z=td.z_after[None])[0, 0]
    assert u < 0.0 and H.ground_force(td.y_after, tr.model.pack(), u) < 0.0


@pytest.mark.parametrize("backend", ["compiled", "reference"])
def test_foot_pushed_back_after_liftoff_is_chattering(backend):
    """A flight that starts with the foot on the ground while the damper pushes
    it down (trunk and foot falling together, q̇ < 0) cannot leave stance:
    reported as chattering, not as a foot sinking through the ground."""
    model = Hopper1D()
    y0 = model.state(z_b=0.24, zd_b=-0.5, q=0.0, qd=-0.5)
    tr = simulate(model, y0, t_end=1.0, backend=backend)
    assert tr.outcome.status == Status.CHATTERING
    assert "cannot leave stance" in tr.outcome.reason


@pytest.mark.parametrize("kind", ["damped", "controlled"])
def test_backends_agree(kind, saturated, damped):
    """Compiled and reference engines: same events, times within 1e-9 s."""
    if kind == "damped":
        model = damped.model
        runs = [simulate(model, model.state(), t_end=2.0, dt_sample=0.0, backend=b)
                for b in ("compiled", "reference")]  # fmt: skip
    else:
        runs = [run_loop(saturated.model, b, t_end=2.0, dt_sample=0.0)
                for b in ("compiled", "reference")]  # fmt: skip
    a, b = runs
    assert [e.guard for e in a.events] == [e.guard for e in b.events]
    assert len(a.events_of("apex")) >= 4
    dt, dy = max_event_difference(a, b)
    assert dt < 1e-9 and dy < 1e-7


def test_scenarios_list_apex_heights_against_targets(scenario_report):
    s = scenario_report("hopper-controlled").summary
    assert s["outcome"]["status"] == "completed" and s["outcome_as_thesis"]
    rows = s["apex_targets"]
    assert [r["z_des"] for r in rows] == [0.35, 0.35, 0.30, 0.40, 0.40, 0.40, 0.40]
    assert all(abs(r["rel_error"]) < 1e-2 for r in rows)
    assert all(c["rel_diff"] < 1e-2 for c in s["comparison"])
    assert s["per_step"][0]["work"] > 0.0 and s["controller"]["variant"] == "saturated"
    d = scenario_report("hopper-damped").summary
    assert d["outcome"]["status"] == "completed"
    assert d["comparison"][0]["rel_diff"] < 5e-3  # eq. (12) at the first touchdown


# --------------------------------------------------------------------------- bad input


def test_bad_input():
    with pytest.raises(ParameterError, match="m2"):
        Hopper1D(m2=0.0)
    with pytest.raises(ParameterError, match="below the ground"):
        model = Hopper1D()
        simulate(model, model.state(z_b=0.2))
    with pytest.raises(ParameterError, match="foot must be on the ground"):
        model = Hopper1D()
        simulate(model, model.state(z_b=0.3), phase="stance")
    model = Hopper1D()
    with pytest.raises(ParameterError, match="beta"):
        EnergyRegulator.for_plant(model, 100.0, TARGETS, variant="force-margin", beta=1.0)
    with pytest.raises(ParameterError, match="variant"):
        EnergyRegulator.for_plant(model, 100.0, TARGETS, variant="clamped")
    with pytest.raises(ParameterError, match="apex target"):
        EnergyRegulator(100.0, [], [])
