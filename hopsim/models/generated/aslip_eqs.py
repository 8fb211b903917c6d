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
    theta = q[2]
    m = p[0]
    J = p[1]
    L = p[2]
    x0 = phi + theta
    x1 = math.sin(x0)
    x2 = 2*x1**2
    x3 = math.cos(x0)
    x4 = 2*x3**2
    x5 = (1/2)*m
    x6 = L*math.cos(theta)
    x7 = l*x1
    x8 = x6 - x7
    x9 = L*math.sin(theta)
    x10 = l*x3
    x11 = -x10 - x9
    x12 = 2*x11
    x13 = l**2
    x14 = -2*x10 - 2*x9
    x15 = 2*x6 - 2*x7
    out = np.zeros((3, 3))
    out[0, 0] = x5*(x2 + x4)
    out[0, 2] = x5*(-x1*x12 + 2*x3*x8)
    out[1, 1] = x5*(x13*x2 + x13*x4)
    out[1, 2] = x5*(-x10*x12 - 2*x7*x8)
    out[2, 0] = x5*(-x1*x14 + x15*x3)
    out[2, 1] = x5*(-x10*x14 - x15*x7)
    out[2, 2] = J + x5*(x11*x14 + x15*x8)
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
    x0 = phi + theta
    x1 = math.cos(x0)
    x2 = g*m
    x3 = math.sin(x0)
    x4 = phid*x3
    x5 = thetad*x3
    x6 = -x4 - x5
    x7 = 2*x1
    x8 = phid*x1
    x9 = thetad*x1
    x10 = -x8 - x9
    x11 = 2*x3
    x12 = (1/2)*m
    x13 = ld*x12
    x14 = ld*x1
    x15 = l*x3
    x16 = phid*x15
    x17 = L*math.cos(theta)
    x18 = -x15 + x17
    x19 = thetad*x18 + x14 - x16
    x20 = x11*x19
    x21 = -thetad*x18
    x22 = -x14 + x16
    x23 = x21 + x22
    x24 = thetad*x12
    x25 = L*math.sin(theta)
    x26 = l*x1
    x27 = -x25 - x26
    x28 = ld*x3
    x29 = phid*x26
    x30 = x28 + x29
    x31 = thetad*x27 - x30
    x32 = thetad*x26
    x33 = -x30 - x32
    x34 = thetad*x15
    x35 = x22 + x34
    x36 = x31*x7
    x37 = x20 + x36
    x38 = phid*x12
    x39 = 2*x26
    x40 = x19*x39
    x41 = 2*x28 + 2*x29
    x42 = -2*x14 + 2*x16
    x43 = 2*x15
    x44 = -2*x25 - x39
    x45 = 2*x17 - x43
    out = np.zeros(3)
    out[0] = x1*x2 - x12*(x19*(-2*x4 - 2*x5) + x31*(-2*x8 - 2*x9)) + x13*(-x10*x11 + x6*x7) + x24*(-x11*x23 - x20) + x38*(2*x1*x33 - x11*x35 - x37)
    out[1] = -x12*(x19*(-2*x32 - x41) + x31*(2*x34 + x42)) + x13*(-x10*x39 - x37 - x43*x6) - x15*x2 + x24*(-x23*x39 - x40) + x38*(2*l*x3*x31 - x33*x43 - x35*x39 - x40)
    out[2] = -x12*(x19*(2*thetad*x27 - x41) + x31*(2*x21 + x42)) + x13*(x10*x44 - x20 - x36 + x45*x6) + x18*x2 + x24*(x19*x44 + x23*x44) + x38*(x31*x43 + x33*x45 + x35*x44 - x40)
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
    x0 = phi + theta
    x1 = math.sin(x0)
    x2 = 2*x1**2
    x3 = math.cos(x0)
    x4 = 2*x3**2
    x5 = (1/2)*m
    x6 = l**2
    x7 = L*math.sin(theta)
    x8 = l*x3
    x9 = 2*x8
    x10 = -2*x7 - x9
    x11 = L*math.cos(theta)
    x12 = l*x1
    x13 = 2*x12
    x14 = 2*x11 - x13
    x15 = x11 - x12
    x16 = -x7 - x8
    x17 = g*m
    x18 = phid*x1
    x19 = thetad*x1
    x20 = -x18 - x19
    x21 = 2*x3
    x22 = phid*x3
    x23 = thetad*x3
    x24 = -x22 - x23
    x25 = 2*x1
    x26 = ld*x5
    x27 = ld*x3
    x28 = phid*x12
    x29 = thetad*x15 + x27 - x28
    x30 = x25*x29
    x31 = -thetad*x15
    x32 = -x27 + x28
    x33 = x31 + x32
    x34 = thetad*x5
    x35 = ld*x1
    x36 = phid*x8 + x35
    x37 = thetad*x16 - x36
    x38 = -thetad*x8 - x36
    x39 = thetad*x12 + x32
    x40 = x21*x37
    x41 = x30 + x40
    x42 = phid*x5
    x43 = x29*x9
    x44 = phid*x9 + 2*x35
    x45 = phid*x13 - 2*x27
    e0 = x5*(x2 + x4)
    e1 = 0
    e2 = x5*(x2*x6 + x4*x6)
    e3 = x5*(-x1*x10 + x14*x3)
    e4 = x5*(-x10*x8 - x12*x14)
    e5 = J + x5*(x10*x16 + x14*x15)
    e6 = (1/2)*m*(x29*(-2*x18 - 2*x19) + x37*(-2*x22 - 2*x23)) + u1 - x17*x3 - x26*(x20*x21 - x24*x25) - x34*(-x25*x33 - x30) - x42*(-x25*x39 + 2*x3*x38 - x41)
    e7 = u2 + x12*x17 - x26*(-x13*x20 - x24*x9 - x41) - x34*(-x33*x9 - x43) - x42*(2*l*x1*x37 - x13*x38 - x39*x9 - x43) + x5*(x29*(-thetad*x9 - x44) + x37*(thetad*x13 + x45))
    e8 = (1/2)*m*(x29*(2*thetad*x16 - x44) + x37*(2*x31 + x45)) - x15*x17 - x26*(x10*x24 + x14*x20 - x30 - x40) - x34*(x10*x29 + x10*x33) - x42*(x10*x39 + x13*x37 + x14*x38 - x43)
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
    x0 = phi + theta
    x1 = math.sin(x0)
    x2 = 2*x1**2
    x3 = math.cos(x0)
    x4 = 2*x3**2
    x5 = (1/2)*m
    x6 = l**2
    x7 = L*math.sin(theta)
    x8 = l*x3
    x9 = 2*x8
    x10 = -2*x7 - x9
    x11 = L*math.cos(theta)
    x12 = l*x1
    x13 = 2*x12
    x14 = 2*x11 - x13
    x15 = -x12
    x16 = x11 + x15
    x17 = -x7 - x8
    x18 = g*m
    x19 = phid*x1
    x20 = thetad*x1
    x21 = -x19 - x20
    x22 = 2*x3
    x23 = phid*x3
    x24 = thetad*x3
    x25 = -x23 - x24
    x26 = 2*x1
    x27 = ld*x5
    x28 = ld*x3
    x29 = phid*x12
    x30 = thetad*x16 + x28 - x29
    x31 = x26*x30
    x32 = -thetad*x16
    x33 = -x28 + x29
    x34 = x32 + x33
    x35 = thetad*x5
    x36 = ld*x1
    x37 = phid*x8 + x36
    x38 = thetad*x17 - x37
    x39 = -thetad*x8 - x37
    x40 = thetad*x12 + x33
    x41 = x22*x38
    x42 = x31 + x41
    x43 = phid*x5
    x44 = x30*x9
    x45 = phid*x9 + 2*x36
    x46 = phid*x13 - 2*x28
    e0 = x5*(x2 + x4)
    e1 = 0
    e2 = x5*(x2*x6 + x4*x6)
    e3 = x5*(-x1*x10 + x14*x3)
    e4 = x5*(-x10*x8 - x12*x14)
    e5 = J + x5*(x10*x17 + x14*x16)
    e6 = (1/2)*m*(x30*(-2*x19 - 2*x20) + x38*(-2*x23 - 2*x24)) + u1 - x18*x3 - x27*(x21*x22 - x25*x26) - x35*(-x26*x34 - x31) - x43*(-x26*x40 + 2*x3*x39 - x42)
    e7 = u2 + x12*x18 - x27*(-x13*x21 - x25*x9 - x42) - x35*(-x34*x9 - x44) - x43*(2*l*x1*x38 - x13*x39 - x40*x9 - x44) + x5*(x30*(-thetad*x9 - x45) + x38*(thetad*x13 + x46))
    e8 = (1/2)*m*(x30*(2*thetad*x17 - x45) + x38*(2*x32 + x46)) - x16*x18 - x27*(x10*x25 + x14*x21 - x31 - x41) - x35*(x10*x30 + x10*x34) - x43*(x10*x40 + x13*x38 + x14*x39 - x44)
    e9 = x38
    e10 = x30
    e11 = -x1
    e12 = -x8
    e13 = x17
    e14 = x3
    e15 = x15
    e16 = x16
    e17 = ld*x25 + phid*x40 + thetad*x34
    e18 = ld*x21 + phid*x39 + thetad*x38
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
    x0 = phi + theta
    x1 = math.sin(x0)
    x2 = phid*x1
    x3 = thetad*x1
    x4 = x2 + x3
    x5 = 2*x1
    x6 = -x4
    x7 = (1/2)*m
    x8 = x7*(-x4*x5 - x5*x6)
    x9 = 2*x2
    x10 = 2*x3
    x11 = x10 + x9
    x12 = -x11
    x13 = math.cos(x0)
    x14 = phid*x13
    x15 = 2*x14
    x16 = thetad*x13
    x17 = 2*x16
    x18 = -x15 - x17
    x19 = -x14 - x16
    x20 = ld*x13
    x21 = l*x2
    x22 = -x20 + x21
    x23 = l*x3 + x22
    x24 = ld*x1
    x25 = l*x14 + x24
    x26 = l*x16 + x25
    x27 = -x26
    x28 = L*math.cos(theta)
    x29 = l*x1
    x30 = x28 - x29
    x31 = thetad*x30 + x20 - x21
    x32 = L*math.sin(theta)
    x33 = l*x13
    x34 = x32 + x33
    x35 = -x34
    x36 = thetad*x35 - x25
    x37 = x11*x36 + x18*x31
    x38 = x26*x5
    x39 = 4*x1
    x40 = 2*x13
    x41 = x31*x40
    x42 = x36*x5
    x43 = x23*x40 + x41 - x42
    x44 = phid*x7
    x45 = x27*x5
    x46 = -x30
    x47 = thetad*x46
    x48 = x22 + x47
    x49 = x40*x48
    x50 = x41 + x49
    x51 = -x38 - x45 - x50
    x52 = thetad*x7
    x53 = x13**2
    x54 = 2*l
    x55 = x1**2
    x56 = x53*x54 + x54*x55
    x57 = x30*x5
    x58 = x35*x40
    x59 = x57 + x58
    x60 = thetadd*x7
    x61 = -g*m*x1
    x62 = ld*x8 + x61
    x63 = thetad*x34
    x64 = x25 + x63
    x65 = l*x9 - 2*x20
    x66 = l*x10 + x65
    x67 = l*x15 + 2*x24
    x68 = l*x17 + x67
    x69 = -x68
    x70 = 2*x33
    x71 = x6*x70
    x72 = x4*x70 + x71
    x73 = x43 + x45
    x74 = -x72 - x73
    x75 = 4*l
    x76 = phidd*x7
    x77 = -x50 - x72
    x78 = ld*x7
    x79 = x61 + x78*(-4*x13*x19 - x39*x6)
    x80 = -g*l*m*x13
    x81 = x30*x70
    x82 = 2*x29
    x83 = x35*x82 - x81
    x84 = -x26*x70
    x85 = x31*x82
    x86 = x48*x82 + x85
    x87 = -x27*x70 + x84 + x86
    x88 = x36*x70
    x89 = -4*x27*x33 + x85 + x88
    x90 = x31*x66 + x36*x68
    x91 = 2*x47 + x65
    x92 = 2*thetad*x35 - x67
    x93 = 2*x32 + x70
    x94 = -x93
    x95 = 2*x28 - x82
    x96 = 2*l*x1*x19 + x19*x95 + x4*x94 - x71 - x73
    x97 = x13*x94
    x98 = x1*x95
    x99 = -x95
    x100 = x19*x95 + x19*x99 + x4*x94 - x41 - x49 + x6*x94
    x101 = x97 + x98
    x102 = x33*x95
    x103 = -x102 + x29*x94
    x104 = ldd*x7
    x105 = x23*x95 + x26*x94
    x106 = x105 + x23*x99 + x27*x94 + x86
    out = np.zeros((3, 3))
    out[0, 0] = (1/2)*m*(x12*x6 + x18*x19) - phid*x8 - thetad*x8
    out[0, 1] = (1/2)*m*(x12*x27 + x18*x23 + x37) - x44*(-x27*x39 - x38 - x43) - x51*x52 - x60*(-x56 - x59) - x62
    out[0, 2] = (1/2)*m*(x12*x36 + x18*x48 + x37) - x44*x51 - x52*(-x42 - x5*x64 - x50) - x60*(-x46*x5 - x57) - x62
    out[1, 0] = (1/2)*m*(x19*x66 + x37 + x6*x69) - x44*x74 - x52*x77 - x60*(x56 - x57 - x58) - x76*(x53*x75 + x55*x75) - x79
    out[1, 1] = (1/2)*m*(x23*x66 + x27*x69 + x90) - x44*(x23*x82 + x84 + x89) - x52*x87 - x60*x83 - x74*x78 - x80
    out[1, 2] = (1/2)*m*(x36*x69 + x48*x66 + x90) - x44*x87 - x52*(-x64*x70 + x86 - x88) - x60*(-x46*x70 - x81) - x77*x78 - x80
    out[2, 0] = (1/2)*m*(x19*x91 + x37 + x6*x92) - x100*x52 - x44*x96 - x60*(-x101 - x59) - x76*(x56 - x97 - x98) - x79
    out[2, 1] = (1/2)*m*(x23*x91 + x27*x92 + x90) - x103*x76 - x104*(-x101 - x56) - x106*x52 - x44*(x105 + 4*x23*x29 + x89) - x60*(x103 + x83) - x78*x96 - x80
    out[2, 2] = -g*m*x35 + (1/2)*m*(x31*x91 + x36*x92 + x36*(2*x63 + x67) + x48*x91) - x100*x78 - x104*(-x1*x99 - x98) - x106*x44 - x52*(x31*x99 + x36*x93 + 2*x36*x94 + x48*x95 + 2*x48*x99 + x64*x94) - x60*(x30*x94 + x35*x95 + x35*x99 + x46*x94) - x76*(-x102 - x33*x99)
    return out


