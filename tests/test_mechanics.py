"""The symbolic-mechanics tools on textbook systems with known equations."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
import sympy as sp
from checks import central, is_zero
from sympy.physics.mechanics import LagrangesMethod, dynamicsymbols

from hopsim.mechanics import (
    contact_jacobian,
    euler_lagrange,
    impact_map,
    lambdify_expr,
    lambdify_rhs,
    projection_impact_map,
    velocity_constraint_jacobian,
)

m, ell, g, k, c, F0, w = sp.symbols("m l g k c F0 omega", positive=True)


# ------------------------------------------------------------------ Euler–Lagrange


def test_damped_pendulum():
    """θ measured from the downward vertical: m l² θ̈ = −m g l sin θ − c θ̇."""
    th = dynamicsymbols("theta")
    form = euler_lagrange(
        [th], T=m * ell**2 * th.diff() ** 2 / 2, V=-m * g * ell * sp.cos(th), Q=[-c * th.diff()]
    )
    (q,), (qd,) = form.q, form.qd
    assert is_zero(form.mass_matrix - sp.Matrix([[m * ell**2]]))
    assert is_zero(form.forcing - sp.Matrix([-m * g * ell * sp.sin(q) - c * qd]))
    # energy decays at the rate of the damper's power
    E = m * ell**2 * qd**2 / 2 - m * g * ell * sp.cos(q)
    assert is_zero([form.time_derivative(E) + c * qd**2])
    rhs = lambdify_rhs(form, [m, ell, g, c])
    p = [2.0, 0.5, 9.81, 0.3]
    np.testing.assert_allclose(
        rhs([0.7], [-1.3], p), [-9.81 / 0.5 * np.sin(0.7) + 0.3 * 1.3 / (2.0 * 0.25)], rtol=1e-14
    )


def test_forced_mass_spring_with_plain_symbols_and_time():
    """m ẍ = −k x + F0 cos(ω t), given as plain symbols with an explicit time."""
    x, xd, t = sp.symbols("x xd t")
    form = euler_lagrange(
        [x], T=m * xd**2 / 2, V=k * x**2 / 2, Q=[F0 * sp.cos(w * t)], qd=[xd], t=t
    )
    assert form.q == (x,) and form.qd == (xd,)
    assert is_zero(form.mass_matrix - sp.Matrix([[m]]))
    assert is_zero(form.forcing - sp.Matrix([-k * x + F0 * sp.cos(w * t)]))
    rhs = lambdify_rhs(form, [m, k, F0, w])
    np.testing.assert_allclose(
        rhs([0.1], [0.0], [2.0, 50.0, 3.0, 4.0], t=0.25),
        [(-50.0 * 0.1 + 3.0 * np.cos(1.0)) / 2.0],
        rtol=1e-14,
    )


def test_plain_symbols_need_rates():
    x = sp.Symbol("x")
    with pytest.raises(ValueError, match="rates"):
        euler_lagrange([x], T=x**2)


@pytest.fixture(scope="module")
def polar():
    """A point mass in a uniform field −g ŷ in polar coordinates (r, θ)."""
    r, th = dynamicsymbols("r theta")
    T = m * (r.diff() ** 2 + r**2 * th.diff() ** 2) / 2
    V = m * g * r * sp.sin(th)
    return r, th, T, V, euler_lagrange([r, th], T, V)


def test_polar_point_mass_hand_derived(polar):
    """M = diag(m, m r²); F = (m r θ̇² − m g sin θ, −2 m r ṙ θ̇ − m g r cos θ)."""
    *_, form = polar
    r, th = form.q
    rd, thd = form.qd
    assert is_zero(form.mass_matrix - sp.diag(m, m * r**2))
    F = sp.Matrix(
        [m * r * thd**2 - m * g * sp.sin(th), -2 * m * r * rd * thd - m * g * r * sp.cos(th)]
    )
    assert is_zero(form.forcing - F)


def test_polar_point_mass_matches_sympy_lagranges_method(polar):
    r, th, T, V, form = polar
    lm = LagrangesMethod(T - V, [r, th])
    lm.form_lagranges_equations()
    plain = {r.diff(): form.qd[0], th.diff(): form.qd[1]}
    plain.update({r: form.q[0], th: form.q[1]})
    assert is_zero(lm.mass_matrix.subs(plain) - form.mass_matrix)
    assert is_zero(lm.forcing.subs(plain) - form.forcing)


def test_polar_point_mass_is_ballistic_in_cartesian(polar):
    """x = r cos θ, y = r sin θ twice differentiated along the flow: ẍ = 0, ÿ = −g."""
    *_, form = polar
    r, th = form.q
    assert is_zero([form.time_derivative(r * sp.cos(th), order=2)])
    assert is_zero([form.time_derivative(r * sp.sin(th), order=2) + g])
    # and numerically through lambdify
    acc = lambdify_rhs(form, [m, g])([1.3, 0.4], [0.2, -0.7], [1.5, 9.81])
    xdd = lambdify_expr(form.time_derivative(r * sp.cos(th), order=2), form, [m, g])
    assert abs(float(xdd([1.3, 0.4], [0.2, -0.7], [1.5, 9.81]))) < 1e-14
    assert acc.shape == (2,)


# ------------------------------------------------------------------ impact


@pytest.fixture(scope="module")
def rod():
    """A uniform rod (mass m, length l) in coordinates (x, z, θ) of its centre;
    its left end p = (x − l/2 cos θ, z − l/2 sin θ) becomes a fixed pivot."""
    x, z, th = q = sp.symbols("x z theta")
    M = sp.diag(m, m, m * ell**2 / 12)
    end = sp.Matrix([x - ell / 2 * sp.cos(th), z - ell / 2 * sp.sin(th)])
    return q, M, end


def test_rod_hitting_a_pivot_with_its_end(rod):
    """Horizontal rod falling flat with speed v, its end catches on a pivot:
    angular momentum about the pivot m v l/2 = (m l²/3) ω gives ω = 3v/(2l),
    the centre moves at 3v/4, the impulse is m v/4 up and m v²/8 is lost."""
    q, M, end = rod
    mv, lv, v = 2.0, 0.8, 1.5
    impact = impact_map(M, contact_jacobian(end, q), q, [m, ell])
    qd_plus, Lam = impact([0.3, 1.0, 0.0], [0.0, -v, 0.0], [mv, lv])
    np.testing.assert_allclose(qd_plus, [0.0, -0.75 * v, -1.5 * v / lv], atol=1e-14)
    np.testing.assert_allclose(Lam, [0.0, mv * v / 4], atol=1e-14)
    Mn = np.diag([mv, mv, mv * lv**2 / 12])
    loss = 0.5 * mv * v**2 - 0.5 * qd_plus @ Mn @ qd_plus
    assert loss == pytest.approx(mv * v**2 / 8, rel=1e-13)


def test_rod_projection_form_agrees(rod):
    """(II) with G = ∂q/∂θ of the pinned rod equals (I) at a generic state."""
    q, M, end = rod
    th = q[2]
    # pinned at the end: centre = pivot + l/2 (cos θ, sin θ)
    G = sp.Matrix([-ell / 2 * sp.sin(th), ell / 2 * sp.cos(th), 1])
    aug = impact_map(M, contact_jacobian(end, q), q, [m, ell])
    proj = projection_impact_map(M, G, q, [m, ell])
    state, rates, p = [0.1, 0.7, 0.4], [1.2, -2.3, 3.1], [1.7, 0.6]
    np.testing.assert_allclose(aug(state, rates, p)[0], proj(state, rates, p)[0], rtol=1e-13)


def test_velocity_constraint_must_be_linear():
    a, ad, b, bd = sp.symbols("a ad b bd")
    jac = velocity_constraint_jacobian([sp.cos(a) * ad + b * bd], [ad, bd])
    assert jac == sp.Matrix([[sp.cos(a), b]])
    with pytest.raises(ValueError, match="linear"):
        velocity_constraint_jacobian([ad**2], [ad, bd])


def test_simulation_code_does_not_import_sympy():
    """Only tests and tools use hopsim.mechanics: importing hopsim (engines and
    models) must not pull in sympy."""
    code = "import sys, hopsim, hopsim.models.slip; sys.exit('sympy' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", code], check=False).returncode == 0


# ------------------------------------------------------------------ generated models


def test_generated_modules_are_up_to_date():
    """Every checked-in generated module equals what the generator writes now."""
    from hopsim.mechanics.generate import emit
    from hopsim.mechanics.specs import SPECS

    for name, make in SPECS.items():
        spec = make()
        assert spec.path.read_text() == emit(spec), (
            f"{spec.module} is out of date: run python -m hopsim.mechanics.generate {name}"
        )


def test_generator_on_a_point_mass_in_polar_coordinates(tmp_path, monkeypatch):
    """The emitted M, h, B, energies and point kinematics of a forced point mass
    in polar coordinates against the hand-derived equations and euler_lagrange."""
    import importlib

    from hopsim.mechanics.generate import LagrangianSpec, derive, emit

    r, th = q = sp.symbols("r theta", real=True)
    rd, thd = qd = sp.symbols("rd thetad", real=True)
    f = sp.Symbol("f", real=True)
    x, y = r * sp.cos(th), r * sp.sin(th)
    spec = LagrangianSpec(
        name="polar",
        source="test",
        spec="tests.test_mechanics",
        q=q,
        qd=qd,
        params=(m, g),
        T=m * (rd**2 + r**2 * thd**2) / 2,
        V=m * g * r * sp.sin(th),
        inputs=(f,),
        Q=(f, sp.S.Zero),
        points={"mass": (x, y)},
        module="polar_eqs",
    )
    d = derive(spec)
    assert is_zero(d.M - sp.diag(m, m * r**2))
    h = sp.Matrix(
        [-m * r * thd**2 + m * g * sp.sin(th), 2 * m * r * rd * thd + m * g * r * sp.cos(th)]
    )
    assert is_zero(d.h - h)
    assert sp.Matrix([[1], [0]]) == d.B
    (tmp_path / "polar_eqs.py").write_text(emit(spec))
    monkeypatch.syspath_prepend(str(tmp_path))
    mod = importlib.import_module("polar_eqs")
    p = np.array([1.5, 9.81])
    qn, qdn = np.array([1.3, 0.4]), np.array([0.2, -0.7])
    form = euler_lagrange(list(q), spec.T, spec.V, Q=[f, 0], qd=list(qd))
    rhs = lambdify_rhs(form, [m, g, f])
    np.testing.assert_allclose(
        mod.accelerations(qn, qdn, p, np.array([0.3])), rhs(qn, qdn, [*p, 0.3]), rtol=1e-13
    )
    # q̈ at u = 0 and its response to the input, from one factor of M
    affine = np.array(mod.accelerations_affine(qn, qdn, p))
    np.testing.assert_allclose(
        affine[:2] + 0.3 * affine[2:], mod.accelerations(qn, qdn, p, np.array([0.3])), rtol=1e-14
    )
    np.testing.assert_allclose(affine[2:], [1 / 1.5, 0.0], rtol=1e-14)  # M⁻¹ B = (1/m, 0)
    # the point's acceleration J q̈ + J̇ q̇ is ballistic plus the force along r
    acc = mod.accelerations(qn, qdn, p, np.array([0.0]))
    a = mod.mass_jacobian(qn, p) @ acc + mod.mass_bias(qn, qdn, p)
    np.testing.assert_allclose(a, [0.0, -9.81], atol=1e-13)
    T = 0.5 * 1.5 * (0.2**2 + 1.3**2 * 0.7**2)
    assert mod.kinetic_energy(qn, qdn, p) == pytest.approx(T, rel=1e-14)
    assert mod.potential_energy(qn, p) == pytest.approx(1.5 * 9.81 * 1.3 * np.sin(0.4), rel=1e-14)
    np.testing.assert_allclose(mod.mass_position(qn, p), [1.3 * np.cos(0.4), 1.3 * np.sin(0.4)])
    # the tuple kinematics (for compiled code without arrays) are the array ones;
    # the mass's velocity (ṙ cos θ − r θ̇ sin θ, ṙ sin θ + r θ̇ cos θ) by hand
    pos, J, v, b = mod.mass_kinematics(qn, qdn, p)
    np.testing.assert_allclose(pos, mod.mass_position(qn, p), rtol=1e-15)
    np.testing.assert_allclose(np.array(J), mod.mass_jacobian(qn, p), rtol=1e-15)
    np.testing.assert_allclose(b, mod.mass_bias(qn, qdn, p), rtol=1e-15)
    v_hand = [
        0.2 * np.cos(0.4) + 1.3 * 0.7 * np.sin(0.4),
        0.2 * np.sin(0.4) - 1.3 * 0.7 * np.cos(0.4),
    ]
    np.testing.assert_allclose(v, v_hand, rtol=1e-14)
    assert all(isinstance(e, float) for row in J for e in row)  # J_yr... as floats, not ints


def _double_pendulum(simplify: str, T_extra=0):
    """A double pendulum in absolute angles (links of length l and mass m at
    their ends), as a spec with the given ``simplify``."""
    from hopsim.mechanics.generate import LagrangianSpec

    a, b = q = sp.symbols("a b", real=True)
    qd = sp.symbols("ad bd", real=True)
    p1 = (ell * sp.sin(a), -ell * sp.cos(a))
    p2 = (p1[0] + ell * sp.sin(b), p1[1] - ell * sp.cos(b))

    def speed2(pt):
        return sum(sum(sp.diff(c, v) * r for v, r in zip(q, qd, strict=True)) ** 2 for c in pt)

    return LagrangianSpec(
        name="double_pendulum",
        source="test",
        spec="tests.test_mechanics",
        q=q,
        qd=qd,
        params=(m, ell, g),
        T=m * (speed2(p1) + speed2(p2)) / 2 + T_extra,
        V=m * g * (p1[1] + p2[1]),
        points={"tip": p2},
        module="double_pendulum_eqs",
        simplify=simplify,
    )


def test_product_to_sum_gives_the_same_equations_in_coordinate_angles(tmp_path, monkeypatch):
    """``simplify="product_to_sum"``: M as sums of sinusoids (M_12 = m l²
    cos(a − b), no product of sinusoids left), h from M by the Christoffel
    symbols equal to the Lagrangian h, and emitted code that calls sin and cos
    of the coordinates alone, with the accelerations of euler_lagrange."""
    import importlib

    from hopsim.mechanics.generate import derive, emit

    plain, short = (derive(_double_pendulum(s)) for s in ("none", "product_to_sum"))
    a, b = sp.symbols("a b", real=True)
    assert sp.simplify(short.M[0, 1] - m * ell**2 * sp.cos(a - b)) == 0
    assert short.M[0, 0] == 2 * m * ell**2 and short.M[1, 1] == m * ell**2
    assert is_zero(sp.expand_trig(short.h - plain.h))
    spec = _double_pendulum("product_to_sum")
    text = emit(spec)
    assert "math.cos(a)" in text and "math.sin(b)" in text
    assert "math.cos(a - b)" not in text and "math.sin(a - b)" not in text
    (tmp_path / "double_pendulum_eqs.py").write_text(text)
    monkeypatch.syspath_prepend(str(tmp_path))
    mod = importlib.import_module("double_pendulum_eqs")
    form = euler_lagrange(list(spec.q), spec.T, spec.V, qd=list(spec.qd))
    rhs = lambdify_rhs(form, [m, ell, g])
    p = np.array([1.2, 0.7, 9.81])
    rng = np.random.default_rng(2)
    for _ in range(5):
        qn, qdn = rng.uniform(-3, 3, 2), rng.uniform(-3, 3, 2)
        np.testing.assert_allclose(
            mod.accelerations(qn, qdn, p, ()), rhs(qn, qdn, p), rtol=1e-12, atol=1e-12
        )


def test_simplify_misuse_is_an_error():
    """A ``simplify`` the generator does not know, and ``product_to_sum`` on a
    kinetic energy that is not a quadratic form in the rates (a term linear in
    them, as in a rotating frame), are errors that say what to use."""
    from hopsim.mechanics.generate import derive

    with pytest.raises(ValueError, match="simplify must be one of none, trigsimp, product_to_sum"):
        _double_pendulum("fast")
    ad = sp.Symbol("ad", real=True)
    with pytest.raises(ValueError, match=r"T quadratic in the rates.*use simplify='none'"):
        derive(_double_pendulum("product_to_sum", T_extra=m * ell**2 * ad))


def test_acceleration_jacobians_match_central_differences():
    """∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂u of the ASLIP's generated stance (what the
    variational equations need, solved numerically from the symbolic partials)
    against central differences of the generated accelerations."""
    from hopsim.models import ASLIP
    from hopsim.models.generated import aslip_eqs as eqs

    n, k = len(eqs.COORDINATES), len(eqs.INPUTS)
    rng = np.random.default_rng(3)
    p = ASLIP().pack()
    base = np.array([0.9, -1.3, 1.57])  # (l, φ, θ) near an upright torso
    for _ in range(5):
        q = base + 0.1 * rng.standard_normal(n)
        qd, u = rng.standard_normal(n), tuple(100.0 * rng.standard_normal(k))
        dq, dqd, du = eqs.acceleration_jacobians(q, qd, p, u)
        h = 1e-6
        fd_q = central(lambda v, qd=qd, u=u: eqs.accelerations(v, qd, p, u), q, h)
        fd_qd = central(lambda v, q=q, u=u: eqs.accelerations(q, v, p, u), qd, h)
        fd_u = central(lambda v, q=q, qd=qd: eqs.accelerations(q, qd, p, tuple(v)), np.array(u), h)
        for exact, fd in ((dq, fd_q), (dqd, fd_qd), (du, fd_u)):
            scale = max(1.0, np.abs(fd).max())
            np.testing.assert_allclose(exact, fd, atol=1e-6 * scale)


@pytest.mark.parametrize("n", [1, 2, 3, 4, 6])
def test_ldl_solve_with_structural_zeros(n):
    """The unrolled L D Lᵀ solve the generator emits, with the entries of M
    known to be zero left out (and their fill-in kept), against numpy's solve
    on random positive-definite matrices of that sparsity."""
    from hopsim.mechanics.generate import _ldl_solve

    rng = np.random.default_rng(n)
    for _ in range(20):
        zero = frozenset(
            (i, j) for i in range(n) for j in range(i) if rng.random() < 0.5
        )  # fmt: skip
        M = rng.standard_normal((n, n))
        M = M + M.T
        for i, j in zero:
            M[i, j] = M[j, i] = 0.0
        M += np.diag(np.abs(M).sum(axis=1) + 0.1)  # diagonally dominant: positive definite
        r = rng.standard_normal(n)
        env = {f"e{k}": v for k, v in enumerate([*M[np.tril_indices(n)], *r])}
        exec("\n".join(_ldl_solve(n, zero)), env)
        a = np.array([env[f"a{i}"] for i in range(n)])
        np.testing.assert_allclose(a, np.linalg.solve(M, r), rtol=1e-12, atol=1e-12)


def test_fused_point_motion_equals_its_parts():
    """``com_motion`` (q̈, J q̇ and J q̈ + J̇ q̇ of the ASLIP's COM from one
    common-subexpression pass) equals ``accelerations``, ``com_velocity`` and
    ``com_acceleration`` evaluated apart."""
    from hopsim.models import ASLIP
    from hopsim.models.generated import aslip_eqs as eqs

    p = ASLIP().pack()
    rng = np.random.default_rng(5)
    for _ in range(20):
        q = (rng.uniform(0.6, 0.9), rng.uniform(-0.5, 0.5), rng.uniform(-0.3, 0.3))
        qd = tuple(rng.standard_normal(3))
        u = (rng.uniform(-500.0, 2000.0), rng.uniform(-50.0, 50.0))
        qdd = eqs.accelerations(q, qd, p, u)
        parts = (*qdd, *eqs.com_velocity(q, qd, p), *eqs.com_acceleration(q, qd, qdd, p))
        np.testing.assert_allclose(eqs.com_motion(q, qd, p, u), parts, rtol=1e-13, atol=1e-12)


def test_motion_points_must_be_declared():
    from hopsim.mechanics.lagrange import LagrangianSpec

    x = sp.Symbol("x", real=True)
    with pytest.raises(ValueError, match="motion_points must be declared points"):
        LagrangianSpec(
            name="bad", source="test", spec="test", q=(x,), qd=(sp.Symbol("xd"),),
            params=(m,), T=sp.S.Zero, V=sp.S.Zero, points={"a": (x, x)}, motion_points=("b",),
        )  # fmt: skip
