"""The equations of the SLIP family of Stivala (2023) §4: SLIP, pitching-SLIP
and body-SLIP (the models are in :mod:`.model`, their exact derivatives in
:mod:`.derivatives`).

All three share one state (S eq. (27)) and one set of equations, which reduce to
each model's own by three constants in the flat parameter array:

* ``J_c`` – leg inertia (body-SLIP, §4.3); 0 for the others,
* ``preload`` – 1 if the spring pushes with m g at r = r0 (body-SLIP), else 0,
* ``fixed_angle`` – 1 if the leg is reset to ``alpha_TD`` at lift-off and held
  there in flight (SLIP, eq. (23), (25)); 0 if it keeps its rate (eq. (30), (32)).

Convention (CONVENTIONS.md): in stance x_c = x_f − r sin α, z_c = r cos α, so the
foot is at x_c + r sin α and α > 0 at touchdown means forward running.

In stance the COM slots are integrated with their exact kinematic derivatives
(from α, r and their rates) so that every sample holds the full state (27).
"""

from __future__ import annotations

import math

import numpy as np

from ...hybrid.outcomes import Status
from ...hybrid.system import START_TOLERANCE, Guard, HybridSystem, Phase, indices
from ...jit import njit
from ..planar_leg import (
    apex_time,
    com_acceleration,
    com_ground_time,
    com_rates,
    first_touchdown,
    foot_height,
    liftoff,
    touchdown_impact,
)

# state (S eq. (27))
XC, DXC, ZC, DZC, AL, DAL, R, DR = range(8)
STATE_NAMES = ("x_c", "xd_c", "z_c", "zd_c", "alpha", "alphad", "r", "rd")

# flat parameter array
P_M, P_KR, P_R0, P_G, P_JC, P_PRELOAD, P_FIXED, P_ALPHA_TD = range(8)
PARAM_SLOTS = ("m", "K_r", "r0", "g", "J_c", "preload", "fixed_angle", "alpha_TD")  # pack()
N_P = 8

PHASES = (
    Phase("flight", closed_form=True, max_duration=60.0, overrun=Status.NO_TOUCHDOWN),
    Phase("stance", max_duration=60.0, overrun=Status.STUCK),
)

GUARDS = (
    Guard("touchdown", "flight", -1, "stance", description="foot height z_c − r0 cos α reaches 0"),
    Guard("apex", "flight", -1, "flight", description="ż_c = 0 (S eq. (28))"),
    Guard.fall("com_ground", "flight", -1, "COM below ground", at_start=True),
    Guard("liftoff", "stance", +1, "flight", description="r = r0"),
    Guard("bottom", "stance", +1, "stance", description="ṙ = 0, maximum compression"),
    Guard.fall("leg_horizontal", "stance", +1, "leg beyond ±π/2 in stance"),
    Guard.fall("leg_collapsed", "stance", -1, "leg compressed below 1 % of r0"),
    Guard.contact_lost(),
    Guard.fall(
        "no_foothold",
        "flight",
        +1,
        "no foothold: the apex z_c + ż_c²/2g of this flight lies below the touchdown "
        "height r0 cos α_TD (the ground for a swinging leg)",
        at_start=True,
    ),
)
# index constants by name, so they follow the declarations above
FLIGHT, STANCE = indices(PHASES, "flight", "stance")
(
    TOUCHDOWN,
    APEX,
    COM_GROUND,
    LIFTOFF,
    BOTTOM,
    LEG_HORIZONTAL,
    LEG_COLLAPSED,
    CONTACT_LOST,
    NO_FOOTHOLD,
) = indices(
    GUARDS,
    "touchdown",
    "apex",
    "com_ground",
    "liftoff",
    "bottom",
    "leg_horizontal",
    "leg_collapsed",
    "contact_lost",
    "no_foothold",
)
MIN_LEG_FRACTION = 0.01  # stance fall rule: r below 1 % of r0
INPUT_NAMES = ("f", "tau")  # leg force along r [N], torque on the leg [N m] (S eq. (36))
NO_INPUT = (0.0, 0.0)


