"""Equations of motion of thumper_stance: GENERATED, do not edit.

From: Poulakakis (2009) §5.3.3, eq. (5.34)-(5.60): the full model with the toe pinned
Lagrangian and points: hopsim.mechanics.specs.thumper_stance
Written by hopsim.mechanics.generate; regenerate with
    python -m hopsim.mechanics.generate thumper_stance

Coordinates q = (q_LA, q_LS, q_mLS, q_Tor); rates qd in the same order; p is the model's flat
parameter array, whose first entries are (m_Tor, J_Tor, L_T, m_Th, J_Th, c_Th, m_Sh, J_Sh, c_Sh, d, J_LA, J_LS, J_mLS, k_T, mu1, mu2, n_LA, g).
M(q) q̈ + h(q, q̇) = B(q) u with h = C(q, q̇) q̇ + G(q); inputs u = (u_LA, u_LS).
"""

import math  # noqa: F401

import numpy as np
from numba import njit

COORDINATES = ('q_LA', 'q_LS', 'q_mLS', 'q_Tor')
PARAMETERS = ('m_Tor', 'J_Tor', 'L_T', 'm_Th', 'J_Th', 'c_Th', 'm_Sh', 'J_Sh', 'c_Sh', 'd', 'J_LA', 'J_LS', 'J_mLS', 'k_T', 'mu1', 'mu2', 'n_LA', 'g')
INPUTS = ('u_LA', 'u_LS')
POINTS = ('com',)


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
    x0 = math.cos(q_LS)
    x1 = d*m_Th
    x2 = d*m_Tor
    x3 = 2*d
    x4 = x3*(2*x0**2 - 1)*(-c_Th*m_Th + x1 + x2)
    x5 = c_Th**2
    x6 = d**2
    x7 = 2*x6
    x8 = 2*c_Th*x1
    x9 = J_Sh + c_Sh**2*m_Sh - c_Sh*m_Sh*x3 + m_Sh*x6
    x10 = J_Th + m_Th*x5 + m_Th*x7 + m_Tor*x7 - x8 + x9
    x11 = x10 + x4
    x12 = -J_Th - m_Th*x5 + x8 + x9
    x13 = -x12
    x14 = math.sin(q_LA)*math.sin(q_LS)
    x15 = math.cos(q_LA)
    x16 = L_T*x2
    x17 = x16*(x0*x15 + x14)
    x18 = x0*x15 - x14
    x19 = x16*x18
    x20 = x11 + x17 + x19
    x21 = L_T*d*m_Tor*x18 - x12 - x17
    out = np.zeros((4, 4))
    out[0, 0] = J_LA + x11
    out[0, 1] = x13
    out[0, 3] = x20
    out[1, 0] = x13
    out[1, 1] = J_LS + x10 - x4
    out[1, 3] = x21
    out[2, 2] = J_mLS
    out[3, 0] = x20
    out[3, 1] = x21
    out[3, 3] = J_Tor + L_T**2*m_Tor + x11 + 2*x17 + 2*x19
    return out


