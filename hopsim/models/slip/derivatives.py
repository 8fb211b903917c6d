"""Exact first derivatives of the SLIP-family functions of :mod:`hopsim.models.slip.equations`.

For the variational equations of a return map (:mod:`hopsim.analysis.variational`)
the model supplies, for the flat parameter array ``p`` of :mod:`.equations` (with its
flags ``J_c``, ``preload`` and ``fixed_angle``):

``dfdy(mode, t, y, p)``
    ∂f/∂y (8 × 8) of ``vector_field``: flight S eq. (23)/(30)/(48), stance
    eq. (24)/(31)/(49) with the COM kinematics x_c = x_f − r sin α, z_c = r cos α.
``dgdy(k, t, y, p)``
    ∂g/∂y (8) of ``guard`` k. No guard depends on time: ∂g/∂t = 0.
``dRdy(k, t, y, p)``
    ∂R/∂y (8 × 8) of ``reset`` k: touchdown eq. (51)–(52) (eq. (26)/(33) for
    J_c = 0), lift-off eq. (25) (SLIP) or (32)/(50) with ṙ⁺ = 0 (CONVENTIONS.md
    errata); the identity for the observation events apex and bottom.
``dflow(mode, tau, y0, p)``
    ∂flow/∂y0 (8 × 8) of the closed-form flight: I + τ A, A = ∂f/∂y in flight
    (A² = 0, so exp(τ A) = I + τ A exactly).
``dfdp``, ``dgdp``, ``dRdp``, ``dflowdp``
    the derivatives in the touchdown angle α_TD (the event input of the
    SLIP, S §4.1.4): only the lift-off reset of the SLIP reads it (α⁺ = α_TD,
    eq. (25)); the fields, guards and the flight do not.

Everything is written out by hand (no sympy in simulation code); the tests check
each function against central differences and a sympy derivation.
"""

from __future__ import annotations

import math

import numpy as np

from ...hybrid.derivatives import ActuatedDerivatives, Derivatives
from ...jit import njit
from .equations import (
    AL,
    APEX,
    BOTTOM,
    COM_GROUND,
    CONTACT_LOST,
    DAL,
    DR,
    DXC,
    DZC,
    FLIGHT,
    LEG_COLLAPSED,
    LEG_HORIZONTAL,
    LIFTOFF,
    NO_FOOTHOLD,
    P_FIXED,
    P_G,
    P_JC,
    P_KR,
    P_M,
    P_PRELOAD,
    P_R0,
    STANCE,
    TOUCHDOWN,
    XC,
    ZC,
    R,
    stance_accelerations,
)

N = 8


@njit(cache=True)
def _flight_matrix():
    """A = ∂f/∂y in flight (S eq. (23)/(30)/(48)): ẋ_c, ż_c and α are integrals
    of their rates; the rates are constant (ż_c up to −g)."""
    A = np.zeros((N, N))
    A[XC, DXC] = 1.0
    A[ZC, DZC] = 1.0
    A[AL, DAL] = 1.0
    return A


@njit(cache=True)
def stance_acceleration_gradients(y, p, f=0.0, tau=0.0):
    """∂(α̈, r̈)/∂(α, α̇, r, ṙ) of S eq. (49) (eq. (24)/(31) for J_c = 0, no
    preload) with leg force f and torque τ held (eq. (36)):

        α̈ = (−2 m r ṙ α̇ + m g r sin α + τ) / (J_c + m r²),
        r̈ = r α̇² − g cos α + preload·g − (K_r/m)(r − r0) + f/m.

    Returns (α̈, r̈, grad α̈, grad r̈), the gradients in the order (α, α̇, r, ṙ)."""
    m, K_r, g, J_c = p[P_M], p[P_KR], p[P_G], p[P_JC]
    dal, r, dr = y[DAL], y[R], y[DR]
    ddal, ddr, s, c = stance_accelerations(y, p, f, tau)
    inertia = J_c + m * r * r
    d_ddal = np.empty(4)
    d_ddal[0] = m * g * r * c / inertia
    d_ddal[1] = -2.0 * m * r * dr / inertia
    # quotient rule: numerator' / I − α̈ I' / I with I' = 2 m r
    d_ddal[2] = (-2.0 * m * dr * dal + m * g * s) / inertia - ddal * 2.0 * m * r / inertia
    d_ddal[3] = -2.0 * m * r * dal / inertia
    d_ddr = np.empty(4)
    d_ddr[0] = g * s
    d_ddr[1] = 2.0 * r * dal
    d_ddr[2] = dal * dal - K_r / m
    d_ddr[3] = 0.0
    return ddal, ddr, d_ddal, d_ddr


