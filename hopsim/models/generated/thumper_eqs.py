"""Equations of motion of thumper: GENERATED, do not edit.

From: Poulakakis (2009) §5.3.1, eq. (5.6)-(5.15) with (5.1)-(5.5), App. B
Lagrangian and points: hopsim.mechanics.specs.thumper
Written by hopsim.mechanics.generate; regenerate with
    python -m hopsim.mechanics.generate thumper

Coordinates q = (q_LA, q_LS, q_mLS, q_Tor, x_cm, y_cm); rates qd in the same order; p is the model's flat
parameter array, whose first entries are (m_Tor, J_Tor, L_T, m_Th, J_Th, c_Th, m_Sh, J_Sh, c_Sh, d, J_LA, J_LS, J_mLS, k_T, mu1, mu2, n_LA, g).
M(q) q̈ + h(q, q̇) = B(q) u with h = C(q, q̇) q̇ + G(q); inputs u = (u_LA, u_LS).
"""

import math  # noqa: F401

import numpy as np
from numba import njit

COORDINATES = ('q_LA', 'q_LS', 'q_mLS', 'q_Tor', 'x_cm', 'y_cm')
PARAMETERS = ('m_Tor', 'J_Tor', 'L_T', 'm_Th', 'J_Th', 'c_Th', 'm_Sh', 'J_Sh', 'c_Sh', 'd', 'J_LA', 'J_LS', 'J_mLS', 'k_T', 'mu1', 'mu2', 'n_LA', 'g')
INPUTS = ('u_LA', 'u_LS')
POINTS = ('toe', 'hip', 'knee', 'torso')
ENERGIES = ('torso', 'links', 'transmission', 'spring', 'gravity')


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
    x15 = c_Th**2
    x16 = d**2
    x17 = m_Th*m_Tor
    x18 = J_Th*m_Sh + J_Th*m_Th + J_Th*m_Tor - c_Th*x3*x5 + x11*x15 + x11*x16 + x13*x16 + x15*x17
    x19 = x12 + x14 + x18 + x7 + x8 + x9
    x20 = x1*(-x12 - x14 + x18 - x7 - x8 - x9)
    x21 = math.sin(q_LA)*math.sin(q_LS)
    x22 = math.cos(q_LA)
    x23 = L_T*x1
    x24 = c_Sh*x13*x23*(x2*x22 + x21)
    x25 = m_Tor*x23*(d*m_Sh + x4)*(x2*x22 - x21)
    x26 = x1*x19 + x24 + x25 + x6
    x27 = x20 - x24 + x25
    x28 = L_T**2
    out = np.zeros((6, 6))
    out[0, 0] = x1*(J_LA*m_Sh + J_LA*m_Th + J_LA*m_Tor + x19) + x6
    out[0, 1] = x20
    out[0, 3] = x26
    out[1, 0] = x20
    out[1, 1] = x1*(J_LS*m_Sh + J_LS*m_Th + J_LS*m_Tor + x19) - x6
    out[1, 3] = x27
    out[2, 2] = J_mLS
    out[3, 0] = x26
    out[3, 1] = x27
    out[3, 3] = x1*(J_Tor*m_Sh + J_Tor*m_Th + J_Tor*m_Tor + x13*x28 + x17*x28 + x19) + 2*x24 + 2*x25 + x6
    out[4, 4] = x0
    out[5, 5] = x0
    return out


@njit(cache=True, error_model="numpy")
def bias(q, qd, p):
    """h(q, q̇) = C(q, q̇) q̇ + G(q)."""
    q_LA = q[0]
    q_LS = q[1]
    q_mLS = q[2]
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
    x24 = k_T*(mu1*q_LS - mu2*q_mLS)
    x25 = q_LAd**2
    x26 = 4*x7
    x27 = q_LSd**2
    x28 = -x13 + x14
    x29 = 2*x13
    x30 = 2*x14
    x31 = -x15
    out = np.zeros(6)
    out[0] = -x0*x8 + x15*x9 + x18*x20 + x19*x20 - x21*x22 + x22*(-x23 - x8)
    out[1] = mu1*x24 + x18*x22 + x19*x22 + x20*(x21 + x26) + x20*(x23 + x26) + x25*x26 + x26*x27 + x9*(x26 + x28)
    out[2] = -mu2*x24
    out[3] = x0*(x13 - x14) + x0*(-x28 - x8) + x20*(-x29 - x30) + x22*(x29 - x30 - x8) + x25*x31 + x27*x31
    out[5] = g*x3
    return out


@njit(cache=True, error_model="numpy")
def input_matrix(q, p):
    """B(q) = ∂Q/∂u."""
    n_LA = p[16]
    out = np.zeros((6, 2))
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
    x_cmd = qd[4]
    y_cmd = qd[5]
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
    x1 = 1/(m_Sh + m_Th + m_Tor)
    x2 = math.cos(q_LA)
    x3 = math.sin(q_LS)
    x4 = math.cos(q_Tor)
    x5 = x3*x4
    x6 = math.sin(q_Tor)
    x7 = math.cos(q_LS)
    x8 = x5 + x6*x7
    x9 = math.sin(q_LA)
    x10 = x3*x6
    x11 = -x10 + x4*x7
    x12 = x11*x9 + x2*x8
    x13 = c_Th*x12
    x14 = m_Th*x13
    x15 = x10 + x4*x7
    x16 = -x5 + x6*x7
    x17 = c_Sh*(x15*x9 + x16*x2)
    x18 = d*x12 + x17
    x19 = m_Sh*x18 + x14
    x20 = x1*x19
    x21 = -d*x12 + x17
    x22 = x1*(-m_Sh*x21 + x14)
    x23 = L_T*x6
    x24 = x1*(-m_Tor*x23 + x19)
    x25 = x11*x2 - x8*x9
    x26 = c_Th*x25
    x27 = m_Th*x26
    x28 = c_Sh*(x15*x2 - x16*x9)
    x29 = d*x25
    x30 = x1*(m_Sh*(x28 - x29) - x27)
    x31 = x28 + x29
    x32 = -x31
    x33 = x1*(m_Sh*x32 - x27)
    x34 = L_T*x4
    x35 = x1*(m_Sh*x32 + m_Tor*x34 - x27)
    x36 = -x20
    x37 = -x24
    return (1/2)*J_LA*q_LAd**2 + (1/2)*J_LS*q_LSd**2 + (1/2)*J_Sh*(-q_LSd + x0)**2 + (1/2)*J_Th*(q_LSd + x0)**2 + (1/2)*J_Tor*q_Tord**2 + (1/2)*J_mLS*q_mLSd**2 + (1/2)*m_Sh*((q_LAd*(x18 + x36) + q_LSd*(-x21 - x22) + q_Tord*(x18 + x37) + y_cmd)**2 + (q_LAd*(-x31 - x33) + q_LSd*(x28 - x29 - x30) + q_Tord*(-x31 - x35) + x_cmd)**2) + (1/2)*m_Th*((q_LAd*(x13 + x36) + q_LSd*(x13 - x22) + q_Tord*(x13 + x37) + y_cmd)**2 + (q_LAd*(-x26 - x33) + q_LSd*(-x26 - x30) + q_Tord*(-x26 - x35) + x_cmd)**2) + (1/2)*m_Tor*((-q_LAd*x20 - q_LSd*x22 + q_Tord*(-x23 - x24) + y_cmd)**2 + (-q_LAd*x33 - q_LSd*x30 + q_Tord*(x34 - x35) + x_cmd)**2)


@njit(cache=True, error_model="numpy")
def potential_energy(q, p):
    """V(q)."""
    q_LS = q[1]
    q_mLS = q[2]
    y_cm = q[5]
    m_Tor = p[0]
    m_Th = p[3]
    m_Sh = p[6]
    k_T = p[13]
    mu1 = p[14]
    mu2 = p[15]
    g = p[17]
    return g*y_cm*(m_Sh + m_Th + m_Tor) + (1/2)*k_T*(mu1*q_LS - mu2*q_mLS)**2


@njit(cache=True, error_model="numpy")
def toe_position(q, p):
    """Position of toe."""
    q_LA = q[0]
    q_LS = q[1]
    q_Tor = q[3]
    x_cm = q[4]
    y_cm = q[5]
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
    out[0] = -d*x14 - x11 - x15*(m_Sh*(-c_Sh*x14 - x11) - x10*x17 + x16*x4) + x_cm
    out[1] = -d*x20 - x15*(m_Sh*(-c_Sh*x20 - x19) + x16*x2 - x17*x18) - x19 + y_cm
    return out