@njit(cache=True, error_model="numpy")
def bias(q, qd, p):
    """h(q, q̇) = C(q, q̇) q̇ + G(q)."""
    q_LA = q[0]
    q_LS = q[1]
    q_mLS = q[2]
    q_Tor = q[3]
    q_LAd = qd[0]
    q_LSd = qd[1]
    q_Tord = qd[3]
    m_Tor = p[0]
    L_T = p[2]
    m_Th = p[3]
    c_Th = p[5]
    m_Sh = p[6]
    c_Sh = p[8]
    d = p[9]
    k_T = p[13]
    mu1 = p[14]
    mu2 = p[15]
    g = p[17]
    x0 = q_Tord**2
    x1 = math.sin(q_LA)
    x2 = math.cos(q_LS)
    x3 = x1*x2
    x4 = math.sin(q_LS)
    x5 = math.cos(q_LA)
    x6 = x4*x5
    x7 = d*m_Tor
    x8 = L_T*x7
    x9 = x8*(x3 + x6)
    x10 = x8*(x3 - x6)
    x11 = x10 + x9
    x12 = (1/2)*x9
    x13 = (1/2)*x10
    x14 = x12 + x13
    x15 = q_LAd*q_Tord
    x16 = -x14
    x17 = -x12 + x13
    x18 = q_LSd*q_Tord
    x19 = d*m_Th + x7
    x20 = -c_Th*m_Th + x19
    x21 = d*x2*x20*x4
    x22 = 8*x21
    x23 = x12 - x13
    x24 = q_LAd*q_LSd
    x25 = math.sin(q_Tor)
    x26 = x25*x4
    x27 = math.cos(q_Tor)
    x28 = x27*x4
    x29 = g*(x1*(x2*x27 + x26) + x5*(x2*x25 - x28))*(-c_Sh*m_Sh + d*m_Sh + x19)
    x30 = -g*x20*(x1*(x2*x27 - x26) + x5*(x2*x25 + x28))
    x31 = -x29 + x30
    x32 = k_T*(mu1*q_LS - mu2*q_mLS)
    x33 = q_LAd**2
    x34 = 4*x21
    x35 = q_LSd**2
    x36 = -x10 + x9
    x37 = -x11
    x38 = 2*x9
    x39 = 2*x10
    out = np.zeros(4)
    out[0] = x0*x11 + x14*x15 + x15*x16 - x17*x18 + x18*(-x22 - x23) - x22*x24 + x31
    out[1] = mu1*x32 + x0*(x34 + x36) + x14*x18 + x15*(x17 + x34) + x15*(x23 + x34) + x16*x18 + x29 + x30 + x33*x34 + x34*x35
    out[2] = -mu2*x32
    out[3] = -L_T*g*m_Tor*x25 + x15*(-x38 - x39) + x18*(-x22 - x38 + x39) + x24*(x10 - x9) + x24*(-x22 - x36) + x31 + x33*x37 + x35*x37
    return out


@njit(cache=True, error_model="numpy")
def input_matrix(q, p):
    """B(q) = ∂Q/∂u."""
    n_LA = p[16]
    out = np.zeros((4, 2))
    out[0, 0] = n_LA
    out[2, 1] = 1
    return out


@njit(cache=True, error_model="numpy")
def kinetic_energy(q, qd, p):
    """T(q, q̇)."""
    q_LA = q[0]
    q_LS = q[1]
    q_Tor = q[3]
    q_LAd = qd[0]
    q_LSd = qd[1]
    q_mLSd = qd[2]
    q_Tord = qd[3]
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
    x0 = q_LAd + q_Tord
    x1 = math.sin(q_Tor)
    x2 = L_T*x1
    x3 = 1/(m_Sh + m_Th + m_Tor)
    x4 = math.cos(q_LA)
    x5 = math.sin(q_LS)
    x6 = math.cos(q_Tor)
    x7 = x5*x6
    x8 = math.cos(q_LS)
    x9 = x1*x8 + x7
    x10 = math.sin(q_LA)
    x11 = x1*x5
    x12 = -x11 + x6*x8
    x13 = x10*x12 + x4*x9
    x14 = c_Th*x13
    x15 = m_Th*x14
    x16 = x11 + x6*x8
    x17 = x1*x8 - x7
    x18 = x10*x16 + x17*x4
    x19 = c_Sh*x18
    x20 = d*x13
    x21 = x19 + x20
    x22 = m_Sh*x21 + x15
    x23 = x3*(-m_Tor*x2 + x22)
    x24 = x22*x3
    x25 = -x20
    x26 = x19 + x25
    x27 = x3*(-m_Sh*x26 + x15)
    x28 = -x24
    x29 = d*x18
    x30 = x20 + x29
    x31 = -x23
    x32 = q_LAd*(-x28 - x30) + q_LSd*(x25 + x27 + x29) + q_Tord*(-x30 - x31)
    x33 = L_T*x6
    x34 = -x10*x9 + x12*x4
    x35 = c_Th*x34
    x36 = m_Th*x35
    x37 = -x10*x17 + x16*x4
    x38 = c_Sh*x37
    x39 = d*x34
    x40 = x38 + x39
    x41 = -x40
    x42 = x3*(m_Sh*x41 + m_Tor*x33 - x36)
    x43 = x3*(m_Sh*x41 - x36)
    x44 = x3*(m_Sh*(x38 - x39) - x36)
    x45 = d*x37
    x46 = x39 + x45
    x47 = x39 + x44
    x48 = q_LAd*(x43 + x46) + q_LSd*(-x45 + x47) + q_Tord*(x42 + x46)
    return (1/2)*J_LA*q_LAd**2 + (1/2)*J_LS*q_LSd**2 + (1/2)*J_Sh*(-q_LSd + x0)**2 + (1/2)*J_Th*(q_LSd + x0)**2 + (1/2)*J_Tor*q_Tord**2 + (1/2)*J_mLS*q_mLSd**2 + (1/2)*m_Sh*((q_LAd*(x21 + x28) + q_LSd*(-x26 - x27) + q_Tord*(x21 + x31) + x32)**2 + (q_LAd*(-x40 - x43) + q_LSd*(x38 - x47) + q_Tord*(-x40 - x42) + x48)**2) + (1/2)*m_Th*((q_LAd*(x14 + x28) + q_LSd*(x14 - x27) + q_Tord*(x14 + x31) + x32)**2 + (q_LAd*(-x35 - x43) + q_LSd*(-x35 - x44) + q_Tord*(-x35 - x42) + x48)**2) + (1/2)*m_Tor*((-q_LAd*x24 - q_LSd*x27 + q_Tord*(-x2 - x23) + x32)**2 + (-q_LAd*x43 - q_LSd*x44 + q_Tord*(x33 - x42) + x48)**2)


