"""Equations of motion of aslip: GENERATED, do not edit.

From: Poulakakis (2009) §3.3, eq. (3.1) with the constraint (3.6); compare (3.7)
Lagrangian and points: hopsim.mechanics.specs.aslip
Written by hopsim.mechanics.generate; regenerate with
    python -m hopsim.mechanics.generate aslip

Coordinates q = (l, phi, theta); rates qd in the same order; p is the model's flat
parameter array, whose first entries are (m, J, L, g).
M(q) q̈ + h(q, q̇) = B(q) u with h = C(q, q̇) q̇ + G(q); inputs u = (u1, u2).
"""

import math  # noqa: F401

import numpy as np
from numba import njit

COORDINATES = ('l', 'phi', 'theta')
PARAMETERS = ('m', 'J', 'L', 'g')
INPUTS = ('u1', 'u2')
POINTS = ('com', 'hip')


@njit(cache=True, error_model="numpy")
def mass_matrix(q, p):
    """M(q), ∂²T/∂q̇∂q̇."""
    l = q[0]
    phi = q[1]
    m = p[0]
    J = p[1]
    L = p[2]
    x0 = L*m*math.cos(phi)
    x1 = l**2
    x2 = L*math.sin(phi)
    x3 = l*m*(l - x2)
    out = np.zeros((3, 3))
    out[0, 0] = m
    out[0, 2] = x0
    out[1, 1] = m*x1
    out[1, 2] = x3
    out[2, 0] = x0
    out[2, 1] = x3
    out[2, 2] = J + m*(L**2 - 2*l*x2 + x1)
    return out


@njit(cache=True, error_model="numpy")
def bias(q, qd, p):
    """h(q, q̇) = C(q, q̇) q̇ + G(q)."""
    l = q[0]
    phi = q[1]
    theta = q[2]
    ld = qd[0]
    phid = qd[1]
    thetad = qd[2]
    m = p[0]
    L = p[2]
    g = p[3]
    x0 = l*phid**2
    x1 = thetad**2
    x2 = 2*l*phid*thetad
    x3 = phi + theta
    x4 = math.sin(phi)
    x5 = 2*ld
    x6 = phid*x5
    x7 = thetad*x5
    x8 = g*math.sin(x3)
    x9 = math.cos(phi)
    x10 = L*x4
    x11 = L*x9
    out = np.zeros(3)
    out[0] = m*(L*x1*x4 + g*math.cos(x3) - l*x1 - x0 - x2)
    out[1] = l*m*(L*x1*x9 + x6 + x7 - x8)
    out[2] = m*(L*g*math.cos(theta) + 2*l*ld*phid + 2*l*ld*thetad - l*x8 - x0*x11 - x10*x6 - x10*x7 - x11*x2)
    return out


@njit(cache=True, error_model="numpy")
def input_matrix(q, p):
    """B(q) = ∂Q/∂u."""
    out = np.zeros((3, 2))
    out[0, 0] = 1
    out[1, 1] = 1
    return out


@njit(cache=True, error_model="numpy")
def kinetic_energy(q, qd, p):
    """T(q, q̇)."""
    l = q[0]
    phi = q[1]
    theta = q[2]
    ld = qd[0]
    phid = qd[1]
    thetad = qd[2]
    m = p[0]
    J = p[1]
    L = p[2]
    x0 = phi + theta
    x1 = math.cos(x0)
    x2 = math.sin(x0)
    x3 = l*x2
    x4 = l*x1
    return (1/2)*J*thetad**2 + (1/2)*m*((ld*x1 - phid*x3 + thetad*(L*math.cos(theta) - x3))**2 + (-ld*x2 - phid*x4 + thetad*(-L*math.sin(theta) - x4))**2)


@njit(cache=True, error_model="numpy")
def potential_energy(q, p):
    """V(q)."""
    l = q[0]
    phi = q[1]
    theta = q[2]
    m = p[0]
    L = p[2]
    g = p[3]
    return g*m*(L*math.sin(theta) + l*math.cos(phi + theta))


@njit(cache=True, error_model="numpy")
def com_position(q, p):
    """Position of com."""
    l = q[0]
    phi = q[1]
    theta = q[2]
    L = p[2]
    x0 = phi + theta
    out = np.zeros(2)
    out[0] = L*math.cos(theta) - l*math.sin(x0)
    out[1] = L*math.sin(theta) + l*math.cos(x0)
    return out


