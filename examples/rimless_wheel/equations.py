"""Equations of motion of rimless_wheel: GENERATED, do not edit.

From: a rimless wheel with a massive hub (McGeer 1990), examples/rimless_wheel
Lagrangian and points: examples/rimless_wheel/spec.py
Written by hopsim.mechanics.generate; regenerate with
    python examples/rimless_wheel/spec.py

Coordinates q = (x, y, theta); rates qd in the same order; p is the model's flat
parameter array, whose first entries are (m, J, L, g, gamma, alpha).
M(q) q̈ + h(q, q̇) = B(q) u with h = C(q, q̇) q̇ + G(q); inputs u = (u).
"""

import math  # noqa: F401

import numpy as np
from numba import njit

COORDINATES = ('x', 'y', 'theta')
PARAMETERS = ('m', 'J', 'L', 'g', 'gamma', 'alpha')
INPUTS = ('u',)
POINTS = ('hub', 'foot', 'next_foot')
ENERGIES = ('kin_trans', 'kin_rot', 'grav')
CONTACTS = {'stance': ('foot',), 'strike': ('next_foot',)}


@njit(cache=True, error_model="numpy")
def mass_matrix(q, p):
    """M(q), ∂²T/∂q̇∂q̇."""
    m = p[0]
    J = p[1]
    out = np.zeros((3, 3))
    out[0, 0] = m
    out[1, 1] = m
    out[2, 2] = J
    return out


@njit(cache=True, error_model="numpy")
def bias(q, qd, p):
    """h(q, q̇) = C(q, q̇) q̇ + G(q)."""
    m = p[0]
    g = p[3]
    gamma = p[4]
    x0 = g*m
    out = np.zeros(3)
    out[0] = -x0*math.sin(gamma)
    out[1] = x0*math.cos(gamma)
    return out


@njit(cache=True, error_model="numpy")
def input_matrix(q, p):
    """B(q) = ∂Q/∂u."""
    out = np.zeros((3, 1))
    out[2, 0] = 1
    return out


@njit(cache=True, error_model="numpy")
def kinetic_energy(q, qd, p):
    """T(q, q̇)."""
    xd = qd[0]
    yd = qd[1]
    thetad = qd[2]
    m = p[0]
    J = p[1]
    return (1/2)*J*thetad**2 + (1/2)*m*(xd**2 + yd**2)


@njit(cache=True, error_model="numpy")
def potential_energy(q, p):
    """V(q)."""
    x = q[0]
    y = q[1]
    m = p[0]
    g = p[3]
    gamma = p[4]
    return g*m*(-x*math.sin(gamma) + y*math.cos(gamma))


@njit(cache=True, error_model="numpy")
def hub_position(q, p):
    """Position of hub."""
    x = q[0]
    y = q[1]
    out = np.zeros(2)
    out[0] = x
    out[1] = y
    return out


@njit(cache=True, error_model="numpy")
def hub_jacobian(q, p):
    """J = ∂p/∂q of hub."""
    out = np.zeros((2, 3))
    out[0, 0] = 1
    out[1, 1] = 1
    return out


@njit(cache=True, error_model="numpy")
def hub_bias(q, qd, p):
    """J̇ q̇ of hub."""
    out = np.zeros(2)
    return out


@njit(cache=True, error_model="numpy")
def hub_velocity(q, qd, p):
    """J q̇ of hub, a tuple."""
    xd = qd[0]
    yd = qd[1]
    return (xd, yd,)


@njit(cache=True, error_model="numpy")
def hub_acceleration(q, qd, qdd, p):
    """J q̈ + J̇ q̇ of hub, a tuple."""
    xdd = qdd[0]
    ydd = qdd[1]
    return (xdd, ydd,)


@njit(cache=True, error_model="numpy")
def hub_kinematics(q, qd, p):
    """((x, y), J by rows, J q̇, J̇ q̇) of hub, nested tuples from one
    common-subexpression pass: for compiled code that creates no arrays."""
    x = q[0]
    y = q[1]
    xd = qd[0]
    yd = qd[1]
    e0 = x
    e1 = y
    e2 = 1.0
    e3 = 0.0
    e4 = 0.0
    e5 = 0.0
    e6 = 1.0
    e7 = 0.0
    e8 = xd
    e9 = yd
    e10 = 0.0
    e11 = 0.0
    return ((e0, e1), ((e2, e3, e4), (e5, e6, e7)), (e8, e9), (e10, e11))


