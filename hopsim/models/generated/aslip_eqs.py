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
    M factored (Cholesky, M positive definite) and solved numerically."""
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
    c00 = math.sqrt(e0)
    c10 = (e1) / c00
    c11 = math.sqrt(e2 - c10 * c10)
    c20 = (e3) / c00
    c21 = (e4 - c20 * c10) / c11
    c22 = math.sqrt(e5 - c20 * c20 - c21 * c21)
    z0 = (e6) / c00
    z1 = (e7 - c10 * z0) / c11
    z2 = (e8 - c20 * z0 - c21 * z1) / c22
    a2 = (z2) / c22
    a1 = (z1 - c21 * a2) / c11
    a0 = (z0 - c10 * a1 - c20 * a2) / c00
    return (a0, a1, a2,)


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
