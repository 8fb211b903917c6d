"""Thumper (Poulakakis 2009 ch. 5): the generated unconstrained model, the
constrained flight and stance, the touchdown and hard-stop impacts against
their closed forms, and the invariants of issue 12 (toe at rest after
touchdown, COM velocity kept and θ̇_B⁺ = 0 at the hard stop, kinetic energy
never gained at an impact, flight angular momentum conserved for any torques,
energy conserved for u = 0 within every phase)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from hopsim import simulate
from hopsim.models.generated import thumper_eqs as eqs
from hopsim.models.thumper import PARAMETER_SETS, Thumper, ThumperParams
from hopsim.models.thumper import dynamics as dyn

RNG = np.random.default_rng(12)
N = dyn.N_Q


@pytest.fixture(scope="module")
def model():
    return Thumper()


@pytest.fixture(scope="module")
def p(model):
    return model.pack()


@pytest.fixture(scope="module")
def passive_run(model):
    """u = 0 from the default apex: flight, touchdown, stance, hard stop, flight."""
    return simulate(model, model.state(), phase="flight", t_end=1.0, dt_sample=1e-3)


def random_state(model, p):
    q = np.array([-0.2, model.leg_shape(0.85), 0.0, 0.1, 0.3, 0.0])
    q += RNG.uniform(-0.1, 0.1, N) * np.array([1, 1, 0, 1, 1, 0])
    q[dyn.Q_MLS] = model.mu * q[dyn.Q_LS] + RNG.uniform(-3.0, 0.0)  # θ_B ≥ 0 in q_mLS
    q[dyn.Y_CM] -= eqs.toe_position(q, p)[1]  # toe on the ground
    return q, RNG.uniform(-1.0, 1.0, N)


def kinetic(q, qd, p):
    return 0.5 * qd @ eqs.mass_matrix(q, p) @ qd


def test_standin_parameters_state_their_provenance():
    """Every value of the named set says whether P gives it (G) or it stands in (SI)."""
    assert PARAMETER_SETS["standin"] == ThumperParams()
    for name in ThumperParams.names():
        doc = ThumperParams.__dataclass_fields__[name].metadata["doc"]
        assert "G " in doc or "G:" in doc or "SI" in doc, name
    assert Thumper().mu == pytest.approx(31.57, abs=0.005)  # (5.16)


def test_mass_matrix_is_block_diagonal_5_9(model, p):
    """D_e = blkdiag(A(q_s), m I₂) (5.9), A independent of (x_cm, y_cm), and
    the kinetic energy is ½ q̇ᵀ D_e q̇."""
    q, qd = random_state(model, p)
    M = eqs.mass_matrix(q, p)
    m = p[0] + p[3] + p[6]
    np.testing.assert_allclose(M[4:, 4:], m * np.eye(2), atol=1e-12)
    np.testing.assert_allclose(M[:4, 4:], 0.0, atol=1e-12)
    shifted = q.copy()
    shifted[4:] += (0.7, -0.2)
    np.testing.assert_allclose(eqs.mass_matrix(shifted, p), M, atol=1e-12)
    np.testing.assert_allclose(eqs.kinetic_energy(q, qd, p), kinetic(q, qd, p), rtol=1e-12)
    parts = sum(f(q, qd, p) for f in (eqs.energy_torso, eqs.energy_links, eqs.energy_transmission))
    assert parts == pytest.approx(eqs.kinetic_energy(q, qd, p), rel=1e-12)


def test_stance_ground_reaction_is_corrected_5_57(model, p):
    """The multiplier of the pinned toe is F_toe = m (ẍ_cm, ÿ_cm + g), the
    corrected (5.57) (P_NOTES E11), for any inputs; the toe stays at rest."""
    q, qd = random_state(model, p)
    qd -= np.linalg.lstsq(eqs.toe_jacobian(q, p), eqs.toe_velocity(q, qd, p), rcond=None)[0]
    u = (4.0, -7.0)
    qdd, lam = dyn.constrained(dyn.STANCE, q, qd, p, u)
    m, g = p[0] + p[3] + p[6], p[dyn.P_G]
    np.testing.assert_allclose(lam, m * np.array([qdd[4], qdd[5] + g]), rtol=1e-10)
    np.testing.assert_allclose(eqs.toe_acceleration(q, qd, qdd, p), 0.0, atol=1e-10)


@pytest.mark.parametrize("mode", [dyn.FLIGHT, dyn.STANCE])
def test_the_multiplier_system_equals_the_whole_block_solve(model, p, mode):
    """The phase's own equations (its Lagrangian with the constraint
    substituted, generated in reduced coordinates) give the solution of the
    whole (6 + k)-system [M −Eᵀ; E 0] (q̈, λ) = (B u − h, −Ė q̇) of the full
    model, solved here by numpy: q̈ and the multipliers (stop torque, ground
    reaction), which the observables report too."""
    q, qd = random_state(model, p)
    u = np.array([3.0, -5.0])
    qdd, lam = dyn.constrained(mode, q, qd, p, tuple(u))
    if mode == dyn.FLIGHT:
        E, e_rhs = dyn.flight_constraint(p), np.zeros(1)
    else:
        E, e_rhs = eqs.toe_jacobian(q, p), -eqs.toe_bias(q, qd, p)
    k = E.shape[0]
    A = np.block([[eqs.mass_matrix(q, p), -E.T], [E, np.zeros((k, k))]])
    b = np.concatenate([eqs.input_matrix(q, p) @ u - eqs.bias(q, qd, p), e_rhs])
    x = np.linalg.solve(A, b)
    np.testing.assert_allclose(qdd, x[:N], rtol=1e-10, atol=1e-10 * np.abs(x[:N]).max())
    np.testing.assert_allclose(lam, x[N:], rtol=1e-10, atol=1e-10 * np.abs(x[N:]).max())
    # the observables report the same multipliers: the stop's torque in flight
    obs = model.observables(np.concatenate([q, qd, np.zeros(4)])[None, :], np.array([mode]),
                            u[None, :])  # fmt: skip
    if mode == dyn.FLIGHT:
        assert obs["stop_torque"][0] == pytest.approx(x[N], rel=1e-10)
    else:
        assert obs["stop_torque"][0] == 0.0
        np.testing.assert_allclose([obs["F_T"][0], obs["F_N"][0]], x[N:], rtol=1e-10)


def test_touchdown_impact_5_62_5_76(model, p):
    """Toe at rest after touchdown, impulse m (v_cm⁺ − v_cm⁻) (5.73), q̇_mLS
    unchanged (the spring isolates the motor shaft, P_NOTES G6), and the
    kinetic-energy loss is the closed form ½ Δq̇ᵀ M Δq̇ > 0."""
    q, qd = random_state(model, p)
    qd_plus, lam = dyn.touchdown_impact(q, qd, p)
    np.testing.assert_allclose(eqs.toe_velocity(q, qd_plus, p), 0.0, atol=1e-12)
    m = p[0] + p[3] + p[6]
    np.testing.assert_allclose(lam, m * (qd_plus[4:] - qd[4:]), rtol=1e-10, atol=1e-12)
    assert qd_plus[dyn.Q_MLS] == pytest.approx(qd[dyn.Q_MLS], abs=1e-12)
    jump = qd - qd_plus
    loss = kinetic(q, qd, p) - kinetic(q, qd_plus, p)
    assert loss == pytest.approx(0.5 * jump @ eqs.mass_matrix(q, p) @ jump, rel=1e-9)
    assert loss > 0.0


def test_stopper_impact_5_77_5_87(model, p):
    """Hard stop: θ̇_B⁺ = 0, v_cm unchanged (5.87), F_stopper↑ = −E_f q̇⁻/ν
    with ν = E_f A⁻¹ E_fᵀ (5.85)–(5.86), and no kinetic energy gained."""
    q, qd = random_state(model, p)
    qd_plus, f_stop = dyn.stopper_impact(q, qd, p)
    assert abs(dyn.spring_deflection(qd_plus, p)) < 1e-12
    np.testing.assert_allclose(qd_plus[4:], qd[4:], atol=1e-12)
    A = eqs.mass_matrix(q, p)[:4, :4]
    E = dyn.flight_constraint(p)[0, :4]
    nu = E @ np.linalg.solve(A, E)
    assert f_stop == pytest.approx(-(E @ qd[:4]) / nu, rel=1e-10)
    assert kinetic(q, qd_plus, p) <= kinetic(q, qd, p) + 1e-12


def test_unloaded_liftoff_puts_the_motor_on_the_stop(model, p):
    """Lift-off at F^N = 0 with the spring compressed (P §6.7): the motor
    moves onto the stop, q_mLS⁺ = μ q_LS (θ_B⁺ = 0 to rounding) with every other
    coordinate kept (the toe where it was), then the hard-stop impact of
    (5.77)–(5.87) on the rates; the energy lost is the spring's potential
    energy plus the impact's kinetic-energy loss, and the record slots hold
    F_stopper↑ and the toe's vertical rate as at the stop."""
    q, qd = random_state(model, p)
    q[dyn.Q_MLS] = model.mu * q[dyn.Q_LS] + 1.0  # θ_B = −μ2: the spring compressed
    y = np.concatenate([q, qd, np.zeros(4)])
    out = np.empty_like(y)
    dyn.reset(dyn.UNLOADED, 0.0, y, p, out)
    q_plus, qd_plus = out[:N], out[N : 2 * N]
    assert q_plus[dyn.Q_MLS] == model.mu * q[dyn.Q_LS]
    assert abs(dyn.spring_deflection(q_plus, p)) < 1e-14  # μ1 q_LS − μ2 (μ q_LS)
    others = [i for i in range(N) if i != dyn.Q_MLS]
    np.testing.assert_array_equal(q_plus[others], q[others])
    np.testing.assert_array_equal(eqs.toe_position(q_plus, p), eqs.toe_position(q, p))
    expected, f_stop = dyn.stopper_impact(q_plus, qd, p)
    np.testing.assert_array_equal(qd_plus, expected)
    assert out[dyn.CHK_B] == f_stop
    assert out[dyn.CHK_TOE] == pytest.approx(eqs.toe_velocity(q_plus, qd_plus, p)[1], abs=1e-15)
    spring = eqs.energy_spring(q, qd, p)
    assert spring > 0.0 and eqs.energy_spring(q_plus, qd_plus, p) < 1e-20
    lost = sum(dyn.energy_parts(y, p)) - sum(dyn.energy_parts(out, p))
    impact_loss = kinetic(q, qd, p) - kinetic(q_plus, qd_plus, p)
    assert impact_loss >= -1e-12
    assert lost == pytest.approx(spring + impact_loss, rel=1e-12, abs=1e-12)