@njit(cache=True, error_model="numpy")
def foot_position(q, p):
    """Position of foot."""
    x = q[0]
    y = q[1]
    theta = q[2]
    L = p[2]
    out = np.zeros(2)
    out[0] = L*math.sin(theta) + x
    out[1] = -L*math.cos(theta) + y
    return out


@njit(cache=True, error_model="numpy")
def foot_jacobian(q, p):
    """J = ∂p/∂q of foot."""
    theta = q[2]
    L = p[2]
    out = np.zeros((2, 3))
    out[0, 0] = 1
    out[0, 2] = L*math.cos(theta)
    out[1, 1] = 1
    out[1, 2] = L*math.sin(theta)
    return out


@njit(cache=True, error_model="numpy")
def foot_bias(q, qd, p):
    """J̇ q̇ of foot."""
    theta = q[2]
    thetad = qd[2]
    L = p[2]
    x0 = L*thetad**2
    out = np.zeros(2)
    out[0] = -x0*math.sin(theta)
    out[1] = x0*math.cos(theta)
    return out


@njit(cache=True, error_model="numpy")
def foot_velocity(q, qd, p):
    """J q̇ of foot, a tuple."""
    theta = q[2]
    xd = qd[0]
    yd = qd[1]
    thetad = qd[2]
    L = p[2]
    x0 = L*thetad
    return (x0*math.cos(theta) + xd, x0*math.sin(theta) + yd,)


@njit(cache=True, error_model="numpy")
def foot_acceleration(q, qd, qdd, p):
    """J q̈ + J̇ q̇ of foot, a tuple."""
    theta = q[2]
    thetad = qd[2]
    xdd = qdd[0]
    ydd = qdd[1]
    thetadd = qdd[2]
    L = p[2]
    x0 = math.cos(theta)
    x1 = L*thetadd
    x2 = math.sin(theta)
    x3 = L*thetad**2
    return (x0*x1 - x2*x3 + xdd, x0*x3 + x1*x2 + ydd,)


@njit(cache=True, error_model="numpy")
def foot_kinematics(q, qd, p):
    """((x, y), J by rows, J q̇, J̇ q̇) of foot, nested tuples from one
    common-subexpression pass: for compiled code that creates no arrays."""
    x = q[0]
    y = q[1]
    theta = q[2]
    xd = qd[0]
    yd = qd[1]
    thetad = qd[2]
    L = p[2]
    x0 = L*math.sin(theta)
    x1 = L*math.cos(theta)
    x2 = thetad**2
    e0 = x + x0
    e1 = -x1 + y
    e2 = 1.0
    e3 = 0.0
    e4 = x1
    e5 = 0.0
    e6 = 1.0
    e7 = x0
    e8 = thetad*x1 + xd
    e9 = thetad*x0 + yd
    e10 = -x0*x2
    e11 = x1*x2
    return ((e0, e1), ((e2, e3, e4), (e5, e6, e7)), (e8, e9), (e10, e11))


@njit(cache=True, error_model="numpy")
def next_foot_position(q, p):
    """Position of next_foot."""
    x = q[0]
    y = q[1]
    theta = q[2]
    L = p[2]
    alpha = p[5]
    x0 = 2*alpha + theta
    out = np.zeros(2)
    out[0] = L*math.sin(x0) + x
    out[1] = -L*math.cos(x0) + y
    return out


@njit(cache=True, error_model="numpy")
def next_foot_jacobian(q, p):
    """J = ∂p/∂q of next_foot."""
    theta = q[2]
    L = p[2]
    alpha = p[5]
    x0 = 2*alpha + theta
    out = np.zeros((2, 3))
    out[0, 0] = 1
    out[0, 2] = L*math.cos(x0)
    out[1, 1] = 1
    out[1, 2] = L*math.sin(x0)
    return out


@njit(cache=True, error_model="numpy")
def next_foot_bias(q, qd, p):
    """J̇ q̇ of next_foot."""
    theta = q[2]
    thetad = qd[2]
    L = p[2]
    alpha = p[5]
    x0 = 2*alpha + theta
    x1 = L*thetad**2
    out = np.zeros(2)
    out[0] = -x1*math.sin(x0)
    out[1] = x1*math.cos(x0)
    return out


@njit(cache=True, error_model="numpy")
def next_foot_velocity(q, qd, p):
    """J q̇ of next_foot, a tuple."""
    theta = q[2]
    xd = qd[0]
    yd = qd[1]
    thetad = qd[2]
    L = p[2]
    alpha = p[5]
    x0 = 2*alpha + theta
    x1 = L*thetad
    return (x1*math.cos(x0) + xd, x1*math.sin(x0) + yd,)


