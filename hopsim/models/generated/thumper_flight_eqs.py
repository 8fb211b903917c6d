"""Equations of motion of thumper_flight: GENERATED, do not edit.

From: Poulakakis (2009) §5.3.2, eq. (5.16)-(5.33): the full model with (5.18)
Lagrangian and points: hopsim.mechanics.specs.thumper_flight
Written by hopsim.mechanics.generate; regenerate with
    python -m hopsim.mechanics.generate thumper_flight

Coordinates q = (q_LA, q_LS, q_Tor, x_cm, y_cm); rates qd in the same order; p is the model's flat
parameter array, whose first entries are (m_Tor, J_Tor, L_T, m_Th, J_Th, c_Th, m_Sh, J_Sh, c_Sh, d, J_LA, J_LS, J_mLS, k_T, mu1, mu2, n_LA, g).
M(q) q̈ + h(q, q̇) = B(q) u with h = C(q, q̇) q̇ + G(q); inputs u = (u_LA, u_LS).
"""

import math  # noqa: F401

import numpy as np
from numba import njit

COORDINATES = ('q_LA', 'q_LS', 'q_Tor', 'x_cm', 'y_cm')
PARAMETERS = ('m_Tor', 'J_Tor', 'L_T', 'm_Th', 'J_Th', 'c_Th', 'm_Sh', 'J_Sh', 'c_Sh', 'd', 'J_LA', 'J_LS', 'J_mLS', 'k_T', 'mu1', 'mu2', 'n_LA', 'g')
INPUTS = ('u_LA', 'u_LS')
POINTS = ()


@njit(cache=True, error_model="numpy")
def mass_matrix(q, p):
    """M(q), ∂²T/∂q̇∂q̇."""
    q_LA = q[0]
    q_LS = q[1]
    m_Tor = p[0]
    J_Tor = p[1]
    L_T = p[2]
    m_Th = p[3]
    J_Th = p[4]
    c_Th = p[5]
    m_Sh = p[6]
    J_Sh = p[7]
    c_Sh = p[8]
    d = p[9]
    J_LA = p[10]
    J_LS = p[11]
    J_mLS = p[12]
    mu1 = p[14]
    mu2 = p[15]
    x0 = m_Sh + m_Th + m_Tor
    x1 = 1/x0
    x2 = math.cos(q_LS)
    x3 = d*m_Th
    x4 = c_Th*m_Th
    x5 = 2*m_Sh
    x6 = c_Sh*x1*x5*(2*x2**2 - 1)*(d*m_Tor + x3 - x4)
    x7 = J_Sh*m_Sh
    x8 = J_Sh*m_Th
    x9 = J_Sh*m_Tor
    x10 = c_Sh**2
    x11 = m_Sh*m_Th
    x12 = x10*x11
    x13 = m_Sh*m_Tor
    x14 = x10*x13
    x15 = J_Th*m_Sh
    x16 = J_Th*m_Th
    x17 = J_Th*m_Tor
    x18 = c_Th**2
    x19 = x11*x18
    x20 = d**2
    x21 = x11*x20
    x22 = x13*x20
    x23 = m_Th*m_Tor
    x24 = x18*x23
    x25 = c_Th*x3*x5
    x26 = x15 + x16 + x17 + x19 + x21 + x22 + x24 - x25
    x27 = x12 + x14 + x26 + x7 + x8 + x9
    x28 = x1*(-x12 - x14 + x26 - x7 - x8 - x9)
    x29 = math.sin(q_LA)*math.sin(q_LS)
    x30 = math.cos(q_LA)
    x31 = L_T*x1
    x32 = c_Sh*x13*x31*(x2*x30 + x29)
    x33 = m_Tor*x31*(d*m_Sh + x4)*(x2*x30 - x29)
    x34 = x1*x27 + x32 + x33 + x6
    x35 = mu2**2
    x36 = J_LS*x35
    x37 = J_mLS*mu1**2
    x38 = x28 - x32 + x33
    x39 = L_T**2
    out = np.zeros((5, 5))
    out[0, 0] = x1*(J_LA*m_Sh + J_LA*m_Th + J_LA*m_Tor + x27) + x6
    out[0, 1] = x28
    out[0, 2] = x34
    out[1, 0] = x28
    out[1, 1] = x1*(m_Sh*x36 + m_Sh*x37 + m_Th*x36 + m_Th*x37 + m_Tor*x36 + m_Tor*x37 + x12*x35 + x14*x35 + x15*x35 + x16*x35 + x17*x35 + x19*x35 + x21*x35 + x22*x35 + x24*x35 - x25*x35 + x35*x7 + x35*x8 + x35*x9)/x35 - x6
    out[1, 2] = x38
    out[2, 0] = x34
    out[2, 1] = x38
    out[2, 2] = x1*(J_Tor*m_Sh + J_Tor*m_Th + J_Tor*m_Tor + x13*x39 + x23*x39 + x27) + 2*x32 + 2*x33 + x6
    out[3, 3] = x0
    out[4, 4] = x0
    return out


