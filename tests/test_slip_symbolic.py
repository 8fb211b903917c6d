"""Independent symbolic re-derivation of the SLIP-family equations (S §4) and a
numeric comparison with the hand-written functions of hopsim.models.slip.

Stance: Lagrangian of the body-SLIP in polar coordinates (α, r) about the fixed
foot (S eq. (49); with J_c = 0 and no preload eq. (24)/(31)); the COM is at
x_c = x_f − r sin α, z_c = r cos α (CONVENTIONS.md). Touchdown: impact map of a
foot that becomes a pivot (hopsim.mechanics.impact) against S eq. (51)–(52) and
(26) (r⁺ printed for ṙ⁺, CONVENTIONS.md errata). Lift-off: eq. (25) and (32)/(50)
corrected to ṙ⁺ = 0.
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
from sympy.physics.mechanics import dynamicsymbols

from hopsim.mechanics import (
    contact_jacobian,
    euler_lagrange,
    impact_map,
    lambdify_expr,
    lambdify_rhs,
    projection_impact_map,
)
from hopsim.models.slip import SLIP, BodySLIP, PitchingSLIP, touchdown_loss
from hopsim.models.slip import equations as slip

# parameter symbols in the order of the flat array p = model.pack()
PARAMS = sp.symbols("m K_r r0 g J_c preload fixed_angle alpha_TD")
m, K_r, r0, g, J_c, pre, fixed, alpha_TD = PARAMS
f, tau = sp.symbols("f tau")  # actuation along the leg and on the leg (S eq. (36))
x_f = sp.Symbol("x_f")  # foot position in stance

MODELS = {
    "slip": SLIP(),
    "pitching-slip": PitchingSLIP(),
    "body-slip": BodySLIP(),
    "body-slip-Jc0.01": BodySLIP(J_c=0.01),
}
N_STATES = 50
RTOL = 1e-12


assert_close = partial(checks.assert_close, rtol=RTOL)


def test_flat_layout():
    layout = (
        slip.P_M,
        slip.P_KR,
        slip.P_R0,
        slip.P_G,
        slip.P_JC,
        slip.P_PRELOAD,
        slip.P_FIXED,
        slip.P_ALPHA_TD,
    )
    assert layout == tuple(range(8))
    assert slip.STATE_NAMES == ("x_c", "xd_c", "z_c", "zd_c", "alpha", "alphad", "r", "rd")
    assert (slip.TOUCHDOWN, slip.LIFTOFF, slip.CONTACT_LOST) == (0, 3, 7)
    assert len(MODELS["body-slip"].pack()) == len(PARAMS)


# ------------------------------------------------------------------ stance derivation


@pytest.fixture(scope="module")
def stance():
    """Body-SLIP stance from T = ½m(ṙ² + r²α̇²) + ½J_c α̇² and
    V = m g r cos α + ½K_r(r − r0 − preload·m g/K_r)², Q = (τ, f)."""
    al_t, r_t = dynamicsymbols("alpha r")
    T = m * (r_t.diff() ** 2 + r_t**2 * al_t.diff() ** 2) / 2 + J_c * al_t.diff() ** 2 / 2
    V = m * g * r_t * sp.cos(al_t) + K_r * (r_t - r0 - pre * m * g / K_r) ** 2 / 2
    form = euler_lagrange([al_t, r_t], T, V, Q=[tau, f])
    (al, r), (dal, dr) = form.q, form.qd
    plain = {al_t.diff(): dal, r_t.diff(): dr, al_t: al, r_t: r}
    acc_forced = form.accelerations()
    acc = acc_forced.subs({f: 0, tau: 0})
    free = euler_lagrange([al_t, r_t], T, V)  # the models have no actuation yet
    xc, zc = x_f - r * sp.sin(al), r * sp.cos(al)
    com = [form.time_derivative(e, order=k, accelerations=acc) for e in (xc, zc) for k in (1, 2)]
    dxc, ddxc, dzc, ddzc = com
    return SimpleNamespace(
        form=form,
        al=al,
        r=r,
        dal=dal,
        dr=dr,
        T=T.subs(plain),
        V=V.subs(plain),
        acc=acc,
        acc_forced=acc_forced,
        xc=xc,
        zc=zc,
        dxc=dxc,
        ddxc=ddxc,
        dzc=dzc,
        ddzc=ddzc,
        rhs=lambdify_rhs(free, PARAMS),
        kinematics=lambdify_expr(sp.Matrix([dxc, ddxc, dzc, ddzc]), free, PARAMS),
        com_velocity=lambdify_expr(sp.Matrix([dxc, dzc]), free, PARAMS),
    )


def stance_states(rng, p, n=N_STATES, r_range=(0.3, 1.0), extending=False):
    """Random stance states with the COM slots from the kinematics about a foot x_f."""
    r0v = p[slip.P_R0]
    Y = np.empty((n, 8))
    for i in range(n):
        al, dal = rng.uniform(-1.2, 1.2), rng.uniform(-40.0, 40.0)
        r, dr = r0v * rng.uniform(*r_range), rng.uniform(0.0 if extending else -3.0, 3.0)
        xf = rng.uniform(-2.0, 2.0)
        s, c = math.sin(al), math.cos(al)
        Y[i] = [xf - r * s, -dr * s - r * dal * c, r * c, dr * c - r * dal * s, al, dal, r, dr]
    return Y


def test_stance_equations_are_the_thesis_equations(stance):
    """The Lagrangian gives S eq. (49) (preload 1), and with J_c = 0, no preload,
    eq. (24)/(31) and, with the actuation, eq. (36)."""
    al, r, dal, dr = stance.al, stance.r, stance.dal, stance.dr
    eq49 = sp.Matrix(
        [
            -2 * m * r * dr / (J_c + m * r**2) * dal
            + m * g * r * sp.sin(al) / (J_c + m * r**2)
            + tau / (J_c + m * r**2),
            r * dal**2 + g * (1 - sp.cos(al)) - K_r / m * (r - r0) + f / m,
        ]
    )
    assert is_zero(stance.acc_forced.subs(pre, 1) - eq49)
    eq36 = sp.Matrix(
        [
            -2 * dr / r * dal + g / r * sp.sin(al) + tau / (m * r**2),
            r * dal**2 - g * sp.cos(al) - K_r / m * (r - r0) + f / m,
        ]
    )
    assert is_zero(stance.acc_forced.subs({pre: 0, J_c: 0}) - eq36)
    assert is_zero(stance.form.mass_matrix - sp.diag(J_c + m * r**2, m))


def test_com_kinematics_symbolic(stance):
    """d/dt and d²/dt² of x_c = x_f − r sin α, z_c = r cos α in closed form."""
    al, r, dal, dr = stance.al, stance.r, stance.dal, stance.dr
    ddal, ddr = sp.symbols("ddal ddr")
    s, c = sp.sin(al), sp.cos(al)
    on = {ddal: stance.acc[0], ddr: stance.acc[1]}
    assert is_zero(stance.dxc - (-dr * s - r * dal * c))
    assert is_zero(stance.dzc - (dr * c - r * dal * s))
    xdd = -ddr * s - 2 * dr * dal * c - r * ddal * c + r * dal**2 * s
    zdd = ddr * c - 2 * dr * dal * s - r * ddal * s - r * dal**2 * c
    assert is_zero(stance.ddxc - xdd.subs(on))
    assert is_zero(stance.ddzc - zdd.subs(on))


@pytest.mark.parametrize("name", MODELS)
def test_stance_accelerations(stance, name):
    p = MODELS[name].pack()
    for y in stance_states(np.random.default_rng(1), p):
        q, qd = y[[slip.AL, slip.R]], y[[slip.DAL, slip.DR]]
        ddal, ddr = slip.stance_accelerations(y, p)[:2]  # (α̈, r̈) lead the tuple
        assert_close([ddal, ddr], stance.rhs(q, qd, p))


@pytest.mark.parametrize("name", MODELS)
def test_stance_vector_field(stance, name):
    """All eight slots of the stance vector field, and the normal-force guard."""
    p = MODELS[name].pack()
    dy = np.empty(8)
    for y in stance_states(np.random.default_rng(2), p):
        q, qd = y[[slip.AL, slip.R]], y[[slip.DAL, slip.DR]]
        acc = stance.rhs(q, qd, p)
        dxc, ddxc, dzc, ddzc = stance.kinematics(q, qd, p).ravel()
        slip.vector_field(slip.STANCE, 0.0, y, p, dy)
        assert_close(dy, [dxc, ddxc, dzc, ddzc, qd[0], acc[0], qd[1], acc[1]])
        F_N = slip.guard(slip.CONTACT_LOST, 0.0, y, p)
        assert_close(F_N, p[slip.P_M] * (ddzc + p[slip.P_G]))


@pytest.mark.parametrize("name", MODELS)
def test_stance_observables(stance, name):
    """Foot, ground forces F = m(ẍ_c, z̈_c + g), angular momentum about the foot
    and the total energy of `observables` against the Lagrangian quantities."""
    model = MODELS[name]
    p = model.pack()
    form = stance.form
    energy = lambdify_expr(stance.T + stance.V, form, PARAMS)
    # angular momentum about the foot from its definition: J_c α̇ + m (Δx ż − Δz ẋ)
    l_f = J_c * stance.dal + m * ((stance.xc - x_f) * stance.dzc - stance.zc * stance.dxc)
    assert is_zero(l_f - (J_c + m * stance.r**2) * stance.dal)
    # S eq. (40) with the leg inertia: dl_f/dt = m g r sin α + τ
    l_dot = form.time_derivative(l_f, accelerations=stance.acc_forced)
    assert is_zero(l_dot - (m * g * stance.r * sp.sin(stance.al) + tau))
    l_f_num = lambdify_expr(l_f, form, PARAMS)
    Y = stance_states(np.random.default_rng(3), p)
    obs = model.observables(Y, np.full(len(Y), slip.STANCE))
    m_, g_ = p[slip.P_M], p[slip.P_G]
    for i, y in enumerate(Y):
        q, qd = y[[slip.AL, slip.R]], y[[slip.DAL, slip.DR]]
        _, ddxc, _, ddzc = stance.kinematics(q, qd, p).ravel()
        x_foot = y[slip.XC] + y[slip.R] * math.sin(y[slip.AL])
        assert_close(obs["x_foot"][i], x_foot)
        assert abs(obs["z_foot"][i]) < 1e-15
        assert_close([obs["F_x"][i], obs["F_z"][i]], [m_ * ddxc, m_ * (ddzc + g_)])
        assert_close(obs["E_total"][i], energy(q, qd, p))
        assert_close(obs["l_f"][i], l_f_num(q, qd, p))


def test_stance_energy_conserved_symbolically(stance):
    """dE/dt = 0 along the passive stance flow, = α̇ τ + ṙ f with actuation (S eq. (38))."""
    E = stance.T + stance.V
    assert is_zero(stance.form.time_derivative(E, accelerations=stance.acc))
    dE = stance.form.time_derivative(E, accelerations=stance.acc_forced)
    assert is_zero(dE - (stance.dal * tau + stance.dr * f))


@pytest.mark.parametrize("name", MODELS)
def test_observable_energy_is_conserved_by_the_vector_field(name):
    """The E_total formula of `observables` in the eight state slots, differentiated
    symbolically and contracted with the model's own stance vector field: 0."""
    model = MODELS[name]
    p = model.pack()
    ys = sp.symbols("x xd z zd a ad r rd")
    _, xd, z, zd, _, ad, r, _ = ys
    E = (
        m * (xd**2 + zd**2) / 2
        + J_c * ad**2 / 2
        + m * g * z
        + K_r * (r - r0 - pre * m * g / K_r) ** 2 / 2
    )
    grad = sp.lambdify([ys, PARAMS], sp.Matrix([E]).jacobian(ys), modules="numpy")
    E_num = sp.lambdify([ys, PARAMS], E, modules="numpy")
    Y = stance_states(np.random.default_rng(4), p)
    obs = model.observables(Y, np.full(len(Y), slip.STANCE))
    dy = np.empty(8)
    for i, y in enumerate(Y):
        slip.vector_field(slip.STANCE, 0.0, y, p, dy)
        terms = np.asarray(grad(y, p), float).ravel() * dy
        assert abs(terms.sum()) <= 1e-12 * np.abs(terms).sum()
        assert_close(obs["E_total"][i], E_num(y, p))