@njit(cache=True, error_model="numpy")
def toe_jacobian(q, p):
    """J = ∂p/∂q of toe."""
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
    x31 = -d*x23
    out = np.zeros((2, 6))
    out[0, 0] = -x0*(m_Sh*x19 - x13) - x21
    out[0, 1] = -x0*(m_Sh*(x17 - x18) - x13) - x18 + x20
    out[0, 3] = -x0*(m_Sh*x19 - x13 + x22*x6) - x21
    out[0, 4] = 1
    out[1, 0] = -x0*x28 + x30
    out[1, 1] = -x0*(m_Sh*(-x26 - x31) + x24) - x29 - x31
    out[1, 3] = -x0*(-x22*x3 + x28) + x30
    out[1, 5] = 1
    return out


@njit(cache=True, error_model="numpy")
def toe_bias(q, qd, p):
    """J̇ q̇ of toe."""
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
    x22 = -x0*x19 + x21
    x23 = -d*x11
    x24 = -x0*(m_Sh*(-x17 - x23) + x13) - x20 - x23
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
    x35 = -x0*x32 + x34
    x36 = -d*x27
    x37 = -x0*(m_Sh*(-x30 - x36) + x28) - x33 - x36
    x38 = q_LAd*x35 + q_LSd*x37
    out = np.zeros(2)
    out[0] = q_LAd*(q_Tord*x22 + x25) + q_LSd*(q_LAd*x24 + q_LSd*x22 + q_Tord*x24) + q_Tord*(q_Tord*(-x0*(x19 - x26*x5) + x21) + x25)
    out[1] = q_LAd*(q_Tord*x35 + x38) + q_LSd*(q_LAd*x37 + q_LSd*x35 + q_Tord*x37) + q_Tord*(q_Tord*(-x0*(-x26*x3 + x32) + x34) + x38)
    return out


@njit(cache=True, error_model="numpy")
def toe_velocity(q, qd, p):
    """J q̇ of toe, a tuple."""
    q_LA = q[0]
    q_LS = q[1]
    q_Tor = q[3]
    q_LAd = qd[0]
    q_LSd = qd[1]
    q_Tord = qd[3]
    x_cmd = qd[4]
    y_cmd = qd[5]
    m_Tor = p[0]
    L_T = p[2]
    m_Th = p[3]
    c_Th = p[5]
    m_Sh = p[6]
    c_Sh = p[8]
    d = p[9]
    x0 = math.cos(q_LA)
    x1 = math.sin(q_LS)
    x2 = math.sin(q_Tor)
    x3 = x1*x2
    x4 = math.cos(q_LS)
    x5 = math.cos(q_Tor)
    x6 = -x3 + x4*x5
    x7 = math.sin(q_LA)
    x8 = x1*x5
    x9 = x2*x4 + x8
    x10 = x0*x6 - x7*x9
    x11 = d*x10
    x12 = x3 + x4*x5
    x13 = x2*x4 - x8
    x14 = x0*x12 - x13*x7
    x15 = d*x14
    x16 = 1/(m_Sh + m_Th + m_Tor)
    x17 = c_Th*m_Th
    x18 = x10*x17
    x19 = c_Sh*x14
    x20 = -x11 - x19
    x21 = x11 + x15
    x22 = L_T*m_Tor
    x23 = x0*x9 + x6*x7
    x24 = x17*x23
    x25 = x0*x13 + x12*x7
    x26 = c_Sh*x25
    x27 = d*x23
    x28 = m_Sh*(x26 + x27) + x24
    x29 = d*x25
    x30 = x27 + x29
    x31 = -d*x23
    return (q_LAd*(-x16*(m_Sh*x20 - x18) - x21) + q_LSd*(-x11 + x15 - x16*(m_Sh*(-x11 + x19) - x18)) + q_Tord*(-x16*(m_Sh*x20 - x18 + x22*x5) - x21) + x_cmd, q_LAd*(-x16*x28 + x30) + q_LSd*(-x16*(m_Sh*(-x26 - x31) + x24) - x29 - x31) + q_Tord*(-x16*(-x2*x22 + x28) + x30) + y_cmd,)


@njit(cache=True, error_model="numpy")
def toe_acceleration(q, qd, qdd, p):
    """J q̈ + J̇ q̇ of toe, a tuple."""
    q_LA = q[0]
    q_LS = q[1]
    q_Tor = q[3]
    q_LAd = qd[0]
    q_LSd = qd[1]
    q_Tord = qd[3]
    q_LAdd = qdd[0]
    q_LSdd = qdd[1]
    q_Tordd = qdd[3]
    x_cmdd = qdd[4]
    y_cmdd = qdd[5]
    m_Tor = p[0]
    L_T = p[2]
    m_Th = p[3]
    c_Th = p[5]
    m_Sh = p[6]
    c_Sh = p[8]
    d = p[9]
    x0 = math.cos(q_LA)
    x1 = math.sin(q_LS)
    x2 = math.sin(q_Tor)
    x3 = x1*x2
    x4 = math.cos(q_LS)
    x5 = math.cos(q_Tor)
    x6 = -x3 + x4*x5
    x7 = math.sin(q_LA)
    x8 = x1*x5
    x9 = x2*x4 + x8
    x10 = x0*x6 - x7*x9
    x11 = d*x10
    x12 = x3 + x4*x5
    x13 = x2*x4 - x8
    x14 = x0*x12 - x13*x7
    x15 = d*x14
    x16 = 1/(m_Sh + m_Th + m_Tor)
    x17 = c_Th*m_Th
    x18 = x10*x17
    x19 = c_Sh*x14
    x20 = -x11
    x21 = x19 + x20
    x22 = x11 + x19
    x23 = -x22
    x24 = x11 + x15
    x25 = L_T*m_Tor
    x26 = x25*x5
    x27 = x0*x9 + x6*x7
    x28 = x17*x27
    x29 = x0*x13 + x12*x7
    x30 = c_Sh*x29
    x31 = d*x27
    x32 = m_Sh*(x30 + x31) + x28
    x33 = d*x29
    x34 = x31 + x33
    x35 = -x16*x32 + x34
    x36 = -d*x27
    x37 = -x16*(m_Sh*(-x30 - x36) + x28) - x33 - x36
    x38 = q_LAd*x35 + q_LSd*x37
    x39 = -x16*(-x2*x25 + x32) + x34
    x40 = m_Sh*x22 + x18
    x41 = -x16*x40 + x24
    x42 = -x15 - x16*(-m_Sh*x21 + x18) - x20
    x43 = q_LAd*x41 + q_LSd*x42
    return (q_LAd*(q_Tord*x35 + x38) + q_LAdd*(-x16*(m_Sh*x23 - x18) - x24) + q_LSd*(q_LAd*x37 + q_LSd*x35 + q_Tord*x37) + q_LSdd*(-x11 + x15 - x16*(m_Sh*x21 - x18)) + q_Tord*(q_Tord*x39 + x38) + q_Tordd*(-x16*(m_Sh*x23 - x18 + x26) - x24) + x_cmdd, q_LAd*(q_Tord*x41 + x43) + q_LAdd*x35 + q_LSd*(q_LAd*x42 + q_LSd*x41 + q_Tord*x42) + q_LSdd*x37 + q_Tord*(q_Tord*(-x16*(-x26 + x40) + x24) + x43) + q_Tordd*x39 + y_cmdd,)