def test_flight_angular_momentum_is_conserved_for_any_torques(model, p):
    """∂L_f/∂q̇_Tor (angular momentum about the COM) is constant in flight for
    any inputs (P_NOTES G4); the spring stays at its stop."""
    y0 = model.flight_state(-0.2, model.leg_shape(0.88), 0.1, 0.0, 1.2, (1.0, -2.0, 0.5, 1.5, 0.3))

    def f(t, y):
        dy = np.zeros_like(y)
        u = (20.0 * np.sin(9.0 * t), -15.0 + 30.0 * t)
        dyn.dynamics(dyn.FLIGHT, t, y, p, u, dy)
        return dy

    sol = solve_ivp(
        f, (0.0, 0.3), y0, method="DOP853", rtol=1e-11, atol=1e-12, t_eval=[0, 0.15, 0.3]
    )
    moment = [(eqs.mass_matrix(y[:N], p) @ y[N : 2 * N])[dyn.Q_TOR] for y in sol.y.T]
    assert np.ptp(moment) < 1e-8 * (1.0 + abs(moment[0]))
    assert abs(np.ptp(sol.y[:, :].T[:, 0])) > 1e-3  # the leg moved
    assert max(abs(dyn.spring_deflection(y[:N], p)) for y in sol.y.T) < 1e-9