@njit(cache=True, error_model="numpy")
def com_jacobian(q, p):
    """J = ∂p/∂q of com."""
    l = q[0]
    phi = q[1]
    theta = q[2]
    L = p[2]
    x0 = phi + theta
    x1 = math.sin(x0)
    x2 = math.cos(x0)
    x3 = l*x2
    x4 = -l*x1
    out = np.zeros((2, 3))
    out[0, 0] = -x1
    out[0, 1] = -x3
    out[0, 2] = -L*math.sin(theta) - x3
    out[1, 0] = x2
    out[1, 1] = x4
    out[1, 2] = L*math.cos(theta) + x4
    return out


@njit(cache=True, error_model="numpy")
def com_bias(q, qd, p):
    """J̇ q̇ of com."""
    l = q[0]
    phi = q[1]
    theta = q[2]
    ld = qd[0]
    phid = qd[1]
    thetad = qd[2]
    L = p[2]
    x0 = phi + theta
    x1 = math.cos(x0)
    x2 = phid*x1
    x3 = thetad*x1
    x4 = math.sin(x0)
    x5 = l*x4
    x6 = -ld*x1 + phid*x5
    x7 = l*x2 + ld*x4
    out = np.zeros(2)
    out[0] = ld*(-x2 - x3) + phid*(thetad*x5 + x6) + thetad*(thetad*(-L*math.cos(theta) + l*x4) + x6)
    out[1] = ld*(-phid*x4 - thetad*x4) + phid*(-l*x3 - x7) + thetad*(thetad*(-L*math.sin(theta) - l*x1) - x7)
    return out


@njit(cache=True, error_model="numpy")
def com_velocity(q, qd, p):
    """J q̇ of com, a tuple."""
    l = q[0]
    phi = q[1]
    theta = q[2]
    ld = qd[0]
    phid = qd[1]
    thetad = qd[2]
    L = p[2]
    x0 = phi + theta
    x1 = math.sin(x0)
    x2 = math.cos(x0)
    x3 = l*x2
    x4 = l*x1
    return (-ld*x1 - phid*x3 + thetad*(-L*math.sin(theta) - x3), ld*x2 - phid*x4 + thetad*(L*math.cos(theta) - x4),)


@njit(cache=True, error_model="numpy")
def com_acceleration(q, qd, qdd, p):
    """J q̈ + J̇ q̇ of com, a tuple."""
    l = q[0]
    phi = q[1]
    theta = q[2]
    ld = qd[0]
    phid = qd[1]
    thetad = qd[2]
    ldd = qdd[0]
    phidd = qdd[1]
    thetadd = qdd[2]
    L = p[2]
    x0 = phi + theta
    x1 = math.sin(x0)
    x2 = math.cos(x0)
    x3 = l*x2
    x4 = -L*math.sin(theta) - x3
    x5 = phid*x2
    x6 = thetad*x2
    x7 = l*x1
    x8 = -ld*x2 + phid*x7
    x9 = L*math.cos(theta) - l*x1
    x10 = l*x5 + ld*x1
    return (ld*(-x5 - x6) - ldd*x1 + phid*(thetad*x7 + x8) - phidd*x3 + thetad*(-thetad*x9 + x8) + thetadd*x4, ld*(-phid*x1 - thetad*x1) + ldd*x2 + phid*(-l*x6 - x10) - phidd*x7 + thetad*(thetad*x4 - x10) + thetadd*x9,)


@njit(cache=True, error_model="numpy")
def com_kinematics(q, qd, p):
    """((x, y), J by rows, J q̇, J̇ q̇) of com, nested tuples from one
    common-subexpression pass: for compiled code that creates no arrays."""
    l = q[0]
    phi = q[1]
    theta = q[2]
    ld = qd[0]
    phid = qd[1]
    thetad = qd[2]
    L = p[2]
    x0 = phi + theta
    x1 = math.sin(x0)
    x2 = l*x1
    x3 = -x2
    x4 = L*math.cos(theta) + x3
    x5 = math.cos(x0)
    x6 = l*x5
    x7 = L*math.sin(theta) + x6
    x8 = -x7
    x9 = ld*x1 + phid*x6
    x10 = thetad*x8 - x9
    x11 = ld*x5
    x12 = phid*x2
    x13 = -x11 + x12
    e0 = x4
    e1 = x7
    e2 = -x1
    e3 = -x6
    e4 = x8
    e5 = x5
    e6 = x3
    e7 = x4
    e8 = x10
    e9 = thetad*x4 + x11 - x12
    e10 = ld*(-phid*x5 - thetad*x5) + phid*(thetad*x2 + x13) + thetad*(-thetad*x4 + x13)
    e11 = ld*(-phid*x1 - thetad*x1) + phid*(-thetad*x6 - x9) + thetad*x10
    return ((e0, e1), ((e2, e3, e4), (e5, e6, e7)), (e8, e9), (e10, e11))


