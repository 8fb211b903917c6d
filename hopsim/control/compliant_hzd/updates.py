"""The compliant HZD controller's phase guards and inner-loop event updates,
Poulakakis (2009) §6.3.1 and §6.5.1.

Guards (6.32): f → sc at p_toe^v = 0 and sd → f at θ_B = 0 are Thumper's
(``touchdown``, ``stopper``, with the resets Δ_f→s, Δ_s→f of (6.33)), and
so is P §6.7's second lift-off, at F^N = 0 with the spring compressed
(``unloaded``, the same lift-off update); the
stance subphases are the controller's own guards (identity resets (6.33)):
sc → si at θ̇_B = 0 (maximum compression) and si → sd at θ = β_s,set, each
live only in its subphase κ (a constant −1 elsewhere, so it cannot fire).

Updates Γ^α (after the plant's reset), each putting the new phase's entry
state on its zero-dynamics surface:

* touchdown (sc): θ_Tor^min := θ⁺ (6.59); β_s,set := θ_Tor^min + 0.7 (θ̄^max −
  θ̄^min) (6.71)–(6.72) (the configuration is continuous at the impact);
  α_s,(0,1) := q_Tor⁺, α_s,(1,1) := q_Tor⁺ + q̇_Tor⁺/(M ṡ_Tor⁺) (6.60); the
  correction polynomial from A_corr α_corr = e_mLS (6.61)–(6.63), with
  e_mLS = (q_mLS⁺ − ᾱ_s,(−1,2), q̇_mLS⁺/ṡ_corr⁺, 0, 0, 0) (P_NOTES E16: the
  second entry as printed lacks the division by ṡ_corr), ending at
  θ⁺ + 0.5 (θ̄_mLS^min − θ̄^min);
* maximum compression (si): θ_mLS^min := θ (6.66);
* end of injection (sd): nothing (6.67);
* lift-off (f): x_cm^f+ := x_cm, and α_f,(0,·), α_f,(1,·) from the toe and
  leg shape (6.69)–(6.70) with ṡ_f = ẋ_cm/ℓ^max.

The outer loop Γ^β (6.73) at touchdown, after Γ_sc^α: β_LQR = β̄_LQR − K (x −
x̄) on the touchdown section's point x (:mod:`.slots`; the angles' differences
taken to the nearest whole turn, as a section reduces them). With K = 0 it
holds β_LQR = β̄_LQR.
"""

from __future__ import annotations

import math

import numpy as np

from ...jit import njit
from ...models.generated import thumper_eqs as eqs
from ...models.thumper import dynamics as tdyn
from .outputs import I_LA, I_LS, I_MLS, I_TOR, I_X, configuration, leg_angle
from .slots import (
    BETA0,
    BETA_BAR,
    GAIN0,
    M_ORDER,
    OUTER_ANGLES,
    OUTER_COORDS,
    SC,
    SD,
    SI,
    X_BAR0,
    F,
    G,
    Q,
    Z,
)

INACTIVE = -1.0  # a subphase guard outside its subphase: below zero, never fires
N_OUTER = len(OUTER_COORDS)
OUTER_ANGLE = tuple(c in OUTER_ANGLES for c in OUTER_COORDS)
TWO_PI = 2.0 * math.pi
MAX_COMPRESSION, INJECTION_END, LEG_REVERSES = range(3)  # the controller's own guards
THETA_RATE_MIN = 1e-9  # rad/s: below it θ no longer parametrises the stance constraints


@njit(cache=True, error_model="numpy")
def guard(j, t, y, p, at):
    """H_sc→si = θ̇_B and H_si→sd = θ − β_s,set (6.32), live in sc and si;
    and the fall guard θ̇_min − θ̇ in all of stance (θ must increase: the
    constraints are functions of it, (6.3)–(6.8))."""
    q, qd = configuration(y, at)
    kappa = p[at[Z.kappa]]
    if j == MAX_COMPRESSION:
        return tdyn.spring_deflection(qd, p) if kappa == SC else INACTIVE
    if j == INJECTION_END:
        return leg_angle(q) - p[at[Z.beta_set]] if kappa == SI else INACTIVE
    return THETA_RATE_MIN - (qd[I_LA] + qd[I_TOR])