@njit(cache=True, inline="always", error_model="numpy")
def stance_accelerations(y, p, f=0.0, tau=0.0):
    """(α̈, r̈) in stance with leg force ``f`` and leg torque ``tau``: S eq. (49)
    (body-SLIP), which is eq. (36) with J_c = 0 and no preload, and eq. (24)/(31)
    with f = τ = 0. Also returns sin α and cos α, which every caller needs next."""
    m, K_r, r0, g, J_c, pre = p[P_M], p[P_KR], p[P_R0], p[P_G], p[P_JC], p[P_PRELOAD]
    al, dal, r, dr = y[AL], y[DAL], y[R], y[DR]
    s, c = math.sin(al), math.cos(al)
    inertia = J_c + m * r * r
    ddal = (-2.0 * m * r * dr * dal + m * g * r * s + tau) / inertia
    ddr = r * dal * dal - g * c + pre * g - K_r / m * (r - r0) + f / m
    return ddal, ddr, s, c


@njit(cache=True, inline="always", error_model="numpy")
def dynamics(mode, t, y, p, u, dy):
    """Flight: S eq. (23)/(30)/(48), ballistic COM, constant leg rate (inputs
    have no effect in flight). Stance: eq. (36)/(49) with leg force f and torque
    τ, plus the COM kinematics x_c = x_f − r sin α, z_c = r cos α differentiated
    twice."""
    if mode == FLIGHT:
        dy[XC] = y[DXC]
        dy[DXC] = 0.0
        dy[ZC] = y[DZC]
        dy[DZC] = -p[P_G]
        dy[AL] = y[DAL]
        dy[DAL] = 0.0
        dy[R] = 0.0
        dy[DR] = 0.0
        return
    dal, r, dr = y[DAL], y[R], y[DR]
    ddal, ddr, s, c = stance_accelerations(y, p, u[0], u[1])
    dy[XC], dy[ZC] = com_rates(s, c, dal, r, dr)
    dy[DXC], dy[DZC] = com_acceleration(dal, r, dr, ddal, ddr, s, c)
    dy[AL] = dal
    dy[DAL] = ddal
    dy[R] = dr
    dy[DR] = ddr


@njit(cache=True, error_model="numpy")
def vector_field(mode, t, y, p, dy):
    """The passive model: :func:`dynamics` with f = τ = 0 (S eq. (24), (31), (49))."""
    dynamics(mode, t, y, p, NO_INPUT, dy)


@njit(cache=True, inline="always", error_model="numpy")
def no_foothold(y, p):
    """The flight rule of the family, > 0 when the leg can never be placed: the
    top of the flight's parabola H = z_c + ż_c²/(2g) at or below the touchdown
    height r0 cos α_TD (SLIP, whose leg is held at α_TD in flight, eq. (23)) or
    the ground (leg swinging). Constant in a ballistic flight, so it is checked
    where a flight starts: a run start and every lift-off (the SLIP's leg jumps
    to α_TD there, eq. (25), which may put its foot below the ground for a while)."""
    height = p[P_FIXED] * p[P_R0] * math.cos(y[AL])
    return height - (y[ZC] + y[DZC] * y[DZC] / (2.0 * p[P_G])) + 2.0 * START_TOLERANCE


@njit(cache=True, inline="always", error_model="numpy")
def actuated_guard(k, t, y, p, u):
    """Guard values with stance inputs u = (f, τ) (they move the ground force); see
    :data:`GUARDS` for their meaning and direction."""
    if k == TOUCHDOWN:  # foot height z_c − r0 cos α reaches the ground
        return foot_height(y[ZC], y[AL], p[P_R0])
    if k == APEX:
        return y[DZC]
    if k == COM_GROUND:
        return y[ZC]
    if k == LIFTOFF:  # leg back at its natural length
        return y[R] - p[P_R0]
    if k == BOTTOM:
        return y[DR]
    if k == LEG_HORIZONTAL:  # cos α = 0: the leg passes ±π/2 (mod 2π after somersaults)
        return -math.cos(y[AL])
    if k == LEG_COLLAPSED:
        return y[R] - MIN_LEG_FRACTION * p[P_R0]
    if k == NO_FOOTHOLD:
        return no_foothold(y, p)
    # CONTACT_LOST: normal ground force F_N = m (z̈_c + g)
    ddal, ddr, s, c = stance_accelerations(y, p, u[0], u[1])
    return p[P_M] * (com_acceleration(y[DAL], y[R], y[DR], ddal, ddr, s, c)[1] + p[P_G])