@njit(cache=True, error_model="numpy")
def hip_position(q, p):
    """Position of hip."""
    l = q[0]
    phi = q[1]
    theta = q[2]
    x0 = phi + theta
    out = np.zeros(2)
    out[0] = -l*math.sin(x0)
    out[1] = l*math.cos(x0)
    return out


@njit(cache=True, error_model="numpy")
def hip_jacobian(q, p):
    """J = ∂p/∂q of hip."""
    l = q[0]
    phi = q[1]
    theta = q[2]
    x0 = phi + theta
    x1 = math.sin(x0)
    x2 = math.cos(x0)
    x3 = -l*x2
    x4 = -l*x1
    out = np.zeros((2, 3))
    out[0, 0] = -x1
    out[0, 1] = x3
    out[0, 2] = x3
    out[1, 0] = x2
    out[1, 1] = x4
    out[1, 2] = x4
    return out


@njit(cache=True, error_model="numpy")
def hip_bias(q, qd, p):
    """J̇ q̇ of hip."""
    l = q[0]
    phi = q[1]
    theta = q[2]
    ld = qd[0]
    phid = qd[1]
    thetad = qd[2]
    x0 = phi + theta
    x1 = math.cos(x0)
    x2 = phid*x1
    x3 = thetad*x1
    x4 = math.sin(x0)
    x5 = phid*x4
    x6 = thetad*x4
    x7 = l*x5 + l*x6 - ld*x1
    x8 = -l*x2 - l*x3 - ld*x4
    out = np.zeros(2)
    out[0] = ld*(-x2 - x3) + phid*x7 + thetad*x7
    out[1] = ld*(-x5 - x6) + phid*x8 + thetad*x8
    return out


@njit(cache=True, error_model="numpy")
def hip_velocity(q, qd, p):
    """J q̇ of hip, a tuple."""
    l = q[0]
    phi = q[1]
    theta = q[2]
    ld = qd[0]
    phid = qd[1]
    thetad = qd[2]
    x0 = phi + theta
    x1 = math.sin(x0)
    x2 = math.cos(x0)
    x3 = l*x2
    x4 = l*x1
    return (-ld*x1 - phid*x3 - thetad*x3, ld*x2 - phid*x4 - thetad*x4,)


@njit(cache=True, error_model="numpy")
def hip_acceleration(q, qd, qdd, p):
    """J q̈ + J̇ q̇ of hip, a tuple."""
    l = q[0]
    phi = q[1]
    theta = q[2]
    ld = qd[0]
    phid = qd[1]
    thetad = qd[2]
    ldd = qdd[0]
    phidd = qdd[1]
    thetadd = qdd[2]
    x0 = phi + theta
    x1 = math.sin(x0)
    x2 = math.cos(x0)
    x3 = l*x2
    x4 = phid*x2
    x5 = thetad*x2
    x6 = phid*x1
    x7 = thetad*x1
    x8 = l*x6 + l*x7 - ld*x2
    x9 = l*x1
    x10 = -l*x4 - l*x5 - ld*x1
    return (ld*(-x4 - x5) - ldd*x1 + phid*x8 - phidd*x3 + thetad*x8 - thetadd*x3, ld*(-x6 - x7) + ldd*x2 + phid*x10 - phidd*x9 + thetad*x10 - thetadd*x9,)


@njit(cache=True, error_model="numpy")
def hip_kinematics(q, qd, p):
    """((x, y), J by rows, J q̇, J̇ q̇) of hip, nested tuples from one
    common-subexpression pass: for compiled code that creates no arrays."""
    l = q[0]
    phi = q[1]
    theta = q[2]
    ld = qd[0]
    phid = qd[1]
    thetad = qd[2]
    x0 = phi + theta
    x1 = math.sin(x0)
    x2 = l*x1
    x3 = -x2
    x4 = math.cos(x0)
    x5 = l*x4
    x6 = -x5
    x7 = -ld*x1 - phid*x5 - thetad*x5
    x8 = -ld*x4 + phid*x2 + thetad*x2
    e0 = x3
    e1 = x5
    e2 = -x1
    e3 = x6
    e4 = x6
    e5 = x4
    e6 = x3
    e7 = x3
    e8 = x7
    e9 = -x8
    e10 = ld*(-phid*x4 - thetad*x4) + phid*x8 + thetad*x8
    e11 = ld*(-phid*x1 - thetad*x1) + phid*x7 + thetad*x7
    return ((e0, e1), ((e2, e3, e4), (e5, e6, e7)), (e8, e9), (e10, e11))


