"""Thumper's hybrid dynamics, compiled: flight and stance as constrained
versions of the unconstrained 6-DOF model (5.6)–(5.15), the touchdown and the
hard-stop impacts, and the guards.

Every phase integrates the full q_e = (q_LA, q_LS, q_mLS, q_Tor, x_cm, y_cm)
and its rates. A phase's holonomic constraints c(q) = 0 (Jacobian E, so that
E q̇ = 0 and E q̈ + Ė q̇ = 0) enter by Lagrange multipliers: with the generated
M(q), h(q, q̇), B (:mod:`..generated.thumper_eqs`)

    [ M  −Eᵀ ] [ q̈ ]   [ B u − h ]
    [ E   0  ] [ λ  ] = [ −Ė q̇   ],

The phases solve it through their own Lagrangians instead (:func:`constrained`):
the constraint substituted into the full one and generated in the phase's
reduced coordinates, so a phase's right-hand side is straight-line code
with no multiplier system (three to four times cheaper than the numerical
solve of the block system above, which the impacts keep: :func:`kkt_solve`).
This is the reduced model of P written in the full coordinates:

* flight (5.16)–(5.33): the spring locked at θ_B = 0, q_mLS = μ q_LS with
  μ = μ1/μ2, E_f = [0 −μ 1 0 0 0] (5.18), (5.78); 5 DOF. λ is the stop's
  torque on the motor shaft; the stop is unilateral, so the locked flight holds
  only while λ ≥ 0 (P assumes it: a controller keeps the spring on its stop);
  below, the spring would leave the stop, which P's flight model excludes, and
  the run ends with that reason;
* stance (5.34)–(5.60): the toe pinned, E_s = ∂p_toe/∂q_e; 4 DOF. λ is then
  the ground reaction on the toe, F_toe = (F^T, F^N) — the corrected (5.57)
  (P_NOTES E11), equal to m (ẍ_cm, ÿ_cm + g) because D_e = blkdiag(A, m I₂).

Impacts (rigid, inelastic; the same block system with b = (M q̇⁻, 0)):

* touchdown (5.62)–(5.76): the toe comes to rest, the spring free; the impulse
  on the toe is F↑ = m (v_cm⁺ − v_cm⁻) (5.73);
* hard stop (5.77)–(5.87) at θ_B = 0 in stance: E_f q̇⁺ = 0, v_cm unchanged
  (5.87), impulse F_stopper↑ = −E_f q̇⁻/ν (5.85)–(5.86);
* lift-off with the spring compressed, at F^N = 0 (P §6.7, on Fig. 6.14:
  stance ends when "either the spring deflection becomes zero or the vertical
  component of the ground reaction force becomes zero", the elastic energy
  "dissipated into heat in the actuator"): the motor put on the stop, q_mLS
  := μ q_LS (the toe stays where it is: only the motor side moves), then the
  hard-stop impact, so flight starts on the stop as (5.16) requires.

Their validity checks (Remarks 5.5, 5.6; and THUMPER.md's θ̇_B⁺ ≤ 0) are kept
in four record slots of the state, read by start-violation guards of the phase
that follows (so an invalid impact ends the run as an outcome with a reason).
"""

from __future__ import annotations

import math

import numpy as np

from ...jit import njit
from ..generated import thumper_eqs as eqs
from ..generated import thumper_flight_eqs as flight_eqs
from ..generated import thumper_stance_eqs as stance_eqs