# ------------------------------------------------------------------ touchdown


@pytest.fixture(scope="module")
def touchdown():
    """Impact maps of the foot becoming a pivot, three ways.

    flight: coordinates (x_c, z_c, α) with r = r0, KE ½m(ẋ² + ż²) + ½J_c α̇²;
        the foot velocity ⊥ to the leg vanishes (the radial part becomes ṙ).
    extended: (x_c, z_c, α, r) with the massless r (singular M); both foot
        velocity components vanish.
    projection: the kinetic-metric projection onto the stance velocities
        q = (x_f − r sin α, r cos α, α, r), v = (α̇, ṙ).
    """
    x_t, z_t, al_t, r_t = dynamicsymbols("x z alpha r")
    T_flight = (m * (x_t.diff() ** 2 + z_t.diff() ** 2) + J_c * al_t.diff() ** 2) / 2
    flight = euler_lagrange([x_t, z_t, al_t], T_flight, m * g * z_t)
    ext = euler_lagrange([x_t, z_t, al_t, r_t], T_flight, m * g * z_t)
    x, z, al, r = ext.q
    assert is_zero(ext.mass_matrix - sp.diag(m, m, J_c, 0))
    leg = sp.Matrix([sp.sin(al), -sp.cos(al)])  # unit vector hip → foot
    normal = leg.diff(al)  # ⊥ to the leg, along the foot's swing
    foot_flight = sp.Matrix([x, z]) + r0 * leg
    J_foot = contact_jacobian(foot_flight, flight.q)
    foot_ext = sp.Matrix([x, z]) + r * leg
    stance_q = sp.Matrix([x_f - r * sp.sin(al), r * sp.cos(al), al, r])
    G = stance_q.jacobian([al, r])
    return SimpleNamespace(
        flight=flight,
        ext=ext,
        flight_map=impact_map(flight.mass_matrix, normal.T * J_foot, flight.q, PARAMS),
        radial=sp.lambdify([flight.q, PARAMS], leg.T * J_foot, modules="numpy"),
        ext_map=impact_map(ext.mass_matrix, contact_jacobian(foot_ext, ext.q), ext.q, PARAMS),
        proj_map=projection_impact_map(ext.mass_matrix, G, ext.q, PARAMS),
        T_flight=lambdify_expr(
            T_flight.subs(
                {x_t.diff(): flight.qd[0], z_t.diff(): flight.qd[1], al_t.diff(): flight.qd[2]}
            ),
            flight,
            PARAMS,
        ),
    )