@njit(cache=True, error_model="numpy")
def accelerations(q, qd, p, u):
    """q̈ from M q̈ = B u − h, a tuple: M and the right-hand side evaluated, then
    M factored (L D Lᵀ, M positive definite) and solved numerically."""
    l = q[0]
    phi = q[1]
    theta = q[2]
    ld = qd[0]
    phid = qd[1]
    thetad = qd[2]
    m = p[0]
    J = p[1]
    L = p[2]
    g = p[3]
    u1 = u[0]
    u2 = u[1]
    x0 = l**2
    x1 = L*math.cos(phi)
    x2 = math.sin(phi)
    x3 = L*x2
    x4 = l*m
    x5 = 2*l
    x6 = l*phid**2
    x7 = thetad**2
    x8 = phid*thetad*x5
    x9 = phi + theta
    x10 = 2*ld
    x11 = phid*x10
    x12 = thetad*x10
    x13 = g*math.sin(x9)
    e0 = m
    e1 = 0.0
    e2 = m*x0
    e3 = m*x1
    e4 = x4*(l - x3)
    e5 = J + m*(L**2 + x0 - x3*x5)
    e6 = -m*(L*x2*x7 + g*math.cos(x9) - l*x7 - x6 - x8) + u1
    e7 = u2 - x4*(x1*x7 + x11 + x12 - x13)
    e8 = -m*(L*g*math.cos(theta) + 2*l*ld*phid + 2*l*ld*thetad - l*x13 - x1*x6 - x1*x8 - x11*x3 - x12*x3)
    v0 = 1.0 / (e0)
    v1 = 1.0 / (e2)
    w20 = e3
    c20 = w20 * v0
    w21 = e4
    c21 = w21 * v1
    v2 = 1.0 / (e5 - w20 * c20 - w21 * c21)
    z0 = e6
    z1 = e7
    z2 = e8 - c20 * z0 - c21 * z1
    a2 = z2 * v2
    a1 = z1 * v1 - c21 * a2
    a0 = z0 * v0 - c20 * a2
    return (a0, a1, a2,)


@njit(cache=True, error_model="numpy")
def com_motion(q, qd, p, u):
    """(q̈, J q̇, J q̈ + J̇ q̇) of com, a tuple: :func:`accelerations`
    and com's velocity and acceleration from one common-subexpression pass
    (a right-hand side that needs all three evaluates each term once)."""
    l = q[0]
    phi = q[1]
    theta = q[2]
    ld = qd[0]
    phid = qd[1]
    thetad = qd[2]
    m = p[0]
    J = p[1]
    L = p[2]
    g = p[3]
    u1 = u[0]
    u2 = u[1]
    x0 = l**2
    x1 = L*math.cos(phi)
    x2 = math.sin(phi)
    x3 = L*x2
    x4 = l*m
    x5 = 2*l
    x6 = l*phid**2
    x7 = thetad**2
    x8 = phid*thetad*x5
    x9 = phi + theta
    x10 = math.cos(x9)
    x11 = 2*ld
    x12 = phid*x11
    x13 = thetad*x11
    x14 = math.sin(x9)
    x15 = g*x14
    x16 = math.cos(theta)
    x17 = l*x10
    x18 = -L*math.sin(theta) - x17
    x19 = ld*x14 + phid*x17
    x20 = thetad*x18 - x19
    x21 = ld*x10
    x22 = l*x14
    x23 = phid*x22
    x24 = -x22
    x25 = L*x16 + x24
    x26 = -x21 + x23
    e0 = m
    e1 = 0.0
    e2 = m*x0
    e3 = m*x1
    e4 = x4*(l - x3)
    e5 = J + m*(L**2 + x0 - x3*x5)
    e6 = -m*(L*x2*x7 + g*x10 - l*x7 - x6 - x8) + u1
    e7 = u2 - x4*(x1*x7 + x12 + x13 - x15)
    e8 = -m*(L*g*x16 + 2*l*ld*phid + 2*l*ld*thetad - l*x15 - x1*x6 - x1*x8 - x12*x3 - x13*x3)
    e9 = x20
    e10 = thetad*x25 + x21 - x23
    e11 = -x14
    e12 = -x17
    e13 = x18
    e14 = x10
    e15 = x24
    e16 = x25
    e17 = ld*(-phid*x10 - thetad*x10) + phid*(thetad*x22 + x26) + thetad*(-thetad*x25 + x26)
    e18 = ld*(-phid*x14 - thetad*x14) + phid*(-thetad*x17 - x19) + thetad*x20
    v0 = 1.0 / (e0)
    v1 = 1.0 / (e2)
    w20 = e3
    c20 = w20 * v0
    w21 = e4
    c21 = w21 * v1
    v2 = 1.0 / (e5 - w20 * c20 - w21 * c21)
    z0 = e6
    z1 = e7
    z2 = e8 - c20 * z0 - c21 * z1
    a2 = z2 * v2
    a1 = z1 * v1 - c21 * a2
    a0 = z0 * v0 - c20 * a2
    return (a0, a1, a2, e9, e10, e17 + e11 * a0 + e12 * a1 + e13 * a2, e18 + e14 * a0 + e15 * a1 + e16 * a2,)


