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
    q_Tor = q[3]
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
    x2 = q_LA + q_Tor
    x3 = q_LS + x2
    x4 = math.sin(x3)
    x5 = c_Th*x4
    x6 = m_Th*x5
    x7 = d*x4
    x8 = -q_LS + x2
    x9 = c_Sh*math.sin(x8)
    x10 = x7 + x9
    x11 = m_Sh*x10 + x6
    x12 = x1*x11
    x13 = -x12
    x14 = x10 + x13
    x15 = 2*x12
    x16 = -x15
    x17 = 2*x9
    x18 = x17 + 2*x7
    x19 = x16 + x18
    x20 = math.cos(x3)
    x21 = c_Th*x20
    x22 = m_Th*x21
    x23 = d*x20
    x24 = c_Sh*math.cos(x8)
    x25 = x23 + x24
    x26 = -x25
    x27 = m_Sh*x26 - x22
    x28 = x1*x27
    x29 = 2*x28
    x30 = 2*x24
    x31 = 2*x23
    x32 = x30 + x31
    x33 = -x29 - x32
    x34 = -x25 - x28
    x35 = (1/2)*m_Sh
    x36 = x13 + x5
    x37 = 2*x5
    x38 = x16 + x37
    x39 = 2*x21
    x40 = -x29 - x39
    x41 = -x21 - x28
    x42 = (1/2)*m_Th
    x43 = 2/x0**2
    x44 = (1/2)*m_Tor
    x45 = J_Sh + J_Th
    x46 = -d*x4 + x9
    x47 = -m_Sh*x46 + x6
    x48 = x1*x47
    x49 = -x46 - x48
    x50 = m_Sh*(-x23 + x24) - x22
    x51 = x1*x50
    x52 = -x23 + x24 - x51
    x53 = -x48 + x5
    x54 = -x21 - x51
    x55 = -J_Sh + J_Th
    x56 = x44*(x11*x43*x47 + x27*x43*x50) + x55
    x57 = L_T*math.sin(q_Tor)
    x58 = x1*(-m_Tor*x57 + x11)
    x59 = -x58
    x60 = x10 + x59
    x61 = L_T*math.cos(q_Tor)
    x62 = x1*(m_Sh*x26 + m_Tor*x61 - x22)
    x63 = -x25 - x62
    x64 = x5 + x59
    x65 = -x21 - x62
    x66 = -x57 - x58
    x67 = x61 - x62
    x68 = -m_Tor*x28 + x33*x35 + x40*x42
    x69 = -m_Tor*x12 + x19*x35 + x38*x42
    x70 = 2*x48
    x71 = 2*d*x4 - x17 - x70
    x72 = 2*x51
    x73 = x30 - x31 - x72
    x74 = x37 - x70
    x75 = -x39 - x72
    x76 = -m_Tor*x51 + x35*x73 + x42*x75
    x77 = -m_Tor*x48 + x35*x71 + x42*x74
    x78 = 2*x58
    x79 = -x78
    x80 = x18 + x79
    x81 = 2*x62
    x82 = -x32 - x81
    x83 = x37 + x79
    x84 = -x39 - x81
    x85 = -2*x57 - x78
    x86 = 2*x61 - x81
    x87 = x35*x82 + x42*x84 + x44*x86
    x88 = x35*x80 + x42*x83 + x44*x85
    out = np.zeros((6, 6))
    out[0, 0] = J_LA + x35*(x14*x19 + x33*x34) + x42*(x36*x38 + x40*x41) + x44*(x11**2*x43 + x27**2*x43) + x45
    out[0, 1] = x35*(x19*x49 + x33*x52) + x42*(x38*x53 + x40*x54) + x56
    out[0, 3] = x35*(x19*x60 + x33*x63) + x42*(x38*x64 + x40*x65) + x44*(-x15*x66 - x29*x67) + x45
    out[0, 4] = x68
    out[0, 5] = x69
    out[1, 0] = x35*(x14*x71 + x34*x73) + x42*(x36*x74 + x41*x75) + x56
    out[1, 1] = J_LS + x35*(x49*x71 + x52*x73) + x42*(x53*x74 + x54*x75) + x44*(x43*x47**2 + x43*x50**2) + x45
    out[1, 3] = x35*(x60*x71 + x63*x73) + x42*(x64*x74 + x65*x75) + x44*(-x66*x70 - x67*x72) + x55
    out[1, 4] = x76
    out[1, 5] = x77
    out[2, 2] = J_mLS
    out[3, 0] = x35*(x14*x80 + x34*x82) + x42*(x36*x83 + x41*x84) + x44*(-x12*x85 - x28*x86) + x45
    out[3, 1] = x35*(x49*x80 + x52*x82) + x42*(x53*x83 + x54*x84) + x44*(-x48*x85 - x51*x86) + x55
    out[3, 3] = J_Tor + x35*(x60*x80 + x63*x82) + x42*(x64*x83 + x65*x84) + x44*(x66*x85 + x67*x86) + x45
    out[3, 4] = x87
    out[3, 5] = x88
    out[4, 0] = x68
    out[4, 1] = x76
    out[4, 3] = x87
    out[4, 4] = x0
    out[5, 0] = x69
    out[5, 1] = x77
    out[5, 3] = x88
    out[5, 5] = x0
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
    x_cmd = qd[4]
    y_cmd = qd[5]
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
    x1 = 1/x0
    x2 = q_LA + q_Tor
    x3 = q_LS + x2
    x4 = math.cos(x3)
    x5 = c_Th*x4
    x6 = m_Th*x5
    x7 = d*x4
    x8 = -q_LS + x2
    x9 = c_Sh*math.cos(x8)
    x10 = x7 + x9
    x11 = m_Sh*x10 + x6
    x12 = x1*x11
    x13 = 2*x12
    x14 = -x7 + x9
    x15 = x1*(-m_Sh*x14 + x6)
    x16 = q_LSd*x15
    x17 = q_LAd*x13 + 2*x16
    x18 = -q_Tord*x13 - x17
    x19 = L_T*math.sin(q_Tor)
    x20 = math.sin(x3)
    x21 = c_Th*x20
    x22 = m_Th*x21
    x23 = d*x20
    x24 = c_Sh*math.sin(x8)
    x25 = x23 + x24
    x26 = m_Sh*x25 + x22
    x27 = x1*(-m_Tor*x19 + x26)
    x28 = -x19 - x27
    x29 = x1*x26
    x30 = -d*x20 + x24
    x31 = x1*(-m_Sh*x30 + x22)
    x32 = q_LSd*x31
    x33 = q_LAd*x29 + x32
    x34 = -q_Tord*x28 + x33
    x35 = -x34 + y_cmd
    x36 = 2*x29
    x37 = q_LAd*x36 + 2*x32
    x38 = -q_Tord*x36 - x37
    x39 = x1*(m_Sh*x14 - x6)
    x40 = -x10
    x41 = x1*(m_Sh*x40 - x6)
    x42 = L_T*math.cos(q_Tor)
    x43 = m_Tor*x42
    x44 = x1*(m_Sh*x40 + x43 - x6)
    x45 = -q_LAd*x41 - q_LSd*x39 + q_Tord*(x42 - x44) + x_cmd
    x46 = (1/2)*m_Tor
    x47 = -x12
    x48 = x47 + x5
    x49 = q_Tord*x48
    x50 = q_LAd*x48
    x51 = -x15 + x5
    x52 = q_LSd*x51
    x53 = 2*x50 + 2*x52
    x54 = 2*x49 + x53
    x55 = -x27
    x56 = q_Tord*(x21 + x55)
    x57 = -x29
    x58 = x21 + x57
    x59 = q_LAd*x58
    x60 = x21 - x31
    x61 = q_LSd*x60
    x62 = x59 + x61
    x63 = x56 + x62
    x64 = x63 + y_cmd
    x65 = q_Tord*x58
    x66 = 2*x59 + 2*x61
    x67 = 2*x65 + x66
    x68 = q_LAd*(-x41 - x5) + q_LSd*(-x39 - x5) + q_Tord*(-x44 - x5) + x_cmd
    x69 = (1/2)*m_Th
    x70 = x10 + x47
    x71 = q_Tord*x70
    x72 = q_LAd*x70
    x73 = -x14 - x15
    x74 = q_LSd*x73
    x75 = 2*x72 + 2*x74
    x76 = 2*x71 + x75
    x77 = q_Tord*(x25 + x55)
    x78 = x25 + x57
    x79 = q_LAd*x78
    x80 = -x30 - x31
    x81 = q_LSd*x80
    x82 = x79 + x81
    x83 = x77 + x82
    x84 = x83 + y_cmd
    x85 = q_Tord*x78
    x86 = 2*x79 + 2*x81
    x87 = 2*x85 + x86
    x88 = q_LAd*(-x10 - x41) + q_LSd*(-x39 - x7 + x9) + q_Tord*(-x10 - x44) + x_cmd
    x89 = (1/2)*m_Sh
    x90 = q_LAd*x12 + x16
    x91 = -q_Tord*x12 - x90
    x92 = -q_Tord*x29 - x33
    x93 = 2*x41
    x94 = x13*x35
    x95 = x36*x45
    x96 = x94 + x95
    x97 = 2*x5
    x98 = -x93 - x97
    x99 = x62 + x65
    x100 = 2*x21
    x101 = -x36
    x102 = x100 + x101
    x103 = x50 + x52
    x104 = x103 + x49
    x105 = -x13
    x106 = x102*x68 + x64*(x105 + x97)
    x107 = 2*x24
    x108 = x107 + 2*x23
    x109 = x101 + x108
    x110 = x72 + x74
    x111 = x110 + x71
    x112 = 2*x9
    x113 = 2*x7
    x114 = x112 + x113
    x115 = -x114 - x93
    x116 = x82 + x85
    x117 = x109*x88 + x84*(x105 + x114)
    x118 = -q_LAd*x15 - q_LSd*x12 - q_Tord*x15
    x119 = -q_LAd*x31 - q_LSd*x29 - q_Tord*x31
    x120 = 2*x15
    x121 = x120*x35
    x122 = 2*x31
    x123 = x122*x45
    x124 = x121 + x123
    x125 = q_LSd*x58
    x126 = q_LAd*x60
    x127 = q_Tord*x60
    x128 = x125 + x126 + x127
    x129 = q_LSd*x48
    x130 = q_LAd*x51
    x131 = q_Tord*x51
    x132 = x129 + x130 + x131
    x133 = x100 - x122
    x134 = x133*x68 + x64*(-x120 + x97)
    x135 = q_LSd*x70
    x136 = q_LAd*x73
    x137 = q_Tord*x73
    x138 = x135 + x136 + x137
    x139 = q_LSd*x78
    x140 = q_LAd*x80
    x141 = q_Tord*x80
    x142 = x139 + x140 + x141
    x143 = 2*d*x20 - x107 - x122
    x144 = x143*x88 + x84*(-x112 + x113 - x120)
    x145 = x1*(x11 - x43)
    x146 = -x145 - x42
    x147 = q_Tord*x146 - x90
    x148 = -x34
    x149 = -x145
    x150 = q_Tord*(x149 + x5)
    x151 = x103 + x150
    x152 = q_Tord*(x10 + x149)
    x153 = x110 + x152
    x154 = k_T*(mu1*q_LS - mu2*q_mLS)
    x155 = -q_LAd*x120 - q_LSd*x13 - q_Tord*x120
    x156 = -q_LAd*x122 - q_LSd*x36 - q_Tord*x122
    x157 = 2*x129 + 2*x130 + 2*x131
    x158 = 2*x125 + 2*x126 + 2*x127
    x159 = 2*x135 + 2*x136 + 2*x137
    x160 = 2*x139 + 2*x140 + 2*x141
    x161 = 2*x39
    x162 = -x161 - x97
    x163 = x112 - x113 - x161
    x164 = 2*q_Tord*x146 - x17
    x165 = 2*q_Tord*x28 - x37
    x166 = 2*x150 + x53
    x167 = 2*x56 + x66
    x168 = 2*x152 + x75
    x169 = 2*x77 + x86
    x170 = 2*x27
    x171 = -x170 - 2*x19
    x172 = 2*x42
    x173 = 2*x44
    x174 = x172 - x173
    x175 = -x173 - x97
    x176 = -x170
    x177 = x100 + x176
    x178 = x108 + x176
    x179 = -x114 - x173
    x180 = 2*x145
    x181 = -x180
    out = np.zeros(6)
    out[0] = q_LAd*(x46*(-x36*x91 - x92*x93 - x96) + x69*(x102*x104 + x106 + x98*x99) + x89*(x109*x111 + x115*x116 + x117)) + q_LSd*(x46*(-x118*x36 - x119*x93 - x124) + x69*(x102*x132 + x128*x98 + x134) + x89*(x109*x138 + x115*x142 + x144)) + q_Tord*(x46*(-x147*x36 - x148*x93 - x96) + x69*(x102*x151 + x106 + x63*x98) + x89*(x109*x153 + x115*x83 + x117)) - x46*(x18*x35 + x38*x45) - x69*(x54*x64 + x67*x68) - x89*(x76*x84 + x87*x88)
    out[1] = mu1*x154 + q_LAd*(x46*(-x122*x91 - x124 - x161*x92) + x69*(x104*x133 + x134 + x162*x99) + x89*(x111*x143 + x116*x163 + x144)) + q_LSd*(x46*(-x118*x122 - x119*x161 - x96) + x69*(x106 + x128*x162 + x132*x133) + x89*(x117 + x138*x143 + x142*x163)) + q_Tord*(x46*(-x122*x147 - x124 - x148*x161) + x69*(x133*x151 + x134 + x162*x63) + x89*(x143*x153 + x144 + x163*x83)) - x46*(x155*x35 + x156*x45) - x69*(x157*x64 + x158*x68) - x89*(x159*x84 + x160*x88)
    out[2] = -mu2*x154
    out[3] = q_LAd*(x46*(x171*x91 + x174*x92 - x94 - x95) + x69*(x104*x177 + x106 + x175*x99) + x89*(x111*x178 + x116*x179 + x117)) + q_LSd*(x46*(x118*x171 + x119*x174 - x121 - x123) + x69*(x128*x175 + x132*x177 + x134) + x89*(x138*x178 + x142*x179 + x144)) + q_Tord*(x46*(x147*x171 + x148*x174 + x171*x45 + x35*(-x172 - x180)) + x69*(x151*x177 + x175*x63 + x177*x68 + x64*(x181 + x97)) + x89*(x153*x178 + x178*x88 + x179*x83 + x84*(x114 + x181))) - x46*(x164*x35 + x165*x45) - x69*(x166*x64 + x167*x68) - x89*(x168*x84 + x169*x88)
    out[4] = q_LAd*(x38*x46 + x67*x69 + x87*x89) + q_LSd*(x156*x46 + x158*x69 + x160*x89) + q_Tord*(x165*x46 + x167*x69 + x169*x89)
    out[5] = g*x0 + q_LAd*(x18*x46 + x54*x69 + x76*x89) + q_LSd*(x155*x46 + x157*x69 + x159*x89) + q_Tord*(x164*x46 + x166*x69 + x168*x89)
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
    x2 = q_LA + q_Tor
    x3 = q_LS + x2
    x4 = math.sin(x3)
    x5 = c_Th*x4
    x6 = m_Th*x5
    x7 = -q_LS + x2
    x8 = c_Sh*math.sin(x7)
    x9 = d*x4 + x8
    x10 = m_Sh*x9 + x6
    x11 = x1*x10
    x12 = -d*x4 + x8
    x13 = x1*(-m_Sh*x12 + x6)
    x14 = L_T*math.sin(q_Tor)
    x15 = x1*(-m_Tor*x14 + x10)
    x16 = math.cos(x3)
    x17 = c_Th*x16
    x18 = m_Th*x17
    x19 = d*x16
    x20 = c_Sh*math.cos(x7)
    x21 = x1*(m_Sh*(-x19 + x20) - x18)
    x22 = x19 + x20
    x23 = -x22
    x24 = x1*(m_Sh*x23 - x18)
    x25 = L_T*math.cos(q_Tor)
    x26 = x1*(m_Sh*x23 + m_Tor*x25 - x18)
    x27 = -x11
    x28 = -x15
    return (1/2)*J_LA*q_LAd**2 + (1/2)*J_LS*q_LSd**2 + (1/2)*J_Sh*(-q_LSd + x0)**2 + (1/2)*J_Th*(q_LSd + x0)**2 + (1/2)*J_Tor*q_Tord**2 + (1/2)*J_mLS*q_mLSd**2 + (1/2)*m_Sh*((q_LAd*(-x22 - x24) + q_LSd*(-x19 + x20 - x21) + q_Tord*(-x22 - x26) + x_cmd)**2 + (q_LAd*(x27 + x9) + q_LSd*(-x12 - x13) + q_Tord*(x28 + x9) + y_cmd)**2) + (1/2)*m_Th*((q_LAd*(-x17 - x24) + q_LSd*(-x17 - x21) + q_Tord*(-x17 - x26) + x_cmd)**2 + (q_LAd*(x27 + x5) + q_LSd*(-x13 + x5) + q_Tord*(x28 + x5) + y_cmd)**2) + (1/2)*m_Tor*((-q_LAd*x11 - q_LSd*x13 + q_Tord*(-x14 - x15) + y_cmd)**2 + (-q_LAd*x24 - q_LSd*x21 + q_Tord*(x25 - x26) + x_cmd)**2)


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
    x0 = q_LA + q_Tor
    x1 = q_LS + x0
    x2 = math.sin(x1)
    x3 = d*x2
    x4 = -q_LS + x0
    x5 = math.sin(x4)
    x6 = 1/(m_Sh + m_Th + m_Tor)
    x7 = L_T*m_Tor
    x8 = c_Th*m_Th
    x9 = math.cos(x1)
    x10 = d*x9
    x11 = math.cos(x4)
    out = np.zeros(2)
    out[0] = -d*x5 - x3 - x6*(m_Sh*(-c_Sh*x5 - x3) - x2*x8 + x7*math.sin(q_Tor)) + x_cm
    out[1] = -d*x11 - x10 - x6*(m_Sh*(-c_Sh*x11 - x10) + x7*math.cos(q_Tor) - x8*x9) + y_cm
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
    x1 = q_LA + q_Tor
    x2 = q_LS + x1
    x3 = math.cos(x2)
    x4 = c_Th*m_Th
    x5 = x3*x4
    x6 = d*x3
    x7 = -q_LS + x1
    x8 = math.cos(x7)
    x9 = c_Sh*x8
    x10 = -x6 - x9
    x11 = d*x8
    x12 = x11 + x6
    x13 = L_T*m_Tor
    x14 = math.sin(x2)
    x15 = x14*x4
    x16 = d*x14
    x17 = math.sin(x7)
    x18 = c_Sh*x17
    x19 = m_Sh*(x16 + x18) + x15
    x20 = d*x17
    x21 = x16 + x20
    x22 = -d*x14
    out = np.zeros((2, 6))
    out[0, 0] = -x0*(m_Sh*x10 - x5) - x12
    out[0, 1] = -x0*(m_Sh*(-x6 + x9) - x5) + x11 - x6
    out[0, 3] = -x0*(m_Sh*x10 + x13*math.cos(q_Tor) - x5) - x12
    out[0, 4] = 1
    out[1, 0] = -x0*x19 + x21
    out[1, 1] = -x0*(m_Sh*(-x18 - x22) + x15) - x20 - x22
    out[1, 3] = -x0*(-x13*math.sin(q_Tor) + x19) + x21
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
    x1 = q_LA + q_Tor
    x2 = q_LS + x1
    x3 = math.sin(x2)
    x4 = c_Th*m_Th
    x5 = x3*x4
    x6 = d*x3
    x7 = -q_LS + x1
    x8 = math.sin(x7)
    x9 = c_Sh*x8
    x10 = m_Sh*(x6 + x9) + x5
    x11 = d*x8
    x12 = x11 + x6
    x13 = -x0*x10 + x12
    x14 = -d*x3
    x15 = -x0*(m_Sh*(-x14 - x9) + x5) - x11 - x14
    x16 = q_LAd*x13 + q_LSd*x15
    x17 = L_T*m_Tor
    x18 = math.cos(x2)
    x19 = x18*x4
    x20 = d*x18
    x21 = math.cos(x7)
    x22 = c_Sh*x21
    x23 = m_Sh*(x20 + x22) + x19
    x24 = d*x21
    x25 = x20 + x24
    x26 = -x0*x23 + x25
    x27 = -d*x18
    x28 = -x0*(m_Sh*(-x22 - x27) + x19) - x24 - x27
    x29 = q_LAd*x26 + q_LSd*x28
    out = np.zeros(2)
    out[0] = q_LAd*(q_Tord*x13 + x16) + q_LSd*(q_LAd*x15 + q_LSd*x13 + q_Tord*x15) + q_Tord*(q_Tord*(-x0*(x10 - x17*math.sin(q_Tor)) + x12) + x16)
    out[1] = q_LAd*(q_Tord*x26 + x29) + q_LSd*(q_LAd*x28 + q_LSd*x26 + q_Tord*x28) + q_Tord*(q_Tord*(-x0*(-x17*math.cos(q_Tor) + x23) + x25) + x29)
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
    x0 = q_LA + q_Tor
    x1 = q_LS + x0
    x2 = math.cos(x1)
    x3 = d*x2
    x4 = -q_LS + x0
    x5 = math.cos(x4)
    x6 = d*x5
    x7 = 1/(m_Sh + m_Th + m_Tor)
    x8 = c_Th*m_Th
    x9 = x2*x8
    x10 = c_Sh*x5
    x11 = -x10 - x3
    x12 = x3 + x6
    x13 = L_T*m_Tor
    x14 = math.sin(x1)
    x15 = x14*x8
    x16 = d*x14
    x17 = math.sin(x4)
    x18 = c_Sh*x17
    x19 = m_Sh*(x16 + x18) + x15
    x20 = d*x17
    x21 = x16 + x20
    x22 = -d*x14
    return (q_LAd*(-x12 - x7*(m_Sh*x11 - x9)) + q_LSd*(-x3 + x6 - x7*(m_Sh*(x10 - x3) - x9)) + q_Tord*(-x12 - x7*(m_Sh*x11 + x13*math.cos(q_Tor) - x9)) + x_cmd, q_LAd*(-x19*x7 + x21) + q_LSd*(-x20 - x22 - x7*(m_Sh*(-x18 - x22) + x15)) + q_Tord*(x21 - x7*(-x13*math.sin(q_Tor) + x19)) + y_cmd,)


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
    x0 = q_LA + q_Tor
    x1 = q_LS + x0
    x2 = math.cos(x1)
    x3 = d*x2
    x4 = -q_LS + x0
    x5 = math.cos(x4)
    x6 = d*x5
    x7 = 1/(m_Sh + m_Th + m_Tor)
    x8 = c_Th*m_Th
    x9 = x2*x8
    x10 = -x3
    x11 = c_Sh*x5
    x12 = x10 + x11
    x13 = x11 + x3
    x14 = -x13
    x15 = x3 + x6
    x16 = L_T*m_Tor
    x17 = x16*math.cos(q_Tor)
    x18 = math.sin(x1)
    x19 = x18*x8
    x20 = d*x18
    x21 = math.sin(x4)
    x22 = c_Sh*x21
    x23 = m_Sh*(x20 + x22) + x19
    x24 = d*x21
    x25 = x20 + x24
    x26 = -x23*x7 + x25
    x27 = -d*x18
    x28 = -x24 - x27 - x7*(m_Sh*(-x22 - x27) + x19)
    x29 = q_LAd*x26 + q_LSd*x28
    x30 = x25 - x7*(-x16*math.sin(q_Tor) + x23)
    x31 = m_Sh*x13 + x9
    x32 = x15 - x31*x7
    x33 = -x10 - x6 - x7*(-m_Sh*x12 + x9)
    x34 = q_LAd*x32 + q_LSd*x33
    return (q_LAd*(q_Tord*x26 + x29) + q_LAdd*(-x15 - x7*(m_Sh*x14 - x9)) + q_LSd*(q_LAd*x28 + q_LSd*x26 + q_Tord*x28) + q_LSdd*(-x3 + x6 - x7*(m_Sh*x12 - x9)) + q_Tord*(q_Tord*x30 + x29) + q_Tordd*(-x15 - x7*(m_Sh*x14 + x17 - x9)) + x_cmdd, q_LAd*(q_Tord*x32 + x34) + q_LAdd*x26 + q_LSd*(q_LAd*x33 + q_LSd*x32 + q_Tord*x33) + q_LSdd*x28 + q_Tord*(q_Tord*(x15 - x7*(-x17 + x31)) + x34) + q_Tordd*x30 + y_cmdd,)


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
    x1 = L_T*m_Tor
    x2 = q_LA + q_Tor
    x3 = q_LS + x2
    x4 = math.sin(x3)
    x5 = c_Th*m_Th
    x6 = -q_LS + x2
    x7 = math.cos(x3)
    out = np.zeros(2)
    out[0] = -x0*(m_Sh*(-c_Sh*math.sin(x6) - d*x4) + x1*math.sin(q_Tor) - x4*x5) + x_cm
    out[1] = -x0*(m_Sh*(-c_Sh*math.cos(x6) - d*x7) + x1*math.cos(q_Tor) - x5*x7) + y_cm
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
    x1 = q_LA + q_Tor
    x2 = q_LS + x1
    x3 = math.cos(x2)
    x4 = c_Th*m_Th
    x5 = x3*x4
    x6 = d*x3
    x7 = -q_LS + x1
    x8 = c_Sh*math.cos(x7)
    x9 = -x6 - x8
    x10 = L_T*m_Tor
    x11 = math.sin(x2)
    x12 = x11*x4
    x13 = c_Sh*math.sin(x7)
    x14 = m_Sh*(d*x11 + x13) + x12
    out = np.zeros((2, 6))
    out[0, 0] = -x0*(m_Sh*x9 - x5)
    out[0, 1] = -x0*(m_Sh*(-x6 + x8) - x5)
    out[0, 3] = -x0*(m_Sh*x9 + x10*math.cos(q_Tor) - x5)
    out[0, 4] = 1
    out[1, 0] = -x0*x14
    out[1, 1] = -x0*(m_Sh*(d*x11 - x13) + x12)
    out[1, 3] = -x0*(-x10*math.sin(q_Tor) + x14)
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
    x1 = q_LA + q_Tor
    x2 = q_LS + x1
    x3 = math.sin(x2)
    x4 = c_Th*m_Th
    x5 = x3*x4
    x6 = -q_LS + x1
    x7 = c_Sh*math.sin(x6)
    x8 = m_Sh*(d*x3 + x7) + x5
    x9 = x0*x8
    x10 = x0*(m_Sh*(d*x3 - x7) + x5)
    x11 = q_LAd*x9 + q_LSd*x10
    x12 = L_T*m_Tor
    x13 = q_Tord*x0
    x14 = math.cos(x2)
    x15 = x14*x4
    x16 = c_Sh*math.cos(x6)
    x17 = m_Sh*(d*x14 + x16) + x15
    x18 = q_LAd*x0
    x19 = m_Sh*(d*x14 - x16) + x15
    x20 = q_LSd*x0
    x21 = x17*x18 + x19*x20
    out = np.zeros(2)
    out[0] = q_LAd*(-q_Tord*x9 - x11) + q_LSd*(-q_LAd*x10 - q_LSd*x9 - q_Tord*x10) + q_Tord*(-x11 - x13*(-x12*math.sin(q_Tor) + x8))
    out[1] = q_LAd*(-x13*x17 - x21) + q_LSd*(-x13*x19 - x17*x20 - x18*x19) + q_Tord*(-x13*(-x12*math.cos(q_Tor) + x17) - x21)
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
    x0 = q_LA + q_Tor
    x1 = q_LS + x0
    x2 = math.cos(x1)
    x3 = c_Th*m_Th
    x4 = x2*x3
    x5 = d*x2
    x6 = -q_LS + x0
    x7 = c_Sh*math.cos(x6)
    x8 = 1/(m_Sh + m_Th + m_Tor)
    x9 = q_LSd*x8
    x10 = -x5 - x7
    x11 = q_LAd*x8
    x12 = L_T*m_Tor
    x13 = q_Tord*x8
    x14 = math.sin(x1)
    x15 = x14*x3
    x16 = c_Sh*math.sin(x6)
    x17 = m_Sh*(d*x14 + x16) + x15
    return (-x11*(m_Sh*x10 - x4) - x13*(m_Sh*x10 + x12*math.cos(q_Tor) - x4) - x9*(m_Sh*(-x5 + x7) - x4) + x_cmd, -x11*x17 - x13*(-x12*math.sin(q_Tor) + x17) - x9*(m_Sh*(d*x14 - x16) + x15) + y_cmd,)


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
    x1 = q_LA + q_Tor
    x2 = q_LS + x1
    x3 = math.cos(x2)
    x4 = c_Th*m_Th
    x5 = x3*x4
    x6 = d*x3
    x7 = -q_LS + x1
    x8 = c_Sh*math.cos(x7)
    x9 = -x6 + x8
    x10 = x6 + x8
    x11 = -x10
    x12 = L_T*m_Tor
    x13 = x12*math.cos(q_Tor)
    x14 = q_Tordd*x0
    x15 = math.sin(x2)
    x16 = x15*x4
    x17 = c_Sh*math.sin(x7)
    x18 = m_Sh*(d*x15 + x17) + x16
    x19 = x0*x18
    x20 = x0*(m_Sh*(d*x15 - x17) + x16)
    x21 = q_LAd*x19 + q_LSd*x20
    x22 = -x12*math.sin(q_Tor) + x18
    x23 = q_Tord*x0
    x24 = m_Sh*x10 + x5
    x25 = q_LAd*x0
    x26 = -m_Sh*x9 + x5
    x27 = q_LSd*x0
    x28 = x24*x25 + x26*x27
    return (q_LAd*(-q_Tord*x19 - x21) - q_LAdd*x0*(m_Sh*x11 - x5) + q_LSd*(-q_LAd*x20 - q_LSd*x19 - q_Tord*x20) - q_LSdd*x0*(m_Sh*x9 - x5) + q_Tord*(-x21 - x22*x23) - x14*(m_Sh*x11 + x13 - x5) + x_cmdd, q_LAd*(-x23*x24 - x28) - q_LAdd*x19 + q_LSd*(-x23*x26 - x24*x27 - x25*x26) - q_LSdd*x20 + q_Tord*(-x23*(-x13 + x24) - x28) - x14*x22 + y_cmdd,)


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
    x0 = q_LA + q_Tor
    x1 = q_LS + x0
    x2 = math.sin(x1)
    x3 = d*x2
    x4 = 1/(m_Sh + m_Th + m_Tor)
    x5 = L_T*m_Tor
    x6 = c_Th*m_Th
    x7 = -q_LS + x0
    x8 = math.cos(x1)
    x9 = d*x8
    out = np.zeros(2)
    out[0] = -x3 - x4*(m_Sh*(-c_Sh*math.sin(x7) - x3) - x2*x6 + x5*math.sin(q_Tor)) + x_cm
    out[1] = -x4*(m_Sh*(-c_Sh*math.cos(x7) - x9) + x5*math.cos(q_Tor) - x6*x8) - x9 + y_cm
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
    x0 = q_LA + q_Tor
    x1 = q_LS + x0
    x2 = math.cos(x1)
    x3 = d*x2
    x4 = 1/(m_Sh + m_Th + m_Tor)
    x5 = c_Th*m_Th
    x6 = x2*x5
    x7 = -q_LS + x0
    x8 = c_Sh*math.cos(x7)
    x9 = -x3 - x8
    x10 = L_T*m_Tor
    x11 = math.sin(x1)
    x12 = d*x11
    x13 = x11*x5
    x14 = c_Sh*math.sin(x7)
    x15 = m_Sh*(x12 + x14) + x13
    out = np.zeros((2, 6))
    out[0, 0] = -x3 - x4*(m_Sh*x9 - x6)
    out[0, 1] = -x3 - x4*(m_Sh*(-x3 + x8) - x6)
    out[0, 3] = -x3 - x4*(m_Sh*x9 + x10*math.cos(q_Tor) - x6)
    out[0, 4] = 1
    out[1, 0] = x12 - x15*x4
    out[1, 1] = x12 - x4*(m_Sh*(d*x11 - x14) + x13)
    out[1, 3] = x12 - x4*(-x10*math.sin(q_Tor) + x15)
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
    x0 = q_LA + q_Tor
    x1 = q_LS + x0
    x2 = math.sin(x1)
    x3 = d*x2
    x4 = 1/(m_Sh + m_Th + m_Tor)
    x5 = c_Th*m_Th
    x6 = x2*x5
    x7 = -q_LS + x0
    x8 = c_Sh*math.sin(x7)
    x9 = m_Sh*(x3 + x8) + x6
    x10 = x3 - x4*x9
    x11 = x3 - x4*(m_Sh*(d*x2 - x8) + x6)
    x12 = q_LAd*x10 + q_LSd*x11
    x13 = L_T*m_Tor
    x14 = math.cos(x1)
    x15 = d*x14
    x16 = x14*x5
    x17 = c_Sh*math.cos(x7)
    x18 = m_Sh*(x15 + x17) + x16
    x19 = x15 - x18*x4
    x20 = x15 - x4*(m_Sh*(d*x14 - x17) + x16)
    x21 = q_LAd*x19 + q_LSd*x20
    out = np.zeros(2)
    out[0] = q_LAd*(q_Tord*x10 + x12) + q_LSd*(q_LAd*x11 + q_LSd*x10 + q_Tord*x11) + q_Tord*(q_Tord*(x3 - x4*(-x13*math.sin(q_Tor) + x9)) + x12)
    out[1] = q_LAd*(q_Tord*x19 + x21) + q_LSd*(q_LAd*x20 + q_LSd*x19 + q_Tord*x20) + q_Tord*(q_Tord*(x15 - x4*(-x13*math.cos(q_Tor) + x18)) + x21)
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
    x0 = q_LA + q_Tor
    x1 = q_LS + x0
    x2 = math.cos(x1)
    x3 = d*x2
    x4 = 1/(m_Sh + m_Th + m_Tor)
    x5 = c_Th*m_Th
    x6 = x2*x5
    x7 = -q_LS + x0
    x8 = c_Sh*math.cos(x7)
    x9 = -x3 - x8
    x10 = L_T*m_Tor
    x11 = math.sin(x1)
    x12 = d*x11
    x13 = x11*x5
    x14 = c_Sh*math.sin(x7)
    x15 = m_Sh*(x12 + x14) + x13
    return (q_LAd*(-x3 - x4*(m_Sh*x9 - x6)) + q_LSd*(-x3 - x4*(m_Sh*(-x3 + x8) - x6)) + q_Tord*(-x3 - x4*(m_Sh*x9 + x10*math.cos(q_Tor) - x6)) + x_cmd, q_LAd*(x12 - x15*x4) + q_LSd*(x12 - x4*(m_Sh*(d*x11 - x14) + x13)) + q_Tord*(x12 - x4*(-x10*math.sin(q_Tor) + x15)) + y_cmd,)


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
    x0 = q_LA + q_Tor
    x1 = q_LS + x0
    x2 = math.cos(x1)
    x3 = d*x2
    x4 = 1/(m_Sh + m_Th + m_Tor)
    x5 = c_Th*m_Th
    x6 = x2*x5
    x7 = -q_LS + x0
    x8 = c_Sh*math.cos(x7)
    x9 = -x3 + x8
    x10 = x3 + x8
    x11 = -x10
    x12 = L_T*m_Tor
    x13 = x12*math.cos(q_Tor)
    x14 = math.sin(x1)
    x15 = d*x14
    x16 = x14*x5
    x17 = c_Sh*math.sin(x7)
    x18 = m_Sh*(x15 + x17) + x16
    x19 = x15 - x18*x4
    x20 = x15 - x4*(m_Sh*(d*x14 - x17) + x16)
    x21 = q_LAd*x19 + q_LSd*x20
    x22 = x15 - x4*(-x12*math.sin(q_Tor) + x18)
    x23 = m_Sh*x10 + x6
    x24 = -x23*x4 + x3
    x25 = x3 - x4*(-m_Sh*x9 + x6)
    x26 = q_LAd*x24 + q_LSd*x25
    return (q_LAd*(q_Tord*x19 + x21) + q_LAdd*(-x3 - x4*(m_Sh*x11 - x6)) + q_LSd*(q_LAd*x20 + q_LSd*x19 + q_Tord*x20) + q_LSdd*(-x3 - x4*(m_Sh*x9 - x6)) + q_Tord*(q_Tord*x22 + x21) + q_Tordd*(-x3 - x4*(m_Sh*x11 + x13 - x6)) + x_cmdd, q_LAd*(q_Tord*x24 + x26) + q_LAdd*x19 + q_LSd*(q_LAd*x25 + q_LSd*x24 + q_Tord*x25) + q_LSdd*x20 + q_Tord*(q_Tord*(x3 - x4*(-x13 + x23)) + x26) + q_Tordd*x22 + y_cmdd,)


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
    x0 = L_T*math.sin(q_Tor)
    x1 = 1/(m_Sh + m_Th + m_Tor)
    x2 = q_LA + q_Tor
    x3 = q_LS + x2
    x4 = math.sin(x3)
    x5 = c_Th*m_Th
    x6 = -q_LS + x2
    x7 = L_T*math.cos(q_Tor)
    x8 = math.cos(x3)
    out = np.zeros(2)
    out[0] = x0 - x1*(m_Sh*(-c_Sh*math.sin(x6) - d*x4) + m_Tor*x0 - x4*x5) + x_cm
    out[1] = -x1*(m_Sh*(-c_Sh*math.cos(x6) - d*x8) + m_Tor*x7 - x5*x8) + x7 + y_cm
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
    x1 = q_LA + q_Tor
    x2 = q_LS + x1
    x3 = math.cos(x2)
    x4 = c_Th*m_Th
    x5 = x3*x4
    x6 = d*x3
    x7 = -q_LS + x1
    x8 = c_Sh*math.cos(x7)
    x9 = -x6 - x8
    x10 = L_T*math.cos(q_Tor)
    x11 = math.sin(x2)
    x12 = x11*x4
    x13 = c_Sh*math.sin(x7)
    x14 = m_Sh*(d*x11 + x13) + x12
    x15 = L_T*math.sin(q_Tor)
    out = np.zeros((2, 6))
    out[0, 0] = -x0*(m_Sh*x9 - x5)
    out[0, 1] = -x0*(m_Sh*(-x6 + x8) - x5)
    out[0, 3] = -x0*(m_Sh*x9 + m_Tor*x10 - x5) + x10
    out[0, 4] = 1
    out[1, 0] = -x0*x14
    out[1, 1] = -x0*(m_Sh*(d*x11 - x13) + x12)
    out[1, 3] = -x0*(-m_Tor*x15 + x14) - x15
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
    x1 = q_LA + q_Tor
    x2 = q_LS + x1
    x3 = math.sin(x2)
    x4 = c_Th*m_Th
    x5 = x3*x4
    x6 = -q_LS + x1
    x7 = c_Sh*math.sin(x6)
    x8 = m_Sh*(d*x3 + x7) + x5
    x9 = x0*x8
    x10 = x0*(m_Sh*(d*x3 - x7) + x5)
    x11 = q_LAd*x9 + q_LSd*x10
    x12 = L_T*math.sin(q_Tor)
    x13 = math.cos(x2)
    x14 = x13*x4
    x15 = c_Sh*math.cos(x6)
    x16 = m_Sh*(d*x13 + x15) + x14
    x17 = x0*x16
    x18 = x0*(m_Sh*(d*x13 - x15) + x14)
    x19 = q_LAd*x17 + q_LSd*x18
    x20 = L_T*math.cos(q_Tor)
    out = np.zeros(2)
    out[0] = q_LAd*(-q_Tord*x9 - x11) + q_LSd*(-q_LAd*x10 - q_LSd*x9 - q_Tord*x10) + q_Tord*(q_Tord*(-x0*(-m_Tor*x12 + x8) - x12) - x11)
    out[1] = q_LAd*(-q_Tord*x17 - x19) + q_LSd*(-q_LAd*x18 - q_LSd*x17 - q_Tord*x18) + q_Tord*(q_Tord*(-x0*(-m_Tor*x20 + x16) - x20) - x19)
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
    x0 = q_LA + q_Tor
    x1 = q_LS + x0
    x2 = math.cos(x1)
    x3 = c_Th*m_Th
    x4 = x2*x3
    x5 = d*x2
    x6 = -q_LS + x0
    x7 = c_Sh*math.cos(x6)
    x8 = 1/(m_Sh + m_Th + m_Tor)
    x9 = q_LSd*x8
    x10 = -x5 - x7
    x11 = q_LAd*x8
    x12 = L_T*math.cos(q_Tor)
    x13 = math.sin(x1)
    x14 = x13*x3
    x15 = c_Sh*math.sin(x6)
    x16 = m_Sh*(d*x13 + x15) + x14
    x17 = L_T*math.sin(q_Tor)
    return (q_Tord*(x12 - x8*(m_Sh*x10 + m_Tor*x12 - x4)) - x11*(m_Sh*x10 - x4) - x9*(m_Sh*(-x5 + x7) - x4) + x_cmd, q_Tord*(-x17 - x8*(-m_Tor*x17 + x16)) - x11*x16 - x9*(m_Sh*(d*x13 - x15) + x14) + y_cmd,)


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
    x1 = q_LA + q_Tor
    x2 = q_LS + x1
    x3 = math.cos(x2)
    x4 = c_Th*m_Th
    x5 = x3*x4
    x6 = d*x3
    x7 = -q_LS + x1
    x8 = c_Sh*math.cos(x7)
    x9 = -x6 + x8
    x10 = x6 + x8
    x11 = -x10
    x12 = L_T*math.cos(q_Tor)
    x13 = m_Tor*x12
    x14 = math.sin(x2)
    x15 = x14*x4
    x16 = c_Sh*math.sin(x7)
    x17 = m_Sh*(d*x14 + x16) + x15
    x18 = x0*x17
    x19 = x0*(m_Sh*(d*x14 - x16) + x15)
    x20 = q_LAd*x18 + q_LSd*x19
    x21 = L_T*math.sin(q_Tor)
    x22 = -x0*(-m_Tor*x21 + x17) - x21
    x23 = m_Sh*x10 + x5
    x24 = x0*x23
    x25 = x0*(-m_Sh*x9 + x5)
    x26 = q_LAd*x24 + q_LSd*x25
    return (q_LAd*(-q_Tord*x18 - x20) - q_LAdd*x0*(m_Sh*x11 - x5) + q_LSd*(-q_LAd*x19 - q_LSd*x18 - q_Tord*x19) - q_LSdd*x0*(m_Sh*x9 - x5) + q_Tord*(q_Tord*x22 - x20) + q_Tordd*(-x0*(m_Sh*x11 + x13 - x5) + x12) + x_cmdd, q_LAd*(-q_Tord*x24 - x26) - q_LAdd*x18 + q_LSd*(-q_LAd*x25 - q_LSd*x24 - q_Tord*x25) - q_LSdd*x19 + q_Tord*(q_Tord*(-x0*(-x13 + x23) - x12) - x26) + q_Tordd*x22 + y_cmdd,)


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
    x0 = q_LA + q_Tor
    x1 = q_LS + x0
    x2 = math.sin(x1)
    x3 = c_Th*m_Th
    x4 = x2*x3
    x5 = -q_LS + x0
    x6 = c_Sh*math.sin(x5)
    x7 = m_Sh*(d*x2 + x6) + x4
    x8 = 1/(m_Sh + m_Th + m_Tor)
    x9 = q_LAd*x8
    x10 = q_LSd*x8
    x11 = L_T*math.sin(q_Tor)
    x12 = math.cos(x1)
    x13 = x12*x3
    x14 = d*x12
    x15 = c_Sh*math.cos(x5)
    x16 = -x14 - x15
    x17 = L_T*math.cos(q_Tor)
    return (1/2)*J_Tor*q_Tord**2 + (1/2)*m_Tor*((q_Tord*(-x11 - x8*(-m_Tor*x11 + x7)) - x10*(m_Sh*(d*x2 - x6) + x4) - x7*x9 + y_cmd)**2 + (q_Tord*(x17 - x8*(m_Sh*x16 + m_Tor*x17 - x13)) - x10*(m_Sh*(-x14 + x15) - x13) - x9*(m_Sh*x16 - x13) + x_cmd)**2)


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
    x1 = q_LA + q_Tor
    x2 = q_LS + x1
    x3 = math.sin(x2)
    x4 = c_Th*x3
    x5 = 1/(m_Sh + m_Th + m_Tor)
    x6 = m_Th*x4
    x7 = -q_LS + x1
    x8 = c_Sh*math.sin(x7)
    x9 = d*x3 + x8
    x10 = m_Sh*x9 + x6
    x11 = -x10*x5
    x12 = -d*x3 + x8
    x13 = x5*(-m_Sh*x12 + x6)
    x14 = L_T*m_Tor
    x15 = -x5*(x10 - x14*math.sin(q_Tor))
    x16 = math.cos(x2)
    x17 = c_Th*x16
    x18 = m_Th*x17
    x19 = d*x16
    x20 = c_Sh*math.cos(x7)
    x21 = x5*(m_Sh*(-x19 + x20) - x18)
    x22 = x19 + x20
    x23 = -x22
    x24 = x5*(m_Sh*x23 - x18)
    x25 = x5*(m_Sh*x23 + x14*math.cos(q_Tor) - x18)
    return (1/2)*J_Sh*(-q_LSd + x0)**2 + (1/2)*J_Th*(q_LSd + x0)**2 + (1/2)*m_Sh*((q_LAd*(x11 + x9) + q_LSd*(-x12 - x13) + q_Tord*(x15 + x9) + y_cmd)**2 + (q_LAd*(-x22 - x24) + q_LSd*(-x19 + x20 - x21) + q_Tord*(-x22 - x25) + x_cmd)**2) + (1/2)*m_Th*((q_LAd*(x11 + x4) + q_LSd*(-x13 + x4) + q_Tord*(x15 + x4) + y_cmd)**2 + (q_LAd*(-x17 - x24) + q_LSd*(-x17 - x21) + q_Tord*(-x17 - x25) + x_cmd)**2)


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
    x0 = m_Sh + m_Th + m_Tor
    x1 = 1/x0
    x2 = q_LA + q_Tor
    x3 = q_LS + x2
    x4 = math.sin(x3)
    x5 = c_Th*x4
    x6 = m_Th*x5
    x7 = d*x4
    x8 = -q_LS + x2
    x9 = c_Sh*math.sin(x8)
    x10 = x7 + x9
    x11 = m_Sh*x10 + x6
    x12 = x1*x11
    x13 = -x12
    x14 = x10 + x13
    x15 = 2*x12
    x16 = -x15
    x17 = 2*x9
    x18 = x17 + 2*x7
    x19 = x16 + x18
    x20 = math.cos(x3)
    x21 = c_Th*x20
    x22 = m_Th*x21
    x23 = d*x20
    x24 = c_Sh*math.cos(x8)
    x25 = x23 + x24
    x26 = -x25
    x27 = m_Sh*x26 - x22
    x28 = x1*x27
    x29 = 2*x28
    x30 = 2*x24
    x31 = 2*x23
    x32 = x30 + x31
    x33 = -x29 - x32
    x34 = -x25 - x28
    x35 = (1/2)*m_Sh
    x36 = x13 + x5
    x37 = 2*x5
    x38 = x16 + x37
    x39 = 2*x21
    x40 = -x29 - x39
    x41 = -x21 - x28
    x42 = (1/2)*m_Th
    x43 = 2/x0**2
    x44 = (1/2)*m_Tor
    x45 = J_Sh + J_Th
    x46 = -d*x4 + x9
    x47 = -m_Sh*x46 + x6
    x48 = x1*x47
    x49 = 2*x48
    x50 = 2*d*x4 - x17 - x49
    x51 = -x23 + x24
    x52 = m_Sh*x51 - x22
    x53 = x1*x52
    x54 = 2*x53
    x55 = x30 - x31 - x54
    x56 = x37 - x49
    x57 = -x39 - x54
    x58 = -J_Sh + J_Th
    x59 = -x46 - x48
    x60 = -x23 + x24 - x53
    x61 = -x48 + x5
    x62 = -x21 - x53
    x63 = L_T*math.sin(q_Tor)
    x64 = x1*(-m_Tor*x63 + x11)
    x65 = 2*x64
    x66 = -x65
    x67 = x18 + x66
    x68 = L_T*math.cos(q_Tor)
    x69 = m_Tor*x68
    x70 = x1*(m_Sh*x26 - x22 + x69)
    x71 = 2*x70
    x72 = -x32 - x71
    x73 = x37 + x66
    x74 = -x39 - x71
    x75 = -2*x63 - x65
    x76 = 2*x68
    x77 = -x71 + x76
    x78 = -x64
    x79 = x10 + x78
    x80 = -x25 - x70
    x81 = x5 + x78
    x82 = -x21 - x70
    x83 = -x63 - x64
    x84 = x68 - x70
    x85 = m_Sh*x25 + x22
    x86 = x1*x85
    x87 = 2*x86
    x88 = x1*(-m_Sh*x51 + x22)
    x89 = q_LSd*x88
    x90 = q_LAd*x87 + 2*x89
    x91 = -q_Tord*x87 - x90
    x92 = q_LAd*x12 + q_LSd*x48
    x93 = -q_Tord*x83 + x92
    x94 = -x93 + y_cmd
    x95 = q_LAd*x15 + q_LSd*x49
    x96 = -q_Tord*x15 - x95
    x97 = -q_LAd*x28 - q_LSd*x53 + q_Tord*x84 + x_cmd
    x98 = -x86
    x99 = x21 + x98
    x100 = q_Tord*x99
    x101 = q_LAd*x99
    x102 = x21 - x88
    x103 = q_LSd*x102
    x104 = 2*x101 + 2*x103
    x105 = 2*x100 + x104
    x106 = q_Tord*x81
    x107 = q_LAd*x36
    x108 = q_LSd*x61
    x109 = x107 + x108
    x110 = x106 + x109
    x111 = x110 + y_cmd
    x112 = q_Tord*x36
    x113 = 2*x107 + 2*x108
    x114 = 2*x112 + x113
    x115 = q_LAd*x41 + q_LSd*x62 + q_Tord*x82 + x_cmd
    x116 = x25 + x98
    x117 = q_Tord*x116
    x118 = q_LAd*x116
    x119 = -x51 - x88
    x120 = q_LSd*x119
    x121 = 2*x118 + 2*x120
    x122 = 2*x117 + x121
    x123 = q_Tord*x79
    x124 = q_LAd*x14
    x125 = q_LSd*x59
    x126 = x124 + x125
    x127 = x123 + x126
    x128 = x127 + y_cmd
    x129 = q_Tord*x14
    x130 = 2*x124 + 2*x125
    x131 = 2*x129 + x130
    x132 = q_LAd*x34 + q_LSd*x60 + q_Tord*x80 + x_cmd
    x133 = q_LAd*x86 + x89
    x134 = -q_Tord*x86 - x133
    x135 = -q_Tord*x12 - x92
    x136 = x87*x94
    x137 = x15*x97
    x138 = x136 + x137
    x139 = x109 + x112
    x140 = x101 + x103
    x141 = x100 + x140
    x142 = -x87
    x143 = x111*(x142 + x39) + x115*x38
    x144 = x118 + x120
    x145 = x117 + x144
    x146 = x126 + x129
    x147 = x128*(x142 + x32) + x132*x19
    x148 = -q_LAd*x88 - q_LSd*x86 - q_Tord*x88
    x149 = -q_LAd*x48 - q_LSd*x12 - q_Tord*x48
    x150 = 2*x88
    x151 = x150*x94
    x152 = x49*x97
    x153 = x151 + x152
    x154 = q_LSd*x36
    x155 = q_LAd*x61
    x156 = q_Tord*x61
    x157 = x154 + x155 + x156
    x158 = q_LSd*x99
    x159 = q_LAd*x102
    x160 = q_Tord*x102
    x161 = x158 + x159 + x160
    x162 = x111*(-x150 + x39) + x115*x56
    x163 = q_LSd*x116
    x164 = q_LAd*x119
    x165 = q_Tord*x119
    x166 = x163 + x164 + x165
    x167 = q_LSd*x14
    x168 = q_LAd*x59
    x169 = q_Tord*x59
    x170 = x167 + x168 + x169
    x171 = x128*(-x150 - x30 + x31) + x132*x50
    x172 = x1*(-x69 + x85)
    x173 = -x172 - x68
    x174 = q_Tord*x173 - x133
    x175 = -x93
    x176 = -x172
    x177 = q_Tord*(x176 + x21)
    x178 = x140 + x177
    x179 = q_Tord*(x176 + x25)
    x180 = x144 + x179
    x181 = k_T*(mu1*q_LS - mu2*q_mLS)
    x182 = -q_LAd*x150 - q_LSd*x87 - q_Tord*x150
    x183 = -q_LAd*x49 - q_LSd*x15 - q_Tord*x49
    x184 = 2*x158 + 2*x159 + 2*x160
    x185 = 2*x154 + 2*x155 + 2*x156
    x186 = 2*x163 + 2*x164 + 2*x165
    x187 = 2*x167 + 2*x168 + 2*x169
    x188 = 2*q_Tord*x173 - x90
    x189 = 2*q_Tord*x83 - x95
    x190 = x104 + 2*x177
    x191 = 2*x106 + x113
    x192 = x121 + 2*x179
    x193 = 2*x123 + x130
    x194 = 2*x172
    x195 = -x194
    e0 = J_LA + x35*(x14*x19 + x33*x34) + x42*(x36*x38 + x40*x41) + x44*(x11**2*x43 + x27**2*x43) + x45
    e1 = x35*(x14*x50 + x34*x55) + x42*(x36*x56 + x41*x57) + x44*(x11*x43*x47 + x27*x43*x52) + x58
    e2 = J_LS + x35*(x50*x59 + x55*x60) + x42*(x56*x61 + x57*x62) + x44*(x43*x47**2 + x43*x52**2) + x45
    e3 = 0
    e4 = 0
    e5 = J_mLS
    e6 = x35*(x14*x67 + x34*x72) + x42*(x36*x73 + x41*x74) + x44*(-x12*x75 - x28*x77) + x45
    e7 = x35*(x59*x67 + x60*x72) + x42*(x61*x73 + x62*x74) + x44*(-x48*x75 - x53*x77) + x58
    e8 = 0
    e9 = J_Tor + x35*(x67*x79 + x72*x80) + x42*(x73*x81 + x74*x82) + x44*(x75*x83 + x77*x84) + x45
    e10 = -m_Tor*x28 + x33*x35 + x40*x42
    e11 = -m_Tor*x53 + x35*x55 + x42*x57
    e12 = 0
    e13 = x35*x72 + x42*x74 + x44*x77
    e14 = x0
    e15 = -m_Tor*x12 + x19*x35 + x38*x42
    e16 = -m_Tor*x48 + x35*x50 + x42*x56
    e17 = 0
    e18 = x35*x67 + x42*x73 + x44*x75
    e19 = 0
    e20 = x0
    e21 = n_LA*u_LA - q_LAd*(x35*(x145*x19 + x146*x33 + x147) + x42*(x139*x40 + x141*x38 + x143) + x44*(-x134*x15 - x135*x29 - x138)) - q_LSd*(x35*(x166*x19 + x170*x33 + x171) + x42*(x157*x40 + x161*x38 + x162) + x44*(-x148*x15 - x149*x29 - x153)) - q_Tord*(x35*(x127*x33 + x147 + x180*x19) + x42*(x110*x40 + x143 + x178*x38) + x44*(-x138 - x15*x174 - x175*x29)) + x35*(x122*x128 + x131*x132) + x42*(x105*x111 + x114*x115) + x44*(x91*x94 + x96*x97)
    e22 = (1/2)*m_Sh*(x128*x186 + x132*x187) + (1/2)*m_Th*(x111*x184 + x115*x185) + (1/2)*m_Tor*(x182*x94 + x183*x97) - mu1*x181 - q_LAd*(x35*(x145*x50 + x146*x55 + x171) + x42*(x139*x57 + x141*x56 + x162) + x44*(-x134*x49 - x135*x54 - x153)) - q_LSd*(x35*(x147 + x166*x50 + x170*x55) + x42*(x143 + x157*x57 + x161*x56) + x44*(-x138 - x148*x49 - x149*x54)) - q_Tord*(x35*(x127*x55 + x171 + x180*x50) + x42*(x110*x57 + x162 + x178*x56) + x44*(-x153 - x174*x49 - x175*x54))
    e23 = mu2*x181 + u_LS
    e24 = -q_LAd*(x35*(x145*x67 + x146*x72 + x147) + x42*(x139*x74 + x141*x73 + x143) + x44*(x134*x75 + x135*x77 - x136 - x137)) - q_LSd*(x35*(x166*x67 + x170*x72 + x171) + x42*(x157*x74 + x161*x73 + x162) + x44*(x148*x75 + x149*x77 - x151 - x152)) - q_Tord*(x35*(x127*x72 + x128*(x195 + x32) + x132*x67 + x180*x67) + x42*(x110*x74 + x111*(x195 + x39) + x115*x73 + x178*x73) + x44*(x174*x75 + x175*x77 + x75*x97 + x94*(-x194 - x76))) + x35*(x128*x192 + x132*x193) + x42*(x111*x190 + x115*x191) + x44*(x188*x94 + x189*x97)
    e25 = -q_LAd*(x114*x42 + x131*x35 + x44*x96) - q_LSd*(x183*x44 + x185*x42 + x187*x35) - q_Tord*(x189*x44 + x191*x42 + x193*x35)
    e26 = -g*x0 - q_LAd*(x105*x42 + x122*x35 + x44*x91) - q_LSd*(x182*x44 + x184*x42 + x186*x35) - q_Tord*(x188*x44 + x190*x42 + x192*x35)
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
    w40 = e10
    c40 = w40 * v0
    w41 = e11 - w40 * c10
    c41 = w41 * v1
    w43 = e13 - w40 * c30 - w41 * c31
    c43 = w43 * v3
    v4 = 1.0 / (e14 - w40 * c40 - w41 * c41 - w43 * c43)
    w50 = e15
    c50 = w50 * v0
    w51 = e16 - w50 * c10
    c51 = w51 * v1
    w53 = e18 - w50 * c30 - w51 * c31
    c53 = w53 * v3
    w54 = e19 - w50 * c40 - w51 * c41 - w53 * c43
    c54 = w54 * v4
    v5 = 1.0 / (e20 - w50 * c50 - w51 * c51 - w53 * c53 - w54 * c54)
    z0 = e21
    z1 = e22 - c10 * z0
    z2 = e23
    z3 = e24 - c30 * z0 - c31 * z1
    z4 = e25 - c40 * z0 - c41 * z1 - c43 * z3
    z5 = e26 - c50 * z0 - c51 * z1 - c53 * z3 - c54 * z4
    a5 = z5 * v5
    a4 = z4 * v4 - c54 * a5
    a3 = z3 * v3 - c43 * a4 - c53 * a5
    a2 = z2 * v2
    a1 = z1 * v1 - c31 * a3 - c41 * a4 - c51 * a5
    a0 = z0 * v0 - c10 * a1 - c30 * a3 - c40 * a4 - c50 * a5
    return (a0, a1, a2, a3, a4, a5,)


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