@njit(cache=True, error_model="numpy")
def toe_kinematics(q, qd, p):
    """((x, y), J by rows, J q̇, J̇ q̇) of toe, nested tuples from one
    common-subexpression pass: for compiled code that creates no arrays."""
    q_LA = q[0]
    q_LS = q[1]
    q_Tor = q[3]
    x_cm = q[4]
    y_cm = q[5]
    q_LAd = qd[0]
    q_LSd = qd[1]
    q_Tord = qd[3]
    x_cmd = qd[4]
    y_cmd = qd[5]
    m_Tor = p[0]
    L_T = p[2]
    m_Th = p[3]
    c_Th = p[5]
    m_Sh = p[6]
    c_Sh = p[8]
    d = p[9]
    x0 = 1/(m_Sh + m_Th + m_Tor)
    x1 = math.sin(q_Tor)
    x2 = L_T*m_Tor
    x3 = x1*x2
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
    x14 = c_Th*m_Th
    x15 = x13*x14
    x16 = x11 + x6*x8
    x17 = x1*x8 - x7
    x18 = x10*x16 + x17*x4
    x19 = c_Sh*x18
    x20 = d*x13
    x21 = x19 + x20
    x22 = d*x18
    x23 = x20 + x22
    x24 = x2*x6
    x25 = -x10*x9 + x12*x4
    x26 = x14*x25
    x27 = -x10*x17 + x16*x4
    x28 = c_Sh*x27
    x29 = d*x25
    x30 = x28 + x29
    x31 = -x30
    x32 = d*x27
    x33 = x29 + x32
    x34 = x0*(m_Sh*x31 + x24 - x26) + x33
    x35 = -x0*(m_Sh*x31 - x26) - x33
    x36 = -x29
    x37 = x28 + x36
    x38 = -x0*(m_Sh*x37 - x26) - x29 + x32
    x39 = -x34
    x40 = m_Sh*x21 + x15
    x41 = -x0*x40 + x23
    x42 = -x20
    x43 = -x0*(m_Sh*(-x19 - x42) + x15) - x22 - x42
    x44 = -x0*(-x3 + x40) + x23
    x45 = q_LAd*x41 + q_LSd*x43
    x46 = q_Tord*x44 + x45
    x47 = m_Sh*x30 + x26
    x48 = -x0*x47 + x33
    x49 = -x0*(-m_Sh*x37 + x26) - x32 - x36
    x50 = q_LAd*x48 + q_LSd*x49
    e0 = -x0*(-m_Sh*x21 - x15 + x3) - x23 + x_cm
    e1 = -x34 + y_cm
    e2 = x35
    e3 = x38
    e4 = 0.0
    e5 = x39
    e6 = 1.0
    e7 = 0.0
    e8 = x41
    e9 = x43
    e10 = 0.0
    e11 = x44
    e12 = 0.0
    e13 = 1.0
    e14 = q_LAd*x35 + q_LSd*x38 + q_Tord*x39 + x_cmd
    e15 = x46 + y_cmd
    e16 = q_LAd*(q_Tord*x41 + x45) + q_LSd*(q_LAd*x43 + q_LSd*x41 + q_Tord*x43) + q_Tord*x46
    e17 = q_LAd*(q_Tord*x48 + x50) + q_LSd*(q_LAd*x49 + q_LSd*x48 + q_Tord*x49) + q_Tord*(q_Tord*(-x0*(-x24 + x47) + x33) + x50)
    return ((e0, e1), ((e2, e3, e4, e5, e6, e7), (e8, e9, e10, e11, e12, e13)), (e14, e15), (e16, e17))


@njit(cache=True, error_model="numpy")
def hip_position(q, p):
    """Position of hip."""
    q_LA = q[0]
    q_LS = q[1]
    q_Tor = q[3]
    x_cm = q[4]
    y_cm = q[5]
    m_Tor = p[0]
    L_T = p[2]
    m_Th = p[3]
    c_Th = p[5]
    m_Sh = p[6]
    c_Sh = p[8]
    d = p[9]
    x0 = 1/(m_Sh + m_Th + m_Tor)
    x1 = math.sin(q_Tor)
    x2 = L_T*m_Tor
    x3 = math.cos(q_LA)
    x4 = math.sin(q_LS)
    x5 = math.cos(q_Tor)
    x6 = x4*x5
    x7 = math.cos(q_LS)
    x8 = x1*x7 + x6
    x9 = math.sin(q_LA)
    x10 = x1*x4
    x11 = -x10 + x5*x7
    x12 = x11*x9 + x3*x8
    x13 = c_Th*m_Th
    x14 = x10 + x5*x7
    x15 = x1*x7 - x6
    x16 = x11*x3 - x8*x9
    out = np.zeros(2)
    out[0] = -x0*(m_Sh*(-c_Sh*(x14*x9 + x15*x3) - d*x12) + x1*x2 - x12*x13) + x_cm
    out[1] = -x0*(m_Sh*(-c_Sh*(x14*x3 - x15*x9) - d*x16) - x13*x16 + x2*x5) + y_cm
    return out


@njit(cache=True, error_model="numpy")
def hip_jacobian(q, p):
    """J = ∂p/∂q of hip."""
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
    x16 = c_Sh*(x1*x14 - x15*x8)
    x17 = d*x11
    x18 = -x16 - x17
    x19 = L_T*m_Tor
    x20 = x1*x10 + x7*x8
    x21 = x12*x20
    x22 = c_Sh*(x1*x15 + x14*x8)
    x23 = m_Sh*(d*x20 + x22) + x21
    out = np.zeros((2, 6))
    out[0, 0] = -x0*(m_Sh*x18 - x13)
    out[0, 1] = -x0*(m_Sh*(x16 - x17) - x13)
    out[0, 3] = -x0*(m_Sh*x18 - x13 + x19*x6)
    out[0, 4] = 1
    out[1, 0] = -x0*x23
    out[1, 1] = -x0*(m_Sh*(d*x20 - x22) + x21)
    out[1, 3] = -x0*(-x19*x3 + x23)
    out[1, 5] = 1
    return out


@njit(cache=True, error_model="numpy")
def hip_bias(q, qd, p):
    """J̇ q̇ of hip."""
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
    x16 = c_Sh*(x1*x15 + x14*x8)
    x17 = m_Sh*(d*x11 + x16) + x13
    x18 = x0*x17
    x19 = x0*(m_Sh*(d*x11 - x16) + x13)
    x20 = q_LAd*x18 + q_LSd*x19
    x21 = L_T*m_Tor
    x22 = q_Tord*x0
    x23 = x1*x10 - x7*x8
    x24 = x12*x23
    x25 = c_Sh*(x1*x14 - x15*x8)
    x26 = m_Sh*(d*x23 + x25) + x24
    x27 = q_LAd*x0
    x28 = m_Sh*(d*x23 - x25) + x24
    x29 = q_LSd*x0
    x30 = x26*x27 + x28*x29
    out = np.zeros(2)
    out[0] = q_LAd*(-q_Tord*x18 - x20) + q_LSd*(-q_LAd*x19 - q_LSd*x18 - q_Tord*x19) + q_Tord*(-x20 - x22*(x17 - x21*x5))
    out[1] = q_LAd*(-x22*x26 - x30) + q_LSd*(-x22*x28 - x26*x29 - x27*x28) + q_Tord*(-x22*(-x21*x3 + x26) - x30)
    return out


@njit(cache=True, error_model="numpy")
def hip_velocity(q, qd, p):
    """J q̇ of hip, a tuple."""
    q_LA = q[0]
    q_LS = q[1]
    q_Tor = q[3]
    q_LAd = qd[0]
    q_LSd = qd[1]
    q_Tord = qd[3]
    x_cmd = qd[4]
    y_cmd = qd[5]
    m_Tor = p[0]
    L_T = p[2]
    m_Th = p[3]
    c_Th = p[5]
    m_Sh = p[6]
    c_Sh = p[8]
    d = p[9]
    x0 = math.cos(q_LA)
    x1 = math.sin(q_LS)
    x2 = math.sin(q_Tor)
    x3 = x1*x2
    x4 = math.cos(q_LS)
    x5 = math.cos(q_Tor)
    x6 = -x3 + x4*x5
    x7 = math.sin(q_LA)
    x8 = x1*x5
    x9 = x2*x4 + x8
    x10 = x0*x6 - x7*x9
    x11 = c_Th*m_Th
    x12 = x10*x11
    x13 = x3 + x4*x5
    x14 = x2*x4 - x8
    x15 = c_Sh*(x0*x13 - x14*x7)
    x16 = d*x10
    x17 = 1/(m_Sh + m_Th + m_Tor)
    x18 = q_LSd*x17
    x19 = -x15 - x16
    x20 = q_LAd*x17
    x21 = L_T*m_Tor
    x22 = q_Tord*x17
    x23 = x0*x9 + x6*x7
    x24 = x11*x23
    x25 = c_Sh*(x0*x14 + x13*x7)
    x26 = m_Sh*(d*x23 + x25) + x24
    return (-x18*(m_Sh*(x15 - x16) - x12) - x20*(m_Sh*x19 - x12) - x22*(m_Sh*x19 - x12 + x21*x5) + x_cmd, -x18*(m_Sh*(d*x23 - x25) + x24) - x20*x26 - x22*(-x2*x21 + x26) + y_cmd,)