def test_passive_run_conserves_energy_in_every_phase(passive_run, p):
    """u = 0: energy constant within flight, stance and flight again; at each
    impact it drops by exactly the closed-form kinetic-energy loss."""
    tr = passive_run
    names = [e.guard for e in tr.events]
    assert names[:2] == ["touchdown", "stopper"], names
    energy, mode = tr.observables["E_total"], tr.mode
    cuts = np.flatnonzero(np.diff(mode) != 0) + 1
    for seg in np.split(np.arange(len(energy)), cuts):
        assert np.ptp(energy[seg]) <= 1e-8 * energy[0]
    for e in tr.events[:2]:
        y_minus, y_plus = e.y_before[: 2 * N], e.y_after[: 2 * N]
        q = y_minus[:N]
        jump = y_minus[N:] - y_plus[N:]
        loss = 0.5 * jump @ eqs.mass_matrix(q, p) @ jump
        assert loss > 0.0
        before = sum(dyn.energy_parts(e.y_before, p))
        after = sum(dyn.energy_parts(e.y_after, p))
        assert before - after == pytest.approx(loss, rel=1e-8)
    td = tr.events[0]
    assert td.y_after[dyn.CHK_N] > 0.0  # Remark 5.5 holds on this landing
    np.testing.assert_allclose(
        eqs.toe_velocity(td.y_after[:N], td.y_after[N : 2 * N], p), 0.0, atol=1e-12
    )
    stop = tr.events[1]
    assert stop.y_after[dyn.CHK_B] > 0.0 and stop.y_after[dyn.CHK_TOE] > 0.0  # Remark 5.6
    # the unpowered leg folds in flight until the unilateral stop would have to pull
    assert names[2] == "stop_releases" and tr.outcome.status.name == "FELL"
    assert "(5.16)" in tr.outcome.reason
    y_end = tr.events[2].y_before
    _, lam = dyn.constrained(dyn.FLIGHT, y_end[:N], y_end[N : 2 * N], p, (0.0, 0.0))
    assert abs(lam[0]) < 1e-8