@njit(cache=True, error_model="numpy")
def guard(k, t, y, p):
    """Guard values of the passive model."""
    return actuated_guard(k, t, y, p, NO_INPUT)


@njit(cache=True, error_model="numpy")
def reset(k, t, y, p, out):
    """Jump maps. Touchdown: S eq. (51)–(52) (with J_c = 0 it is eq. (26)/(33)).
    Lift-off: eq. (25) (SLIP) or (32)/(50) (ṙ⁺ = 0, see CONVENTIONS.md errata).
    Apex and bottom are observation events: identity."""
    out[:] = y
    if k == TOUCHDOWN:  # μ_TD of eq. (52) stopped by the impact
        out[DXC], out[DZC], out[DAL], out[DR] = touchdown_impact(
            p[P_M], p[P_JC], p[P_R0], y[AL], y[DXC], y[DZC], y[DAL]
        )
        out[R] = p[P_R0]
    elif k == LIFTOFF:
        out[ZC], out[DXC], out[DZC] = liftoff(y[AL], y[DAL], y[R], y[DR])
        out[R] = p[P_R0]
        out[DR] = 0.0
        if p[P_FIXED] != 0.0:
            out[AL] = p[P_ALPHA_TD]
            out[DAL] = 0.0


@njit(cache=True, error_model="numpy")
def flow(mode, tau, y0, p, out):
    """Closed-form flight (S eq. (23)/(30)/(48)): ballistic COM, α = α0 + α̇ τ."""
    out[:] = y0
    out[XC] = y0[XC] + y0[DXC] * tau
    out[ZC] = y0[ZC] + y0[DZC] * tau - 0.5 * p[P_G] * tau * tau
    out[DZC] = y0[DZC] - p[P_G] * tau
    out[AL] = y0[AL] + y0[DAL] * tau


@njit(cache=True, inline="always", error_model="numpy")
def _foot_height(tau, y0, p):
    """Foot height h(τ) = z0 + ż0 τ − g τ²/2 − r0 cos(α0 + α̇ τ) and h'(τ)."""
    g, r0 = p[P_G], p[P_R0]
    a = y0[AL] + y0[DAL] * tau
    h = y0[ZC] + y0[DZC] * tau - 0.5 * g * tau * tau - r0 * math.cos(a)
    return h, y0[DZC] - g * tau + r0 * y0[DAL] * math.sin(a)


@njit(error_model="numpy")  # cached within the kernels that bind it
def event_time(k, y0, p):
    """Exact firing times of the flight guards from the closed-form flight;
    the foot height h(τ) has h'' in [−g − r0 α̇², r0 α̇² − g]."""
    g, r0 = p[P_G], p[P_R0]
    if k == TOUCHDOWN:
        curvature = r0 * y0[DAL] * y0[DAL]
        return first_touchdown(_foot_height, y0, p, y0[ZC], y0[DZC], g, r0, curvature, r0)
    if k == APEX:
        return apex_time(y0[DZC], g)
    if k == COM_GROUND:
        return com_ground_time(y0[ZC], y0[DZC], g)
    return np.inf


@njit(cache=True, error_model="numpy")
def max_step(mode, y, p):
    """In flight the leg may rotate at most 0.1 rad per step, so that no pair of
    foot-height roots hides inside one step of an integrated flight."""
    if mode == FLIGHT and y[DAL] != 0.0:
        return 0.1 / abs(y[DAL])
    return np.inf


SYSTEM = HybridSystem(
    name="slip-family",
    state_names=STATE_NAMES,
    phases=PHASES,
    guards=GUARDS,
    vector_field=vector_field,
    guard=guard,
    reset=reset,
    flow=flow,
    event_time=event_time,
    max_step=max_step,
)