@njit(cache=True, error_model="numpy")
def hip_acceleration(q, qd, qdd, p):
    """J q̈ + J̇ q̇ of hip, a tuple."""
    q_LA = q[0]
    q_LS = q[1]
    q_Tor = q[3]
    q_LAd = qd[0]
    q_LSd = qd[1]
    q_Tord = qd[3]
    q_LAdd = qdd[0]
    q_LSdd = qdd[1]
    q_Tordd = qdd[3]
    x_cmdd = qdd[4]
    y_cmdd = qdd[5]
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
    x16 = c_Sh*(x1*x14 - x15*x8)
    x17 = d*x11
    x18 = x16 - x17
    x19 = x16 + x17
    x20 = -x19
    x21 = L_T*m_Tor
    x22 = x21*x6
    x23 = q_Tordd*x0
    x24 = x1*x10 + x7*x8
    x25 = x12*x24
    x26 = c_Sh*(x1*x15 + x14*x8)
    x27 = m_Sh*(d*x24 + x26) + x25
    x28 = x0*x27
    x29 = x0*(m_Sh*(d*x24 - x26) + x25)
    x30 = q_LAd*x28 + q_LSd*x29
    x31 = -x21*x3 + x27
    x32 = q_Tord*x0
    x33 = m_Sh*x19 + x13
    x34 = q_LAd*x0
    x35 = -m_Sh*x18 + x13
    x36 = q_LSd*x0
    x37 = x33*x34 + x35*x36
    return (q_LAd*(-q_Tord*x28 - x30) - q_LAdd*x0*(m_Sh*x20 - x13) + q_LSd*(-q_LAd*x29 - q_LSd*x28 - q_Tord*x29) - q_LSdd*x0*(m_Sh*x18 - x13) + q_Tord*(-x30 - x31*x32) - x23*(m_Sh*x20 - x13 + x22) + x_cmdd, q_LAd*(-x32*x33 - x37) - q_LAdd*x28 + q_LSd*(-x32*x35 - x33*x36 - x34*x35) - q_LSdd*x29 + q_Tord*(-x32*(-x22 + x33) - x37) - x23*x31 + y_cmdd,)


@njit(cache=True, error_model="numpy")
def hip_kinematics(q, qd, p):
    """((x, y), J by rows, J q̇, J̇ q̇) of hip, nested tuples from one
    common-subexpression pass: for compiled code that creates no arrays."""
    q_LA = q[0]
    q_LS = q[1]
    q_Tor = q[3]
    x_cm = q[4]
    y_cm = q[5]
    q_LAd = qd[0]
    q_LSd = qd[1]
    q_Tord = qd[3]
    x_cmd = qd[4]
    y_cmd = qd[5]
    m_Tor = p[0]
    L_T = p[2]
    m_Th = p[3]
    c_Th = p[5]
    m_Sh = p[6]
    c_Sh = p[8]
    d = p[9]
    x0 = 1/(m_Sh + m_Th + m_Tor)
    x1 = math.sin(q_Tor)
    x2 = L_T*m_Tor
    x3 = x1*x2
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
    x14 = c_Th*m_Th
    x15 = x13*x14
    x16 = x11 + x6*x8
    x17 = x1*x8 - x7
    x18 = c_Sh*(x10*x16 + x17*x4)
    x19 = d*x13
    x20 = x18 + x19
    x21 = x2*x6
    x22 = -x10*x9 + x12*x4
    x23 = x14*x22
    x24 = c_Sh*(-x10*x17 + x16*x4)
    x25 = d*x22
    x26 = x24 + x25
    x27 = -x26
    x28 = x0*(m_Sh*x27 + x21 - x23)
    x29 = -x28
    x30 = x0*(m_Sh*x27 - x23)
    x31 = x24 - x25
    x32 = x0*(m_Sh*x31 - x23)
    x33 = m_Sh*x20 + x15
    x34 = x0*x33
    x35 = x0*(m_Sh*(-x18 + x19) + x15)
    x36 = x0*(-x3 + x33)
    x37 = q_LAd*x34 + q_LSd*x35
    x38 = q_Tord*x36 + x37
    x39 = m_Sh*x26 + x23
    x40 = x0*x39
    x41 = x0*(-m_Sh*x31 + x23)
    x42 = q_LAd*x40 + q_LSd*x41
    e0 = -x0*(-m_Sh*x20 - x15 + x3) + x_cm
    e1 = x29 + y_cm
    e2 = -x30
    e3 = -x32
    e4 = 0.0
    e5 = x29
    e6 = 1.0
    e7 = 0.0
    e8 = -x34
    e9 = -x35
    e10 = 0.0
    e11 = -x36
    e12 = 0.0
    e13 = 1.0
    e14 = -q_LAd*x30 - q_LSd*x32 - q_Tord*x28 + x_cmd
    e15 = -x38 + y_cmd
    e16 = q_LAd*(-q_Tord*x34 - x37) + q_LSd*(-q_LAd*x35 - q_LSd*x34 - q_Tord*x35) - q_Tord*x38
    e17 = q_LAd*(-q_Tord*x40 - x42) + q_LSd*(-q_LAd*x41 - q_LSd*x40 - q_Tord*x41) + q_Tord*(-q_Tord*x0*(-x21 + x39) - x42)
    return ((e0, e1), ((e2, e3, e4, e5, e6, e7), (e8, e9, e10, e11, e12, e13)), (e14, e15), (e16, e17))


@njit(cache=True, error_model="numpy")
def knee_position(q, p):
    """Position of knee."""
    q_LA = q[0]
    q_LS = q[1]
    q_Tor = q[3]
    x_cm = q[4]
    y_cm = q[5]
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
    x12 = 1/(m_Sh + m_Th + m_Tor)
    x13 = L_T*m_Tor
    x14 = c_Th*m_Th
    x15 = x2*x5 + x8
    x16 = -x3 + x4*x5
    x17 = x0*x9 - x6*x7
    x18 = d*x17
    out = np.zeros(2)
    out[0] = -x11 - x12*(m_Sh*(-c_Sh*(x0*x16 + x15*x7) - x11) - x10*x14 + x13*x4) + x_cm
    out[1] = -x12*(m_Sh*(-c_Sh*(x0*x15 - x16*x7) - x18) + x13*x2 - x14*x17) - x18 + y_cm
    return out


@njit(cache=True, error_model="numpy")
def knee_jacobian(q, p):
    """J = ∂p/∂q of knee."""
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
    x2 = math.sin(q_Tor)
    x3 = x1*x2
    x4 = math.cos(q_LS)
    x5 = math.cos(q_Tor)
    x6 = -x3 + x4*x5
    x7 = math.sin(q_LA)
    x8 = x1*x5
    x9 = x2*x4 + x8
    x10 = x0*x6 - x7*x9
    x11 = d*x10
    x12 = 1/(m_Sh + m_Th + m_Tor)
    x13 = c_Th*m_Th
    x14 = x10*x13
    x15 = x3 + x4*x5
    x16 = x2*x4 - x8
    x17 = c_Sh*(x0*x15 - x16*x7)
    x18 = -x11 - x17
    x19 = L_T*m_Tor
    x20 = x0*x9 + x6*x7
    x21 = d*x20
    x22 = x13*x20
    x23 = c_Sh*(x0*x16 + x15*x7)
    x24 = m_Sh*(x21 + x23) + x22
    out = np.zeros((2, 6))
    out[0, 0] = -x11 - x12*(m_Sh*x18 - x14)
    out[0, 1] = -x11 - x12*(m_Sh*(-x11 + x17) - x14)
    out[0, 3] = -x11 - x12*(m_Sh*x18 - x14 + x19*x5)
    out[0, 4] = 1
    out[1, 0] = -x12*x24 + x21
    out[1, 1] = -x12*(m_Sh*(d*x20 - x23) + x22) + x21
    out[1, 3] = -x12*(-x19*x2 + x24) + x21
    out[1, 5] = 1
    return out


@njit(cache=True, error_model="numpy")
def knee_bias(q, qd, p):
    """J̇ q̇ of knee."""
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
    x12 = 1/(m_Sh + m_Th + m_Tor)
    x13 = c_Th*m_Th
    x14 = x10*x13
    x15 = x2*x5 + x8
    x16 = -x3 + x4*x5
    x17 = c_Sh*(x0*x16 + x15*x7)
    x18 = m_Sh*(x11 + x17) + x14
    x19 = x11 - x12*x18
    x20 = x11 - x12*(m_Sh*(d*x10 - x17) + x14)
    x21 = q_LAd*x19 + q_LSd*x20
    x22 = L_T*m_Tor
    x23 = x0*x9 - x6*x7
    x24 = d*x23
    x25 = x13*x23
    x26 = c_Sh*(x0*x15 - x16*x7)
    x27 = m_Sh*(x24 + x26) + x25
    x28 = -x12*x27 + x24
    x29 = -x12*(m_Sh*(d*x23 - x26) + x25) + x24
    x30 = q_LAd*x28 + q_LSd*x29
    out = np.zeros(2)
    out[0] = q_LAd*(q_Tord*x19 + x21) + q_LSd*(q_LAd*x20 + q_LSd*x19 + q_Tord*x20) + q_Tord*(q_Tord*(x11 - x12*(x18 - x22*x4)) + x21)
    out[1] = q_LAd*(q_Tord*x28 + x30) + q_LSd*(q_LAd*x29 + q_LSd*x28 + q_Tord*x29) + q_Tord*(q_Tord*(-x12*(-x2*x22 + x27) + x24) + x30)
    return out