@njit(cache=True, error_model="numpy")
def accelerations_affine(q, qd, p):
    """(q̈ at u = 0, then ∂q̈/∂u_j = M⁻¹ B e_j for each input j), a tuple: q̈
    is affine in u, so one factor of M serves 1 + k right-hand sides
    (an input–output linearising law needs them all)."""
    l = q[0]
    phi = q[1]
    theta = q[2]
    ld = qd[0]
    phid = qd[1]
    thetad = qd[2]
    m = p[0]
    J = p[1]
    L = p[2]
    g = p[3]
    x0 = l**2
    x1 = L*math.cos(phi)
    x2 = math.sin(phi)
    x3 = L*x2
    x4 = l*m
    x5 = 2*l
    x6 = l*phid**2
    x7 = thetad**2
    x8 = phid*thetad*x5
    x9 = phi + theta
    x10 = 2*ld
    x11 = phid*x10
    x12 = thetad*x10
    x13 = g*math.sin(x9)
    e0 = m
    e1 = 0.0
    e2 = m*x0
    e3 = m*x1
    e4 = x4*(l - x3)
    e5 = J + m*(L**2 + x0 - x3*x5)
    e6 = -m*(L*x2*x7 + g*math.cos(x9) - l*x7 - x6 - x8)
    e7 = -x4*(x1*x7 + x11 + x12 - x13)
    e8 = -m*(L*g*math.cos(theta) + 2*l*ld*phid + 2*l*ld*thetad - l*x13 - x1*x6 - x1*x8 - x11*x3 - x12*x3)
    e9 = 1.0
    e10 = 0.0
    e11 = 0.0
    e12 = 0.0
    e13 = 1.0
    e14 = 0.0
    v0 = 1.0 / (e0)
    v1 = 1.0 / (e2)
    w20 = e3
    c20 = w20 * v0
    w21 = e4
    c21 = w21 * v1
    v2 = 1.0 / (e5 - w20 * c20 - w21 * c21)
    z0 = e6
    z1 = e7
    z2 = e8 - c20 * z0 - c21 * z1
    a2 = z2 * v2
    a1 = z1 * v1 - c21 * a2
    a0 = z0 * v0 - c20 * a2
    z0_0 = e9
    z1_0 = e10
    z2_0 = e11 - c20 * z0_0 - c21 * z1_0
    a2_0 = z2_0 * v2
    a1_0 = z1_0 * v1 - c21 * a2_0
    a0_0 = z0_0 * v0 - c20 * a2_0
    z0_1 = e12
    z1_1 = e13
    z2_1 = e14 - c20 * z0_1 - c21 * z1_1
    a2_1 = z2_1 * v2
    a1_1 = z1_1 * v1 - c21 * a2_1
    a0_1 = z0_1 * v0 - c20 * a2_1
    return (a0, a1, a2, a0_0, a1_0, a2_0, a0_1, a1_1, a2_1,)