@pytest.mark.parametrize(
    ("slot", "value", "status"),
    [(dyn.CHK_N, -1.0, "CONTACT_LOST"), (dyn.CHK_T, 50.0, "SLIPPED"), (dyn.CHK_B, -0.1, "FELL")],
)
def test_invalid_touchdown_impact_is_an_outcome(model, p, slot, value, status):
    """A stance entered after an impact that pulls on the ground, leaves the
    friction cone (Remark 5.5) or extends the spring ends at once with that
    outcome and its reason; the record slots hold what the reset computed."""
    q = np.array([-0.1, model.leg_shape(0.9), 0.0, 0.0, 0.0, 0.0])
    q[dyn.Q_MLS] = model.mu * q[dyn.Q_LS]
    q[dyn.Y_CM] = -eqs.toe_position(q, p)[1]
    y = np.concatenate([q, np.zeros(N), [0.0, 1.0, 0.0, 0.0]])
    y[slot] = value
    tr = simulate(model, y, phase="stance", t_end=0.2, dt_sample=1e-3)
    assert tr.outcome.status.name == status, tr.outcome
    assert tr.t[-1] == 0.0


def test_generated_kinematics_are_THUMPER_md_5_3(model, p):
    """Hip to toe is −l u(ψ) with l = 2 d cos q_LS (5.3), ψ = q_Tor + q_LA,
    u(a) = (sin a, cos a); the knee at −d u(ψ + q_LS) from the hip; the torso
    COM at L_T u(q_Tor); and the mass-weighted bodies centre on (x_cm, y_cm)."""
    q, _ = random_state(model, p)
    pr = model.params
    psi = q[dyn.Q_TOR] + q[dyn.Q_LA]

    def unit(a):
        return np.array([np.sin(a), np.cos(a)])

    hip = eqs.hip_position(q, p)
    length = 2 * pr.d * np.cos(q[dyn.Q_LS])
    np.testing.assert_allclose(eqs.toe_position(q, p) - hip, -length * unit(psi), atol=1e-12)
    knee = eqs.knee_position(q, p)
    np.testing.assert_allclose(knee - hip, -pr.d * unit(psi + q[dyn.Q_LS]), atol=1e-12)
    torso = eqs.torso_position(q, p)
    np.testing.assert_allclose(torso - hip, pr.L_T * unit(q[dyn.Q_TOR]), atol=1e-12)
    thigh = hip - pr.c_Th * unit(psi + q[dyn.Q_LS])
    shin = knee - pr.c_Sh * unit(psi - q[dyn.Q_LS])
    centre = (pr.m_Tor * torso + pr.m_Th * thigh + pr.m_Sh * shin) / (pr.m_Tor + pr.m_Th + pr.m_Sh)
    np.testing.assert_allclose(centre, q[4:], atol=1e-12)