def touchdown_states(rng, model, n=N_STATES, mu_zero=False):
    """Pre-impact flight states: r = r0, ṙ = 0, foot on the ground; some leg angles
    near 0 mod 2π (somersaults) for the models whose leg rotates in flight."""
    p = model.pack()
    r0v = p[slip.P_R0]
    Y = np.empty((n, 8))
    for i in range(n):
        al = rng.uniform(-1.2, 1.2)
        if not p[slip.P_FIXED] and i % 3 == 0:
            al += 2.0 * math.pi * rng.choice([-2, -1, 1, 2])
        dal = 0.0 if p[slip.P_FIXED] else rng.uniform(-50.0, 50.0)
        dx, dz = rng.uniform(-15.0, 15.0), rng.uniform(-5.0, 5.0)
        if mu_zero:  # leg swing matching the COM: no impulse needed (eq. (52) = 0)
            dal = -(math.cos(al) * dx + math.sin(al) * dz) / r0v
        Y[i] = [rng.uniform(-2.0, 2.0), dx, r0v * math.cos(al), dz, al, dal, r0v, 0.0]
    return Y


def closed_form_touchdown(y, p):
    """S eq. (51)–(52) with ṙ⁺ for the printed r⁺ (CONVENTIONS.md)."""
    m_, J, r = p[slip.P_M], p[slip.P_JC], p[slip.P_R0]
    al, dx, dz, dal = y[slip.AL], y[slip.DXC], y[slip.DZC], y[slip.DAL]
    mu = r * dal + math.cos(al) * dx + math.sin(al) * dz
    dxp = dx - J * math.cos(al) / (J + m_ * r**2) * mu
    dzp = dz - J * math.sin(al) / (J + m_ * r**2) * mu
    dalp = dal - m_ * r / (J + m_ * r**2) * mu
    return np.array([dxp, dzp, dalp, -math.sin(al) * dxp + math.cos(al) * dzp])