@njit(cache=True, error_model="numpy")
def bias(q, qd, p):
    """h(q, q̇) = C(q, q̇) q̇ + G(q)."""
    q_LA = q[0]
    q_LS = q[1]
    q_LAd = qd[0]
    q_LSd = qd[1]
    q_Tord = qd[2]
    m_Tor = p[0]
    L_T = p[2]
    m_Th = p[3]
    c_Th = p[5]
    m_Sh = p[6]
    c_Sh = p[8]
    d = p[9]
    g = p[17]
    x0 = q_LAd*q_LSd
    x1 = math.sin(q_LS)
    x2 = math.cos(q_LS)
    x3 = m_Sh + m_Th + m_Tor
    x4 = 1/x3
    x5 = c_Th*m_Th
    x6 = c_Sh*m_Sh
    x7 = x1*x2*x4*x6*(d*m_Th + d*m_Tor - x5)
    x8 = 8*x7
    x9 = q_Tord**2
    x10 = x2*math.sin(q_LA)
    x11 = x1*math.cos(q_LA)
    x12 = L_T*m_Tor*x4
    x13 = x12*x6*(x10 - x11)
    x14 = x12*(x10 + x11)*(d*m_Sh + x5)
    x15 = x13 + x14
    x16 = (1/2)*x13
    x17 = (1/2)*x14
    x18 = x16 + x17
    x19 = -x18
    x20 = q_LAd*q_Tord
    x21 = x16 - x17
    x22 = q_LSd*q_Tord
    x23 = -x16 + x17
    x24 = q_LAd**2
    x25 = 4*x7
    x26 = q_LSd**2
    x27 = -x13 + x14
    x28 = 2*x13
    x29 = 2*x14
    x30 = -x15
    out = np.zeros(5)
    out[0] = -x0*x8 + x15*x9 + x18*x20 + x19*x20 - x21*x22 + x22*(-x23 - x8)
    out[1] = x18*x22 + x19*x22 + x20*(x21 + x25) + x20*(x23 + x25) + x24*x25 + x25*x26 + x9*(x25 + x27)
    out[2] = x0*(x13 - x14) + x0*(-x27 - x8) + x20*(-x28 - x29) + x22*(x28 - x29 - x8) + x24*x30 + x26*x30
    out[4] = g*x3
    return out


@njit(cache=True, error_model="numpy")
def input_matrix(q, p):
    """B(q) = ∂Q/∂u."""
    mu1 = p[14]
    mu2 = p[15]
    n_LA = p[16]
    out = np.zeros((5, 2))
    out[0, 0] = n_LA
    out[1, 1] = mu1/mu2
    return out