def test_generated_bias_is_the_euler_lagrange_remainder(model, p):
    """h = Σ_j ∂M/∂q_j q̇_j q̇ − ∂T/∂q + ∂V/∂q (Euler–Lagrange, M q̈ + h = B u),
    by central differences of the generated M, T and V; and B is (5.14)."""
    q, qd = random_state(model, p)
    eps = 1e-6
    dM = np.zeros((N, N))
    dT, dV = np.zeros(N), np.zeros(N)
    for j in range(N):
        e = np.zeros(N)
        e[j] = eps
        dM += (eqs.mass_matrix(q + e, p) - eqs.mass_matrix(q - e, p)) / (2 * eps) * qd[j]
        dT[j] = (eqs.kinetic_energy(q + e, qd, p) - eqs.kinetic_energy(q - e, qd, p)) / (2 * eps)
        dV[j] = (eqs.potential_energy(q + e, p) - eqs.potential_energy(q - e, p)) / (2 * eps)
    np.testing.assert_allclose(eqs.bias(q, qd, p), dM @ qd - dT + dV, rtol=1e-6, atol=1e-6)
    B = np.zeros((N, 2))
    B[dyn.Q_LA, 0], B[dyn.Q_MLS, 1] = model.params.n_LA, 1.0
    np.testing.assert_allclose(eqs.input_matrix(q, p), B)
    theta_b = dyn.spring_deflection(q, p)
    spring = 0.5 * model.params.k_T * theta_b**2
    assert eqs.energy_spring(q, qd, p) == pytest.approx(spring, rel=1e-12)  # (5.5)


def test_compiled_and_reference_paths_agree_on_a_passive_stride(model, passive_run):
    """The scipy reference path through touchdown, stance and the hard stop
    gives the compiled path's events and states."""
    ref = simulate(
        model, model.state(), phase="flight", t_end=0.3, dt_sample=1e-3, backend="reference"
    )
    assert [e.guard for e in ref.events] == [e.guard for e in passive_run.events][: len(ref.events)]
    for a, b in zip(ref.events, passive_run.events, strict=False):
        assert abs(a.t - b.t) < 1e-8
        np.testing.assert_allclose(a.y_after[: 2 * N], b.y_after[: 2 * N], atol=1e-6)


def test_drop_start_and_the_jump_metric(model, p):
    """The ``drop`` start is at rest with the toe at the given height and the
    spring on its stop; ``jump`` reads what a reset changes (zero COM velocity
    change at the hard stop, an energy loss at touchdown)."""
    from hopsim.metrics import evaluate
    from hopsim.params import ParameterError

    y = model.drop(height=0.1)
    assert eqs.toe_position(y[:N], p)[1] == pytest.approx(0.1, abs=1e-14)
    assert not y[N : 2 * N].any() and dyn.spring_deflection(y[:N], p) == pytest.approx(
        0.0, abs=1e-12
    )
    model.validate_state(y, dyn.FLIGHT)
    with pytest.raises(ParameterError, match="out of reach"):
        model.drop(leg_length=1.2)
    tr = simulate(model, y, phase="flight", t_end=0.3, dt_sample=1e-3)
    assert abs(evaluate(tr, "jump:liftoff:1:x_cmd")) < 1e-12
    assert evaluate(tr, "jump:touchdown:1:E_total") == pytest.approx(
        -evaluate(tr, "touchdown_loss:1")
    )
    assert evaluate(tr, "jump:touchdown:1:E_total") < 0.0
    assert evaluate(tr, "jump:touchdown:5:E_total") is None


def test_touchdown_section_lifts_to_a_pinned_resting_toe(model, p, passive_run):
    """A TD⁺ point lifted from the section has the toe at the origin and at
    rest, θ_B = 0, and passes the stance start checks; reducing the run's
    TD⁺ state and lifting it gives that state up to the toe's position."""
    sec = model.sections()["touchdown"]
    names = model.state_names
    y_run = passive_run.events[0].y_after
    y = sec.lift(names, sec.reduce(names, y_run))
    np.testing.assert_allclose(eqs.toe_position(y[:N], p), 0.0, atol=1e-12)
    np.testing.assert_allclose(eqs.toe_velocity(y[:N], y[N : 2 * N], p), 0.0, atol=1e-12)
    assert dyn.spring_deflection(y[:N], p) == pytest.approx(0.0, abs=1e-12)
    model.validate_state(y, dyn.STANCE)
    np.testing.assert_allclose(y[N : 2 * N], y_run[N : 2 * N], atol=1e-9)
    np.testing.assert_allclose(y[:4], y_run[:4], atol=1e-12)