# --------------------------------------------------------------------------- energy, momentum


@njit(cache=True, inline="always", error_model="numpy")
def stance_energy_parts(m, K_r, r0, g, J_c, preload, alpha, alphad, r, rd):
    """:func:`energy_parts` in stance from named values (a controller passes
    them from its declared layout, :mod:`hopsim.control.layout`)."""
    trans = 0.5 * m * (rd * rd + r * r * alphad * alphad)
    height = r * math.cos(alpha)
    deflection = r - r0 - preload * m * g / K_r
    return trans, 0.5 * J_c * alphad * alphad, m * g * height, 0.5 * K_r * deflection**2


@njit(cache=True, inline="always", error_model="numpy")
def stance_energy(m, K_r, r0, g, J_c, preload, alpha, alphad, r, rd):
    """Total energy E in stance (the sum of :func:`stance_energy_parts`)."""
    a, b, c, d = stance_energy_parts(m, K_r, r0, g, J_c, preload, alpha, alphad, r, rd)
    return a + b + c + d


@njit(cache=True, inline="always", error_model="numpy")
def stance_foot_momentum(m, J_c, r, alphad):
    """l_f = (J_c + m r²) α̇ in stance (S eq. (39), with J_c), from named values."""
    return (J_c + m * r * r) * alphad


@njit(cache=True, inline="always", error_model="numpy")
def energy_parts(mode, y, p):
    """(translational kinetic, rotational kinetic, gravitational, spring) energy:
    S eq. (37) (with ½ m r² α̇², CONVENTIONS.md erratum), the leg inertia J_c of
    the body-SLIP and its spring preload, ½ K_r (r − r0 − m g/K_r)² (§4.3.1)."""
    m, K_r, r0, g, J_c, pre = p[P_M], p[P_KR], p[P_R0], p[P_G], p[P_JC], p[P_PRELOAD]
    if mode == STANCE:
        return stance_energy_parts(m, K_r, r0, g, J_c, pre, y[AL], y[DAL], y[R], y[DR])
    else:
        trans = 0.5 * m * (y[DXC] * y[DXC] + y[DZC] * y[DZC])
        height = y[ZC]
    deflection = y[R] - r0 - pre * m * g / K_r
    return trans, 0.5 * J_c * y[DAL] * y[DAL], m * g * height, 0.5 * K_r * deflection**2


@njit(cache=True, inline="always", error_model="numpy")
def energy(mode, y, p):
    """Total energy E (the sum of :func:`energy_parts`)."""
    a, b, c, d = energy_parts(mode, y, p)
    return a + b + c + d


@njit(cache=True, inline="always", error_model="numpy")
def foot_momentum(mode, y, p):
    """Angular momentum about the foot: (J_c + m r²) α̇ in stance (S eq. (39),
    with J_c, CONVENTIONS.md); in flight about the point where the foot would
    land, J_c α̇ − m r0 (sin α ż_c + cos α ẋ_c), which touchdown conserves."""
    m, r0, J_c = p[P_M], p[P_R0], p[P_JC]
    if mode == STANCE:
        return stance_foot_momentum(m, J_c, y[R], y[DAL])
    s, c = math.sin(y[AL]), math.cos(y[AL])
    return J_c * y[DAL] - m * r0 * (s * y[DZC] + c * y[DXC])


@njit(cache=True, error_model="numpy")
def _observe(y, mode, p, u):
    """Per sample: derivative rows (for ground forces), the four energy parts and
    l_f, with stance inputs ``u`` = (f, τ) per sample."""
    n = y.shape[0]
    acc = np.empty_like(y)
    parts = np.empty((n, 5))
    for i in range(n):
        dynamics(mode[i], 0.0, y[i], p, (u[i, 0], u[i, 1]), acc[i])
        parts[i, 0], parts[i, 1], parts[i, 2], parts[i, 3] = energy_parts(mode[i], y[i], p)
        parts[i, 4] = foot_momentum(mode[i], y[i], p)
    return acc, parts