@njit(cache=True, error_model="numpy")
def forcing_rate_jacobian(q, qd, p, u):
    """∂(B u − h)/∂q̇ = −∂h/∂q̇."""
    l = q[0]
    phi = q[1]
    theta = q[2]
    ld = qd[0]
    phid = qd[1]
    thetad = qd[2]
    m = p[0]
    L = p[2]
    x0 = phi + theta
    x1 = math.cos(x0)
    x2 = math.sin(x0)
    x3 = phid*x2
    x4 = 2*x3
    x5 = thetad*x2
    x6 = 2*x5
    x7 = -x4 - x6
    x8 = phid*x1
    x9 = 2*x8
    x10 = thetad*x1
    x11 = 2*x10
    x12 = -x11 - x9
    x13 = (1/2)*m
    x14 = -x3 - x5
    x15 = 2*x1
    x16 = -x10 - x8
    x17 = 2*x2
    x18 = l*x1
    x19 = l*x2
    x20 = ld*x1
    x21 = l*x3
    x22 = L*math.cos(theta)
    x23 = -x19 + x22
    x24 = thetad*x23 + x20 - x21
    x25 = x17*x24
    x26 = L*math.sin(theta)
    x27 = -x18 - x26
    x28 = ld*x2
    x29 = l*x8 + x28
    x30 = thetad*x27 - x29
    x31 = x15*x30
    x32 = x25 + x31
    x33 = -l*x10 - x29
    x34 = -x20 + x21
    x35 = l*x5 + x34
    x36 = -x23
    x37 = x17*x23
    x38 = thetad*x13
    x39 = x1**2
    x40 = 2*l
    x41 = x2**2
    x42 = x39*x40 + x40*x41
    x43 = x15*x27
    x44 = x37 + x43
    x45 = phid*x13
    x46 = thetad*x36
    x47 = x34 + x46
    x48 = -x25 - x31
    x49 = 2*x18
    x50 = 2*x19
    x51 = l*x4 - 2*x20
    x52 = l*x6 + x51
    x53 = l*x9 + 2*x28
    x54 = -l*x11 - x53
    x55 = 4*l
    x56 = ld*x13
    x57 = x24*x49
    x58 = -2*l*x2*x30 + x57
    x59 = x23*x49
    x60 = x27*x50 - x59
    x61 = x30*x50 - x57
    x62 = 2*x22 - x50
    x63 = -x62
    x64 = x2*x62
    x65 = -2*x26 - x49
    x66 = x1*x65
    x67 = x64 + x66
    x68 = 2*x46 + x51
    x69 = 2*thetad*x27 - x53
    x70 = x18*x62
    x71 = x19*x65 - x70
    x72 = x24*x65 + x30*x63
    out = np.zeros((3, 3))
    out[0, 0] = x13*(x1*x7 - x12*x2) - x13*(x14*x15 - x16*x17)
    out[0, 1] = (1/2)*m*(-x12*x18 - x19*x7 - x32) - x13*(2*x1*x33 - x17*x35 - x32)
    out[0, 2] = (1/2)*m*(x12*x27 + x23*x7 + x48) - x13*(-x17*x47 - x25) - x38*(-x17*x36 - x37) - x45*(-x42 - x44)
    out[1, 0] = x13*(x1*x54 - x2*x52 - x32) - x13*(-x14*x50 - x16*x49 - x32)
    out[1, 1] = (1/2)*m*(-x18*x52 - x19*x54 - x58) - x13*(-x33*x50 - x35*x49 - x58) - x56*(x39*x55 + x41*x55)
    out[1, 2] = (1/2)*m*(x23*x54 + x27*x52 + x61) - x13*(-x47*x49 - x57) - x38*(-x36*x49 - x59) - x45*x60 - x56*(-x37 + x42 - x43)
    out[2, 0] = (1/2)*m*(x1*x69 - x2*x68 - x32) - x13*(x14*x62 + x16*x65 + x48) - x38*(-x2*x63 - x64) - x45*(-x42 - x67)
    out[2, 1] = (1/2)*m*(-x18*x68 - x19*x69 - x58) - x13*(x33*x62 + x35*x65 + x61) - x38*(-x18*x63 - x70) - x45*x71 - x56*(x42 - x64 - x66)
    out[2, 2] = (1/2)*m*(x23*x69 + x27*x68 + x72) - x13*(x30*x62 + x47*x65 + x72) - x38*(x23*x65 + x27*x62 + x27*x63 + x36*x65) - x45*(x60 + x71) - x56*(-x44 - x67)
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