@njit(cache=True, error_model="numpy")
def knee_velocity(q, qd, p):
    """J q̇ of knee, a tuple."""
    q_LA = q[0]
    q_LS = q[1]
    q_Tor = q[3]
    q_LAd = qd[0]
    q_LSd = qd[1]
    q_Tord = qd[3]
    x_cmd = qd[4]
    y_cmd = qd[5]
    m_Tor = p[0]
    L_T = p[2]
    m_Th = p[3]
    c_Th = p[5]
    m_Sh = p[6]
    c_Sh = p[8]
    d = p[9]
    x0 = math.cos(q_LA)
    x1 = math.sin(q_LS)
    x2 = math.sin(q_Tor)
    x3 = x1*x2
    x4 = math.cos(q_LS)
    x5 = math.cos(q_Tor)
    x6 = -x3 + x4*x5
    x7 = math.sin(q_LA)
    x8 = x1*x5
    x9 = x2*x4 + x8
    x10 = x0*x6 - x7*x9
    x11 = d*x10
    x12 = 1/(m_Sh + m_Th + m_Tor)
    x13 = c_Th*m_Th
    x14 = x10*x13
    x15 = x3 + x4*x5
    x16 = x2*x4 - x8
    x17 = c_Sh*(x0*x15 - x16*x7)
    x18 = -x11 - x17
    x19 = L_T*m_Tor
    x20 = x0*x9 + x6*x7
    x21 = d*x20
    x22 = x13*x20
    x23 = c_Sh*(x0*x16 + x15*x7)
    x24 = m_Sh*(x21 + x23) + x22
    return (q_LAd*(-x11 - x12*(m_Sh*x18 - x14)) + q_LSd*(-x11 - x12*(m_Sh*(-x11 + x17) - x14)) + q_Tord*(-x11 - x12*(m_Sh*x18 - x14 + x19*x5)) + x_cmd, q_LAd*(-x12*x24 + x21) + q_LSd*(-x12*(m_Sh*(d*x20 - x23) + x22) + x21) + q_Tord*(-x12*(-x19*x2 + x24) + x21) + y_cmd,)


@njit(cache=True, error_model="numpy")
def knee_acceleration(q, qd, qdd, p):
    """J q̈ + J̇ q̇ of knee, a tuple."""
    q_LA = q[0]
    q_LS = q[1]
    q_Tor = q[3]
    q_LAd = qd[0]
    q_LSd = qd[1]
    q_Tord = qd[3]
    q_LAdd = qdd[0]
    q_LSdd = qdd[1]
    q_Tordd = qdd[3]
    x_cmdd = qdd[4]
    y_cmdd = qdd[5]
    m_Tor = p[0]
    L_T = p[2]
    m_Th = p[3]
    c_Th = p[5]
    m_Sh = p[6]
    c_Sh = p[8]
    d = p[9]
    x0 = math.cos(q_LA)
    x1 = math.sin(q_LS)
    x2 = math.sin(q_Tor)
    x3 = x1*x2
    x4 = math.cos(q_LS)
    x5 = math.cos(q_Tor)
    x6 = -x3 + x4*x5
    x7 = math.sin(q_LA)
    x8 = x1*x5
    x9 = x2*x4 + x8
    x10 = x0*x6 - x7*x9
    x11 = d*x10
    x12 = 1/(m_Sh + m_Th + m_Tor)
    x13 = c_Th*m_Th
    x14 = x10*x13
    x15 = x3 + x4*x5
    x16 = x2*x4 - x8
    x17 = c_Sh*(x0*x15 - x16*x7)
    x18 = -x11 + x17
    x19 = x11 + x17
    x20 = -x19
    x21 = L_T*m_Tor
    x22 = x21*x5
    x23 = x0*x9 + x6*x7
    x24 = d*x23
    x25 = x13*x23
    x26 = c_Sh*(x0*x16 + x15*x7)
    x27 = m_Sh*(x24 + x26) + x25
    x28 = -x12*x27 + x24
    x29 = -x12*(m_Sh*(d*x23 - x26) + x25) + x24
    x30 = q_LAd*x28 + q_LSd*x29
    x31 = -x12*(-x2*x21 + x27) + x24
    x32 = m_Sh*x19 + x14
    x33 = x11 - x12*x32
    x34 = x11 - x12*(-m_Sh*x18 + x14)
    x35 = q_LAd*x33 + q_LSd*x34
    return (q_LAd*(q_Tord*x28 + x30) + q_LAdd*(-x11 - x12*(m_Sh*x20 - x14)) + q_LSd*(q_LAd*x29 + q_LSd*x28 + q_Tord*x29) + q_LSdd*(-x11 - x12*(m_Sh*x18 - x14)) + q_Tord*(q_Tord*x31 + x30) + q_Tordd*(-x11 - x12*(m_Sh*x20 - x14 + x22)) + x_cmdd, q_LAd*(q_Tord*x33 + x35) + q_LAdd*x28 + q_LSd*(q_LAd*x34 + q_LSd*x33 + q_Tord*x34) + q_LSdd*x29 + q_Tord*(q_Tord*(x11 - x12*(-x22 + x32)) + x35) + q_Tordd*x31 + y_cmdd,)


@njit(cache=True, error_model="numpy")
def knee_kinematics(q, qd, p):
    """((x, y), J by rows, J q̇, J̇ q̇) of knee, nested tuples from one
    common-subexpression pass: for compiled code that creates no arrays."""
    q_LA = q[0]
    q_LS = q[1]
    q_Tor = q[3]
    x_cm = q[4]
    y_cm = q[5]
    q_LAd = qd[0]
    q_LSd = qd[1]
    q_Tord = qd[3]
    x_cmd = qd[4]
    y_cmd = qd[5]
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
    x12 = 1/(m_Sh + m_Th + m_Tor)
    x13 = L_T*m_Tor
    x14 = x13*x4
    x15 = c_Th*m_Th
    x16 = x10*x15
    x17 = x2*x5 + x8
    x18 = -x3 + x4*x5
    x19 = c_Sh*(x0*x18 + x17*x7)
    x20 = x11 + x19
    x21 = x0*x9 - x6*x7
    x22 = d*x21
    x23 = x13*x2
    x24 = x15*x21
    x25 = c_Sh*(x0*x17 - x18*x7)
    x26 = x22 + x25
    x27 = -x26
    x28 = x12*(m_Sh*x27 + x23 - x24) + x22
    x29 = -x12*(m_Sh*x27 - x24) - x22
    x30 = -x22 + x25
    x31 = -x12*(m_Sh*x30 - x24) - x22
    x32 = -x28
    x33 = m_Sh*x20 + x16
    x34 = x11 - x12*x33
    x35 = x11 - x12*(m_Sh*(x11 - x19) + x16)
    x36 = x11 - x12*(-x14 + x33)
    x37 = q_LAd*x34 + q_LSd*x35
    x38 = q_Tord*x36 + x37
    x39 = m_Sh*x26 + x24
    x40 = -x12*x39 + x22
    x41 = -x12*(-m_Sh*x30 + x24) + x22
    x42 = q_LAd*x40 + q_LSd*x41
    e0 = -x11 - x12*(-m_Sh*x20 + x14 - x16) + x_cm
    e1 = -x28 + y_cm
    e2 = x29
    e3 = x31
    e4 = 0.0
    e5 = x32
    e6 = 1.0
    e7 = 0.0
    e8 = x34
    e9 = x35
    e10 = 0.0
    e11 = x36
    e12 = 0.0
    e13 = 1.0
    e14 = q_LAd*x29 + q_LSd*x31 + q_Tord*x32 + x_cmd
    e15 = x38 + y_cmd
    e16 = q_LAd*(q_Tord*x34 + x37) + q_LSd*(q_LAd*x35 + q_LSd*x34 + q_Tord*x35) + q_Tord*x38
    e17 = q_LAd*(q_Tord*x40 + x42) + q_LSd*(q_LAd*x41 + q_LSd*x40 + q_Tord*x41) + q_Tord*(q_Tord*(-x12*(-x23 + x39) + x22) + x42)
    return ((e0, e1), ((e2, e3, e4, e5, e6, e7), (e8, e9, e10, e11, e12, e13)), (e14, e15), (e16, e17))


