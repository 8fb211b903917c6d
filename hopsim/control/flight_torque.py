"""Flight torque profiles of the non-dissipative touchdown control, Stivala
(2023) §5.3.2, §5.3.4 and App. B.

In flight the leg and body angles obey the linear equations (93), here with the
torque τ acting +τ on the body and −τ on the leg (S Table 7):

    J_l α̈ + J_b φ̈ = 0,        J_b φ̈ + K_h (φ − α) = τ(t).

With σ = J_b φ + J_l α (eq. (99)) and ψ = α − φ (eq. (98)):

    σ̈ = 0,        ψ̈ + Ω_h² ψ = −κ τ(t),     κ = 1/J_l + 1/J_b,  Ω_h² = K_h κ (69).

σ (the flight angular momentum about the COM) cannot be changed by the hip, so
the touchdown pair (α_td, α̇_td) fixes (ψ, ψ̇) at t = T_f:

    φ(T_f) = (σ_lo + σ̇_lo T_f − J_l α_td)/J_b,  φ̇(T_f) = (σ̇_lo − J_l α̇_td)/J_b  (101).

Each profile is c₁ b₁(t) + c₂ b₂(t), linear in two coefficients, so they follow
from one 2 × 2 linear solve of the exact response (variation of constants):

    ψ(T) = cos(Ω T) ψ₀ + sin(Ω T)/Ω ψ̇₀ − κ/Ω ∫₀ᵀ sin(Ω(T − s)) τ(s) ds,
    ψ̇(T) = −Ω sin(Ω T) ψ₀ + cos(Ω T) ψ̇₀ − κ ∫₀ᵀ cos(Ω(T − s)) τ(s) ds.

Profiles (``PROFILES``):

* ``constant``: τ₁ on [0, T_f/2), τ₂ on [T_f/2, T_f] (Fig. 65; App. B.1, whose
  closed form (100)–(104) the tests compare with);
* ``triangular``: two triangles of heights τ_A, τ_B peaking at T_f/4 and
  3T_f/4 (eq. (92); App. B.2 prints τ_A and τ_B in closed form, eq. (105)
  and (106), which the tests compare with);
* ``fourier``: the square wave of the constant profile's τ₁, τ₂ expanded to
  order N (eq. (94)); not an exact solve, so the touchdown misses its target a
  little (S §5.3.4).

The integrals of the piecewise-linear shapes are exact (closed form per segment),
so the profile reaches the commanded touchdown angle and rate up to the
integrator's tolerance.
"""

from __future__ import annotations

import math

from ..jit import njit

CONSTANT, TRIANGULAR, FOURIER = 0, 1, 2
PROFILES = ("constant", "triangular", "fourier")


@njit(cache=True, inline="always")
def shape(kind, i, T, s):
    """Basis shape b_i(s) (i = 0, 1) of a piecewise-linear profile on [0, T]."""
    h = 0.5 * T
    if kind == CONSTANT:
        if i == 0:
            return 1.0 if s < h else 0.0
        return 1.0 if s >= h else 0.0
    a = 0.0 if i == 0 else h  # triangle on [a, a + T/2] peaking at a + T/4
    q = 0.25 * T
    x = s - a
    if x < 0.0 or x > h:
        return 0.0
    return x / q if x <= q else (h - x) / q


@njit(cache=True)
def fourier_value(c1, c2, T, s, order):
    """Eq. (94): the square wave of heights c1 (first half) and c2 (second half)
    to order N."""
    total = 0.0
    w = 2.0 * math.pi / T
    for n in range(order + 1):
        k = 2.0 * n + 1.0
        total += math.sin(k * w * s) / k
    return (4.0 / math.pi) * (c1 if s <= 0.5 * T else -c2) * total


@njit(cache=True)
def profile_value(kind, c1, c2, T, s, order):
    """Flight torque τ at time s after lift-off; 0 outside [0, T]."""
    if s < 0.0 or s > T or T <= 0.0:
        return 0.0
    if kind == FOURIER:
        return fourier_value(c1, c2, T, s, order)
    return c1 * shape(kind, 0, T, s) + c2 * shape(kind, 1, T, s)


@njit(cache=True, inline="always")
def _segment(omega, T, a, b, v_a, v_b):
    """(∫ sin(Ω(T − s)) τ ds, ∫ cos(Ω(T − s)) τ ds) over [a, b] for τ linear from
    v_a at a to v_b at b (integration by parts, exact)."""
    if b <= a:
        return 0.0, 0.0
    slope = (v_b - v_a) / (b - a)

    def _sin(s):  # antiderivatives at s
        return v_a * math.cos(omega * (T - s)) / omega + slope * (
            (s - a) * math.cos(omega * (T - s)) / omega + math.sin(omega * (T - s)) / omega**2
        )

    def _cos(s):
        return -v_a * math.sin(omega * (T - s)) / omega + slope * (
            -(s - a) * math.sin(omega * (T - s)) / omega + math.cos(omega * (T - s)) / omega**2
        )

    return _sin(b) - _sin(a), _cos(b) - _cos(a)


@njit(cache=True)
def shape_response(kind, i, T, omega):
    """(∫₀ᵀ sin(Ω(T − s)) b_i ds, ∫₀ᵀ cos(Ω(T − s)) b_i ds) for basis shape i."""
    h, q = 0.5 * T, 0.25 * T
    a = 0.0 if i == 0 else h
    if kind == CONSTANT:
        return _segment(omega, T, a, a + h, 1.0, 1.0)
    s1, c1 = _segment(omega, T, a, a + q, 0.0, 1.0)
    s2, c2 = _segment(omega, T, a + q, a + h, 1.0, 0.0)
    return s1 + s2, c1 + c2


@njit(cache=True)
def solve_profile(kind, T, alpha, dalpha, phi, dphi, alpha_td, dalpha_td, J_l, J_b, K_h):
    """Coefficients (c1, c2) of profile ``kind`` that take the lift-off angles
    (α, α̇, φ, φ̇) to (α_td, α̇_td) at t = T in passive flight with hip stiffness
    K_h (> 0); the Fourier profile takes the constant profile's τ₁, τ₂ (eq. (94))."""
    kappa = 1.0 / J_l + 1.0 / J_b
    omega = math.sqrt(K_h * kappa)
    sigma, dsigma = J_b * phi + J_l * alpha, J_b * dphi + J_l * dalpha
    phi_T = (sigma + dsigma * T - J_l * alpha_td) / J_b
    dphi_T = (dsigma - J_l * dalpha_td) / J_b
    psi0, dpsi0 = alpha - phi, dalpha - dphi
    cs, sn = math.cos(omega * T), math.sin(omega * T)
    # what the torque must add to the free response, divided by −κ
    r1 = ((alpha_td - phi_T) - (cs * psi0 + sn / omega * dpsi0)) * omega / -kappa
    r2 = ((dalpha_td - dphi_T) - (-omega * sn * psi0 + cs * dpsi0)) / -kappa
    base = CONSTANT if kind == FOURIER else kind
    a11, a21 = shape_response(base, 0, T, omega)
    a12, a22 = shape_response(base, 1, T, omega)
    det = a11 * a22 - a12 * a21
    return (r1 * a22 - a12 * r2) / det, (a11 * r2 - a21 * r1) / det