@njit(cache=True, error_model="numpy")
def next_foot_acceleration(q, qd, qdd, p):
    """J q̈ + J̇ q̇ of next_foot, a tuple."""
    theta = q[2]
    thetad = qd[2]
    xdd = qdd[0]
    ydd = qdd[1]
    thetadd = qdd[2]
    L = p[2]
    alpha = p[5]
    x0 = 2*alpha + theta
    x1 = math.cos(x0)
    x2 = L*thetadd
    x3 = math.sin(x0)
    x4 = L*thetad**2
    return (x1*x2 - x3*x4 + xdd, x1*x4 + x2*x3 + ydd,)


@njit(cache=True, error_model="numpy")
def next_foot_kinematics(q, qd, p):
    """((x, y), J by rows, J q̇, J̇ q̇) of next_foot, nested tuples from one
    common-subexpression pass: for compiled code that creates no arrays."""
    x = q[0]
    y = q[1]
    theta = q[2]
    xd = qd[0]
    yd = qd[1]
    thetad = qd[2]
    L = p[2]
    alpha = p[5]
    x0 = 2*alpha + theta
    x1 = L*math.sin(x0)
    x2 = L*math.cos(x0)
    x3 = thetad**2
    e0 = x + x1
    e1 = -x2 + y
    e2 = 1.0
    e3 = 0.0
    e4 = x2
    e5 = 0.0
    e6 = 1.0
    e7 = x1
    e8 = thetad*x2 + xd
    e9 = thetad*x1 + yd
    e10 = -x1*x3
    e11 = x2*x3
    return ((e0, e1), ((e2, e3, e4), (e5, e6, e7)), (e8, e9), (e10, e11))


@njit(cache=True, error_model="numpy")
def energy_kin_trans(q, qd, p):
    """Energy part kin_trans."""
    xd = qd[0]
    yd = qd[1]
    m = p[0]
    return (1/2)*m*(xd**2 + yd**2)


@njit(cache=True, error_model="numpy")
def energy_kin_rot(q, qd, p):
    """Energy part kin_rot."""
    thetad = qd[2]
    J = p[1]
    return (1/2)*J*thetad**2


@njit(cache=True, error_model="numpy")
def energy_grav(q, qd, p):
    """Energy part grav."""
    x = q[0]
    y = q[1]
    m = p[0]
    g = p[3]
    gamma = p[4]
    return g*m*(-x*math.sin(gamma) + y*math.cos(gamma))


@njit(cache=True, error_model="numpy")
def accelerations(q, qd, p, u):
    """q̈ from M q̈ = B u − h, a tuple: M and the right-hand side evaluated, then
    M factored (L D Lᵀ, M positive definite) and solved numerically."""
    m = p[0]
    J = p[1]
    g = p[3]
    gamma = p[4]
    u = u[0]
    x0 = g*m
    e0 = m
    e1 = 0.0
    e2 = m
    e3 = 0.0
    e4 = 0.0
    e5 = J
    e6 = x0*math.sin(gamma)
    e7 = -x0*math.cos(gamma)
    e8 = u
    v0 = 1.0 / (e0)
    v1 = 1.0 / (e2)
    v2 = 1.0 / (e5)
    z0 = e6
    z1 = e7
    z2 = e8
    a2 = z2 * v2
    a1 = z1 * v1
    a0 = z0 * v0
    return (a0, a1, a2,)


@njit(cache=True, error_model="numpy")
def accelerations_affine(q, qd, p):
    """(q̈ at u = 0, then ∂q̈/∂u_j = M⁻¹ B e_j for each input j), a tuple: q̈
    is affine in u, so one factor of M serves 1 + k right-hand sides
    (an input–output linearising law needs them all)."""
    m = p[0]
    J = p[1]
    g = p[3]
    gamma = p[4]
    x0 = g*m
    e0 = m
    e1 = 0.0
    e2 = m
    e3 = 0.0
    e4 = 0.0
    e5 = J
    e6 = x0*math.sin(gamma)
    e7 = -x0*math.cos(gamma)
    e8 = 0.0
    e9 = 0.0
    e10 = 0.0
    e11 = 1.0
    v0 = 1.0 / (e0)
    v1 = 1.0 / (e2)
    v2 = 1.0 / (e5)
    z0 = e6
    z1 = e7
    z2 = e8
    a2 = z2 * v2
    a1 = z1 * v1
    a0 = z0 * v0
    z0_0 = e9
    z1_0 = e10
    z2_0 = e11
    a2_0 = z2_0 * v2
    a1_0 = z1_0 * v1
    a0_0 = z0_0 * v0
    return (a0, a1, a2, a0_0, a1_0, a2_0,)