def test_reduced_mass_matrices_5_20_5_47(model, p):
    """The multiplier solutions are P's reduced models: with q̇_e = Y q̇_s,
    Y = [I₄; Υ_q] in stance, D_s = Yᵀ D_e Y = A + m Υ_qᵀ Υ_q (5.47) and
    D_s q̈_s = Yᵀ (B u − h − D_e Ẏ q̇_s); in flight, Y_f maps q̇_f to q̇_e with
    q̇_mLS = μ q̇_LS and D_f = Y_fᵀ D_e Y_f (5.20) gives the same q̈_f."""
    q, qd = random_state(model, p)
    J = eqs.toe_jacobian(q, p)
    ups = -J[:, :4]  # Υ_q = ∂(p_cm − p_toe)/∂q_s: the toe Jacobian has J[:, 4:] = I₂
    np.testing.assert_allclose(J[:, 4:], np.eye(2), atol=1e-12)
    qd[4:] = ups @ qd[:4]  # toe at rest
    M = eqs.mass_matrix(q, p)
    m = p[0] + p[3] + p[6]
    Y = np.vstack([np.eye(4), ups])
    D_s = M[:4, :4] + m * ups.T @ ups
    np.testing.assert_allclose(Y.T @ M @ Y, D_s, rtol=1e-12)
    u = np.array([3.0, -8.0])
    rhs = eqs.input_matrix(q, p) @ u - eqs.bias(q, qd, p)
    qdd, _ = dyn.constrained(dyn.STANCE, q, qd, p, tuple(u))
    ydot_qd = np.concatenate([np.zeros(4), -np.asarray(eqs.toe_bias(q, qd, p))])  # Ẏ q̇_s
    np.testing.assert_allclose(D_s @ qdd[:4], Y.T @ (rhs - M @ ydot_qd), rtol=1e-9, atol=1e-9)
    # flight: q_f = (q_LA, q_LS, q_Tor, x_cm, y_cm)
    Y_f = np.zeros((N, 5))
    Y_f[[0, 1, 3, 4, 5], [0, 1, 2, 3, 4]] = 1.0
    Y_f[dyn.Q_MLS, 1] = model.mu
    qd_f = Y_f @ RNG.uniform(-1.0, 1.0, 5)
    rhs = eqs.input_matrix(q, p) @ u - eqs.bias(q, qd_f, p)
    qdd, _ = dyn.constrained(dyn.FLIGHT, q, qd_f, p, tuple(u))
    D_f = Y_f.T @ M @ Y_f
    np.testing.assert_allclose(qdd, Y_f @ np.linalg.solve(D_f, Y_f.T @ rhs), rtol=1e-9, atol=1e-9)


def test_guards_without_reference_counting_compile_first_on_a_fresh_machine(tmp_path):
    """The guards and the vector field are compiled without reference counting
    (dyn.NO_REFCOUNT), and the compiled functions they call inherit that
    unless they set their own: the toe's and the hip's heights create arrays.
    In a process with an empty numba cache the guards are compiled first, as
    a kernel on a fresh machine compiles them, and give the generated heights."""
    import os
    import subprocess
    import sys

    code = """
from hopsim.models.thumper import Thumper
from hopsim.models.thumper import dynamics as dyn
m = Thumper(); p = m.pack(); y = m.state(); dy = y.copy()
values = (dyn.guard(dyn.TOUCHDOWN, 0.0, y, p), dyn.guard(dyn.HIP_GROUND, 0.0, y, p))
dyn.vector_field(dyn.FLIGHT, 0.0, y, p, dy)
from hopsim.models.generated import thumper_eqs as eqs
q = y[:dyn.N_Q]
assert values == (eqs.toe_position(q, p)[1], eqs.hip_position(q, p)[1]), values
assert (dy[:dyn.N_Q] == y[dyn.N_Q:2 * dyn.N_Q]).all()
"""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path), "HOPSIM_CACHE_DIR": str(tmp_path)}
    run = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr[-2000:]