N_Q = 6
Q_LA, Q_LS, Q_MLS, Q_TOR, X_CM, Y_CM = range(N_Q)
# record slots: touchdown impulse (F↑T, F↑N), spring check, toe-rate check
CHK_T, CHK_N, CHK_B, CHK_TOE = range(2 * N_Q, 2 * N_Q + 4)
N_STATE = 2 * N_Q + 4
COORDS = eqs.COORDINATES
STATE_NAMES = (
    *COORDS,
    *(c + "d" for c in COORDS),
    "chk_FT",
    "chk_FN",
    "chk_spring",
    "chk_toe_rate",
)
N_EQ = len(eqs.PARAMETERS)  # the generated module's parameters come first
P_M_TOR, P_M_TH, P_M_SH, P_J_MLS, P_K_T, P_MU1, P_MU2, P_G = 0, 3, 6, 12, 13, 14, 15, 17
P_MU_S, P_ULA_MAX, P_ULS_MAX = N_EQ, N_EQ + 1, N_EQ + 2
N_P = N_EQ + 3
assert eqs.PARAMETERS[P_MU1] == "mu1" and eqs.PARAMETERS[P_MU2] == "mu2"
assert eqs.PARAMETERS[P_G] == "g" and eqs.PARAMETERS[P_J_MLS] == "J_mLS"
assert eqs.PARAMETERS[P_K_T] == "k_T" and eqs.PARAMETERS[P_M_SH] == "m_Sh"
assert flight_eqs.PARAMETERS == stance_eqs.PARAMETERS == eqs.PARAMETERS

FLIGHT, STANCE = 0, 1
NO_INPUT = (0.0, 0.0)
# numba's option _nrt=False compiles a function without reference counting.
# The vector field and the guards take arrays and pass them on to compiled
# functions, and numba otherwise increments and decrements the arrays'
# reference counts (atomic operations) around those calls: a quarter of a
# passive stride's time (bench/bench_thumper_stride.py). A function so compiled
# cannot create an array (numba refuses to compile one that does), and the
# compiled functions it calls inherit the setting unless they set their own
# ({"_nrt": True} for one that creates arrays): so the guards read points
# through the generated tuple kinematics (``*_kinematics``).
NO_REFCOUNT = {"_nrt": False}


@njit(cache=True, inline="always", error_model="numpy")
def spring_deflection(q, p):
    """θ_B = μ1 q_LS − μ2 q_mLS (5.4); admissible θ_B ≤ 0."""
    return p[P_MU1] * q[Q_LS] - p[P_MU2] * q[Q_MLS]


@njit(cache=True, inline="always", error_model="numpy")
def flight_constraint(p):
    """E_f = [0 −μ 1 0 0 0] (5.18), (5.78): q̇_mLS = μ q̇_LS, μ = μ1/μ2."""
    e = np.zeros((1, N_Q))
    e[0, Q_LS] = -p[P_MU1] / p[P_MU2]
    e[0, Q_MLS] = 1.0
    return e


@njit(cache=True, error_model="numpy")
def kkt_solve(M, rhs, E, e_rhs):
    """(x, λ) with [M −Eᵀ; E 0] (x, λ) = (rhs, e_rhs) for a positive definite
    M (n × n) and E (k × n) of full rank: the Cholesky factor M = L Lᵀ, the
    solves M⁻¹ rhs and M⁻¹ Eᵀ, then (E M⁻¹ Eᵀ) λ = e_rhs − E M⁻¹ rhs and
    x = M⁻¹ rhs + M⁻¹ Eᵀ λ."""
    n, k = M.shape[0], E.shape[0]
    L = np.zeros((n, n))
    for j in range(n):
        acc = M[j, j]
        for m in range(j):
            acc -= L[j, m] * L[j, m]
        L[j, j] = math.sqrt(acc)
        for i in range(j + 1, n):
            acc = M[i, j]
            for m in range(j):
                acc -= L[i, m] * L[j, m]
            L[i, j] = acc / L[j, j]
    # columns: rhs, then the rows of E (the columns of Eᵀ); solved in place
    X = np.empty((n, k + 1))
    X[:, 0] = rhs
    X[:, 1:] = E.T
    for c in range(k + 1):
        for i in range(n):  # L z = b
            acc = X[i, c]
            for m in range(i):
                acc -= L[i, m] * X[m, c]
            X[i, c] = acc / L[i, i]
        for i in range(n - 1, -1, -1):  # Lᵀ x = z
            acc = X[i, c]
            for m in range(i + 1, n):
                acc -= L[m, i] * X[m, c]
            X[i, c] = acc / L[i, i]
    S = np.empty((k, k))
    r = np.empty(k)
    for a in range(k):
        acc = e_rhs[a]
        for i in range(n):
            acc -= E[a, i] * X[i, 0]
        r[a] = acc
        for b in range(k):
            acc = 0.0
            for i in range(n):
                acc += E[a, i] * X[i, b + 1]
            S[a, b] = acc
    lam = eqs.solve(S, r)
    x = X[:, 0].copy()
    for b in range(k):
        for i in range(n):
            x[i] += X[i, b + 1] * lam[b]
    return x, lam