@njit(cache=True)
def _stance_matrix(y, p, f=0.0, tau=0.0):
    """∂f/∂y in stance (inputs f, τ held). Only (α, α̇, r, ṙ) enter the stance field; the COM slots
    are the kinematics of x_c = x_f − r sin α, z_c = r cos α:

        ẋ_c = −ṙ s − r α̇ c,                      ż_c = ṙ c − r α̇ s,
        ẍ_c = −r̈ s − 2ṙα̇ c − r α̈ c + r α̇² s,   z̈_c = r̈ c − 2ṙα̇ s − r α̈ s − r α̇² c,

    differentiated explicitly in (α, α̇, r, ṙ) and through (α̈, r̈) by the chain rule."""
    dal, r, dr = y[DAL], y[R], y[DR]
    s, c = math.sin(y[AL]), math.cos(y[AL])
    ddal, ddr, d_ddal, d_ddr = stance_acceleration_gradients(y, p, f, tau)
    cols = (AL, DAL, R, DR)
    J = np.zeros((N, N))
    # velocity rows: ∂/∂α of (ẋ_c, ż_c) is (−ż_c, ẋ_c) (a rotation of the leg)
    vx, vz = -dr * s - r * dal * c, dr * c - r * dal * s
    row_x = (-vz, -r * c, -dal * c, -s)
    row_z = (vx, -r * s, -dal * s, c)
    # acceleration rows, explicit part; again ∂/∂α of (ẍ_c, z̈_c) is (−z̈_c, ẍ_c)
    ax = -ddr * s - 2.0 * dr * dal * c - r * ddal * c + r * dal * dal * s
    az = ddr * c - 2.0 * dr * dal * s - r * ddal * s - r * dal * dal * c
    acc_x = (-az, -2.0 * dr * c + 2.0 * r * dal * s, -ddal * c + dal * dal * s, -2.0 * dal * c)
    acc_z = (ax, -2.0 * dr * s - 2.0 * r * dal * c, -ddal * s - dal * dal * c, -2.0 * dal * s)
    for j in range(4):
        col = cols[j]
        J[XC, col] = row_x[j]
        J[ZC, col] = row_z[j]
        # chain rule through α̈ (coefficient −r c / −r s) and r̈ (−s / c)
        J[DXC, col] = acc_x[j] - r * c * d_ddal[j] - s * d_ddr[j]
        J[DZC, col] = acc_z[j] - r * s * d_ddal[j] + c * d_ddr[j]
        J[DAL, col] = d_ddal[j]
        J[DR, col] = d_ddr[j]
    J[AL, DAL] = 1.0
    J[R, DR] = 1.0
    return J


@njit(cache=True)
def dfdy(mode, t, y, p):
    """∂f/∂y of ``slip.vector_field`` in phase ``mode``."""
    if mode == FLIGHT:
        return _flight_matrix()
    return _stance_matrix(y, p)


@njit(cache=True)
def dflow(mode, tau, y0, p):
    """∂flow(τ, y0)/∂y0 of the closed-form flight: I + τ A (exact, A² = 0)."""
    return np.eye(N) + tau * _flight_matrix()


@njit(cache=True)
def dgdy(k, t, y, p):
    """∂g/∂y of ``slip.guard`` k (autonomous guards: ∂g/∂t = 0)."""
    G = np.zeros(N)
    if k == TOUCHDOWN:  # g = z_c − r0 cos α
        G[ZC] = 1.0
        G[AL] = p[P_R0] * math.sin(y[AL])
    elif k == APEX:  # g = ż_c
        G[DZC] = 1.0
    elif k == COM_GROUND:  # g = z_c
        G[ZC] = 1.0
    elif k in (LIFTOFF, LEG_COLLAPSED):  # g = r − r0, r − 0.01 r0
        G[R] = 1.0
    elif k == BOTTOM:  # g = ṙ
        G[DR] = 1.0
    elif k == LEG_HORIZONTAL:  # g = −cos α
        G[AL] = math.sin(y[AL])
    elif k == CONTACT_LOST:  # g = m (z̈_c + g): m times the z̈_c row of the stance field
        G[:] = p[P_M] * _stance_matrix(y, p)[DZC]
    elif k == NO_FOOTHOLD:  # g = fixed r0 cos α − z_c − ż_c²/(2g) + const
        G[AL] = -p[P_FIXED] * p[P_R0] * math.sin(y[AL])
        G[ZC] = -1.0
        G[DZC] = -y[DZC] / p[P_G]
    return G