@njit(cache=True, error_model="numpy")
def kinetic_energy(q, qd, p):
    """T(q, q̇)."""
    q_LA = q[0]
    q_LS = q[1]
    q_Tor = q[2]
    q_LAd = qd[0]
    q_LSd = qd[1]
    q_Tord = qd[2]
    x_cmd = qd[3]
    y_cmd = qd[4]
    m_Tor = p[0]
    J_Tor = p[1]
    L_T = p[2]
    m_Th = p[3]
    J_Th = p[4]
    c_Th = p[5]
    m_Sh = p[6]
    J_Sh = p[7]
    c_Sh = p[8]
    d = p[9]
    J_LA = p[10]
    J_LS = p[11]
    J_mLS = p[12]
    mu1 = p[14]
    mu2 = p[15]
    x0 = (1/2)*q_LSd**2
    x1 = q_LAd + q_Tord
    x2 = 1/(m_Sh + m_Th + m_Tor)
    x3 = math.cos(q_LA)
    x4 = math.sin(q_LS)
    x5 = math.cos(q_Tor)
    x6 = x4*x5
    x7 = math.sin(q_Tor)
    x8 = math.cos(q_LS)
    x9 = x6 + x7*x8
    x10 = math.sin(q_LA)
    x11 = x4*x7
    x12 = -x11 + x5*x8
    x13 = x10*x12 + x3*x9
    x14 = c_Th*x13
    x15 = m_Th*x14
    x16 = x11 + x5*x8
    x17 = -x6 + x7*x8
    x18 = c_Sh*(x10*x16 + x17*x3)
    x19 = d*x13 + x18
    x20 = m_Sh*x19 + x15
    x21 = x2*x20
    x22 = -d*x13 + x18
    x23 = x2*(-m_Sh*x22 + x15)
    x24 = L_T*x7
    x25 = x2*(-m_Tor*x24 + x20)
    x26 = -x10*x9 + x12*x3
    x27 = c_Th*x26
    x28 = m_Th*x27
    x29 = c_Sh*(-x10*x17 + x16*x3)
    x30 = d*x26
    x31 = x2*(m_Sh*(x29 - x30) - x28)
    x32 = x29 + x30
    x33 = -x32
    x34 = x2*(m_Sh*x33 - x28)
    x35 = L_T*x5
    x36 = x2*(m_Sh*x33 + m_Tor*x35 - x28)
    x37 = -x21
    x38 = -x25
    return (1/2)*J_LA*q_LAd**2 + J_LS*x0 + (1/2)*J_Sh*(-q_LSd + x1)**2 + (1/2)*J_Th*(q_LSd + x1)**2 + (1/2)*J_Tor*q_Tord**2 + J_mLS*mu1**2*x0/mu2**2 + (1/2)*m_Sh*((q_LAd*(x19 + x37) + q_LSd*(-x22 - x23) + q_Tord*(x19 + x38) + y_cmd)**2 + (q_LAd*(-x32 - x34) + q_LSd*(x29 - x30 - x31) + q_Tord*(-x32 - x36) + x_cmd)**2) + (1/2)*m_Th*((q_LAd*(x14 + x37) + q_LSd*(x14 - x23) + q_Tord*(x14 + x38) + y_cmd)**2 + (q_LAd*(-x27 - x34) + q_LSd*(-x27 - x31) + q_Tord*(-x27 - x36) + x_cmd)**2) + (1/2)*m_Tor*((-q_LAd*x21 - q_LSd*x23 + q_Tord*(-x24 - x25) + y_cmd)**2 + (-q_LAd*x34 - q_LSd*x31 + q_Tord*(x35 - x36) + x_cmd)**2)


@njit(cache=True, error_model="numpy")
def potential_energy(q, p):
    """V(q)."""
    y_cm = q[4]
    m_Tor = p[0]
    m_Th = p[3]
    m_Sh = p[6]
    g = p[17]
    return g*y_cm*(m_Sh + m_Th + m_Tor)