@njit(cache=True, inline="always", error_model="numpy")
def flight_coordinates(q):
    """q_f = (q_LA, q_LS, q_Tor, x_cm, y_cm) of q_e (or of its rates): the
    flight's reduced coordinates, q_mLS = μ q_LS left out (5.18)."""
    return q[Q_LA], q[Q_LS], q[Q_TOR], q[X_CM], q[Y_CM]


@njit(cache=True, inline="always", error_model="numpy")
def stance_coordinates(q):
    """q_s = (q_LA, q_LS, q_mLS, q_Tor) of q_e (or of its rates): the
    stance's reduced coordinates, the COM given by the pinned toe (5.36)."""
    return q[Q_LA], q[Q_LS], q[Q_MLS], q[Q_TOR]


@njit(cache=True, inline="always", error_model="numpy")
def phase_motion(mode, q, qd, p, u):
    """(q̈_LA, q̈_LS, q̈_mLS, q̈_Tor, ẍ_cm, ÿ_cm, λ0, λ1) of the phase ``mode``,
    the multiplier system of the module docstring solved through each phase's
    own Lagrangian (generated in its reduced coordinates,
    :mod:`..generated.thumper_flight_eqs` and
    :mod:`..generated.thumper_stance_eqs`, no multipliers to solve for; equal
    to the full system up to rounding, tests/test_thumper.py); a tuple, no
    allocation. Flight: q̈_mLS = μ q̈_LS and λ0 the locked spring's torque on
    the motor shaft, the q_mLS row of M q̈ + h − B u = Eᵀ λ, i.e. J_mLS q̈_mLS −
    μ2 k_T θ_B − u_LS (q_mLS enters K^tr and the spring alone, (B.3), (5.5));
    λ1 = 0. Stance: (λ0, λ1) the ground reaction (F^T, F^N) = m (ẍ_cm, ÿ_cm +
    g) on the toe (the corrected (5.57): the COM rows of the full system)."""
    if mode == FLIGHT:
        mu = p[P_MU1] / p[P_MU2]
        a_la, a_ls, a_tor, a_x, a_y = flight_eqs.accelerations(
            flight_coordinates(q), flight_coordinates(qd), p, u
        )
        a_mls = mu * a_ls
        theta_b = p[P_MU1] * q[Q_LS] - p[P_MU2] * q[Q_MLS]  # (5.4)
        stop = p[P_J_MLS] * a_mls - p[P_MU2] * p[P_K_T] * theta_b - u[1]
        return a_la, a_ls, a_mls, a_tor, a_x, a_y, stop, 0.0
    a_la, a_ls, a_mls, a_tor, _, _, a_x, a_y = stance_eqs.com_motion(
        stance_coordinates(q), stance_coordinates(qd), p, u
    )
    m = p[P_M_TOR] + p[P_M_TH] + p[P_M_SH]
    return a_la, a_ls, a_mls, a_tor, a_x, a_y, m * a_x, m * (a_y + p[P_G])