@njit(cache=True, error_model="numpy")
def com_motion_affine(q, qd, p):
    """(q̈ and com's J q̈ + J̇ q̇ at u = 0, then for each input j ∂q̈/∂u_j and
    J ∂q̈/∂u_j), a tuple: :func:`accelerations_affine` with com's
    acceleration."""
    l = q[0]
    phi = q[1]
    theta = q[2]
    ld = qd[0]
    phid = qd[1]
    thetad = qd[2]
    m = p[0]
    J = p[1]
    L = p[2]
    g = p[3]
    x0 = l**2
    x1 = L*math.cos(phi)
    x2 = math.sin(phi)
    x3 = L*x2
    x4 = l*m
    x5 = 2*l
    x6 = l*phid**2
    x7 = thetad**2
    x8 = phid*thetad*x5
    x9 = phi + theta
    x10 = math.cos(x9)
    x11 = 2*ld
    x12 = phid*x11
    x13 = thetad*x11
    x14 = math.sin(x9)
    x15 = g*x14
    x16 = math.cos(theta)
    x17 = l*x10
    x18 = -L*math.sin(theta) - x17
    x19 = l*x14
    x20 = -x19
    x21 = L*x16 + x20
    x22 = -ld*x10 + phid*x19
    x23 = ld*x14 + phid*x17
    e0 = m
    e1 = 0.0
    e2 = m*x0
    e3 = m*x1
    e4 = x4*(l - x3)
    e5 = J + m*(L**2 + x0 - x3*x5)
    e6 = -m*(L*x2*x7 + g*x10 - l*x7 - x6 - x8)
    e7 = -x4*(x1*x7 + x12 + x13 - x15)
    e8 = -m*(L*g*x16 + 2*l*ld*phid + 2*l*ld*thetad - l*x15 - x1*x6 - x1*x8 - x12*x3 - x13*x3)
    e9 = 1.0
    e10 = 0.0
    e11 = 0.0
    e12 = 0.0
    e13 = 1.0
    e14 = 0.0
    e15 = -x14
    e16 = -x17
    e17 = x18
    e18 = x10
    e19 = x20
    e20 = x21
    e21 = ld*(-phid*x10 - thetad*x10) + phid*(thetad*x19 + x22) + thetad*(-thetad*x21 + x22)
    e22 = ld*(-phid*x14 - thetad*x14) + phid*(-thetad*x17 - x23) + thetad*(thetad*x18 - x23)
    v0 = 1.0 / (e0)
    v1 = 1.0 / (e2)
    w20 = e3
    c20 = w20 * v0
    w21 = e4
    c21 = w21 * v1
    v2 = 1.0 / (e5 - w20 * c20 - w21 * c21)
    z0 = e6
    z1 = e7
    z2 = e8 - c20 * z0 - c21 * z1
    a2 = z2 * v2
    a1 = z1 * v1 - c21 * a2
    a0 = z0 * v0 - c20 * a2
    z0_0 = e9
    z1_0 = e10
    z2_0 = e11 - c20 * z0_0 - c21 * z1_0
    a2_0 = z2_0 * v2
    a1_0 = z1_0 * v1 - c21 * a2_0
    a0_0 = z0_0 * v0 - c20 * a2_0
    z0_1 = e12
    z1_1 = e13
    z2_1 = e14 - c20 * z0_1 - c21 * z1_1
    a2_1 = z2_1 * v2
    a1_1 = z1_1 * v1 - c21 * a2_1
    a0_1 = z0_1 * v0 - c20 * a2_1
    return (a0, a1, a2, e21 + e15 * a0 + e16 * a1 + e17 * a2, e22 + e18 * a0 + e19 * a1 + e20 * a2, a0_0, a1_0, a2_0, e15 * a0_0 + e16 * a1_0 + e17 * a2_0, e18 * a0_0 + e19 * a1_0 + e20 * a2_0, a0_1, a1_1, a2_1, e15 * a0_1 + e16 * a1_1 + e17 * a2_1, e18 * a0_1 + e19 * a1_1 + e20 * a2_1,)


@njit(cache=True, error_model="numpy")
def com_velocity_partials(q, qd, p):
    """∂(J q̇)/∂q of com."""
    l = q[0]
    phi = q[1]
    theta = q[2]
    ld = qd[0]
    phid = qd[1]
    thetad = qd[2]
    L = p[2]
    x0 = phi + theta
    x1 = math.cos(x0)
    x2 = phid*x1
    x3 = thetad*x1
    x4 = math.sin(x0)
    x5 = l*x4
    x6 = -ld*x1 + phid*x5
    x7 = l*x2 + ld*x4
    out = np.zeros((2, 3))
    out[0, 0] = -x2 - x3
    out[0, 1] = thetad*x5 + x6
    out[0, 2] = thetad*(-L*math.cos(theta) + l*x4) + x6
    out[1, 0] = -phid*x4 - thetad*x4
    out[1, 1] = -l*x3 - x7
    out[1, 2] = thetad*(-L*math.sin(theta) - l*x1) - x7
    return out