@njit(cache=True, error_model="numpy")
def potential_energy(q, p):
    """V(q)."""
    q_LA = q[0]
    q_LS = q[1]
    q_mLS = q[2]
    q_Tor = q[3]
    m_Tor = p[0]
    L_T = p[2]
    m_Th = p[3]
    c_Th = p[5]
    m_Sh = p[6]
    c_Sh = p[8]
    d = p[9]
    k_T = p[13]
    mu1 = p[14]
    mu2 = p[15]
    g = p[17]
    x0 = m_Sh + m_Th + m_Tor
    x1 = math.cos(q_LA)
    x2 = math.sin(q_LS)
    x3 = math.sin(q_Tor)
    x4 = x2*x3
    x5 = math.cos(q_LS)
    x6 = math.cos(q_Tor)
    x7 = math.sin(q_LA)
    x8 = x2*x6
    x9 = x1*(-x4 + x5*x6) - x7*(x3*x5 + x8)
    x10 = d*x9
    x11 = x1*(x4 + x5*x6) - x7*(x3*x5 - x8)
    return g*x0*(d*x11 + x10 + (L_T*m_Tor*x6 - c_Th*m_Th*x9 + m_Sh*(-c_Sh*x11 - x10))/x0) + (1/2)*k_T*(mu1*q_LS - mu2*q_mLS)**2


@njit(cache=True, error_model="numpy")
def com_position(q, p):
    """Position of com."""
    q_LA = q[0]
    q_LS = q[1]
    q_Tor = q[3]
    m_Tor = p[0]
    L_T = p[2]
    m_Th = p[3]
    c_Th = p[5]
    m_Sh = p[6]
    c_Sh = p[8]
    d = p[9]
    x0 = math.cos(q_LA)
    x1 = math.sin(q_LS)
    x2 = math.cos(q_Tor)
    x3 = x1*x2
    x4 = math.sin(q_Tor)
    x5 = math.cos(q_LS)
    x6 = x3 + x4*x5
    x7 = math.sin(q_LA)
    x8 = x1*x4
    x9 = x2*x5 - x8
    x10 = x0*x6 + x7*x9
    x11 = d*x10
    x12 = x2*x5 + x8
    x13 = -x3 + x4*x5
    x14 = x0*x13 + x12*x7
    x15 = 1/(m_Sh + m_Th + m_Tor)
    x16 = L_T*m_Tor
    x17 = c_Th*m_Th
    x18 = x0*x9 - x6*x7
    x19 = d*x18
    x20 = x0*x12 - x13*x7
    out = np.zeros(2)
    out[0] = d*x14 + x11 + x15*(m_Sh*(-c_Sh*x14 - x11) - x10*x17 + x16*x4)
    out[1] = d*x20 + x15*(m_Sh*(-c_Sh*x20 - x19) + x16*x2 - x17*x18) + x19
    return out