@njit(cache=True, inline="always", error_model="numpy")
def phase_response(mode, q, qd, p):
    """(q̈ at u = 0, ∂q̈/∂u_LA, ∂q̈/∂u_LS) of the phase ``mode``, each the six
    of q_e as in :func:`phase_motion` (q̈ is affine in u): one factor of the
    phase's mass matrix for the three (the generated ``accelerations_affine``
    and ``com_motion_affine``), where three calls of :func:`phase_motion`
    would factor it three times."""
    if mode == FLIGHT:
        mu = p[P_MU1] / p[P_MU2]
        r = flight_eqs.accelerations_affine(flight_coordinates(q), flight_coordinates(qd), p)
        return (
            (r[0], r[1], mu * r[1], r[2], r[3], r[4]),
            (r[5], r[6], mu * r[6], r[7], r[8], r[9]),
            (r[10], r[11], mu * r[11], r[12], r[13], r[14]),
        )
    r = stance_eqs.com_motion_affine(stance_coordinates(q), stance_coordinates(qd), p)
    return (
        (r[0], r[1], r[2], r[3], r[4], r[5]),
        (r[6], r[7], r[8], r[9], r[10], r[11]),
        (r[12], r[13], r[14], r[15], r[16], r[17]),
    )


@njit(cache=True, inline="always", error_model="numpy")
def state_q(y):
    """(q, q̇) of a state as tuples (no array views)."""
    return (y[0], y[1], y[2], y[3], y[4], y[5]), (y[6], y[7], y[8], y[9], y[10], y[11])


@njit(cache=True, error_model="numpy")
def constrained(mode, q, qd, p, u):
    """(q̈, λ) of the phase ``mode`` as arrays (:func:`phase_motion`): flight
    λ (1) the locked spring's torque on the motor shaft; stance λ (2) the
    ground reaction (F^T, F^N) on the toe."""
    m = phase_motion(mode, q, qd, p, u)
    qdd = np.empty(N_Q)
    for i in range(N_Q):
        qdd[i] = m[i]
    lam = np.empty(1 if mode == FLIGHT else 2)
    for i in range(lam.shape[0]):
        lam[i] = m[N_Q + i]
    return qdd, lam


@njit(cache=True, error_model="numpy")
def impact(q, qd_minus, p, E):
    """(q̇⁺, Λ): [M −Eᵀ; E 0] (q̇⁺, Λ) = (M q̇⁻, 0), the rigid impact with the
    velocity constraints E q̇⁺ = 0 (so M (q̇⁺ − q̇⁻) = Eᵀ Λ)."""
    M = eqs.mass_matrix(q, p)
    return kkt_solve(M, M @ qd_minus, E, np.zeros(E.shape[0]))


@njit(cache=True, error_model="numpy")
def touchdown_impact(q, qd_minus, p):
    """Δ_f→s (5.62)–(5.76): q̇⁺ with the toe at rest (spring free) and the
    impulse (F↑T, F↑N) = m (v_cm⁺ − v_cm⁻) (5.73) on the toe."""
    return impact(q, qd_minus, p, eqs.toe_jacobian(q, p))


@njit(cache=True, error_model="numpy")
def stopper_impact(q, qd_minus, p):
    """The hard stop at θ_B = 0 (5.77)–(5.87): q̇⁺ with E_f q̇⁺ = 0 and the
    stopper impulse F_stopper↑ = −E_f q̇⁻/ν (> 0 when the stop pushes)."""
    qd_plus, lam = impact(q, qd_minus, p, flight_constraint(p))
    return qd_plus, lam[0]


@njit(cache=True, inline="always", error_model="numpy")
def split(y):
    return y[:N_Q], y[N_Q : 2 * N_Q]


@njit(cache=True, inline="always", error_model="numpy")
def write_rates(qd, qdd, dy):
    """ẏ = (q̇, q̈) into ``dy`` from q̇ and the first six entries of ``qdd``;
    the record slots held (rate 0)."""
    for i in range(N_Q):
        dy[i] = qd[i]
        dy[N_Q + i] = qdd[i]
    for i in range(2 * N_Q, N_STATE):
        dy[i] = 0.0