@njit(cache=True, error_model="numpy")
def torso_position(q, p):
    """Position of torso."""
    q_LA = q[0]
    q_LS = q[1]
    q_Tor = q[3]
    x_cm = q[4]
    y_cm = q[5]
    m_Tor = p[0]
    L_T = p[2]
    m_Th = p[3]
    c_Th = p[5]
    m_Sh = p[6]
    c_Sh = p[8]
    d = p[9]
    x0 = math.sin(q_Tor)
    x1 = L_T*x0
    x2 = 1/(m_Sh + m_Th + m_Tor)
    x3 = math.cos(q_LA)
    x4 = math.sin(q_LS)
    x5 = math.cos(q_Tor)
    x6 = x4*x5
    x7 = math.cos(q_LS)
    x8 = x0*x7 + x6
    x9 = math.sin(q_LA)
    x10 = x0*x4
    x11 = -x10 + x5*x7
    x12 = x11*x9 + x3*x8
    x13 = c_Th*m_Th
    x14 = x10 + x5*x7
    x15 = x0*x7 - x6
    x16 = L_T*x5
    x17 = x11*x3 - x8*x9
    out = np.zeros(2)
    out[0] = x1 - x2*(m_Sh*(-c_Sh*(x14*x9 + x15*x3) - d*x12) + m_Tor*x1 - x12*x13) + x_cm
    out[1] = x16 - x2*(m_Sh*(-c_Sh*(x14*x3 - x15*x9) - d*x17) + m_Tor*x16 - x13*x17) + y_cm
    return out


@njit(cache=True, error_model="numpy")
def torso_jacobian(q, p):
    """J = ∂p/∂q of torso."""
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
    x16 = c_Sh*(x1*x14 - x15*x8)
    x17 = d*x11
    x18 = -x16 - x17
    x19 = L_T*x6
    x20 = x1*x10 + x7*x8
    x21 = x12*x20
    x22 = c_Sh*(x1*x15 + x14*x8)
    x23 = m_Sh*(d*x20 + x22) + x21
    x24 = L_T*x3
    out = np.zeros((2, 6))
    out[0, 0] = -x0*(m_Sh*x18 - x13)
    out[0, 1] = -x0*(m_Sh*(x16 - x17) - x13)
    out[0, 3] = -x0*(m_Sh*x18 + m_Tor*x19 - x13) + x19
    out[0, 4] = 1
    out[1, 0] = -x0*x23
    out[1, 1] = -x0*(m_Sh*(d*x20 - x22) + x21)
    out[1, 3] = -x0*(-m_Tor*x24 + x23) - x24
    out[1, 5] = 1
    return out


@njit(cache=True, error_model="numpy")
def torso_bias(q, qd, p):
    """J̇ q̇ of torso."""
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
    x16 = c_Sh*(x1*x15 + x14*x8)
    x17 = m_Sh*(d*x11 + x16) + x13
    x18 = x0*x17
    x19 = x0*(m_Sh*(d*x11 - x16) + x13)
    x20 = q_LAd*x18 + q_LSd*x19
    x21 = L_T*x5
    x22 = x1*x10 - x7*x8
    x23 = x12*x22
    x24 = c_Sh*(x1*x14 - x15*x8)
    x25 = m_Sh*(d*x22 + x24) + x23
    x26 = x0*x25
    x27 = x0*(m_Sh*(d*x22 - x24) + x23)
    x28 = q_LAd*x26 + q_LSd*x27
    x29 = L_T*x3
    out = np.zeros(2)
    out[0] = q_LAd*(-q_Tord*x18 - x20) + q_LSd*(-q_LAd*x19 - q_LSd*x18 - q_Tord*x19) + q_Tord*(q_Tord*(-x0*(-m_Tor*x21 + x17) - x21) - x20)
    out[1] = q_LAd*(-q_Tord*x26 - x28) + q_LSd*(-q_LAd*x27 - q_LSd*x26 - q_Tord*x27) + q_Tord*(q_Tord*(-x0*(-m_Tor*x29 + x25) - x29) - x28)
    return out


@njit(cache=True, error_model="numpy")
def torso_velocity(q, qd, p):
    """J q̇ of torso, a tuple."""
    q_LA = q[0]
    q_LS = q[1]
    q_Tor = q[3]
    q_LAd = qd[0]
    q_LSd = qd[1]
    q_Tord = qd[3]
    x_cmd = qd[4]
    y_cmd = qd[5]
    m_Tor = p[0]
    L_T = p[2]
    m_Th = p[3]
    c_Th = p[5]
    m_Sh = p[6]
    c_Sh = p[8]
    d = p[9]
    x0 = math.cos(q_LA)
    x1 = math.sin(q_LS)
    x2 = math.sin(q_Tor)
    x3 = x1*x2
    x4 = math.cos(q_LS)
    x5 = math.cos(q_Tor)
    x6 = -x3 + x4*x5
    x7 = math.sin(q_LA)
    x8 = x1*x5
    x9 = x2*x4 + x8
    x10 = x0*x6 - x7*x9
    x11 = c_Th*m_Th
    x12 = x10*x11
    x13 = x3 + x4*x5
    x14 = x2*x4 - x8
    x15 = c_Sh*(x0*x13 - x14*x7)
    x16 = d*x10
    x17 = 1/(m_Sh + m_Th + m_Tor)
    x18 = q_LSd*x17
    x19 = -x15 - x16
    x20 = q_LAd*x17
    x21 = L_T*x5
    x22 = x0*x9 + x6*x7
    x23 = x11*x22
    x24 = c_Sh*(x0*x14 + x13*x7)
    x25 = m_Sh*(d*x22 + x24) + x23
    x26 = L_T*x2
    return (q_Tord*(-x17*(m_Sh*x19 + m_Tor*x21 - x12) + x21) - x18*(m_Sh*(x15 - x16) - x12) - x20*(m_Sh*x19 - x12) + x_cmd, q_Tord*(-x17*(-m_Tor*x26 + x25) - x26) - x18*(m_Sh*(d*x22 - x24) + x23) - x20*x25 + y_cmd,)


@njit(cache=True, error_model="numpy")
def torso_acceleration(q, qd, qdd, p):
    """J q̈ + J̇ q̇ of torso, a tuple."""
    q_LA = q[0]
    q_LS = q[1]
    q_Tor = q[3]
    q_LAd = qd[0]
    q_LSd = qd[1]
    q_Tord = qd[3]
    q_LAdd = qdd[0]
    q_LSdd = qdd[1]
    q_Tordd = qdd[3]
    x_cmdd = qdd[4]
    y_cmdd = qdd[5]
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
    x16 = c_Sh*(x1*x14 - x15*x8)
    x17 = d*x11
    x18 = x16 - x17
    x19 = x16 + x17
    x20 = -x19
    x21 = L_T*x6
    x22 = m_Tor*x21
    x23 = x1*x10 + x7*x8
    x24 = x12*x23
    x25 = c_Sh*(x1*x15 + x14*x8)
    x26 = m_Sh*(d*x23 + x25) + x24
    x27 = x0*x26
    x28 = x0*(m_Sh*(d*x23 - x25) + x24)
    x29 = q_LAd*x27 + q_LSd*x28
    x30 = L_T*x3
    x31 = -x0*(-m_Tor*x30 + x26) - x30
    x32 = m_Sh*x19 + x13
    x33 = x0*x32
    x34 = x0*(-m_Sh*x18 + x13)
    x35 = q_LAd*x33 + q_LSd*x34
    return (q_LAd*(-q_Tord*x27 - x29) - q_LAdd*x0*(m_Sh*x20 - x13) + q_LSd*(-q_LAd*x28 - q_LSd*x27 - q_Tord*x28) - q_LSdd*x0*(m_Sh*x18 - x13) + q_Tord*(q_Tord*x31 - x29) + q_Tordd*(-x0*(m_Sh*x20 - x13 + x22) + x21) + x_cmdd, q_LAd*(-q_Tord*x33 - x35) - q_LAdd*x27 + q_LSd*(-q_LAd*x34 - q_LSd*x33 - q_Tord*x34) - q_LSdd*x28 + q_Tord*(q_Tord*(-x0*(-x22 + x32) - x21) - x35) + q_Tordd*x31 + y_cmdd,)