def eq26(y, p):
    """S eq. (26)/(33) (J_c = 0), with ṙ⁺ for the printed r⁺ of (33)."""
    r, al, dx, dz = p[slip.P_R0], y[slip.AL], y[slip.DXC], y[slip.DZC]
    s, c = math.sin(al), math.cos(al)
    return np.array([dx, dz, -c * dx / r - s * dz / r, -s * dx + c * dz])


RATES = [slip.DXC, slip.DZC, slip.DAL, slip.DR]


@pytest.mark.parametrize("name", MODELS)
def test_touchdown_reset(touchdown, name):
    model = MODELS[name]
    p = model.pack()
    out = np.empty(8)
    for y in touchdown_states(np.random.default_rng(5), model):
        slip.reset(slip.TOUCHDOWN, 0.0, y, p, out)
        # configuration continuous, leg at its rest length
        assert_close(
            out[[slip.XC, slip.ZC, slip.AL, slip.R]], y[[slip.XC, slip.ZC, slip.AL, slip.R]]
        )
        got = out[RATES]
        # (I) in flight coordinates; ṙ⁺ from the radial foot velocity being zero
        q, qd = y[[slip.XC, slip.ZC, slip.AL]], y[[slip.DXC, slip.DZC, slip.DAL]]
        qd_plus, _ = touchdown.flight_map(q, qd, p)
        dr_plus = -(np.asarray(touchdown.radial(q, p), float) @ qd_plus)[0]
        assert_close(got, [*qd_plus, dr_plus])
        # (I) in extended coordinates, singular M
        q4, qd4 = y[[slip.XC, slip.ZC, slip.AL, slip.R]], y[RATES]
        assert_close(got, touchdown.ext_map(q4, qd4, p)[0])
        # (II) projection onto the stance velocities
        qd_proj, v = touchdown.proj_map(q4, qd4, p)
        assert_close(got, qd_proj)
        assert_close(v, got[[2, 3]])
        # closed forms
        assert_close(got, closed_form_touchdown(y, p))
        if p[slip.P_JC] == 0.0:
            assert_close(got, eq26(y, p))