@njit(cache=True, inline="always", error_model="numpy")
def dynamics(mode, t, y, p, u, dy):
    """ẏ of flight or stance with inputs u = (u_LA, u_LS); record slots held.
    Inlined into its callers (one call level fewer: a passive stride 10 %
    faster, bench/bench_thumper_stride.py)."""
    q, qd = state_q(y)
    write_rates(qd, phase_motion(mode, q, qd, p, u), dy)


@njit(cache=True, error_model="numpy", **NO_REFCOUNT)
def vector_field(mode, t, y, p, dy):
    """The passive Thumper: :func:`dynamics` with u = 0."""
    dynamics(mode, t, y, p, NO_INPUT, dy)


@njit(cache=True, error_model="numpy")
def ground_reaction(y, p, u):
    """(F^T, F^N) on the toe in stance: the multiplier λ, the corrected (5.57)."""
    q, qd = state_q(y)
    m = phase_motion(STANCE, q, qd, p, u)
    return m[6], m[7]


(
    TOUCHDOWN,
    COM_GROUND,
    TORSO_FLIGHT,
    KNEE_FLIGHT,
    STOPPER_PULLS,
    TOE_SINKS,
    STOPPER,
    HIP_GROUND,
    TORSO_STANCE,
    KNEE_STANCE,
    IMPULSE_PULLS,
    IMPULSE_SLIPS,
    IMPACT_EXTENDS,
    UNLOADED,
    FRICTION_CONE,
    STOP_HOLDS,
) = range(16)
STOP_MARGIN = 1e-9  # N m: a force-free flight (λ = 0 up to rounding) keeps the stop


@njit(cache=True, error_model="numpy", **NO_REFCOUNT)
def height(toe, q, qd, p):
    """The toe's height (``toe`` true) or the hip's, from the generated
    tuple kinematics (no arrays, so no reference counting)."""
    return (eqs.toe_kinematics(q, qd, p) if toe else eqs.hip_kinematics(q, qd, p))[0][1]


@njit(cache=True, error_model="numpy", **NO_REFCOUNT)
def actuated_guard(k, t, y, p, u):
    """Guard values with inputs u = (u_LA, u_LS); see the model's GUARDS."""
    q, qd = state_q(y)
    if k == TOUCHDOWN:
        return height(True, q, qd, p)
    if k == COM_GROUND:
        return q[Y_CM]
    if k in (TORSO_FLIGHT, TORSO_STANCE):
        return math.cos(q[Q_TOR])
    if k in (KNEE_FLIGHT, KNEE_STANCE):  # the knee straight, q_LS = 0 (5.3)
        return q[Q_LS]
    if k == STOPPER_PULLS:  # Remark 5.6: F_stopper↑ > 0
        return y[CHK_B]
    if k == TOE_SINKS:  # Remark 5.6: ṗ_toe^v⁺ > 0
        return y[CHK_TOE]
    if k == STOPPER:  # θ_B reaches 0 from below
        return spring_deflection(q, p)
    if k == HIP_GROUND:
        return height(False, q, qd, p)
    if k == IMPULSE_PULLS:  # Remark 5.5: F↑N > 0
        return y[CHK_N]
    if k == IMPULSE_SLIPS:  # Remark 5.5: |F↑T| ≤ μ_s F↑N
        return p[P_MU_S] * y[CHK_N] - abs(y[CHK_T])
    if k == IMPACT_EXTENDS:  # THUMPER.md: the touchdown must not extend the spring
        return y[CHK_B]
    if k == STOP_HOLDS:  # the unilateral stop can only push: λ ≥ 0 (5.16) holds
        return phase_motion(FLIGHT, q, qd, p, u)[6] + STOP_MARGIN
    f_t, f_n = ground_reaction(y, p, u)
    if k == UNLOADED:  # (5.58): lift-off at F^N = 0 (P §6.7)
        return f_n
    return p[P_MU_S] * f_n - abs(f_t)  # FRICTION_CONE, (5.59)