@njit(cache=True, error_model="numpy")
def com_jacobian(q, p):
    """J = ∂p/∂q of com."""
    q_LA = q[0]
    q_LS = q[1]
    q_Tor = q[3]
    m_Tor = p[0]
    L_T = p[2]
    m_Th = p[3]
    c_Th = p[5]
    m_Sh = p[6]
    c_Sh = p[8]
    d = p[9]
    x0 = 1/(m_Sh + m_Th + m_Tor)
    x1 = math.cos(q_LA)
    x2 = math.sin(q_LS)
    x3 = math.sin(q_Tor)
    x4 = x2*x3
    x5 = math.cos(q_LS)
    x6 = math.cos(q_Tor)
    x7 = -x4 + x5*x6
    x8 = math.sin(q_LA)
    x9 = x2*x6
    x10 = x3*x5 + x9
    x11 = x1*x7 - x10*x8
    x12 = c_Th*m_Th
    x13 = x11*x12
    x14 = x4 + x5*x6
    x15 = x3*x5 - x9
    x16 = x1*x14 - x15*x8
    x17 = c_Sh*x16
    x18 = d*x11
    x19 = -x17 - x18
    x20 = d*x16
    x21 = x18 + x20
    x22 = L_T*m_Tor
    x23 = x1*x10 + x7*x8
    x24 = x12*x23
    x25 = x1*x15 + x14*x8
    x26 = c_Sh*x25
    x27 = d*x23
    x28 = m_Sh*(x26 + x27) + x24
    x29 = d*x25
    x30 = x27 + x29
    x31 = -x27
    out = np.zeros((2, 4))
    out[0, 0] = x0*(m_Sh*x19 - x13) + x21
    out[0, 1] = x0*(m_Sh*(x17 - x18) - x13) + x18 - x20
    out[0, 3] = x0*(m_Sh*x19 - x13 + x22*x6) + x21
    out[1, 0] = x0*x28 - x30
    out[1, 1] = x0*(m_Sh*(-x26 - x31) + x24) + x29 + x31
    out[1, 3] = x0*(-x22*x3 + x28) - x30
    return out


@njit(cache=True, error_model="numpy")
def com_bias(q, qd, p):
    """J̇ q̇ of com."""
    q_LA = q[0]
    q_LS = q[1]
    q_Tor = q[3]
    q_LAd = qd[0]
    q_LSd = qd[1]
    q_Tord = qd[3]
    m_Tor = p[0]
    L_T = p[2]
    m_Th = p[3]
    c_Th = p[5]
    m_Sh = p[6]
    c_Sh = p[8]
    d = p[9]
    x0 = 1/(m_Sh + m_Th + m_Tor)
    x1 = math.cos(q_LA)
    x2 = math.sin(q_LS)
    x3 = math.cos(q_Tor)
    x4 = x2*x3
    x5 = math.sin(q_Tor)
    x6 = math.cos(q_LS)
    x7 = x4 + x5*x6
    x8 = math.sin(q_LA)
    x9 = x2*x5
    x10 = x3*x6 - x9
    x11 = x1*x7 + x10*x8
    x12 = c_Th*m_Th
    x13 = x11*x12
    x14 = x3*x6 + x9
    x15 = -x4 + x5*x6
    x16 = x1*x15 + x14*x8
    x17 = c_Sh*x16
    x18 = d*x11
    x19 = m_Sh*(x17 + x18) + x13
    x20 = d*x16
    x21 = x18 + x20
    x22 = x0*x19 - x21
    x23 = -x18
    x24 = x0*(m_Sh*(-x17 - x23) + x13) + x20 + x23
    x25 = q_LAd*x22 + q_LSd*x24
    x26 = L_T*m_Tor
    x27 = x1*x10 - x7*x8
    x28 = x12*x27
    x29 = x1*x14 - x15*x8
    x30 = c_Sh*x29
    x31 = d*x27
    x32 = m_Sh*(x30 + x31) + x28
    x33 = d*x29
    x34 = x31 + x33
    x35 = x0*x32 - x34
    x36 = -x31
    x37 = x0*(m_Sh*(-x30 - x36) + x28) + x33 + x36
    x38 = q_LAd*x35 + q_LSd*x37
    out = np.zeros(2)
    out[0] = q_LAd*(q_Tord*x22 + x25) + q_LSd*(q_LAd*x24 + q_LSd*x22 + q_Tord*x24) + q_Tord*(q_Tord*(x0*(x19 - x26*x5) - x21) + x25)
    out[1] = q_LAd*(q_Tord*x35 + x38) + q_LSd*(q_LAd*x37 + q_LSd*x35 + q_Tord*x37) + q_Tord*(q_Tord*(x0*(-x26*x3 + x32) - x34) + x38)
    return out