@pytest.mark.parametrize("name", MODELS)
def test_touchdown_momentum_and_energy(touchdown, name):
    """Angular momentum about the foot is conserved; the kinetic energy lost is
    m J_c μ² / (2 (J_c + m r0²)) (= touchdown_loss, = 0 for μ = 0 or J_c = 0)."""
    model = MODELS[name]
    p = model.pack()
    m_, J, r = p[slip.P_M], p[slip.P_JC], p[slip.P_R0]
    out = np.empty(8)
    for mu_zero in (False, True):
        Y = touchdown_states(np.random.default_rng(6), model, mu_zero=mu_zero)
        Yp = np.empty_like(Y)
        for i, y in enumerate(Y):
            slip.reset(slip.TOUCHDOWN, 0.0, y, p, out)
            Yp[i] = out
        obs_m = model.observables(Y, np.full(len(Y), slip.FLIGHT))
        obs_p = model.observables(Yp, np.full(len(Y), slip.STANCE))
        for i, (y, yp) in enumerate(zip(Y, Yp, strict=True)):
            s, c = math.sin(y[slip.AL]), math.cos(y[slip.AL])
            l_minus = J * y[slip.DAL] - m_ * r * (s * y[slip.DZC] + c * y[slip.DXC])
            l_plus = (J + m_ * r**2) * yp[slip.DAL]
            assert_close(l_plus, l_minus)
            assert_close([obs_m["l_f"][i], obs_p["l_f"][i]], [l_minus, l_plus])
            T_minus = touchdown.T_flight(y[[0, 2, 4]], y[[1, 3, 5]], p)
            T_plus_flight = touchdown.T_flight(yp[[0, 2, 4]], yp[[1, 3, 5]], p)
            T_plus_stance = 0.5 * m_ * (yp[slip.DR] ** 2 + r**2 * yp[slip.DAL] ** 2)
            T_plus_stance += 0.5 * J * yp[slip.DAL] ** 2
            assert_close(T_plus_stance, T_plus_flight)
            mu = r * y[slip.DAL] + c * y[slip.DXC] + s * y[slip.DZC]
            expected = m_ * J * mu**2 / (2.0 * (J + m_ * r**2))
            floor = 1e-12 * T_minus
            assert abs((T_minus - T_plus_flight) - expected) <= floor
            assert abs(touchdown_loss(y, p) - expected) <= 1e-12 * max(expected, 1e-300)
            assert abs((obs_m["E_total"][i] - obs_p["E_total"][i]) - expected) <= floor
            if mu_zero or J == 0.0:
                assert abs(T_minus - T_plus_flight) <= floor
                if mu_zero:
                    assert_close(
                        yp[[slip.DXC, slip.DZC, slip.DAL]], y[[slip.DXC, slip.DZC, slip.DAL]]
                    )