@njit(cache=True)
def _touchdown_jacobian(y, p):
    """∂R/∂y of the touchdown S eq. (51)–(52): with μ = r0 α̇ + c ẋ_c + s ż_c and
    I = J_c + m r0²,

        ẋ_c⁺ = ẋ_c − (J_c c/I) μ,  ż_c⁺ = ż_c − (J_c s/I) μ,  α̇⁺ = α̇ − (m r0/I) μ,
        r⁺ = r0,  ṙ⁺ = −s ẋ_c⁺ + c ż_c⁺;   x_c, z_c, α continuous."""
    m, J_c, r0 = p[P_M], p[P_JC], p[P_R0]
    s, c = math.sin(y[AL]), math.cos(y[AL])
    mu = r0 * y[DAL] + c * y[DXC] + s * y[DZC]
    inertia = J_c + m * r0 * r0
    dmu = np.zeros(N)  # ∂μ/∂y
    dmu[DXC] = c
    dmu[DZC] = s
    dmu[AL] = -s * y[DXC] + c * y[DZC]
    dmu[DAL] = r0
    J = np.eye(N)
    kx, kz, ka = J_c * c / inertia, J_c * s / inertia, m * r0 / inertia
    for j in range(N):
        J[DXC, j] -= kx * dmu[j]
        J[DZC, j] -= kz * dmu[j]
        J[DAL, j] -= ka * dmu[j]
    J[DXC, AL] += J_c * s / inertia * mu  # ∂(J_c c/I)/∂α = −J_c s/I
    J[DZC, AL] -= J_c * c / inertia * mu
    J[R, :] = 0.0
    dxp = y[DXC] - kx * mu
    dzp = y[DZC] - kz * mu
    for j in range(N):
        J[DR, j] = -s * J[DXC, j] + c * J[DZC, j]
    J[DR, AL] += -c * dxp - s * dzp
    return J


@njit(cache=True)
def _liftoff_jacobian(y, p):
    """∂R/∂y of the lift-off S eq. (25) / (32) / (50) with ṙ⁺ = 0: the COM slots
    are set from the stance kinematics, ẋ_c⁺ = −ṙ s − r α̇ c, ż_c⁺ = ṙ c − r α̇ s,
    z_c⁺ = r c; r⁺ = r0, ṙ⁺ = 0; the SLIP also sets α⁺ = α_TD, α̇⁺ = 0."""
    al, dal, r, dr = y[AL], y[DAL], y[R], y[DR]
    s, c = math.sin(al), math.cos(al)
    J = np.eye(N)
    for i in (DXC, ZC, DZC, R, DR):
        J[i, :] = 0.0
    J[DXC, AL], J[DXC, DAL], J[DXC, R], J[DXC, DR] = -dr * c + r * dal * s, -r * c, -dal * c, -s
    J[ZC, AL], J[ZC, R] = -r * s, c
    J[DZC, AL], J[DZC, DAL], J[DZC, R], J[DZC, DR] = -dr * s - r * dal * c, -r * s, -dal * s, c
    if p[P_FIXED] != 0.0:
        J[AL, AL] = 0.0
        J[DAL, DAL] = 0.0
    return J


@njit(cache=True)
def dRdy(k, t, y, p):
    """∂R/∂y of ``slip.reset`` k; the identity for events without a jump."""
    if k == TOUCHDOWN:
        return _touchdown_jacobian(y, p)
    if k == LIFTOFF:
        return _liftoff_jacobian(y, p)
    return np.eye(N)


# --------------------------------------------------------------------------- with inputs


@njit(cache=True)
def dfdy_u(mode, t, y, p, u):
    """∂f/∂y of ``slip.dynamics`` with the inputs u = (f, τ) held."""
    if mode == FLIGHT:
        return _flight_matrix()
    return _stance_matrix(y, p, u[0], u[1])


@njit(cache=True)
def dfdu(mode, t, y, p, u):
    """∂f/∂u (8 × 2) of ``slip.dynamics`` (S eq. (36), (49)): in stance
    ∂α̈/∂τ = 1/(J_c + m r²), ∂r̈/∂f = 1/m, into the COM accelerations through
    ẍ_c = … − r c α̈ − s r̈, z̈_c = … − r s α̈ + c r̈; no effect in flight."""
    J = np.zeros((N, 2))
    if mode == FLIGHT:
        return J
    m, J_c = p[P_M], p[P_JC]
    r, s, c = y[R], math.sin(y[AL]), math.cos(y[AL])
    dal_tau = 1.0 / (J_c + m * r * r)
    dr_f = 1.0 / m
    J[DAL, 1], J[DR, 0] = dal_tau, dr_f
    J[DXC, 0], J[DXC, 1] = -s * dr_f, -r * c * dal_tau
    J[DZC, 0], J[DZC, 1] = c * dr_f, -r * s * dal_tau
    return J