@njit(cache=True, error_model="numpy")
def com_velocity(q, qd, p):
    """J q̇ of com, a tuple."""
    q_LA = q[0]
    q_LS = q[1]
    q_Tor = q[3]
    q_LAd = qd[0]
    q_LSd = qd[1]
    q_Tord = qd[3]
    m_Tor = p[0]
    L_T = p[2]
    m_Th = p[3]
    c_Th = p[5]
    m_Sh = p[6]
    c_Sh = p[8]
    d = p[9]
    x0 = 1/(m_Sh + m_Th + m_Tor)
    x1 = math.cos(q_LA)
    x2 = math.sin(q_LS)
    x3 = math.sin(q_Tor)
    x4 = x2*x3
    x5 = math.cos(q_LS)
    x6 = math.cos(q_Tor)
    x7 = -x4 + x5*x6
    x8 = math.sin(q_LA)
    x9 = x2*x6
    x10 = x3*x5 + x9
    x11 = x1*x7 - x10*x8
    x12 = c_Th*m_Th
    x13 = x11*x12
    x14 = x4 + x5*x6
    x15 = x3*x5 - x9
    x16 = x1*x14 - x15*x8
    x17 = c_Sh*x16
    x18 = d*x11
    x19 = -x17 - x18
    x20 = d*x16
    x21 = x18 + x20
    x22 = L_T*m_Tor
    x23 = x1*x10 + x7*x8
    x24 = x12*x23
    x25 = x1*x15 + x14*x8
    x26 = c_Sh*x25
    x27 = d*x23
    x28 = m_Sh*(x26 + x27) + x24
    x29 = d*x25
    x30 = x27 + x29
    x31 = -x27
    return (q_LAd*(x0*(m_Sh*x19 - x13) + x21) + q_LSd*(x0*(m_Sh*(x17 - x18) - x13) + x18 - x20) + q_Tord*(x0*(m_Sh*x19 - x13 + x22*x6) + x21), q_LAd*(x0*x28 - x30) + q_LSd*(x0*(m_Sh*(-x26 - x31) + x24) + x29 + x31) + q_Tord*(x0*(-x22*x3 + x28) - x30),)


@njit(cache=True, error_model="numpy")
def com_acceleration(q, qd, qdd, p):
    """J q̈ + J̇ q̇ of com, a tuple."""
    q_LA = q[0]
    q_LS = q[1]
    q_Tor = q[3]
    q_LAd = qd[0]
    q_LSd = qd[1]
    q_Tord = qd[3]
    q_LAdd = qdd[0]
    q_LSdd = qdd[1]
    q_Tordd = qdd[3]
    m_Tor = p[0]
    L_T = p[2]
    m_Th = p[3]
    c_Th = p[5]
    m_Sh = p[6]
    c_Sh = p[8]
    d = p[9]
    x0 = 1/(m_Sh + m_Th + m_Tor)
    x1 = math.cos(q_LA)
    x2 = math.sin(q_LS)
    x3 = math.sin(q_Tor)
    x4 = x2*x3
    x5 = math.cos(q_LS)
    x6 = math.cos(q_Tor)
    x7 = -x4 + x5*x6
    x8 = math.sin(q_LA)
    x9 = x2*x6
    x10 = x3*x5 + x9
    x11 = x1*x7 - x10*x8
    x12 = c_Th*m_Th
    x13 = x11*x12
    x14 = x4 + x5*x6
    x15 = x3*x5 - x9
    x16 = x1*x14 - x15*x8
    x17 = c_Sh*x16
    x18 = d*x11
    x19 = x17 + x18
    x20 = -x19
    x21 = d*x16
    x22 = x18 + x21
    x23 = -x18
    x24 = x17 + x23
    x25 = L_T*m_Tor
    x26 = x25*x6
    x27 = x1*x10 + x7*x8
    x28 = x12*x27
    x29 = x1*x15 + x14*x8
    x30 = c_Sh*x29
    x31 = d*x27
    x32 = m_Sh*(x30 + x31) + x28
    x33 = d*x29
    x34 = x31 + x33
    x35 = x0*x32 - x34
    x36 = -x31
    x37 = x0*(m_Sh*(-x30 - x36) + x28) + x33 + x36
    x38 = q_LAd*x35 + q_LSd*x37
    x39 = x0*(-x25*x3 + x32) - x34
    x40 = m_Sh*x19 + x13
    x41 = x0*x40 - x22
    x42 = x0*(-m_Sh*x24 + x13) + x21 + x23
    x43 = q_LAd*x41 + q_LSd*x42
    return (q_LAd*(q_Tord*x35 + x38) + q_LAdd*(x0*(m_Sh*x20 - x13) + x22) + q_LSd*(q_LAd*x37 + q_LSd*x35 + q_Tord*x37) + q_LSdd*(x0*(m_Sh*x24 - x13) + x18 - x21) + q_Tord*(q_Tord*x39 + x38) + q_Tordd*(x0*(m_Sh*x20 - x13 + x26) + x22), q_LAd*(q_Tord*x41 + x43) + q_LAdd*x35 + q_LSd*(q_LAd*x42 + q_LSd*x41 + q_Tord*x42) + q_LSdd*x37 + q_Tord*(q_Tord*(x0*(-x26 + x40) - x22) + x43) + q_Tordd*x39,)