@njit(cache=True, error_model="numpy")
def accelerations(q, qd, p, u):
    """q̈ from M q̈ = B u − h, a tuple: M and the right-hand side evaluated, then
    M factored (L D Lᵀ, M positive definite) and solved numerically."""
    q_LA = q[0]
    q_LS = q[1]
    q_LAd = qd[0]
    q_LSd = qd[1]
    q_Tord = qd[2]
    m_Tor = p[0]
    J_Tor = p[1]
    L_T = p[2]
    m_Th = p[3]
    J_Th = p[4]
    c_Th = p[5]
    m_Sh = p[6]
    J_Sh = p[7]
    c_Sh = p[8]
    d = p[9]
    J_LA = p[10]
    J_LS = p[11]
    J_mLS = p[12]
    mu1 = p[14]
    mu2 = p[15]
    n_LA = p[16]
    g = p[17]
    u_LA = u[0]
    u_LS = u[1]
    x0 = math.cos(q_LS)
    x1 = 2*m_Sh
    x2 = m_Sh + m_Th + m_Tor
    x3 = 1/x2
    x4 = d*m_Th
    x5 = c_Th*m_Th
    x6 = d*m_Tor + x4 - x5
    x7 = c_Sh*x3*x6
    x8 = x1*x7*(2*x0**2 - 1)
    x9 = J_Sh*m_Sh
    x10 = J_Sh*m_Th
    x11 = J_Sh*m_Tor
    x12 = c_Sh**2
    x13 = m_Sh*m_Th
    x14 = x12*x13
    x15 = m_Sh*m_Tor
    x16 = x12*x15
    x17 = J_Th*m_Sh
    x18 = J_Th*m_Th
    x19 = J_Th*m_Tor
    x20 = c_Th**2
    x21 = x13*x20
    x22 = d**2
    x23 = x13*x22
    x24 = x15*x22
    x25 = m_Th*m_Tor
    x26 = x20*x25
    x27 = c_Th*x1*x4
    x28 = x17 + x18 + x19 + x21 + x23 + x24 + x26 - x27
    x29 = x10 + x11 + x14 + x16 + x28 + x9
    x30 = x3*(-x10 - x11 - x14 - x16 + x28 - x9)
    x31 = mu2**2
    x32 = J_LS*x31
    x33 = J_mLS*mu1**2
    x34 = math.sin(q_LA)
    x35 = math.sin(q_LS)
    x36 = x34*x35
    x37 = math.cos(q_LA)
    x38 = L_T*x3
    x39 = c_Sh*x15*x38
    x40 = x39*(x0*x37 + x36)
    x41 = m_Tor*x38*(d*m_Sh + x5)
    x42 = x41*(x0*x37 - x36)
    x43 = L_T**2
    x44 = q_Tord**2
    x45 = x0*x34
    x46 = x35*x37
    x47 = x39*(x45 - x46)
    x48 = x41*(x45 + x46)
    x49 = x47 + x48
    x50 = (1/2)*x47
    x51 = (1/2)*x48
    x52 = x50 + x51
    x53 = -x52
    x54 = q_LAd*q_Tord
    x55 = x50 - x51
    x56 = q_LSd*q_Tord
    x57 = m_Sh*x0*x35*x7
    x58 = 8*x57
    x59 = -x50 + x51
    x60 = q_LAd**2
    x61 = 4*x57
    x62 = q_LSd**2
    x63 = -x47 + x48
    x64 = q_LAd*q_LSd
    x65 = 2*x47
    x66 = 2*x48
    x67 = -x49
    e0 = x3*(J_LA*m_Sh + J_LA*m_Th + J_LA*m_Tor + x29) + x8
    e1 = x30
    e2 = x3*(m_Sh*x32 + m_Sh*x33 + m_Th*x32 + m_Th*x33 + m_Tor*x32 + m_Tor*x33 + x10*x31 + x11*x31 + x14*x31 + x16*x31 + x17*x31 + x18*x31 + x19*x31 + x21*x31 + x23*x31 + x24*x31 + x26*x31 - x27*x31 + x31*x9)/x31 - x8
    e3 = x29*x3 + x40 + x42 + x8
    e4 = x30 - x40 + x42
    e5 = x3*(J_Tor*m_Sh + J_Tor*m_Th + J_Tor*m_Tor + x15*x43 + x25*x43 + x29) + 2*x40 + 2*x42 + x8
    e6 = 0.0
    e7 = 0.0
    e8 = 0.0
    e9 = x2
    e10 = 0.0
    e11 = 0.0
    e12 = 0.0
    e13 = 0.0
    e14 = x2
    e15 = 8*c_Sh*m_Sh*q_LAd*q_LSd*x0*x3*x35*x6 + n_LA*u_LA - x44*x49 - x52*x54 - x53*x54 + x55*x56 - x56*(-x58 - x59)
    e16 = mu1*u_LS/mu2 - x44*(x61 + x63) - x52*x56 - x53*x56 - x54*(x55 + x61) - x54*(x59 + x61) - x60*x61 - x61*x62
    e17 = -x54*(-x65 - x66) - x56*(-x58 + x65 - x66) - x60*x67 - x62*x67 - x64*(x47 - x48) - x64*(-x58 - x63)
    e18 = 0.0
    e19 = -g*x2
    v0 = 1.0 / (e0)
    w10 = e1
    c10 = w10 * v0
    v1 = 1.0 / (e2 - w10 * c10)
    w20 = e3
    c20 = w20 * v0
    w21 = e4 - w20 * c10
    c21 = w21 * v1
    v2 = 1.0 / (e5 - w20 * c20 - w21 * c21)
    v3 = 1.0 / (e9)
    v4 = 1.0 / (e14)
    z0 = e15
    z1 = e16 - c10 * z0
    z2 = e17 - c20 * z0 - c21 * z1
    z3 = e18
    z4 = e19
    a4 = z4 * v4
    a3 = z3 * v3
    a2 = z2 * v2
    a1 = z1 * v1 - c21 * a2
    a0 = z0 * v0 - c10 * a1 - c20 * a2
    return (a0, a1, a2, a3, a4,)