@njit(cache=True, error_model="numpy")
def torso_kinematics(q, qd, p):
    """((x, y), J by rows, J q̇, J̇ q̇) of torso, nested tuples from one
    common-subexpression pass: for compiled code that creates no arrays."""
    q_LA = q[0]
    q_LS = q[1]
    q_Tor = q[3]
    x_cm = q[4]
    y_cm = q[5]
    q_LAd = qd[0]
    q_LSd = qd[1]
    q_Tord = qd[3]
    x_cmd = qd[4]
    y_cmd = qd[5]
    m_Tor = p[0]
    L_T = p[2]
    m_Th = p[3]
    c_Th = p[5]
    m_Sh = p[6]
    c_Sh = p[8]
    d = p[9]
    x0 = math.sin(q_Tor)
    x1 = L_T*x0
    x2 = 1/(m_Sh + m_Th + m_Tor)
    x3 = m_Tor*x1
    x4 = math.cos(q_LA)
    x5 = math.sin(q_LS)
    x6 = math.cos(q_Tor)
    x7 = x5*x6
    x8 = math.cos(q_LS)
    x9 = x0*x8 + x7
    x10 = math.sin(q_LA)
    x11 = x0*x5
    x12 = -x11 + x6*x8
    x13 = x10*x12 + x4*x9
    x14 = c_Th*m_Th
    x15 = x13*x14
    x16 = x11 + x6*x8
    x17 = x0*x8 - x7
    x18 = c_Sh*(x10*x16 + x17*x4)
    x19 = d*x13
    x20 = x18 + x19
    x21 = L_T*x6
    x22 = m_Tor*x21
    x23 = -x10*x9 + x12*x4
    x24 = x14*x23
    x25 = c_Sh*(-x10*x17 + x16*x4)
    x26 = d*x23
    x27 = x25 + x26
    x28 = -x27
    x29 = -x2*(m_Sh*x28 + x22 - x24) + x21
    x30 = x2*(m_Sh*x28 - x24)
    x31 = x25 - x26
    x32 = x2*(m_Sh*x31 - x24)
    x33 = m_Sh*x20 + x15
    x34 = x2*x33
    x35 = x2*(m_Sh*(-x18 + x19) + x15)
    x36 = -x1 - x2*(-x3 + x33)
    x37 = q_LAd*x34 + q_LSd*x35
    x38 = -q_Tord*x36 + x37
    x39 = m_Sh*x27 + x24
    x40 = x2*x39
    x41 = x2*(-m_Sh*x31 + x24)
    x42 = q_LAd*x40 + q_LSd*x41
    e0 = x1 - x2*(-m_Sh*x20 - x15 + x3) + x_cm
    e1 = x29 + y_cm
    e2 = -x30
    e3 = -x32
    e4 = 0.0
    e5 = x29
    e6 = 1.0
    e7 = 0.0
    e8 = -x34
    e9 = -x35
    e10 = 0.0
    e11 = x36
    e12 = 0.0
    e13 = 1.0
    e14 = -q_LAd*x30 - q_LSd*x32 + q_Tord*x29 + x_cmd
    e15 = -x38 + y_cmd
    e16 = q_LAd*(-q_Tord*x34 - x37) + q_LSd*(-q_LAd*x35 - q_LSd*x34 - q_Tord*x35) - q_Tord*x38
    e17 = q_LAd*(-q_Tord*x40 - x42) + q_LSd*(-q_LAd*x41 - q_LSd*x40 - q_Tord*x41) + q_Tord*(q_Tord*(-x2*(-x22 + x39) - x21) - x42)
    return ((e0, e1), ((e2, e3, e4, e5, e6, e7), (e8, e9, e10, e11, e12, e13)), (e14, e15), (e16, e17))


@njit(cache=True, error_model="numpy")
def energy_torso(q, qd, p):
    """Energy part torso."""
    q_LA = q[0]
    q_LS = q[1]
    q_Tor = q[3]
    q_LAd = qd[0]
    q_LSd = qd[1]
    q_Tord = qd[3]
    x_cmd = qd[4]
    y_cmd = qd[5]
    m_Tor = p[0]
    J_Tor = p[1]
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
    x11 = c_Th*m_Th
    x12 = x10*x11
    x13 = x2*x5 + x8
    x14 = -x3 + x4*x5
    x15 = c_Sh*(x0*x14 + x13*x7)
    x16 = m_Sh*(d*x10 + x15) + x12
    x17 = 1/(m_Sh + m_Th + m_Tor)
    x18 = q_LAd*x17
    x19 = q_LSd*x17
    x20 = L_T*x4
    x21 = x0*x9 - x6*x7
    x22 = x11*x21
    x23 = c_Sh*(x0*x13 - x14*x7)
    x24 = d*x21
    x25 = -x23 - x24
    x26 = L_T*x2
    return (1/2)*J_Tor*q_Tord**2 + (1/2)*m_Tor*((q_Tord*(-x17*(-m_Tor*x20 + x16) - x20) - x16*x18 - x19*(m_Sh*(d*x10 - x15) + x12) + y_cmd)**2 + (q_Tord*(-x17*(m_Sh*x25 + m_Tor*x26 - x22) + x26) - x18*(m_Sh*x25 - x22) - x19*(m_Sh*(x23 - x24) - x22) + x_cmd)**2)


@njit(cache=True, error_model="numpy")
def energy_links(q, qd, p):
    """Energy part links."""
    q_LA = q[0]
    q_LS = q[1]
    q_Tor = q[3]
    q_LAd = qd[0]
    q_LSd = qd[1]
    q_Tord = qd[3]
    x_cmd = qd[4]
    y_cmd = qd[5]
    m_Tor = p[0]
    L_T = p[2]
    m_Th = p[3]
    J_Th = p[4]
    c_Th = p[5]
    m_Sh = p[6]
    J_Sh = p[7]
    c_Sh = p[8]
    d = p[9]
    x0 = q_LAd + q_Tord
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
    x12 = c_Th*x11
    x13 = 1/(m_Sh + m_Th + m_Tor)
    x14 = m_Th*x12
    x15 = x3*x6 + x9
    x16 = -x4 + x5*x6
    x17 = c_Sh*(x1*x16 + x15*x8)
    x18 = d*x11 + x17
    x19 = m_Sh*x18 + x14
    x20 = -x13*x19
    x21 = -d*x11 + x17
    x22 = x13*(-m_Sh*x21 + x14)
    x23 = L_T*m_Tor
    x24 = -x13*(x19 - x23*x5)
    x25 = x1*x10 - x7*x8
    x26 = c_Th*x25
    x27 = m_Th*x26
    x28 = c_Sh*(x1*x15 - x16*x8)
    x29 = d*x25
    x30 = x13*(m_Sh*(x28 - x29) - x27)
    x31 = x28 + x29
    x32 = -x31
    x33 = x13*(m_Sh*x32 - x27)
    x34 = x13*(m_Sh*x32 + x23*x3 - x27)
    return (1/2)*J_Sh*(-q_LSd + x0)**2 + (1/2)*J_Th*(q_LSd + x0)**2 + (1/2)*m_Sh*((q_LAd*(x18 + x20) + q_LSd*(-x21 - x22) + q_Tord*(x18 + x24) + y_cmd)**2 + (q_LAd*(-x31 - x33) + q_LSd*(x28 - x29 - x30) + q_Tord*(-x31 - x34) + x_cmd)**2) + (1/2)*m_Th*((q_LAd*(x12 + x20) + q_LSd*(x12 - x22) + q_Tord*(x12 + x24) + y_cmd)**2 + (q_LAd*(-x26 - x33) + q_LSd*(-x26 - x30) + q_Tord*(-x26 - x34) + x_cmd)**2)


@njit(cache=True, error_model="numpy")
def energy_transmission(q, qd, p):
    """Energy part transmission."""
    q_LAd = qd[0]
    q_LSd = qd[1]
    q_mLSd = qd[2]
    J_LA = p[10]
    J_LS = p[11]
    J_mLS = p[12]
    return (1/2)*J_LA*q_LAd**2 + (1/2)*J_LS*q_LSd**2 + (1/2)*J_mLS*q_mLSd**2


@njit(cache=True, error_model="numpy")
def energy_spring(q, qd, p):
    """Energy part spring."""
    q_LS = q[1]
    q_mLS = q[2]
    k_T = p[13]
    mu1 = p[14]
    mu2 = p[15]
    return (1/2)*k_T*(mu1*q_LS - mu2*q_mLS)**2