@njit(cache=True, error_model="numpy")
def accelerations(q, qd, p, u):
    """q̈ from M q̈ = B u − h, a tuple: M and the right-hand side evaluated, then
    M factored (L D Lᵀ, M positive definite) and solved numerically."""
    q_LA = q[0]
    q_LS = q[1]
    q_mLS = q[2]
    q_Tor = q[3]
    q_LAd = qd[0]
    q_LSd = qd[1]
    q_Tord = qd[3]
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
    k_T = p[13]
    mu1 = p[14]
    mu2 = p[15]
    n_LA = p[16]
    g = p[17]
    u_LA = u[0]
    u_LS = u[1]
    x0 = math.cos(q_LS)
    x1 = d*m_Th
    x2 = d*m_Tor
    x3 = x1 + x2
    x4 = -c_Th*m_Th + x3
    x5 = d*x4
    x6 = 2*x5*(2*x0**2 - 1)
    x7 = c_Th**2
    x8 = d**2
    x9 = 2*x8
    x10 = 2*c_Th*x1
    x11 = d*m_Sh
    x12 = J_Sh + c_Sh**2*m_Sh - 2*c_Sh*x11 + m_Sh*x8
    x13 = J_Th + m_Th*x7 + m_Th*x9 + m_Tor*x9 - x10 + x12
    x14 = x13 + x6
    x15 = -J_Th - m_Th*x7 + x10 + x12
    x16 = math.sin(q_LA)
    x17 = math.sin(q_LS)
    x18 = x16*x17
    x19 = math.cos(q_LA)
    x20 = L_T*x2
    x21 = x20*(x0*x19 + x18)
    x22 = x0*x19 - x18
    x23 = x20*x22
    x24 = q_Tord**2
    x25 = x0*x16
    x26 = x17*x19
    x27 = x20*(x25 + x26)
    x28 = x20*(x25 - x26)
    x29 = x27 + x28
    x30 = (1/2)*x27
    x31 = (1/2)*x28
    x32 = x30 + x31
    x33 = q_LAd*q_Tord
    x34 = -x32
    x35 = -x30 + x31
    x36 = q_LSd*q_Tord
    x37 = x0*x17*x5
    x38 = 8*x37
    x39 = x30 - x31
    x40 = math.sin(q_Tor)
    x41 = x17*x40
    x42 = math.cos(q_Tor)
    x43 = x17*x42
    x44 = g*(x16*(x0*x42 + x41) + x19*(x0*x40 - x43))*(-c_Sh*m_Sh + x11 + x3)
    x45 = -g*x4*(x16*(x0*x42 - x41) + x19*(x0*x40 + x43))
    x46 = -x44 + x45
    x47 = k_T*(mu1*q_LS - mu2*q_mLS)
    x48 = q_LAd**2
    x49 = 4*x37
    x50 = q_LSd**2
    x51 = x27 - x28
    x52 = -x29
    x53 = q_LAd*q_LSd
    x54 = 2*x27
    x55 = 2*x28
    e0 = J_LA + x14
    e1 = -x15
    e2 = J_LS + x13 - x6
    e3 = 0
    e4 = 0
    e5 = J_mLS
    e6 = x14 + x21 + x23
    e7 = L_T*d*m_Tor*x22 - x15 - x21
    e8 = 0
    e9 = J_Tor + L_T**2*m_Tor + x14 + 2*x21 + 2*x23
    e10 = 8*d*q_LAd*q_LSd*x0*x17*x4 + n_LA*u_LA - x24*x29 - x32*x33 - x33*x34 + x35*x36 - x36*(-x38 - x39) - x46
    e11 = -mu1*x47 - x24*(x49 + x51) - x32*x36 - x33*(x35 + x49) - x33*(x39 + x49) - x34*x36 - x44 - x45 - x48*x49 - x49*x50
    e12 = mu2*x47 + u_LS
    e13 = L_T*g*m_Tor*x40 - x33*(-x54 - x55) - x36*(-x38 - x54 + x55) - x46 - x48*x52 - x50*x52 - x53*(-x27 + x28) - x53*(-x38 - x51)
    v0 = 1.0 / (e0)
    w10 = e1
    c10 = w10 * v0
    v1 = 1.0 / (e2 - w10 * c10)
    v2 = 1.0 / (e5)
    w30 = e6
    c30 = w30 * v0
    w31 = e7 - w30 * c10
    c31 = w31 * v1
    v3 = 1.0 / (e9 - w30 * c30 - w31 * c31)
    z0 = e10
    z1 = e11 - c10 * z0
    z2 = e12
    z3 = e13 - c30 * z0 - c31 * z1
    a3 = z3 * v3
    a2 = z2 * v2
    a1 = z1 * v1 - c31 * a3
    a0 = z0 * v0 - c10 * a1 - c30 * a3
    return (a0, a1, a2, a3,)