@njit(cache=True, error_model="numpy")
def stance_constrained(q, qd, p, u):
    """(q̈, λ) with foot held: [M −Eᵀ; E 0] (q̈, λ) = (B u − h, −Ė q̇),
    M q̈ + h = B u + Eᵀ λ; λ the force on each held point, (x, y) per point.
    Assembled and solved numerically."""
    A = np.zeros((5, 5))
    b = np.zeros(5)
    M = mass_matrix(q, p)
    A[:3, :3] = M
    E = foot_jacobian(q, p)
    A[3:5, :3] = E
    A[:3, 3:5] = -E.T
    b[:3] = -bias(q, qd, p)
    Bu = input_matrix(q, p)
    for j in range(1):
        b[:3] += Bu[:, j] * u[j]
    b[3:5] = -foot_bias(q, qd, p)
    sol = solve(A, b)
    return sol[:3], sol[3:]


@njit(cache=True, error_model="numpy")
def stance_impact(q, qd, p):
    """(q̇⁺, Λ) of a rigid inelastic impact that brings foot to rest:
    [M −Eᵀ; E 0] (q̇⁺, Λ) = (M q̇⁻, 0), so M (q̇⁺ − q̇⁻) = Eᵀ Λ and E q̇⁺ = 0;
    Λ the impulse on each point, (x, y) per point."""
    A = np.zeros((5, 5))
    b = np.zeros(5)
    M = mass_matrix(q, p)
    A[:3, :3] = M
    E = foot_jacobian(q, p)
    A[3:5, :3] = E
    A[:3, 3:5] = -E.T
    b[:3] = M @ qd
    sol = solve(A, b)
    return sol[:3], sol[3:]


@njit(cache=True, error_model="numpy")
def strike_constrained(q, qd, p, u):
    """(q̈, λ) with next_foot held: [M −Eᵀ; E 0] (q̈, λ) = (B u − h, −Ė q̇),
    M q̈ + h = B u + Eᵀ λ; λ the force on each held point, (x, y) per point.
    Assembled and solved numerically."""
    A = np.zeros((5, 5))
    b = np.zeros(5)
    M = mass_matrix(q, p)
    A[:3, :3] = M
    E = next_foot_jacobian(q, p)
    A[3:5, :3] = E
    A[:3, 3:5] = -E.T
    b[:3] = -bias(q, qd, p)
    Bu = input_matrix(q, p)
    for j in range(1):
        b[:3] += Bu[:, j] * u[j]
    b[3:5] = -next_foot_bias(q, qd, p)
    sol = solve(A, b)
    return sol[:3], sol[3:]


@njit(cache=True, error_model="numpy")
def strike_impact(q, qd, p):
    """(q̇⁺, Λ) of a rigid inelastic impact that brings next_foot to rest:
    [M −Eᵀ; E 0] (q̇⁺, Λ) = (M q̇⁻, 0), so M (q̇⁺ − q̇⁻) = Eᵀ Λ and E q̇⁺ = 0;
    Λ the impulse on each point, (x, y) per point."""
    A = np.zeros((5, 5))
    b = np.zeros(5)
    M = mass_matrix(q, p)
    A[:3, :3] = M
    E = next_foot_jacobian(q, p)
    A[3:5, :3] = E
    A[:3, 3:5] = -E.T
    b[:3] = M @ qd
    sol = solve(A, b)
    return sol[:3], sol[3:]


@njit(cache=True, error_model="numpy")
def solve(A, b):
    """x with A x = b by Gaussian elimination with partial pivoting, in place
    on A and b (small dense systems such as impact maps; no LAPACK call)."""
    n = b.shape[0]
    for c in range(n):
        piv = c
        for r in range(c + 1, n):
            if abs(A[r, c]) > abs(A[piv, c]):
                piv = r
        if piv != c:
            for j in range(n):
                A[c, j], A[piv, j] = A[piv, j], A[c, j]
            b[c], b[piv] = b[piv], b[c]
        for r in range(c + 1, n):
            f = A[r, c] / A[c, c]
            for j in range(c, n):
                A[r, j] -= f * A[c, j]
            b[r] -= f * b[c]
    for c in range(n - 1, -1, -1):
        acc = b[c]
        for j in range(c + 1, n):
            acc -= A[c, j] * b[j]
        b[c] = acc / A[c, c]
    return b
