"""The virtual constraints of the compliant HZD controller and their
input–output linearisation, Poulakakis (2009) §6.2–6.3.

Every output is y = q_c − h^d(σ(q)) with σ a scalar phase variable, so with
q̈ of the plant's constrained dynamics, affine in u: q̈ = f0 + G u
(:func:`hopsim.models.thumper.dynamics.phase_response` gives f0 and G)

    ÿ = W q̈ + c,   W = ∂q_c/∂q − h^d' ∂σ/∂q,   c = (J̇ q̇ of q_c) − h^d'' σ̇²,

and (6.28)–(6.29) give u from (W G) u = v − c − W f0 with
v = −K_P/ε² y − K_V/ε ẏ: the output error obeys ÿ = v exactly (unless
the controller saturates the motors, :func:`saturated`).

Stance (6.2)–(6.12): q_c = (q_Tor, q_mLS), θ = −3π/2 + q_LA + q_Tor (6.3).

* torso (6.4): the Bézier polynomial of (α_s,(0,1), α_s,(1,1), α_s,(2,1),
  α_s,(3,1), β_s,Tor, β_s,Tor, β_s,Tor) (β_s,Tor, β_s,mLS and β_f as the
  outer loop holds them, :mod:`.slots`) (the tie (6.10)) in
  s_Tor = (θ − θ_Tor^min)/(β_s,set − θ_Tor^min) (6.6), β_s,Tor beyond s_Tor = 1;
* motor (6.7): in compression (κ = sc) the held ᾱ_s,(−1,2) plus the
  correction polynomial (6.51)–(6.54), Σ α_corr,k s_corr^k with
  s_corr = (θ − θ̄^min)/(θ̄_mLS^min − θ̄^min), until the angle where it
  reaches zero with its first two derivatives (6.63), then 0 (THUMPER.md
  §4: implied by Remark 6.9); afterwards the Bézier polynomial of
  (ᾱ, ᾱ, ᾱ, α_s,(3,2), β_s,mLS, β_s,mLS, β_s,mLS) (the ties (6.9)–(6.10)) in
  s_mLS = (θ − θ_mLS^min)/(β_s,set − θ_mLS^min) (6.8), ᾱ below 0 and
  β_s,mLS beyond 1.

Both stance polynomials join their constant end values at s = 1 (θ =
β_s,set) with two derivatives, not three. The join is where injection ends
(si → sd), so in si the polynomials run on past s = 1: the step that
overshoots the event integrates their smooth continuation, and only up to
the event (located on its dense output) do the two agree. With the join
in that step instead, DOP853 (order 8) shrank its steps to ~1 ns before
the event (bench/bench_thumper_hzd.py).

Flight (6.14)–(6.17): q_c = (p_toe^h − x_cm, q_LS), σ = s_f = ℓ/ℓ^max with
ℓ = x_cm − x_cm^f+ (6.15); Bézier polynomials of (α_f,(0,1) … α_f,(5,1), β_f)
and (α_f,(0,2) … α_f,(6,2)) (6.16). Beyond s_f = 1 (a late touchdown, on
which P says nothing, Remark 6.11) the constraints hold their values at
s_f = 1 (our choice: an extrapolated polynomial flings the leg).
"""

from __future__ import annotations

import math

from ...jit import njit
from ...models.generated import thumper_eqs as eqs
from ...models.thumper import dynamics as tdyn
from ...models.thumper.dynamics import NO_REFCOUNT
from ..bezier import bezier
from .slots import M_ORDER, PH, PL, SC, SI, Q, S, Z

I_LA, I_LS, I_MLS, I_TOR, I_X = 0, 1, 2, 3, 4  # positions in q_e (the generated order)
assert M_ORDER == 6  # the coefficient tuples below have seven entries


@njit(cache=True, inline="always", error_model="numpy")
def configuration(y, at):
    """(q, q̇) of Thumper as tuples, q_e = (q_LA, q_LS, q_mLS, q_Tor, x_cm,
    y_cm), read by name."""
    q = (y[at[S.q_LA]], y[at[S.q_LS]], y[at[S.q_mLS]], y[at[S.q_Tor]], y[at[S.x_cm]], y[at[S.y_cm]])
    qd = (
        y[at[S.q_LAd]],
        y[at[S.q_LSd]],
        y[at[S.q_mLSd]],
        y[at[S.q_Tord]],
        y[at[S.x_cmd]],
        y[at[S.y_cmd]],
    )
    return q, qd


@njit(cache=True, inline="always", error_model="numpy")
def leg_angle(q):
    """(6.3): θ = −3π/2 + q_LA + q_Tor."""
    return -1.5 * math.pi + q[I_LA] + q[I_TOR]