@njit(cache=True, error_model="numpy", **NO_REFCOUNT)
def guard(k, t, y, p):
    """Guard values of the passive Thumper."""
    return actuated_guard(k, t, y, p, NO_INPUT)


@njit(cache=True, error_model="numpy")
def reset(k, t, y, p, out):
    """Touchdown: Δ_f→s, recording (F↑T, F↑N) and −θ̇_B⁺. Hard stop: the
    stopper impact, q_mLS := μ q_LS (θ_B = 0 exactly), recording F_stopper↑
    and ṗ_toe^v⁺. Unloaded (F^N = 0 with the spring compressed, P §6.7): the
    same reset, whose q_mLS := μ q_LS now moves the motor onto the stop (the
    spring's potential energy lost, "dissipated into heat in the actuator")
    before the stopper impact; its checks are those of Remark 5.6."""
    out[:] = y
    q, qd = split(y)
    if k == TOUCHDOWN:
        qd_plus, lam = touchdown_impact(q, qd, p)
        out[N_Q : 2 * N_Q] = qd_plus
        out[CHK_T], out[CHK_N] = lam[0], lam[1]
        out[CHK_B] = -spring_deflection(qd_plus, p)  # −θ̇_B⁺ (θ_B is linear in q)
        out[CHK_TOE] = 0.0
    elif k in (STOPPER, UNLOADED):
        qd_plus, f_stop = stopper_impact(q, qd, p)
        out[Q_MLS] = p[P_MU1] / p[P_MU2] * q[Q_LS]
        out[N_Q : 2 * N_Q] = qd_plus
        out[CHK_T], out[CHK_N] = 0.0, 0.0
        out[CHK_B] = f_stop
        out[CHK_TOE] = eqs.toe_velocity(out[:N_Q], qd_plus, p)[1]


@njit(cache=True, error_model="numpy")
def energy_parts(y, p):
    """(torso, links, transmission, spring, gravity): the generated parts of
    K_e (5.7) and V_e (5.10)–(5.11)."""
    q, qd = split(y)
    return (
        eqs.energy_torso(q, qd, p),
        eqs.energy_links(q, qd, p),
        eqs.energy_transmission(q, qd, p),
        eqs.energy_spring(q, qd, p),
        eqs.energy_gravity(q, qd, p),
    )


@njit(cache=True, error_model="numpy")
def observe(y, mode, p, u):
    """Per sample: the five energy parts, (F^T, F^N) in stance, θ_B, toe (x, y),
    θ̇_B, the toe velocity, in flight the stop's torque λ on the motor
    shaft (:func:`phase_motion`; the locked flight (5.16) needs λ ≥ 0), and
    p_Tor = ∂L/∂q̇_Tor = (M q̇)_Tor, the angular momentum about the COM
    (constant in flight whatever the torques: they act between the bodies)."""
    n = y.shape[0]
    out = np.zeros((n, 15))
    for i in range(n):
        yi = y[i]
        out[i, 0], out[i, 1], out[i, 2], out[i, 3], out[i, 4] = energy_parts(yi, p)
        if mode[i] == STANCE:
            out[i, 5], out[i, 6] = ground_reaction(yi, p, (u[i, 0], u[i, 1]))
        else:
            q_i, qd_i = state_q(yi)
            out[i, 13] = phase_motion(FLIGHT, q_i, qd_i, p, (u[i, 0], u[i, 1]))[6]
        q = yi[:N_Q]
        out[i, 7] = spring_deflection(q, p)
        toe = eqs.toe_position(q, p)
        out[i, 8], out[i, 9] = toe[0], toe[1]
        qd = yi[N_Q : 2 * N_Q]
        out[i, 10] = spring_deflection(qd, p)  # θ_B is linear in q
        out[i, 11], out[i, 12] = eqs.toe_velocity(q, qd, p)
        out[i, 14] = (eqs.mass_matrix(q, p)[Q_TOR] * qd).sum()
    return out