@njit(cache=True, error_model="numpy")
def energy_gravity(q, qd, p):
    """Energy part gravity."""
    y_cm = q[5]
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
    q_mLS = q[2]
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
    x17 = c_Th**2
    x18 = d**2
    x19 = m_Th*m_Tor
    x20 = J_Th*m_Sh + J_Th*m_Th + J_Th*m_Tor - c_Th*x1*x4 + x13*x17 + x13*x18 + x15*x18 + x17*x19
    x21 = x10 + x11 + x14 + x16 + x20 + x9
    x22 = x3*(-x10 - x11 - x14 - x16 + x20 - x9)
    x23 = math.sin(q_LA)
    x24 = math.sin(q_LS)
    x25 = x23*x24
    x26 = math.cos(q_LA)
    x27 = L_T*x3
    x28 = c_Sh*x15*x27
    x29 = x28*(x0*x26 + x25)
    x30 = m_Tor*x27*(d*m_Sh + x5)
    x31 = x30*(x0*x26 - x25)
    x32 = L_T**2
    x33 = q_Tord**2
    x34 = x0*x23
    x35 = x24*x26
    x36 = x28*(x34 - x35)
    x37 = x30*(x34 + x35)
    x38 = x36 + x37
    x39 = (1/2)*x36
    x40 = (1/2)*x37
    x41 = x39 + x40
    x42 = -x41
    x43 = q_LAd*q_Tord
    x44 = x39 - x40
    x45 = q_LSd*q_Tord
    x46 = m_Sh*x0*x24*x7
    x47 = 8*x46
    x48 = -x39 + x40
    x49 = k_T*(mu1*q_LS - mu2*q_mLS)
    x50 = q_LAd**2
    x51 = 4*x46
    x52 = q_LSd**2
    x53 = -x36 + x37
    x54 = q_LAd*q_LSd
    x55 = 2*x36
    x56 = 2*x37
    x57 = -x38
    e0 = x3*(J_LA*m_Sh + J_LA*m_Th + J_LA*m_Tor + x21) + x8
    e1 = x22
    e2 = x3*(J_LS*m_Sh + J_LS*m_Th + J_LS*m_Tor + x21) - x8
    e3 = 0.0
    e4 = 0.0
    e5 = J_mLS
    e6 = x21*x3 + x29 + x31 + x8
    e7 = x22 - x29 + x31
    e8 = 0.0
    e9 = 2*x29 + x3*(J_Tor*m_Sh + J_Tor*m_Th + J_Tor*m_Tor + x15*x32 + x19*x32 + x21) + 2*x31 + x8
    e10 = 0.0
    e11 = 0.0
    e12 = 0.0
    e13 = 0.0
    e14 = x2
    e15 = 0.0
    e16 = 0.0
    e17 = 0.0
    e18 = 0.0
    e19 = 0.0
    e20 = x2
    e21 = 8*c_Sh*m_Sh*q_LAd*q_LSd*x0*x24*x3*x6 + n_LA*u_LA - x33*x38 - x41*x43 - x42*x43 + x44*x45 - x45*(-x47 - x48)
    e22 = -mu1*x49 - x33*(x51 + x53) - x41*x45 - x42*x45 - x43*(x44 + x51) - x43*(x48 + x51) - x50*x51 - x51*x52
    e23 = mu2*x49 + u_LS
    e24 = -x43*(-x55 - x56) - x45*(-x47 + x55 - x56) - x50*x57 - x52*x57 - x54*(x36 - x37) - x54*(-x47 - x53)
    e25 = 0.0
    e26 = -g*x2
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
    v4 = 1.0 / (e14)
    v5 = 1.0 / (e20)
    z0 = e21
    z1 = e22 - c10 * z0
    z2 = e23
    z3 = e24 - c30 * z0 - c31 * z1
    z4 = e25
    z5 = e26
    a5 = z5 * v5
    a4 = z4 * v4
    a3 = z3 * v3
    a2 = z2 * v2
    a1 = z1 * v1 - c31 * a3
    a0 = z0 * v0 - c10 * a1 - c30 * a3
    return (a0, a1, a2, a3, a4, a5,)


@njit(cache=True, error_model="numpy")
def accelerations_affine(q, qd, p):
    """(q̈ at u = 0, then ∂q̈/∂u_j = M⁻¹ B e_j for each input j), a tuple: q̈
    is affine in u, so one factor of M serves 1 + k right-hand sides
    (an input–output linearising law needs them all)."""
    q_LA = q[0]
    q_LS = q[1]
    q_mLS = q[2]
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
    x17 = c_Th**2
    x18 = d**2
    x19 = m_Th*m_Tor
    x20 = J_Th*m_Sh + J_Th*m_Th + J_Th*m_Tor - c_Th*x1*x4 + x13*x17 + x13*x18 + x15*x18 + x17*x19
    x21 = x10 + x11 + x14 + x16 + x20 + x9
    x22 = x3*(-x10 - x11 - x14 - x16 + x20 - x9)
    x23 = math.sin(q_LA)
    x24 = math.sin(q_LS)
    x25 = x23*x24
    x26 = math.cos(q_LA)
    x27 = L_T*x3
    x28 = c_Sh*x15*x27
    x29 = x28*(x0*x26 + x25)
    x30 = m_Tor*x27*(d*m_Sh + x5)
    x31 = x30*(x0*x26 - x25)
    x32 = L_T**2
    x33 = q_Tord**2
    x34 = x0*x23
    x35 = x24*x26
    x36 = x28*(x34 - x35)
    x37 = x30*(x34 + x35)
    x38 = x36 + x37
    x39 = (1/2)*x36
    x40 = (1/2)*x37
    x41 = x39 + x40
    x42 = -x41
    x43 = q_LAd*q_Tord
    x44 = x39 - x40
    x45 = q_LSd*q_Tord
    x46 = m_Sh*x0*x24*x7
    x47 = 8*x46
    x48 = -x39 + x40
    x49 = k_T*(mu1*q_LS - mu2*q_mLS)
    x50 = q_LAd**2
    x51 = 4*x46
    x52 = q_LSd**2
    x53 = -x36 + x37
    x54 = q_LAd*q_LSd
    x55 = 2*x36
    x56 = 2*x37
    x57 = -x38
    e0 = x3*(J_LA*m_Sh + J_LA*m_Th + J_LA*m_Tor + x21) + x8
    e1 = x22
    e2 = x3*(J_LS*m_Sh + J_LS*m_Th + J_LS*m_Tor + x21) - x8
    e3 = 0.0
    e4 = 0.0
    e5 = J_mLS
    e6 = x21*x3 + x29 + x31 + x8
    e7 = x22 - x29 + x31
    e8 = 0.0
    e9 = 2*x29 + x3*(J_Tor*m_Sh + J_Tor*m_Th + J_Tor*m_Tor + x15*x32 + x19*x32 + x21) + 2*x31 + x8
    e10 = 0.0
    e11 = 0.0
    e12 = 0.0
    e13 = 0.0
    e14 = x2
    e15 = 0.0
    e16 = 0.0
    e17 = 0.0
    e18 = 0.0
    e19 = 0.0
    e20 = x2
    e21 = 8*c_Sh*m_Sh*q_LAd*q_LSd*x0*x24*x3*x6 - x33*x38 - x41*x43 - x42*x43 + x44*x45 - x45*(-x47 - x48)
    e22 = -mu1*x49 - x33*(x51 + x53) - x41*x45 - x42*x45 - x43*(x44 + x51) - x43*(x48 + x51) - x50*x51 - x51*x52
    e23 = mu2*x49
    e24 = -x43*(-x55 - x56) - x45*(-x47 + x55 - x56) - x50*x57 - x52*x57 - x54*(x36 - x37) - x54*(-x47 - x53)
    e25 = 0.0
    e26 = -g*x2
    e27 = n_LA
    e28 = 0.0
    e29 = 0.0
    e30 = 0.0
    e31 = 0.0
    e32 = 0.0
    e33 = 0.0
    e34 = 0.0
    e35 = 1.0
    e36 = 0.0
    e37 = 0.0
    e38 = 0.0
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
    v4 = 1.0 / (e14)
    v5 = 1.0 / (e20)
    z0 = e21
    z1 = e22 - c10 * z0
    z2 = e23
    z3 = e24 - c30 * z0 - c31 * z1
    z4 = e25
    z5 = e26
    a5 = z5 * v5
    a4 = z4 * v4
    a3 = z3 * v3
    a2 = z2 * v2
    a1 = z1 * v1 - c31 * a3
    a0 = z0 * v0 - c10 * a1 - c30 * a3
    z0_0 = e27
    z1_0 = e28 - c10 * z0_0
    z2_0 = e29
    z3_0 = e30 - c30 * z0_0 - c31 * z1_0
    z4_0 = e31
    z5_0 = e32
    a5_0 = z5_0 * v5
    a4_0 = z4_0 * v4
    a3_0 = z3_0 * v3
    a2_0 = z2_0 * v2
    a1_0 = z1_0 * v1 - c31 * a3_0
    a0_0 = z0_0 * v0 - c10 * a1_0 - c30 * a3_0
    z0_1 = e33
    z1_1 = e34 - c10 * z0_1
    z2_1 = e35
    z3_1 = e36 - c30 * z0_1 - c31 * z1_1
    z4_1 = e37
    z5_1 = e38
    a5_1 = z5_1 * v5
    a4_1 = z4_1 * v4
    a3_1 = z3_1 * v3
    a2_1 = z2_1 * v2
    a1_1 = z1_1 * v1 - c31 * a3_1
    a0_1 = z0_1 * v0 - c10 * a1_1 - c30 * a3_1
    return (a0, a1, a2, a3, a4, a5, a0_0, a1_0, a2_0, a3_0, a4_0, a5_0, a0_1, a1_1, a2_1, a3_1, a4_1, a5_1,)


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