@njit(cache=True, error_model="numpy")
def polynomial(a, s):
    """(h, h', h'') of the power series Σ a_k s^k (the correction (6.53))."""
    h = d1 = d2 = 0.0
    for k in range(len(a) - 1, -1, -1):
        d2 = d2 * s + 2.0 * d1
        d1 = d1 * s + h
        h = h * s + a[k]
    return h, d1, d2


@njit(cache=True, error_model="numpy", **NO_REFCOUNT)
def torso_constraint(theta, p, at):
    """(h, dh/dθ, d²h/dθ²) of the torso constraint (6.4), (6.6), (6.10)."""
    beta = p[at[Z.beta_Tor_lqr]]
    c = (p[at[Z.alpha_Tor0]], p[at[Z.alpha_Tor1]], p[at[Q.alpha_Tor2]], p[at[Q.alpha_Tor3]],
         beta, beta, beta)  # fmt: skip
    lo = p[at[Z.theta_Tor_min]]
    span = p[at[Z.beta_set]] - lo
    s = (theta - lo) / span
    if s > 1.0 and p[at[Z.kappa]] != SI:
        return beta, 0.0, 0.0
    b, b1, b2 = bezier(c, s)
    return b, b1 / span, b2 / (span * span)


@njit(cache=True, error_model="numpy", **NO_REFCOUNT)
def motor_constraint(theta, p, at):
    """(h, dh/dθ, d²h/dθ²) of the motor constraint: (6.51)–(6.54) in
    compression, (6.7)–(6.10) afterwards (module docstring)."""
    hold = p[at[Q.alpha_mLS_hold]]
    if p[at[Z.kappa]] == SC:
        if theta >= p[at[Z.theta_corr_end]]:
            return hold, 0.0, 0.0
        lo = p[at[Q.theta_min_bar]]
        span = p[at[Q.theta_mLS_min_bar]] - lo
        a = (p[at[Z.corr0]], p[at[Z.corr1]], p[at[Z.corr2]], p[at[Z.corr3]], p[at[Z.corr4]])
        h, h1, h2 = polynomial(a, (theta - lo) / span)
        return hold + h, h1 / span, h2 / (span * span)
    lo = p[at[Z.theta_mLS_min]]
    span = p[at[Z.beta_set]] - lo
    s = (theta - lo) / span
    if s < 0.0:
        return hold, 0.0, 0.0
    beta = p[at[Z.beta_mLS_lqr]]
    if s > 1.0 and p[at[Z.kappa]] != SI:
        return beta, 0.0, 0.0
    b, b1, b2 = bezier((hold, hold, hold, p[at[Q.alpha_mLS3]], beta, beta, beta), s)
    return b, b1 / span, b2 / (span * span)


@njit(cache=True, error_model="numpy", **NO_REFCOUNT)
def stance_outputs(q, qd, p, at):
    """(y, ẏ, W, c) of the stance outputs (6.2) (6.51 in compression), each a
    tuple (W by rows: ÿ_i = W_i · q̈ + c_i)."""
    theta = leg_angle(q)
    thetad = qd[I_LA] + qd[I_TOR]
    h, h1, h2 = torso_constraint(theta, p, at)  # on q_Tor
    g, g1, g2 = motor_constraint(theta, p, at)  # on q_mLS
    return (
        (q[I_TOR] - h, q[I_MLS] - g),
        (qd[I_TOR] - h1 * thetad, qd[I_MLS] - g1 * thetad),
        ((-h1, 0.0, 0.0, 1.0 - h1, 0.0, 0.0), (-g1, 0.0, 1.0, -g1, 0.0, 0.0)),
        (-h2 * thetad * thetad, -g2 * thetad * thetad),
    )


@njit(cache=True, error_model="numpy", **NO_REFCOUNT)
def flight_outputs(q, qd, p, at):
    """(y, ẏ, W, c) of the flight outputs (6.14)–(6.17), as
    :func:`stance_outputs`."""
    l_max = p[at[Q.l_max]]
    s = (q[I_X] - p[at[Z.x_cm_f]]) / l_max
    sd = qd[I_X] / l_max
    if s > 1.0:  # a late touchdown: the constraints hold their end values
        s, sd = 1.0, 0.0
    toe = (p[at[Z.alpha_f01]], p[at[Z.alpha_f11]], p[at[Q.alpha_f21]], p[at[Q.alpha_f31]],
           p[at[Q.alpha_f41]], p[at[Q.alpha_f51]], p[at[Z.beta_f_lqr]])  # fmt: skip
    shape = (p[at[Z.alpha_f02]], p[at[Z.alpha_f12]], p[at[Q.alpha_f22]], p[at[Q.alpha_f32]],
             p[at[Q.alpha_f42]], p[at[Q.alpha_f52]], p[at[Q.alpha_f62]])  # fmt: skip
    (x_toe, _), (J, _), (v_toe, _), (jb, _) = eqs.toe_kinematics(q, qd, p)  # horizontal rows
    b, b1, b2 = bezier(toe, s)
    d, d1, d2 = bezier(shape, s)
    return (
        (x_toe - q[I_X] - b, q[I_LS] - d),
        (v_toe - qd[I_X] - b1 * sd, qd[I_LS] - d1 * sd),
        (
            (J[0], J[1], J[2], J[3], J[4] - 1.0 - b1 / l_max, J[5]),
            (0.0, 1.0, 0.0, 0.0, -d1 / l_max, 0.0),
        ),
        (jb - b2 * sd * sd, -d2 * sd * sd),
    )


