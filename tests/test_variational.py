"""Exact return-map Jacobians (variational equations and saltation matrices,
hopsim.analysis.variational) against the central differences of
hopsim.analysis.stability, S §2.3 eq. (4), for the SLIP family of S §4.

First the pieces: ∂f/∂y, ∂g/∂y, ∂R/∂y and ∂flow/∂y0 of
hopsim.models.slip.derivatives against central differences of the njit
functions of hopsim.models.slip.equations and against a sympy derivation (Lagrangian of
the stance, kinetic-metric projection at touchdown, hopsim.mechanics). Then the
return maps: exact and finite-difference Jacobians agree to 1e-6 (max entry
difference relative to max(1, max |J|)) at the gaits of S §4.1.4 and
Tables 12–15, for the apex and the touchdown (TD⁺) sections, and at points that
are not periodic; the exact multipliers are those of the thesis.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
import sympy as sp

from hopsim import SLIP, BodySLIP, ParameterError, PitchingSLIP, simulate
from hopsim.analysis import ReturnMap, find_fixed_point, jacobian
from hopsim.analysis.variational import (
    Derivatives,
    derivatives_of,
    exact_jacobian,
    saltation_matrix,
    stride_sensitivity,
)
from hopsim.mechanics import euler_lagrange
from hopsim.models.slip import derivatives as sd
from hopsim.models.slip import equations as slip

MODELS = {
    "slip": SLIP(),
    "pitching-slip": PitchingSLIP(),
    "body-slip": BodySLIP(),
    "body-slip-Jc0.01": BodySLIP(J_c=0.01),
}
N_STATES = 20
GUARDS = range(len(slip.GUARDS))
RESETS = (slip.TOUCHDOWN, slip.APEX, slip.LIFTOFF, slip.BOTTOM)
PIECE_RTOL = 1e-7  # derivative pieces: rtol with a floor at rtol × the largest entry
SYM_RTOL = 1e-11  # against sympy: both exact up to roundoff
MAP_TOL = 1e-6  # exact vs finite-difference Jacobian of a return map


def assert_close(actual, expected, rtol=PIECE_RTOL):
    actual, expected = np.asarray(actual, float), np.asarray(expected, float)
    scale = max(1.0, float(np.max(np.abs(expected))))
    np.testing.assert_allclose(actual, expected, rtol=rtol, atol=rtol * scale)


def central_difference(fun, y, h_rel=1e-4):
    """∂fun/∂y by the fourth-order central stencil (error ~ h⁴, roundoff ~ ε/h)."""
    cols = []
    for j in range(len(y)):
        h = h_rel * max(1.0, abs(y[j]))
        e = np.zeros(len(y))
        e[j] = h
        cols.append(
            (8.0 * (fun(y + e) - fun(y - e)) - (fun(y + 2 * e) - fun(y - 2 * e))) / (12 * h)
        )
    return np.array(cols).T


def random_states(rng, p, n=N_STATES):
    """Arbitrary states (the formulas hold anywhere, on a guard or not), with
    some angles a few turns away for the somersaulting models."""
    r0 = p[slip.P_R0]
    Y = np.empty((n, 8))
    for i in range(n):
        al = rng.uniform(-1.3, 1.3) + 2.0 * math.pi * rng.integers(-2, 3)
        r = r0 * rng.uniform(0.3, 1.0)
        Y[i] = [rng.uniform(-2, 2), rng.uniform(-15, 15), rng.uniform(0, 0.5), rng.uniform(-5, 5),
                al, rng.uniform(-50, 50), r, rng.uniform(-3, 3)]  # fmt: skip
    return Y


def field_fn(mode, p):
    def f(y):
        dy = np.empty(8)
        slip.vector_field(mode, 0.0, y, p, dy)
        return dy

    return f


def reset_fn(k, p):
    def f(y):
        out = np.empty(8)
        slip.reset(k, 0.0, y, p, out)
        return out

    return f


# ------------------------------------------------------------- pieces vs differences


@pytest.mark.parametrize("name", MODELS)
def test_dfdy_against_differences(name):
    p = MODELS[name].pack()
    for y in random_states(np.random.default_rng(1), p):
        for mode in (slip.FLIGHT, slip.STANCE):
            assert_close(sd.dfdy(mode, 0.0, y, p), central_difference(field_fn(mode, p), y))


@pytest.mark.parametrize("name", MODELS)
def test_dgdy_against_differences(name):
    p = MODELS[name].pack()
    for y in random_states(np.random.default_rng(2), p):
        for k in GUARDS:
            fd = central_difference(lambda v, k=k: np.array([slip.guard(k, 0.0, v, p)]), y)
            assert_close(sd.dgdy(k, 0.0, y, p), fd[0])


@pytest.mark.parametrize("name", MODELS)
def test_dRdy_against_differences(name):
    p = MODELS[name].pack()
    for y in random_states(np.random.default_rng(3), p):
        for k in RESETS:
            assert_close(sd.dRdy(k, 0.0, y, p), central_difference(reset_fn(k, p), y))
        for k in (slip.APEX, slip.BOTTOM):  # observation events: no jump
            assert np.array_equal(sd.dRdy(k, 0.0, y, p), np.eye(8))


@pytest.mark.parametrize("name", MODELS)
def test_dflow_is_the_flight_flow_jacobian(name):
    """Closed-form flight: ∂flow/∂y0 = I + τ A = exp(τ ∂f/∂y) exactly (A² = 0)."""
    p = MODELS[name].pack()
    A = sd.dfdy(slip.FLIGHT, 0.0, np.zeros(8), p)
    assert np.array_equal(A @ A, np.zeros((8, 8)))
    for tau in (0.0, 0.137, 0.9):
        for y in random_states(np.random.default_rng(4), p, n=5):

            def flown(v, tau=tau):
                out = np.empty(8)
                slip.flow(slip.FLIGHT, tau, v, p, out)
                return out

            assert_close(sd.dflow(slip.FLIGHT, tau, y, p), central_difference(flown, y))
            assert np.array_equal(sd.dflow(slip.FLIGHT, tau, y, p), np.eye(8) + tau * A)


# ------------------------------------------------------------- pieces vs sympy

PARAMS = sp.symbols("m K_r r0 g J_c preload fixed_angle alpha_TD")
STATE = sp.symbols("x xd z zd a ad r rd")


@pytest.fixture(scope="module")
def symbolic():
    """The SLIP-family functions re-derived in sympy and differentiated there.

    Stance: Lagrangian T = ½m(ṙ² + r²α̇²) + ½J_c α̇², V = m g r cos α
    + ½K_r(r − r0 − preload·m g/K_r)² (S eq. (49)); the COM slots are the time
    derivatives of x_c = x_f − r sin α, z_c = r cos α along that flow.
    Touchdown: q̇⁺ = G v⁺ with (Gᵀ M G) v⁺ = Gᵀ M q̇⁻, the kinetic-metric
    projection onto the stance velocities (angular momentum about the foot
    conserved), M = diag(m, m, J_c, 0) in (x_c, z_c, α, r), G = ∂(x_f − r sin α,
    r cos α, α, r)/∂(α, r) at r = r0. Lift-off: COM from the stance kinematics,
    r⁺ = r0, ṙ⁺ = 0, the SLIP's leg back at α_TD at rest.
    """
    m, K_r, r0, g, J_c, pre, fixed, alpha_TD = PARAMS
    x, xd, z, zd, a, ad, r, rd = STATE
    y = sp.Matrix(STATE)
    T = m * (rd**2 + r**2 * ad**2) / 2 + J_c * ad**2 / 2
    V = m * g * r * sp.cos(a) + K_r * (r - r0 - pre * m * g / K_r) ** 2 / 2
    form = euler_lagrange([a, r], T, V, qd=[ad, rd])
    acc = form.mass_matrix.LUsolve(form.forcing)
    xf = sp.Symbol("x_f")
    dxc, ddxc = (form.time_derivative(xf - r * sp.sin(a), order=o, accelerations=acc)
                 for o in (1, 2))  # fmt: skip
    dzc, ddzc = (form.time_derivative(r * sp.cos(a), order=o, accelerations=acc) for o in (1, 2))
    stance = sp.Matrix([dxc, ddxc, dzc, ddzc, ad, acc[0], rd, acc[1]])
    flight = sp.Matrix([xd, 0, zd, -g, ad, 0, 0, 0])
    guards = sp.Matrix([z - r0 * sp.cos(a), m * (ddzc + g)])  # touchdown, contact lost
    # touchdown by projection (independent of the closed form (51)–(52))
    M = sp.diag(m, m, J_c, 0)
    G = sp.Matrix([xf - r * sp.sin(a), r * sp.cos(a), a, r]).jacobian([a, r]).subs(r, r0)
    v_plus = (G.T * M * G).LUsolve(G.T * M * sp.Matrix([xd, zd, ad, rd]))
    qd_plus = G * v_plus
    touchdown = sp.Matrix([x, qd_plus[0], z, qd_plus[1], a, v_plus[0], r0, v_plus[1]])
    a_lo, ad_lo = fixed * alpha_TD + (1 - fixed) * a, (1 - fixed) * ad
    liftoff = sp.Matrix([x, dxc, r * sp.cos(a), dzc, a_lo, ad_lo, r0, 0])

    def jac(expr):
        return sp.lambdify([STATE, PARAMS], sp.Matrix(expr).jacobian(y), modules="numpy", cse=True)

    return SimpleNamespace(
        stance=jac(stance),
        flight=jac(flight),
        guards=jac(guards),
        touchdown=jac(touchdown),
        liftoff=jac(liftoff),
        touchdown_value=sp.lambdify([STATE, PARAMS], touchdown, modules="numpy"),
    )


@pytest.mark.parametrize("name", MODELS)
def test_pieces_against_sympy(symbolic, name):
    p = MODELS[name].pack()
    names = ("stance", "flight", "guards", "touchdown", "liftoff", "touchdown_value")
    for y in random_states(np.random.default_rng(5), p):
        sym = {k: np.asarray(getattr(symbolic, k)(y, p), float) for k in names}
        # the projection is the reset itself (S eq. (51)–(52), (26)/(33))
        assert_close(reset_fn(slip.TOUCHDOWN, p)(y), sym["touchdown_value"].ravel(), SYM_RTOL)
        assert_close(sd.dfdy(slip.STANCE, 0.0, y, p), sym["stance"], SYM_RTOL)
        assert_close(sd.dfdy(slip.FLIGHT, 0.0, y, p), sym["flight"], SYM_RTOL)
        assert_close(sd.dgdy(slip.TOUCHDOWN, 0.0, y, p), sym["guards"][0], SYM_RTOL)
        assert_close(sd.dgdy(slip.CONTACT_LOST, 0.0, y, p), sym["guards"][1], SYM_RTOL)
        assert_close(sd.dRdy(slip.TOUCHDOWN, 0.0, y, p), sym["touchdown"], SYM_RTOL)
        assert_close(sd.dRdy(slip.LIFTOFF, 0.0, y, p), sym["liftoff"], SYM_RTOL)


# ------------------------------------------------------------- saltation, registry


def test_bouncing_ball_saltation(ball_cls):
    """The classic saltation matrix of a ball hitting the ground (v⁻ < 0, z⁺ = 0,
    v⁺ = −e v⁻): S = [[−e, 0], [−(1 + e) g / v⁻, −e]] (Leine & Nijmeijer 2004)."""
    ball = ball_cls(e=0.7)
    p = ball.pack()
    der = Derivatives(
        dfdy=lambda mode, t, y, p: np.array([[0.0, 1.0], [0.0, 0.0]]),
        dgdy=lambda k, t, y, p: np.array([1.0, 0.0]),
        dRdy=lambda k, t, y, p: np.array([[0.0, 0.0], [0.0, -p[1]]]),
    )
    v = -3.2
    S = saltation_matrix(ball.system, der, 0, 0.0, np.array([0.0, v]), np.array([0.0, 0.7 * -v]), p)
    e, g = 0.7, 9.81
    np.testing.assert_allclose(S, [[-e, 0.0], [-(1 + e) * g / v, -e]], rtol=1e-14)
    with pytest.raises(ParameterError, match="no exact derivatives"):
        derivatives_of(ball)


# ------------------------------------------------------------- return maps

GAITS = {
    # S §4.1.4: the unstable SLIP gait, α_TD = 0.3011, apex height held
    "slip": (SLIP, {"alpha_TD": 0.3011}, {"xd_c": 2.26, "z_c": 0.9169}, "z_c"),
    # S Table 12 (unstable somersault gait)
    "pitch-T12": (PitchingSLIP, {},
                  {"xd_c": 13.1966, "z_c": 0.2003, "alpha": math.pi, "alphad": -44.1199}, "xd_c"),
    # S Table 13 (stable), apex height from its lift-off column (CONVENTIONS.md errata)
    "pitch-T13": (PitchingSLIP, {},
                  {"xd_c": 18.1294, "z_c": 0.19168, "alpha": math.pi, "alphad": -61.1917}, "xd_c"),
    # S Table 14 ("very unstable")
    "pitch-T14": (PitchingSLIP, {},
                  {"xd_c": 3.9925, "z_c": 0.5722, "alpha": math.pi, "alphad": -9.6476}, "xd_c"),
    # S Table 15, gait 1, converged at the same apex speed (CONVENTIONS.md errata)
    "body-T15": (BodySLIP, {},
                 {"xd_c": 8.6373, "z_c": 0.23016, "alpha": math.pi, "alphad": -28.938}, "xd_c"),
}  # fmt: skip

# What Stivala (2023) says of the multipliers of these gaits. It prints one
# number: 3.0842 for the SLIP gait (S §4.1.4, Fig. 23), given to 4 decimals, so
# ±5e-5. Of the others it says only whether they are stable: Table 12
# "unstable", Table 13 "stable", Table 14 "very unstable" (and S §4.2.2, Fig. 28,
# for the same gait: besides 1 and 0, "two are located on the real axis outside
# the unit circle"), Table 15 "unstable".
THESIS_MULTIPLIERS = {"slip": ([3.0842], 5e-5)}
THESIS_STABLE = {
    "slip": False,
    "pitch-T12": False,
    "pitch-T13": True,
    "pitch-T14": False,
    "body-T15": False,
}

# Regression: our own values (the non-trivial multipliers produced by
# hopsim.analysis.variational.exact_jacobian at the fixed points of the
# `gaits` fixture, commit 22d9026; the finite-difference multipliers of
# hopsim.analysis.stability agree to 5 digits), not thesis numbers: S prints no
# multiplier of these gaits, and no figure of S can be read to these digits.
# Rounded to 6 decimals; 1e-4 allows for the fixed-point search's tolerance and
# still catches any change of the model, the resets or the variational equations.
REGRESSION_MULTIPLIERS = {
    "slip": [3.084220],
    "pitch-T12": [-1.511702, -0.396887],
    "pitch-T13": [-0.102826 + 0.883168j, -0.102826 - 0.883168j],
    "pitch-T14": [-5.576377, 1.179833],
    "body-T15": [-5.482901, -0.006269],
}
REGRESSION_TOL = 1e-4


@pytest.fixture(scope="module")
def gaits():
    """Fixed points of the apex maps and the TD⁺ states of the same gaits."""
    out = {}
    for key, (cls, params, guess, hold) in GAITS.items():
        model = cls(**params)
        rm = ReturnMap(model, "apex")
        fp = find_fixed_point(rm, guess, hold=(hold,))
        assert fp.converged, fp.message
        tr = simulate(model, rm.lift(fp.x), stop_at="touchdown", dt_sample=0.0,
                      disable=("apex", "bottom"), rtol=rm.rtol, atol=rm.atol)  # fmt: skip
        rt = ReturnMap(model, "touchdown")
        x_td = rt.section.reduce(model.state_names, tr.events[-1].y_after)
        out[key] = {"apex": (rm, fp.x), "touchdown": (rt, x_td)}
    return out


def map_difference(J_exact, J_fd) -> float:
    return float(np.max(np.abs(J_exact - J_fd)) / max(1.0, float(np.max(np.abs(J_fd)))))


@pytest.mark.parametrize("section", ["apex", "touchdown"])
@pytest.mark.parametrize("key", GAITS)
def test_exact_jacobian_matches_differences_at_gaits(gaits, key, section):
    rmap, x = gaits[key][section]
    assert np.max(np.abs(rmap(x).x - x)) < 1e-8  # periodic on this section too
    J_exact, J_fd = exact_jacobian(rmap, x), jacobian(rmap, x)
    assert J_exact.shape == (len(x), len(x))
    assert map_difference(J_exact, J_fd) < MAP_TOL


def nontrivial_multipliers(rmap, x, n_expected):
    """The multipliers of the exact Jacobian with the structural ones removed:
    a 1 on every gait here, and a 0 on the 4-d apex map of the somersaulting
    models; each structural one must be there to 1e-7."""
    lam = list(np.linalg.eigvals(exact_jacobian(rmap, x)))
    structural = [1.0] + ([0.0] if len(x) > n_expected + 1 else [])
    for want in structural:
        i = int(np.argmin(np.abs(np.array(lam) - want)))
        assert abs(lam.pop(i) - want) < 1e-7, (lam, want)
    assert len(lam) == n_expected, lam
    return np.array(lam)


@pytest.mark.parametrize("key", GAITS)
def test_exact_multipliers_against_the_thesis(gaits, key):
    """What Stivala (2023) says of the multipliers, on both sections: the SLIP
    gait's 3.0842 (S §4.1.4), the stability of the gaits of Tables 12–15, and for
    the Table 14 gait two real multipliers outside the unit circle (S §4.2.2,
    Fig. 28). Every gait here has a multiplier 1, exact to far better than by
    differences: the conservative models' family of gaits, and for the body-SLIP
    a gait with μ_TD = 0 (eq. (52)) loses energy only to second order. The 4-d
    apex map of the somersaulting models also has a multiplier 0: it factors
    through the 3-d TD⁺ section (α, α̇, ṙ), so its rank is 3 (S §4.2)."""
    n = len(REGRESSION_MULTIPLIERS[key])
    for section in ("apex", "touchdown"):
        rmap, x = gaits[key][section]
        lam = nontrivial_multipliers(rmap, x, n)
        assert (np.max(np.abs(lam)) < 1.0) == THESIS_STABLE[key], (section, lam)
        if key in THESIS_MULTIPLIERS:
            expected, tol = THESIS_MULTIPLIERS[key]
            np.testing.assert_allclose(np.sort(lam.real), np.sort(expected), rtol=0, atol=tol)
            assert np.all(lam.imag == 0.0)
        if key == "pitch-T14":  # Fig. 28: both real, both outside the unit circle
            assert np.all(np.abs(lam.imag) < 1e-12) and np.all(np.abs(lam) > 1.0), lam


@pytest.mark.parametrize("key", GAITS)
def test_exact_multipliers_regression(gaits, key):
    """Regression, not a thesis check: the non-trivial multipliers equal our own
    earlier values (REGRESSION_MULTIPLIERS) on both sections."""
    expected = REGRESSION_MULTIPLIERS[key]
    for section in ("apex", "touchdown"):
        rmap, x = gaits[key][section]
        lam = list(nontrivial_multipliers(rmap, x, len(expected)))
        for want in expected:
            i = int(np.argmin(np.abs(np.array(lam) - want)))
            assert abs(lam.pop(i) - want) < REGRESSION_TOL, (section, lam, want)


def test_apex_and_touchdown_multipliers_agree(gaits):
    """Two sections of one gait: the same non-trivial multipliers, exactly."""
    rmap_a, xa = gaits["body-T15"]["apex"]
    rmap_t, xt = gaits["body-T15"]["touchdown"]
    la = np.sort_complex(np.linalg.eigvals(exact_jacobian(rmap_a, xa)))
    lt = np.sort_complex(np.linalg.eigvals(exact_jacobian(rmap_t, xt)))
    la = la[np.abs(la) > 1e-9]  # the apex map's zero multiplier
    np.testing.assert_allclose(la, lt, rtol=1e-8)


NON_PERIODIC = {
    # (gait, section, offset of the reduced point): strides that still return
    "slip": ("slip", "apex", [0.05, -0.02]),
    "pitch-T12": ("pitch-T12", "apex", [0.1, 0.002, 0.02, 0.5]),
    "pitch-T14": ("pitch-T14", "touchdown", [0.01, 0.3, -0.05]),
    "body-T15": ("body-T15", "touchdown", [-0.01, 0.4, 0.02]),
}


@pytest.mark.parametrize("case", NON_PERIODIC)
def test_exact_jacobian_matches_differences_off_gaits(gaits, case):
    key, section, offset = NON_PERIODIC[case]
    rmap, x0 = gaits[key][section]
    x = x0 + np.array(offset)
    assert rmap(x).ok and np.max(np.abs(rmap(x).x - x)) > 1e-3  # not periodic
    d = map_difference(exact_jacobian(rmap, x), jacobian(rmap, x))
    assert d < MAP_TOL


def test_differences_converge_to_the_exact_jacobian(gaits):
    """Central differences approach the exact Jacobian as h² (until roundoff):
    the exact one is the limit, not just another estimate."""
    rmap, x = gaits["pitch-T13"]["touchdown"]
    J = exact_jacobian(rmap, x)
    err = [np.max(np.abs(jacobian(rmap, x, step=h) - J)) for h in (1e-3, 1e-4)]
    assert 50.0 < err[0] / err[1] < 200.0


def test_sensitivity_details_and_failed_strides(gaits):
    rmap, x = gaits["pitch-T12"]["apex"]
    s = stride_sensitivity(rmap, x)
    assert s.ok and s.events == ("touchdown", "liftoff", "apex")
    assert abs(s.T - rmap(x).T) < 1e-9
    # the section projection kills the flow direction: Φ f(y0) = 0 at the return
    f0 = np.empty(8)
    slip.vector_field(slip.FLIGHT, 0.0, rmap.lift(x), rmap.p, f0)
    assert np.max(np.abs(s.phi @ f0)) < 1e-8 * np.max(np.abs(s.phi))
    # a stride that does not return: NaN, like the finite differences
    rmap, x = gaits["slip"]["apex"]
    low = x.copy()
    low[rmap.section.index("z_c")] = 0.2  # foot below the ground at the apex
    assert not rmap(low).ok
    bad = stride_sensitivity(rmap, low)
    assert not bad.ok and np.all(np.isnan(bad.jacobian))
    assert np.all(np.isnan(jacobian(rmap, low)))