@njit(cache=True, error_model="numpy")
def correction_matrix(s_in, s_fin):
    """A_corr of (6.62)."""
    A = np.zeros((5, 5))
    for row, s in ((0, s_in), (2, s_fin)):
        for k in range(5):
            A[row, k] = s**k
            if k >= 1:
                A[row + 1, k] = k * s ** (k - 1)
            if row == 2 and k >= 2:
                A[4, k] = k * (k - 1) * s ** (k - 2)
    return A


@njit(cache=True, error_model="numpy")
def touchdown_update(y, p, at):
    """Γ_sc^α (6.59)–(6.63) and β_s,set (6.72)."""
    q, qd = configuration(y, at)
    theta = leg_angle(q)
    thetad = qd[0] + qd[I_TOR]
    p[at[Z.kappa]] = SC
    p[at[Z.theta_Tor_min]] = theta
    p[at[Z.beta_set]] = theta + p[at[Q.set_range]]
    sd_tor = thetad / p[at[Q.set_range]]
    p[at[Z.alpha_Tor0]] = q[I_TOR]
    p[at[Z.alpha_Tor1]] = q[I_TOR] + qd[I_TOR] / (M_ORDER * sd_tor)
    lo = p[at[Q.theta_min_bar]]
    span = p[at[Q.theta_mLS_min_bar]] - lo
    s_in = (theta - lo) / span
    e = np.zeros(5)
    e[0] = q[I_MLS] - p[at[Q.alpha_mLS_hold]]
    e[1] = qd[I_MLS] / (thetad / span)
    a = eqs.solve(correction_matrix(s_in, s_in + 0.5), e)
    p[at[Z.corr0]], p[at[Z.corr1]], p[at[Z.corr2]] = a[0], a[1], a[2]
    p[at[Z.corr3]], p[at[Z.corr4]] = a[3], a[4]
    p[at[Z.theta_corr_end]] = theta + 0.5 * span


@njit(cache=True, error_model="numpy")
def outer_update(y, p, at):
    """Γ^β (6.73): β_LQR = β̄_LQR − K (x − x̄) (module docstring)."""
    q, qd = configuration(y, at)
    x = (q[I_LA], q[I_LS], q[I_TOR], qd[I_LA], qd[I_LS], qd[I_MLS], qd[I_TOR])
    for i in range(len(BETA_BAR)):
        b = p[at[BETA_BAR[i]]]
        for j in range(N_OUTER):
            dx = x[j] - p[at[X_BAR0 + j]]
            if OUTER_ANGLE[j]:
                dx -= TWO_PI * round(dx / TWO_PI)
            b -= p[at[GAIN0 + N_OUTER * i + j]] * dx
        p[at[BETA0 + i]] = b


@njit(cache=True, error_model="numpy")
def liftoff_update(y, p, at):
    """Γ_f^α (6.69)–(6.70)."""
    q, qd = configuration(y, at)
    p[at[Z.kappa]] = F
    p[at[Z.x_cm_f]] = q[I_X]
    msd = M_ORDER * qd[I_X] / p[at[Q.l_max]]
    toe = eqs.toe_position(q, p)
    toe_rate = eqs.toe_velocity(q, qd, p)
    p[at[Z.alpha_f01]] = toe[0] - q[I_X]
    p[at[Z.alpha_f11]] = toe[0] - q[I_X] + (toe_rate[0] - qd[I_X]) / msd
    p[at[Z.alpha_f02]] = q[I_LS]
    p[at[Z.alpha_f12]] = q[I_LS] + qd[I_LS] / msd


@njit(cache=True, error_model="numpy")
def update(k, t, y, p, at):
    """The inner-loop update at event ``k`` (module docstring)."""
    if k == at[G.touchdown]:
        touchdown_update(y, p, at)
        outer_update(y, p, at)
    elif k == at[G.max_compression]:
        q, _ = configuration(y, at)
        p[at[Z.kappa]] = SI
        p[at[Z.theta_mLS_min]] = leg_angle(q)
    elif k == at[G.injection_end]:
        p[at[Z.kappa]] = SD
    elif k == at[G.stopper] or k == at[G.unloaded]:
        liftoff_update(y, p, at)