@pytest.mark.parametrize("mode", [dyn.FLIGHT, dyn.STANCE])
def test_phase_response_is_the_affine_part_of_the_phase_motion(model, p, mode):
    """q̈ is affine in u: phase_response's (q̈(0), ∂q̈/∂u_LA, ∂q̈/∂u_LS), from one
    factor of the phase's mass matrix, against phase_motion at u = 0, e1, e2
    and at a random u (flight: the spring locked, so q_mLS = μ q_LS)."""
    for _ in range(5):
        q, qd = random_state(model, p)
        if mode == dyn.FLIGHT:
            q[dyn.Q_MLS], qd[dyn.Q_MLS] = model.mu * q[dyn.Q_LS], model.mu * qd[dyn.Q_LS]
        q, qd = tuple(q), tuple(qd)
        f0, g1, g2 = dyn.phase_response(mode, q, qd, p)
        at = [
            np.array(dyn.phase_motion(mode, q, qd, p, u)[:N])
            for u in ((0.0, 0.0), (1.0, 0.0), (0.0, 1.0))
        ]
        scale = 1.0 + np.abs(at[0]).max()
        np.testing.assert_allclose(f0, at[0], rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(g1, at[1] - at[0], rtol=0, atol=1e-11 * scale)
        np.testing.assert_allclose(g2, at[2] - at[0], rtol=0, atol=1e-11 * scale)
        u = RNG.uniform(-30.0, 30.0, 2)
        affine = np.array(f0) + u[0] * np.array(g1) + u[1] * np.array(g2)
        np.testing.assert_allclose(
            affine, dyn.phase_motion(mode, q, qd, p, tuple(u))[:N], rtol=0, atol=1e-11 * scale
        )


def test_a_passive_stance_that_starts_outside_the_cone_slips(model):
    """From the apex at 1.6 m/s the touchdown impact leaves the toe with
    |F^T|/F^N = 1.2 > μ_s = 0.7 at the first instant of stance: the run ends
    there as slipped, at the touchdown, with the reason (before, the guard
    watched only crossings, and a stance that started outside ran on); the
    force just after the impact pushes (F^N > 0) but outside the cone, and
    with the cone disabled the same start runs on to the hard stop."""
    y = model.state()
    y[model.state_names.index("x_cmd")] = 1.6
    strict = simulate(model, y, phase="flight", stop_at="stopper", t_end=1.0, dt_sample=0.0)
    assert strict.outcome.status.name == "SLIPPED"
    assert "already at the start of stance" in strict.outcome.reason
    (td,) = strict.events
    assert td.guard == "touchdown" and strict.t_final == td.t
    loose = simulate(model, y, phase="flight", stop_at="stopper", t_end=1.0, dt_sample=1e-3,
                     disable=("friction_cone",))  # fmt: skip
    assert loose.outcome.ok and loose.events[0].t == pytest.approx(td.t, abs=1e-12)
    f = model.observables(td.y_after[None, :], np.array([dyn.STANCE]))
    assert f["F_N"][0] > 0.0 and abs(f["F_T"][0]) > model.params.mu_s * f["F_N"][0]


def test_phase_spread_reads_each_stretch_of_a_phase(passive_run, p):
    """``phase_spread:NAME:PHASE`` is the largest max − min over one stretch
    of a phase: on a toy series by hand, and on the passive run the energy
    (u = 0) and the observable p_Tor = (M q̇)_Tor in flight stay constant
    while p_Tor jumps at the impacts between the stretches."""
    from hopsim.metrics import evaluate, phase_spread
    from hopsim.params import ParameterError

    values = np.array([0.0, 1.0, 5.0, 7.0, 2.0, 2.5, 9.0])
    mode = np.array([0, 0, 1, 1, 0, 0, 1])
    assert phase_spread(values, mode, 0) == 1.0  # stretches [0, 1] and [2, 2.5]
    assert phase_spread(values, mode, 1) == 2.0  # [5, 7]; the last stretch has one sample
    assert phase_spread(values, np.ones(7, dtype=int), 0) is None
    tr = passive_run
    obs = tr.observables
    flight = tr.mode == dyn.FLIGHT
    rows = tr.y[flight]
    p_tor = [(eqs.mass_matrix(y[:N], p) @ y[N : 2 * N])[dyn.Q_TOR] for y in rows[:5]]
    np.testing.assert_allclose(obs["p_Tor"][flight][:5], p_tor, rtol=1e-14, atol=1e-14)
    assert evaluate(tr, "phase_spread:E_total:stance") < 1e-8 * obs["E_total"][0]
    assert evaluate(tr, "phase_spread:p_Tor:flight") < 1e-9
    assert np.ptp(obs["p_Tor"][flight]) > 1e-3  # the impacts change it
    with pytest.raises(ParameterError, match="no phase 'air'"):
        evaluate(tr, "phase_spread:E_total:air")
