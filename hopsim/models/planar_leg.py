"""Kinematics every planar legged model shares: a point COM that flies
ballistically, and a prismatic leg (r, α) whose foot rests on the ground in
stance (Stivala (2023) §4.1, §5.1; the SLIP family and the monopod).

Convention (CONVENTIONS.md): in stance x_c = x_f − r sin α, z_c = r cos α, so
the foot is at x_c + r sin α; in flight the foot hangs r0 below the hip along
the leg. The models call these with their own state slots; the functions take
and return plain numbers, so one copy serves every state layout.

Flight (any model with a ballistic COM, the ASLIP's too):

* :func:`apex_time`, :func:`com_ground_time` — exact times of ż = 0 and z = 0;
* :func:`fall_time_bound` — a time after which a point ``reach`` below the COM
  is surely below the ground (the bracket of a touchdown search);
* :func:`first_touchdown` — the earliest downward zero of a foot height along
  the closed-form flight, given a bound on its curvature.

The leg (SLIP family, monopod):

* :func:`foot_height` — z_c − r0 cos α, the touchdown guard;
* :func:`com_rates` — (ẋ_c, ż_c) with the foot on the ground, the stance
  kinematics differentiated once; :func:`com_acceleration` twice;
* :func:`touchdown_impact` — the plastic impact of a leg with inertia J at the
  foot, S eq. (51)–(52) (J = J_c) and eq. (56)–(57) (J = J_l);
* :func:`liftoff` — the COM from the stance kinematics, the leg back at r0 with
  ṙ⁺ = 0 (S eq. (25), (32), (50), (55); CONVENTIONS.md errata);
* :func:`foot_position` — where the foot is, for observables and drawings;
* :func:`foot_on_ground`, :func:`check_flight_leg`, :func:`check_stance_leg` —
  the same for named states and starts, with errors that say what to change.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ..hybrid.roots import first_downcrossing
from ..jit import njit
from ..params import ParameterError

STANCE_TOL = 1e-9  # relative: a stance start's COM slots agree with its leg to this


# --------------------------------------------------------------------------- ballistic flight


@njit(cache=True, inline="always", error_model="numpy")
def apex_time(dz0, g):
    """Time to the apex ż = 0 of a ballistic flight; inf if the COM falls."""
    return dz0 / g if dz0 > 0.0 else np.inf


@njit(cache=True, inline="always", error_model="numpy")
def com_ground_time(z0, dz0, g):
    """Time at which a ballistic COM at height z0 > 0 reaches the ground; inf
    if it starts on or below it."""
    if z0 <= 0.0:
        return np.inf
    return (dz0 + math.sqrt(dz0**2 + 2.0 * g * z0)) / g


@njit(cache=True, inline="always", error_model="numpy")
def fall_time_bound(z0, dz0, g, reach):
    """Past this time the COM is more than ``reach`` below the ground, so any
    point within ``reach`` of it is too."""
    return (dz0 + math.sqrt(dz0 * dz0 + 2.0 * g * (abs(z0) + reach))) / g


# takes a dispatcher: inlined, so that ``height`` is bound when it compiles (a
# dispatcher passed at run time is a pointer numba cannot cache: the kernels
# that bind this would compile again in every process)
@njit(inline="always", error_model="numpy")
def first_touchdown(height, y0, p, z0, dz0, g, reach, curvature, scale):
    """Earliest τ > 0 at which ``height(τ, y0, p)`` (a foot's height and rate)
    crosses zero downwards (:func:`hopsim.hybrid.roots.first_downcrossing`),
    the foot within ``reach`` of the COM: its second derivative lies in
    [−g − ``curvature``, ``curvature`` − g]; ``scale`` is the length the root
    finder's tolerance is relative to."""
    tau_max = fall_time_bound(z0, dz0, g, reach)
    return first_downcrossing(height, y0, p, g + curvature, max(curvature - g, 0.0), tau_max, scale)


# --------------------------------------------------------------------------- the leg


@njit(cache=True, inline="always", error_model="numpy")
def foot_height(z, alpha, r0):
    """Height of the foot of a leg of length r0 at angle α below a COM at z."""
    return z - r0 * math.cos(alpha)


@njit(cache=True, inline="always", error_model="numpy")
def com_rates(s, c, dal, r, dr):
    """(ẋ_c, ż_c) of x_c = x_f − r sin α, z_c = r cos α with the foot fixed."""
    return -dr * s - r * dal * c, dr * c - r * dal * s


@njit(cache=True, inline="always", error_model="numpy")
def com_acceleration(dal, r, dr, ddal, ddr, s, c):
    """(ẍ_c, z̈_c) from x_c = x_f − r sin α, z_c = r cos α differentiated twice."""
    xdd = -ddr * s - 2.0 * dr * dal * c - r * ddal * c + r * dal * dal * s
    zdd = ddr * c - 2.0 * dr * dal * s - r * ddal * s - r * dal * dal * c
    return xdd, zdd


@njit(cache=True, inline="always", error_model="numpy")
def touchdown_impact(m, J, r0, alpha, dxc, dzc, dal):
    """(ẋ_c⁺, ż_c⁺, α̇⁺, ṙ⁺) of the plastic foot impact of a leg of inertia J:
    μ_TD = r0 α̇ + cos α ẋ_c + sin α ż_c is the foot's velocity across the leg,
    which the impact stops; ṙ⁺ is the foot-fixed rate of the new stance."""
    s, c = math.sin(alpha), math.cos(alpha)
    mu = r0 * dal + c * dxc + s * dzc
    inertia = J + m * r0 * r0
    dxc_plus = dxc - J * c / inertia * mu
    dzc_plus = dzc - J * s / inertia * mu
    return dxc_plus, dzc_plus, dal - m * r0 / inertia * mu, -s * dxc_plus + c * dzc_plus


@njit(cache=True, inline="always", error_model="numpy")
def liftoff(alpha, dal, r, dr):
    """(z_c, ẋ_c, ż_c) at lift-off from the stance kinematics; the leg then
    flies at r0 with ṙ = 0."""
    s, c = math.sin(alpha), math.cos(alpha)
    dxc, dzc = com_rates(s, c, dal, r, dr)
    return r * c, dxc, dzc


def foot_position(x_c, z_c, alpha, r):
    """(x_f, z_f) of the foot at the end of the leg (r, α) from the COM; numbers
    or arrays of samples."""
    return x_c + r * np.sin(alpha), z_c - r * np.cos(alpha)


def foot_on_ground(alpha: float, alphad: float, r: float, rd: float) -> dict[str, float]:
    """The COM slots of a stance state, the foot on the ground at x_f = x_c + r sin α:
    z_c = r cos α, ẋ_c = −ṙ sin α − r α̇ cos α, ż_c = ṙ cos α − r α̇ sin α."""
    s, c = math.sin(alpha), math.cos(alpha)
    return {"z_c": r * c, "xd_c": -rd * s - r * alphad * c, "zd_c": rd * c - r * alphad * s}


def check_flight_leg(
    z_c: float,
    alpha: float,
    r: float,
    rd: float,
    r0: float,
    rises: bool = False,
    tolerance: float = 0.0,
) -> None:
    """A flight start: the foot above the ground (or below it by at most
    ``tolerance``, or below it but ``rises`` above it in this flight) and the
    leg at rest at r0."""
    foot = z_c - r0 * math.cos(alpha)
    if foot < -tolerance and not rises:
        raise ParameterError(
            f"initial state has the foot {-foot:.4g} m below the ground "
            f"(z_c = {z_c:.4g} m, r0 cos alpha = {r0 * math.cos(alpha):.4g} m) "
            "and it does not rise above it in this flight; raise z_c or change alpha"
        )
    if r != r0 or rd != 0.0:
        raise ParameterError("in flight the leg is at rest: r must be r0 and rd 0")


def check_stance_leg(
    y: np.ndarray, names: Sequence[str], alpha: float, alphad: float, r: float, rd: float, r0: float
) -> None:
    """A stance start: 0 < r ≤ r0 and the COM slots of ``y`` (named ``names``)
    those of :func:`foot_on_ground`."""
    if not 0.0 < r <= r0:
        raise ParameterError(f"stance needs 0 < r <= r0 = {r0} m, got r = {r}")
    for name, value in foot_on_ground(alpha, alphad, r, rd).items():
        got = y[list(names).index(name)]
        if abs(got - value) > STANCE_TOL * (1.0 + abs(value)):
            raise ParameterError(
                f"stance start: {name} = {got:.6g} does not put the foot on the ground; "
                f"with alpha, alphad, r, rd as given it must be {value:.12g} "
                "(z_c = r cos α, ẋ_c = −ṙ sin α − r α̇ cos α, ż_c = ṙ cos α − r α̇ sin α)"
            )
