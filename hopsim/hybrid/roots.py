"""The earliest zero crossing of a closed-form guard, never jumping a root.

A closed-form flight (the SLIP family's, the monopod's) knows its guards as
functions of the time τ since the phase began. The foot height is not monotone
when the leg swings or somersaults (CONVENTIONS.md), so a plain root bracket can
find a later touchdown than the first. With bounds on the second derivative,
h'' ∈ [−m_low, m_up], h is bounded by parabolas around any point; stepping to
the first root of the lower bound (while h > 0) or of the upper bound (while
h ≤ 0) can never jump over a root, and near a simple root each step is a Newton
step from the safe side.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(inline="always", error_model="numpy")
def first_downcrossing(height, y0, p, m_low, m_up, tau_max, scale):
    """Earliest τ > 0 at which ``height(τ, y0, p) -> (h, h')`` crosses zero
    downwards by the half-open rule (a guard at or below zero at τ = 0 must
    rise first), given h'' ∈ [−m_low, m_up] (m_low > 0, m_up ≥ 0); ``inf``
    when no crossing comes before ``tau_max``. ``scale`` (a length) sets the
    tolerance of "strictly above zero", 1e-16 of it.

    Inlined into its caller (numba IR): ``height`` then is a call on a known
    function, not a function value, which would make the caller's compiled
    code impossible to cache on disk (a function value is lowered as a
    process-specific address)."""
    tau = 0.0
    h, dh = height(tau, y0, p)
    tol = 1e-16 * scale
    for _ in range(10000):  # arming: wait until h is strictly positive
        if h > tol:
            break
        if dh <= 0.0 and m_up == 0.0:
            return np.inf  # never rises: not armed, a fall guard takes over
        if m_up > 0.0:  # first root of the upper bound h + h' s + m_up s²/2
            s = (-dh + np.sqrt(dh * dh - 2.0 * m_up * min(h, 0.0))) / m_up
        else:  # h is concave: its tangent lies above it
            s = -h / dh
        tau += max(s, 1e-15 * (1.0 + tau))
        if tau > tau_max:
            return np.inf
        h, dh = height(tau, y0, p)
    for _ in range(10000):  # descent: safe steps on the lower bound
        s = (dh + np.sqrt(dh * dh + 2.0 * m_low * max(h, 0.0))) / m_low
        if h <= tol or s <= 1e-15 * (1.0 + tau):
            break
        tau += s
        if tau > tau_max:
            return np.inf
        h, dh = height(tau, y0, p)
    for _ in range(3):  # polish with Newton from the left
        if dh >= 0.0 or h <= 0.0:
            break
        tau -= h / dh
        h, dh = height(tau, y0, p)
    for _ in range(64):  # report the post-trigger side (half-open rule)
        if h <= 0.0:
            break
        tau = np.nextafter(tau, np.inf)
        h, dh = height(tau, y0, p)
    return tau