@njit(cache=True, error_model="numpy")
def com_acceleration_partials(q, qd, qdd, p):
    """[∂(J q̈ + J̇ q̇)/∂q with q̈ held, ∂(J̇ q̇)/∂q̇] of com."""
    l = q[0]
    phi = q[1]
    theta = q[2]
    ld = qd[0]
    phid = qd[1]
    thetad = qd[2]
    ldd = qdd[0]
    phidd = qdd[1]
    thetadd = qdd[2]
    L = p[2]
    x0 = phi + theta
    x1 = math.cos(x0)
    x2 = phidd*x1
    x3 = thetadd*x1
    x4 = math.sin(x0)
    x5 = phid*x4
    x6 = thetad*x4
    x7 = x5 + x6
    x8 = l*x1
    x9 = thetad*x8
    x10 = ld*x4
    x11 = phid*x8
    x12 = x10 + x11
    x13 = x12 + x9
    x14 = l*x4
    x15 = ld*x7 - ldd*x1 + phid*x13 + phidd*x14
    x16 = L*math.sin(theta) + x8
    x17 = -L*math.cos(theta) + l*x4
    x18 = phid*x1
    x19 = thetad*x1
    x20 = l*x6
    x21 = ld*x1
    x22 = l*x5
    x23 = -2*x21 + 2*x22
    x24 = thetad*x17
    x25 = -x18 - x19
    x26 = ldd*x4
    x27 = l*x2
    x28 = -x21 + x22
    x29 = x20 + x28
    x30 = -x16
    x31 = 2*x10 + 2*x11
    out = np.zeros((2, 6))
    out[0, 0] = phid*x7 + thetad*x7 - x2 - x3
    out[0, 1] = thetad*x13 + thetadd*x14 + x15
    out[0, 2] = thetad*(thetad*x16 + x12) + thetadd*x17 + x15
    out[0, 3] = -2*x18 - 2*x19
    out[0, 4] = 2*x20 + x23
    out[0, 5] = x23 + 2*x24
    out[1, 0] = phid*x25 - phidd*x4 + thetad*x25 - thetadd*x4
    out[1, 1] = -l*x3 + ld*x25 + phid*x29 + thetad*x29 - x26 - x27
    out[1, 2] = ld*x25 + phid*x29 + thetad*(x24 + x28) + thetadd*x30 - x26 - x27
    out[1, 3] = -2*x5 - 2*x6
    out[1, 4] = -x31 - 2*x9
    out[1, 5] = 2*thetad*x30 - x31
    return out


@njit(cache=True, error_model="numpy")
def hip_velocity_partials(q, qd, p):
    """∂(J q̇)/∂q of hip."""
    l = q[0]
    phi = q[1]
    theta = q[2]
    ld = qd[0]
    phid = qd[1]
    thetad = qd[2]
    x0 = phi + theta
    x1 = math.cos(x0)
    x2 = phid*x1
    x3 = thetad*x1
    x4 = math.sin(x0)
    x5 = phid*x4
    x6 = thetad*x4
    x7 = l*x5 + l*x6 - ld*x1
    x8 = -l*x2 - l*x3 - ld*x4
    out = np.zeros((2, 3))
    out[0, 0] = -x2 - x3
    out[0, 1] = x7
    out[0, 2] = x7
    out[1, 0] = -x5 - x6
    out[1, 1] = x8
    out[1, 2] = x8
    return out


@njit(cache=True, error_model="numpy")
def hip_acceleration_partials(q, qd, qdd, p):
    """[∂(J q̈ + J̇ q̇)/∂q with q̈ held, ∂(J̇ q̇)/∂q̇] of hip."""
    l = q[0]
    phi = q[1]
    theta = q[2]
    ld = qd[0]
    phid = qd[1]
    thetad = qd[2]
    ldd = qdd[0]
    phidd = qdd[1]
    thetadd = qdd[2]
    x0 = phi + theta
    x1 = math.cos(x0)
    x2 = phidd*x1
    x3 = thetadd*x1
    x4 = math.sin(x0)
    x5 = phid*x4
    x6 = thetad*x4
    x7 = x5 + x6
    x8 = phidd*x4
    x9 = thetadd*x4
    x10 = ld*x4
    x11 = phid*x1
    x12 = l*x11
    x13 = thetad*x1
    x14 = l*x13
    x15 = x10 + x12 + x14
    x16 = l*x8 + l*x9 + ld*x7 - ldd*x1 + phid*x15 + thetad*x15
    x17 = ld*x1
    x18 = l*x5
    x19 = l*x6
    x20 = -2*x17 + 2*x18 + 2*x19
    x21 = -x11 - x13
    x22 = -x17 + x18 + x19
    x23 = -l*x2 - l*x3 + ld*x21 - ldd*x4 + phid*x22 + thetad*x22
    x24 = -2*x10 - 2*x12 - 2*x14
    out = np.zeros((2, 6))
    out[0, 0] = phid*x7 + thetad*x7 - x2 - x3
    out[0, 1] = x16
    out[0, 2] = x16
    out[0, 3] = -2*x11 - 2*x13
    out[0, 4] = x20
    out[0, 5] = x20
    out[1, 0] = phid*x21 + thetad*x21 - x8 - x9
    out[1, 1] = x23
    out[1, 2] = x23
    out[1, 3] = -2*x5 - 2*x6
    out[1, 4] = x24
    out[1, 5] = x24
    return out