@njit(cache=True, error_model="numpy")
def com_motion(q, qd, p, u):
    """(q̈, J q̇, J q̈ + J̇ q̇) of com, a tuple: :func:`accelerations`
    and com's velocity and acceleration from one common-subexpression pass
    (a right-hand side that needs all three evaluates each term once)."""
    q_LA = q[0]
    q_LS = q[1]
    q_mLS = q[2]
    q_Tor = q[3]
    q_LAd = qd[0]
    q_LSd = qd[1]
    q_Tord = qd[3]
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
    k_T = p[13]
    mu1 = p[14]
    mu2 = p[15]
    n_LA = p[16]
    g = p[17]
    u_LA = u[0]
    u_LS = u[1]
    x0 = math.cos(q_LS)
    x1 = c_Th*m_Th
    x2 = d*m_Th
    x3 = d*m_Tor
    x4 = x2 + x3
    x5 = -x1 + x4
    x6 = d*x5
    x7 = 2*x6*(2*x0**2 - 1)
    x8 = c_Th**2
    x9 = d**2
    x10 = 2*x9
    x11 = 2*c_Th*x2
    x12 = d*m_Sh
    x13 = J_Sh + c_Sh**2*m_Sh - 2*c_Sh*x12 + m_Sh*x9
    x14 = J_Th + m_Th*x10 + m_Th*x8 + m_Tor*x10 - x11 + x13
    x15 = x14 + x7
    x16 = -J_Th - m_Th*x8 + x11 + x13
    x17 = math.sin(q_LA)
    x18 = math.sin(q_LS)
    x19 = x17*x18
    x20 = math.cos(q_LA)
    x21 = L_T*x3
    x22 = x21*(x0*x20 + x19)
    x23 = x0*x20 - x19
    x24 = x21*x23
    x25 = q_Tord**2
    x26 = x0*x17
    x27 = x18*x20
    x28 = x21*(x26 + x27)
    x29 = x21*(x26 - x27)
    x30 = x28 + x29
    x31 = (1/2)*x28
    x32 = (1/2)*x29
    x33 = x31 + x32
    x34 = q_LAd*q_Tord
    x35 = -x33
    x36 = -x31 + x32
    x37 = q_LSd*q_Tord
    x38 = x0*x18*x6
    x39 = 8*x38
    x40 = x31 - x32
    x41 = math.sin(q_Tor)
    x42 = x18*x41
    x43 = math.cos(q_Tor)
    x44 = x0*x43 + x42
    x45 = x18*x43
    x46 = x0*x41 - x45
    x47 = x17*x44 + x20*x46
    x48 = g*x47*(-c_Sh*m_Sh + x12 + x4)
    x49 = x0*x41 + x45
    x50 = x0*x43 - x42
    x51 = x17*x50 + x20*x49
    x52 = -g*x5*x51
    x53 = -x48 + x52
    x54 = k_T*(mu1*q_LS - mu2*q_mLS)
    x55 = q_LAd**2
    x56 = 4*x38
    x57 = q_LSd**2
    x58 = x28 - x29
    x59 = -x30
    x60 = q_LAd*q_LSd
    x61 = 2*x28
    x62 = 2*x29
    x63 = 1/(m_Sh + m_Th + m_Tor)
    x64 = -x17*x49 + x20*x50
    x65 = x1*x64
    x66 = -x17*x46 + x20*x44
    x67 = c_Sh*x66
    x68 = d*x64
    x69 = x67 + x68
    x70 = -x69
    x71 = d*x66
    x72 = x68 + x71
    x73 = x63*(m_Sh*x70 - x65) + x72
    x74 = -x68
    x75 = x67 + x74
    x76 = x63*(m_Sh*x75 - x65) + x68 - x71
    x77 = L_T*m_Tor
    x78 = x43*x77
    x79 = x63*(m_Sh*x70 - x65 + x78) + x72
    x80 = x1*x51
    x81 = c_Sh*x47
    x82 = d*x51
    x83 = m_Sh*(x81 + x82) + x80
    x84 = d*x47
    x85 = x82 + x84
    x86 = x63*(-x41*x77 + x83) - x85
    x87 = x63*x83 - x85
    x88 = -x82
    x89 = x63*(m_Sh*(-x81 - x88) + x80) + x84 + x88
    x90 = q_LAd*x87 + q_LSd*x89
    x91 = q_Tord*x86 + x90
    x92 = m_Sh*x69 + x65
    x93 = x63*x92 - x72
    x94 = x63*(-m_Sh*x75 + x65) + x71 + x74
    x95 = q_LAd*x93 + q_LSd*x94
    e0 = J_LA + x15
    e1 = -x16
    e2 = J_LS + x14 - x7
    e3 = 0
    e4 = 0
    e5 = J_mLS
    e6 = x15 + x22 + x24
    e7 = L_T*d*m_Tor*x23 - x16 - x22
    e8 = 0
    e9 = J_Tor + L_T**2*m_Tor + x15 + 2*x22 + 2*x24
    e10 = 8*d*q_LAd*q_LSd*x0*x18*x5 + n_LA*u_LA - x25*x30 - x33*x34 - x34*x35 + x36*x37 - x37*(-x39 - x40) - x53
    e11 = -mu1*x54 - x25*(x56 + x58) - x33*x37 - x34*(x36 + x56) - x34*(x40 + x56) - x35*x37 - x48 - x52 - x55*x56 - x56*x57
    e12 = mu2*x54 + u_LS
    e13 = L_T*g*m_Tor*x41 - x34*(-x61 - x62) - x37*(-x39 - x61 + x62) - x53 - x55*x59 - x57*x59 - x60*(-x28 + x29) - x60*(-x39 - x58)
    e14 = q_LAd*x73 + q_LSd*x76 + q_Tord*x79
    e15 = x91
    e16 = x73
    e17 = x76
    e18 = 0
    e19 = x79
    e20 = x87
    e21 = x89
    e22 = 0
    e23 = x86
    e24 = q_LAd*(q_Tord*x87 + x90) + q_LSd*(q_LAd*x89 + q_LSd*x87 + q_Tord*x89) + q_Tord*x91
    e25 = q_LAd*(q_Tord*x93 + x95) + q_LSd*(q_LAd*x94 + q_LSd*x93 + q_Tord*x94) + q_Tord*(q_Tord*(x63*(-x78 + x92) - x72) + x95)
    v0 = 1.0 / (e0)
    w10 = e1
    c10 = w10 * v0
    v1 = 1.0 / (e2 - w10 * c10)
    v2 = 1.0 / (e5)
    w30 = e6
    c30 = w30 * v0
    w31 = e7 - w30 * c10
    c31 = w31 * v1
    v3 = 1.0 / (e9 - w30 * c30 - w31 * c31)
    z0 = e10
    z1 = e11 - c10 * z0
    z2 = e12
    z3 = e13 - c30 * z0 - c31 * z1
    a3 = z3 * v3
    a2 = z2 * v2
    a1 = z1 * v1 - c31 * a3
    a0 = z0 * v0 - c10 * a1 - c30 * a3
    return (a0, a1, a2, a3, e14, e15, e24 + e16 * a0 + e17 * a1 + e18 * a2 + e19 * a3, e25 + e20 * a0 + e21 * a1 + e22 * a2 + e23 * a3,)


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