# ------------------------------------------------------------------ lift-off


@pytest.mark.parametrize("name", MODELS)
def test_liftoff_reset(stance, name):
    """S eq. (25) (SLIP: leg reset to α_TD at rest) or (32)/(50) with ṙ⁺ = 0;
    COM position and velocity continuous (= the stance kinematics before)."""
    model = MODELS[name]
    p = model.pack()
    Y = stance_states(np.random.default_rng(7), p, r_range=(1.0, 1.0), extending=True)
    out = np.empty(8)
    Yp = np.empty_like(Y)
    for i, y in enumerate(Y):
        slip.reset(slip.LIFTOFF, 0.0, y, p, out)
        Yp[i] = out
        q, qd = y[[slip.AL, slip.R]], y[[slip.DAL, slip.DR]]
        com_v = stance.com_velocity(q, qd, p).ravel()
        assert_close(out[[slip.DXC, slip.DZC]], com_v)
        assert_close(out[[slip.DXC, slip.DZC]], y[[slip.DXC, slip.DZC]])
        assert_close(out[[slip.XC, slip.ZC]], y[[slip.XC, slip.ZC]])
        assert out[slip.R] == p[slip.P_R0] and out[slip.DR] == 0.0
        if p[slip.P_FIXED]:
            assert out[slip.AL] == p[slip.P_ALPHA_TD] and out[slip.DAL] == 0.0
        else:
            assert out[slip.AL] == y[slip.AL] and out[slip.DAL] == y[slip.DAL]
    # no energy changes hands at lift-off (massless foot; J_c = 0 where α̇ is reset)
    E_minus = model.observables(Y, np.full(len(Y), slip.STANCE))["E_total"]
    E_plus = model.observables(Yp, np.full(len(Y), slip.FLIGHT))["E_total"]
    assert_close(E_plus, E_minus)