@njit(cache=True, error_model="numpy")
def forcing_position_jacobian(q, qd, qdd, p, u):
    """∂(B u − h)/∂q − (∂M/∂q) q̈, the accelerations q̈ held."""
    l = q[0]
    phi = q[1]
    theta = q[2]
    ld = qd[0]
    phid = qd[1]
    thetad = qd[2]
    ldd = qdd[0]
    phidd = qdd[1]
    thetadd = qdd[2]
    m = p[0]
    L = p[2]
    g = p[3]
    x0 = phid**2
    x1 = thetad**2
    x2 = 2*phid
    x3 = thetad*x2
    x4 = math.sin(phi)
    x5 = L*x4
    x6 = m*thetadd
    x7 = phi + theta
    x8 = g*math.sin(x7)
    x9 = L*math.cos(phi)
    x10 = x1*x9 - x8
    x11 = l*m
    x12 = phidd*x11
    x13 = m*(l - x5) + x11
    x14 = ld*x2
    x15 = 2*ld*thetad
    x16 = thetadd*x11*x9
    x17 = g*math.cos(x7)
    x18 = l*x17
    out = np.zeros((3, 3))
    out[0, 0] = -m*(-x0 - x1 - x3)
    out[0, 1] = -m*x10 + x5*x6
    out[0, 2] = m*x8
    out[1, 0] = -m*(x10 + x14 + x15) - thetadd*x13 - 2*x12
    out[1, 1] = -x11*(-x1*x5 - x17) + x16
    out[1, 2] = x11*x17
    out[2, 0] = -m*(2*ld*phid + 2*ld*thetad - x0*x9 - x3*x9 - x8) - phidd*x13 - x6*(2*l - 2*x5)
    out[2, 1] = ldd*m*x5 - m*(2*L*l*phid*thetad*x4 + L*l*x0*x4 - x14*x9 - x15*x9 - x18) + x12*x9 + 2*x16
    out[2, 2] = -m*(-L*g*math.sin(theta) - x18)
    return out


@njit(cache=True, error_model="numpy")
def forcing_rate_jacobian(q, qd, p, u):
    """∂(B u − h)/∂q̇ = −∂h/∂q̇."""
    l = q[0]
    phi = q[1]
    ld = qd[0]
    phid = qd[1]
    thetad = qd[2]
    m = p[0]
    L = p[2]
    x0 = 2*phid
    x1 = l*x0
    x2 = 2*thetad
    x3 = l*x2
    x4 = x1 + x3
    x5 = math.sin(phi)
    x6 = L*x2
    x7 = x5*x6
    x8 = l*m
    x9 = 2*ld
    x10 = math.cos(phi)
    x11 = L*x5
    x12 = L*x10
    x13 = -2*l*ld + x1*x12 + x11*x9
    out = np.zeros((3, 3))
    out[0, 1] = m*x4
    out[0, 2] = -m*(-x4 + x7)
    out[1, 0] = -x8*(x0 + x2)
    out[1, 1] = -x8*x9
    out[1, 2] = -x8*(x10*x6 + x9)
    out[2, 0] = -m*(-x0*x11 + x1 + x3 - x7)
    out[2, 1] = -m*(-x12*x3 - x13)
    out[2, 2] = m*x13
    return out


@njit(cache=True, error_model="numpy")
def acceleration_jacobians(q, qd, p, u):
    """(∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂u) of M q̈ = B u − h for the variational
    equations: M X = (forcing_position_jacobian, forcing_rate_jacobian, B)
    solved numerically column by column."""
    a = accelerations(q, qd, p, u)
    qdd = np.array([a[0], a[1], a[2]])
    M = mass_matrix(q, p)
    rhs = np.zeros((3, 8))
    rhs[:, :3] = forcing_position_jacobian(q, qd, qdd, p, u)
    rhs[:, 3:6] = forcing_rate_jacobian(q, qd, p, u)
    rhs[:, 6:] = input_matrix(q, p)
    out = np.zeros((3, 8))
    for j in range(8):
        out[:, j] = solve(M.copy(), rhs[:, j].copy())
    return out[:, :3].copy(), out[:, 3:6].copy(), out[:, 6:].copy()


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