@njit(cache=True, error_model="numpy")
def accelerations_affine(q, qd, p):
    """(q̈ at u = 0, then ∂q̈/∂u_j = M⁻¹ B e_j for each input j), a tuple: q̈
    is affine in u, so one factor of M serves 1 + k right-hand sides
    (an input–output linearising law needs them all)."""
    q_LA = q[0]
    q_LS = q[1]
    q_LAd = qd[0]
    q_LSd = qd[1]
    q_Tord = qd[2]
    m_Tor = p[0]
    J_Tor = p[1]
    L_T = p[2]
    m_Th = p[3]
    J_Th = p[4]
    c_Th = p[5]
    m_Sh = p[6]
    J_Sh = p[7]
    c_Sh = p[8]
    d = p[9]
    J_LA = p[10]
    J_LS = p[11]
    J_mLS = p[12]
    mu1 = p[14]
    mu2 = p[15]
    n_LA = p[16]
    g = p[17]
    x0 = math.cos(q_LS)
    x1 = 2*m_Sh
    x2 = m_Sh + m_Th + m_Tor
    x3 = 1/x2
    x4 = d*m_Th
    x5 = c_Th*m_Th
    x6 = d*m_Tor + x4 - x5
    x7 = c_Sh*x3*x6
    x8 = x1*x7*(2*x0**2 - 1)
    x9 = J_Sh*m_Sh
    x10 = J_Sh*m_Th
    x11 = J_Sh*m_Tor
    x12 = c_Sh**2
    x13 = m_Sh*m_Th
    x14 = x12*x13
    x15 = m_Sh*m_Tor
    x16 = x12*x15
    x17 = J_Th*m_Sh
    x18 = J_Th*m_Th
    x19 = J_Th*m_Tor
    x20 = c_Th**2
    x21 = x13*x20
    x22 = d**2
    x23 = x13*x22
    x24 = x15*x22
    x25 = m_Th*m_Tor
    x26 = x20*x25
    x27 = c_Th*x1*x4
    x28 = x17 + x18 + x19 + x21 + x23 + x24 + x26 - x27
    x29 = x10 + x11 + x14 + x16 + x28 + x9
    x30 = x3*(-x10 - x11 - x14 - x16 + x28 - x9)
    x31 = mu2**2
    x32 = J_LS*x31
    x33 = J_mLS*mu1**2
    x34 = math.sin(q_LA)
    x35 = math.sin(q_LS)
    x36 = x34*x35
    x37 = math.cos(q_LA)
    x38 = L_T*x3
    x39 = c_Sh*x15*x38
    x40 = x39*(x0*x37 + x36)
    x41 = m_Tor*x38*(d*m_Sh + x5)
    x42 = x41*(x0*x37 - x36)
    x43 = L_T**2
    x44 = q_Tord**2
    x45 = x0*x34
    x46 = x35*x37
    x47 = x39*(x45 - x46)
    x48 = x41*(x45 + x46)
    x49 = x47 + x48
    x50 = (1/2)*x47
    x51 = (1/2)*x48
    x52 = x50 + x51
    x53 = -x52
    x54 = q_LAd*q_Tord
    x55 = x50 - x51
    x56 = q_LSd*q_Tord
    x57 = m_Sh*x0*x35*x7
    x58 = 8*x57
    x59 = -x50 + x51
    x60 = q_LAd**2
    x61 = 4*x57
    x62 = q_LSd**2
    x63 = -x47 + x48
    x64 = q_LAd*q_LSd
    x65 = 2*x47
    x66 = 2*x48
    x67 = -x49
    e0 = x3*(J_LA*m_Sh + J_LA*m_Th + J_LA*m_Tor + x29) + x8
    e1 = x30
    e2 = x3*(m_Sh*x32 + m_Sh*x33 + m_Th*x32 + m_Th*x33 + m_Tor*x32 + m_Tor*x33 + x10*x31 + x11*x31 + x14*x31 + x16*x31 + x17*x31 + x18*x31 + x19*x31 + x21*x31 + x23*x31 + x24*x31 + x26*x31 - x27*x31 + x31*x9)/x31 - x8
    e3 = x29*x3 + x40 + x42 + x8
    e4 = x30 - x40 + x42
    e5 = x3*(J_Tor*m_Sh + J_Tor*m_Th + J_Tor*m_Tor + x15*x43 + x25*x43 + x29) + 2*x40 + 2*x42 + x8
    e6 = 0.0
    e7 = 0.0
    e8 = 0.0
    e9 = x2
    e10 = 0.0
    e11 = 0.0
    e12 = 0.0
    e13 = 0.0
    e14 = x2
    e15 = 8*c_Sh*m_Sh*q_LAd*q_LSd*x0*x3*x35*x6 - x44*x49 - x52*x54 - x53*x54 + x55*x56 - x56*(-x58 - x59)
    e16 = -x44*(x61 + x63) - x52*x56 - x53*x56 - x54*(x55 + x61) - x54*(x59 + x61) - x60*x61 - x61*x62
    e17 = -x54*(-x65 - x66) - x56*(-x58 + x65 - x66) - x60*x67 - x62*x67 - x64*(x47 - x48) - x64*(-x58 - x63)
    e18 = 0.0
    e19 = -g*x2
    e20 = n_LA
    e21 = 0.0
    e22 = 0.0
    e23 = 0.0
    e24 = 0.0
    e25 = 0.0
    e26 = mu1/mu2
    e27 = 0.0
    e28 = 0.0
    e29 = 0.0
    v0 = 1.0 / (e0)
    w10 = e1
    c10 = w10 * v0
    v1 = 1.0 / (e2 - w10 * c10)
    w20 = e3
    c20 = w20 * v0
    w21 = e4 - w20 * c10
    c21 = w21 * v1
    v2 = 1.0 / (e5 - w20 * c20 - w21 * c21)
    v3 = 1.0 / (e9)
    v4 = 1.0 / (e14)
    z0 = e15
    z1 = e16 - c10 * z0
    z2 = e17 - c20 * z0 - c21 * z1
    z3 = e18
    z4 = e19
    a4 = z4 * v4
    a3 = z3 * v3
    a2 = z2 * v2
    a1 = z1 * v1 - c21 * a2
    a0 = z0 * v0 - c10 * a1 - c20 * a2
    z0_0 = e20
    z1_0 = e21 - c10 * z0_0
    z2_0 = e22 - c20 * z0_0 - c21 * z1_0
    z3_0 = e23
    z4_0 = e24
    a4_0 = z4_0 * v4
    a3_0 = z3_0 * v3
    a2_0 = z2_0 * v2
    a1_0 = z1_0 * v1 - c21 * a2_0
    a0_0 = z0_0 * v0 - c10 * a1_0 - c20 * a2_0
    z0_1 = e25
    z1_1 = e26 - c10 * z0_1
    z2_1 = e27 - c20 * z0_1 - c21 * z1_1
    z3_1 = e28
    z4_1 = e29
    a4_1 = z4_1 * v4
    a3_1 = z3_1 * v3
    a2_1 = z2_1 * v2
    a1_1 = z1_1 * v1 - c21 * a2_1
    a0_1 = z0_1 * v0 - c10 * a1_1 - c20 * a2_1
    return (a0, a1, a2, a3, a4, a0_0, a1_0, a2_0, a3_0, a4_0, a0_1, a1_1, a2_1, a3_1, a4_1,)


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