@njit(cache=True, error_model="numpy", **NO_REFCOUNT)
def outputs(mode, q, qd, p, at):
    """(y, ẏ, W, c) of the phase ``mode``'s outputs."""
    if mode == at[PH.stance]:
        return stance_outputs(q, qd, p, at)
    return flight_outputs(q, qd, p, at)


@njit(cache=True, error_model="numpy", **NO_REFCOUNT)
def law(mode, t, y, p, at):
    """(u_LA, u_LS) of (6.28)–(6.29) (module docstring)."""
    return _law_response(mode, t, y, p, at)[0]


@njit(cache=True, error_model="numpy", **NO_REFCOUNT)
def law_and_dynamics(mode, t, y, p, dy, at):
    """:func:`law` and Thumper's rates under it into ``dy``, q̈ = f0 + G u
    from the affine response the law has computed (q̈ is affine in u), so
    the closed loop does not factor the phase's mass matrix again: equal to
    the law followed by :func:`hopsim.models.thumper.dynamics.dynamics` up
    to rounding (tests/test_compliant_hzd.py)."""
    u, qd, f0, g1, g2 = _law_response(mode, t, y, p, at)
    qdd = (f0[0] + g1[0] * u[0] + g2[0] * u[1], f0[1] + g1[1] * u[0] + g2[1] * u[1],
           f0[2] + g1[2] * u[0] + g2[2] * u[1], f0[3] + g1[3] * u[0] + g2[3] * u[1],
           f0[4] + g1[4] * u[0] + g2[4] * u[1], f0[5] + g1[5] * u[0] + g2[5] * u[1])  # fmt: skip
    tdyn.write_rates(qd, qdd, dy)
    return u


@njit(cache=True, inline="always", error_model="numpy", **NO_REFCOUNT)
def _law_response(mode, t, y, p, at):
    """((u_LA, u_LS), q̇, f0, ∂q̈/∂u_LA, ∂q̈/∂u_LS): the law of (6.28)–(6.29)
    with the phase's affine response it is computed from."""
    q, qd = configuration(y, at)
    m = tdyn.STANCE if mode == at[PH.stance] else tdyn.FLIGHT
    out, rate, W, c = outputs(mode, q, qd, p, at)
    f0, g1, g2 = tdyn.phase_response(m, q, qd, p)
    eps = p[at[Q.eps]]
    kp, kv = p[at[Q.K_P]] / (eps * eps), p[at[Q.K_V]] / eps
    r0 = -kp * out[0] - kv * rate[0] - c[0]
    r1 = -kp * out[1] - kv * rate[1] - c[1]
    a10 = a11 = a20 = a21 = 0.0  # W G, column by column
    for j in range(6):
        r0 -= W[0][j] * f0[j]
        r1 -= W[1][j] * f0[j]
        a10 += W[0][j] * g1[j]
        a11 += W[1][j] * g1[j]
        a20 += W[0][j] * g2[j]
        a21 += W[1][j] * g2[j]
    det = a10 * a21 - a20 * a11
    u = (a21 * r0 - a20 * r1) / det, (a10 * r1 - a11 * r0) / det
    if p[at[Q.saturate]] != 0.0:
        u = saturated(u[0], u[1], a11, a21, r1, p[at[PL.u_LA_max]], p[at[PL.u_LS_max]])
    return u, qd, f0, g1, g2


@njit(cache=True, error_model="numpy", **NO_REFCOUNT)
def saturated(u_la, u_ls, a11, a21, r1, u_la_max, u_ls_max):
    """(u_LA, u_LS) within the motor limits (our extension; P's law does
    not saturate): u_LA beyond ±u_LA_max is held at the limit and u_LS
    solved again from the second output's row, a11 u_LA + a21 u_LS = r1, so
    that q_mLS in stance (the spring's energy injection) and q_LS in flight
    keep ÿ = v while the first output lags (the next phase entry's update
    plans it from where it is); then u_LS is clipped to ±u_LS_max. On the
    fast orbit this rejects 0.64 of (6.81) within both limits, clipping both
    torques alone 0.41 (:mod:`hopsim.studies.thumper_recovery`)."""
    if abs(u_la) > u_la_max:
        u_la = math.copysign(u_la_max, u_la)
        u_ls = (r1 - a11 * u_la) / a21
    return u_la, min(max(u_ls, -u_ls_max), u_ls_max)