@njit(cache=True)
def dgdy_u(k, t, y, p, u):
    """∂g/∂y of ``slip.actuated_guard`` k with the inputs held: only the
    normal force (contact lost) reads them."""
    if k == CONTACT_LOST:
        return p[P_M] * _stance_matrix(y, p, u[0], u[1])[DZC]
    return dgdy(k, t, y, p)


@njit(cache=True)
def dgdu(k, t, y, p, u):
    """∂g/∂u of ``slip.actuated_guard`` k: m ∂z̈_c/∂u for the normal force."""
    if k == CONTACT_LOST:
        return p[P_M] * dfdu(STANCE, t, y, p, u)[DZC]
    return np.zeros(2)


@njit(cache=True, inline="always")
def stance_denergy(m, K_r, r0, g, J_c, preload, alpha, alphad, r, rd):
    """∂E/∂(α, α̇, r, ṙ) of ``slip.stance_energy`` from named values (E in
    stance reads no other coordinate)."""
    spring = K_r * (r - r0 - preload * m * g / K_r)
    return (
        -m * g * r * math.sin(alpha),
        J_c * alphad + m * r * r * alphad,
        spring + (m * r * alphad * alphad + m * g * math.cos(alpha)),
        m * rd,
    )


@njit(cache=True, inline="always")
def stance_dfoot_momentum(m, J_c, r, alphad):
    """∂l_f/∂(α̇, r) of ``slip.stance_foot_momentum`` (S eq. (39))."""
    return J_c + m * r * r, 2.0 * m * r * alphad


@njit(cache=True)
def denergy(mode, y, p):
    """∂E/∂y of ``slip.energy`` (S eq. (37) with J_c and the preload)."""
    m, K_r, r0, g, J_c, pre = p[P_M], p[P_KR], p[P_R0], p[P_G], p[P_JC], p[P_PRELOAD]
    G = np.zeros(N)
    if mode == STANCE:
        G[AL], G[DAL], G[R], G[DR] = stance_denergy(
            m, K_r, r0, g, J_c, pre, y[AL], y[DAL], y[R], y[DR]
        )
    else:
        G[DAL] = J_c * y[DAL]
        G[R] = K_r * (y[R] - r0 - pre * m * g / K_r)
        G[DXC], G[DZC], G[ZC] = m * y[DXC], m * y[DZC], m * g
    return G


@njit(cache=True)
def dfoot_momentum(mode, y, p):
    """∂l_f/∂y of ``slip.foot_momentum`` (S eq. (39))."""
    m, r0, J_c = p[P_M], p[P_R0], p[P_JC]
    G = np.zeros(N)
    if mode == STANCE:
        G[DAL], G[R] = stance_dfoot_momentum(m, J_c, y[R], y[DAL])
        return G
    s, c = math.sin(y[AL]), math.cos(y[AL])
    G[DAL] = J_c
    G[DZC], G[DXC] = -m * r0 * s, -m * r0 * c
    G[AL] = -m * r0 * (c * y[DZC] - s * y[DXC])
    return G


@njit(cache=True)
def dfdp(mode, t, y, p):
    """∂f/∂α_TD: no field reads α_TD."""
    return np.zeros((N, 1))


@njit(cache=True)
def dflowdp(mode, tau, y0, p):
    """∂flow/∂α_TD of the closed-form flight: 0."""
    return np.zeros((N, 1))


@njit(cache=True)
def dgdp(k, t, y, p):
    """∂g/∂α_TD: no guard reads α_TD."""
    return np.zeros(1)


@njit(cache=True)
def dRdp(k, t, y, p):
    """∂R/∂α_TD: the SLIP's lift-off sets α⁺ = α_TD (eq. (25))."""
    J = np.zeros((N, 1))
    if k == LIFTOFF and p[P_FIXED] != 0.0:
        J[AL, 0] = 1.0
    return J


DERIVATIVES = Derivatives(
    dfdy, dgdy, dRdy, dflow, params=("alpha_TD",), dfdp=dfdp, dgdp=dgdp, dRdp=dRdp,
    dflowdp=dflowdp,
)  # fmt: skip
ACTUATED = ActuatedDerivatives(dfdy_u, dfdu, dgdy_u, dgdu, dRdy, dflow)
