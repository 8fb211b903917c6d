"""The planar one-legged robot with body and hip of Stivala (2023) §5.1,
eq. (53)–(58), Table 6 (after Hyon and Emura): a body (inertia J_b) and a leg
(inertia J_l) joined at the hip, where the whole mass m sits; a rotational hip
spring K_h between them, a preloaded leg spring K_r along the prismatic joint
and a massless foot.

State: [x_c, ẋ_c, z_c, ż_c, α, α̇, φ, φ̇, r, ṙ] (Table 7): the COM (= hip), the
absolute leg angle α from the vertical, the absolute body angle φ and the leg
length r. Convention (CONVENTIONS.md): the foot is at (x_c + r sin α,
z_c − r cos α), so α > 0 at touchdown means forward running; the body points
along (cos φ, sin φ) (φ = 0: horizontal), so φ − α is the hip deflection.

Inputs u = (τ, f, ΔK_h): τ the hip motor torque (Table 7), on the body +τ and on
the leg −τ; f the leg force along r (no effect in flight: the foot is massless);
ΔK_h the stiffness a variable hip spring adds to K_h (S eq. (89) adapts the hip
frequency through K_h; 0 for a fixed spring).
Viscous joint damping (S §5.3.6): the hip torque −C_h (φ̇ − α̇) on the body (and
its opposite on the leg), the leg force −C_r ṙ in stance.

* Flight, eq. (53): ballistic COM, r = r0, ṙ = 0 and
  J_l α̈ = −τ_h, J_b φ̈ = τ_h with τ_h = τ − C_h (φ̇ − α̇) − K_h (φ − α).
  The passive flight is in closed form (:func:`flow`: σ = J_b φ + J_l α moves
  uniformly, ψ = α − φ is a damped oscillator, S eq. (93)) with the earliest
  touchdown found without jumping a root (:mod:`hopsim.hybrid.roots`). With a
  controller acting in flight it is integrated, with a step bound on the leg's
  rotation so that no pair of foot-height roots hides in one step
  (CONVENTIONS.md).
* Stance, eq. (54) (Lagrangian about the foot, see the symbolic test), with the
  COM slots integrated with their exact kinematic derivatives as in
  :mod:`.slip`: m r̈ = m r α̇² + K_r (r0 − r) + m g (1 − cos α) + f − C_r ṙ,
  (J_l + m r²) α̈ = m g r sin α − 2 m r ṙ α̇ − τ_h, J_b φ̈ = τ_h.
  The leg spring is preloaded with m g at r = r0.
* Lift-off, eq. (55): r = r0 (extending); ṙ⁺ = 0, the rest continuous.
* Touchdown, eq. (56)–(57) corrected (CONVENTIONS.md erratum): the foot becomes
  a pivot, the angular momentum about it is conserved and φ̇ is unchanged:
  ẋ⁺ = ẋ⁻ − J_l cos α/(J_l + m r0²) μ, ż⁺ = ż⁻ − J_l sin α/(J_l + m r0²) μ,
  α̇⁺ = α̇⁻ − m r0/(J_l + m r0²) μ, ṙ⁺ = −sin α ẋ⁺ + cos α ż⁺, with
  μ_TD = r0 α̇ + cos α ẋ + sin α ż (eq. (57)). S prints J_b where J_l belongs in
  the three jumps; only J_l conserves the momentum and gives the loss (58),
  ΔE = −m J_l μ² / (2 (J_l + m r0²)).

Energy (CONVENTIONS.md): ½ m (ẋ² + ż²) + ½ (J_l α̇² + J_b φ̇²) + m g z_c +
½ K_r (r − r0 − m g/K_r)² + ½ K_h (φ − α)²; in flight the leg spring keeps its
preload energy (m g)²/(2 K_r).

The body half-length ``l_b`` is not in S (it only draws the body and decides
when the body touches the ground); its default is the half-length of a uniform
bar of the body's inertia and most of the mass.
"""

from __future__ import annotations

import dataclasses
import math
from typing import ClassVar

import numpy as np

from ..hybrid.outcomes import Status
from ..hybrid.sections import Section
from ..hybrid.system import Guard, HybridSystem, Phase, indices
from ..jit import njit
from ..params import (
    MAX_DAMPING,
    MAX_GRAVITY,
    MAX_INERTIA,
    MAX_LENGTH,
    MAX_MASS,
    MAX_STIFFNESS,
    ParameterError,
    Params,
    param,
)
from .base import Model
from .planar_leg import (
    apex_time,
    check_flight_leg,
    check_stance_leg,
    com_acceleration,
    com_ground_time,
    com_rates,
    first_touchdown,
    foot_height,
    foot_on_ground,
    foot_position,
    liftoff,
    touchdown_impact,
)

# state (S Table 7)
XC, DXC, ZC, DZC, AL, DAL, PH, DPH, R, DR = range(10)
STATE_NAMES = ("x_c", "xd_c", "z_c", "zd_c", "alpha", "alphad", "phi", "phid", "r", "rd")

# flat parameter array
P_M, P_JL, P_JB, P_KR, P_KH, P_R0, P_G, P_CH, P_CR, P_LB = range(10)
PARAM_SLOTS = ("m", "J_l", "J_b", "K_r", "K_h", "r0", "g", "C_h", "C_r", "l_b")  # names of pack()
N_P = 10

BODY_REMEDY = (
    "the body hit the ground; start with the body more level (smaller |phi|) or higher, "
    "or let the hip torque hold it up"
)

PHASES = (
    Phase("flight", closed_form=True, max_duration=60.0, overrun=Status.NO_TOUCHDOWN),
    Phase("stance", max_duration=60.0, overrun=Status.STUCK),
)

GUARDS = (
    Guard("touchdown", "flight", -1, "stance", description="foot height z_c − r0 cos α reaches 0"),
    Guard("apex", "flight", -1, "flight", description="ż_c = 0"),
    Guard.fall("com_ground", "flight", -1, "COM below ground", at_start=True),
    Guard.fall(
        "body_ground",
        "flight",
        -1,
        "body end z_c − l_b |sin φ| below ground",
        at_start=True,
        remedy=BODY_REMEDY,
    ),
    Guard("liftoff", "stance", +1, "flight", description="r = r0 (S §5.1)"),
    Guard("bottom", "stance", +1, "stance", description="ṙ = 0, maximum compression"),
    Guard.fall("leg_horizontal", "stance", +1, "leg beyond ±π/2 in stance"),
    Guard.fall("leg_collapsed", "stance", -1, "leg compressed below 1 % of r0"),
    Guard.fall(
        "body_ground_stance",
        "stance",
        -1,
        "body end z_c − l_b |sin φ| below ground",
        at_start=True,
        remedy=BODY_REMEDY,
    ),
    Guard.contact_lost(),
)
# index constants by name, so they follow the declarations above
FLIGHT, STANCE = indices(PHASES, "flight", "stance")
(
    TOUCHDOWN,
    APEX,
    COM_GROUND,
    BODY_GROUND,
    LIFTOFF,
    BOTTOM,
    LEG_HORIZONTAL,
    LEG_COLLAPSED,
    BODY_GROUND_STANCE,
    CONTACT_LOST,
) = indices(
    GUARDS,
    "touchdown",
    "apex",
    "com_ground",
    "body_ground",
    "liftoff",
    "bottom",
    "leg_horizontal",
    "leg_collapsed",
    "body_ground_stance",
    "contact_lost",
)
MIN_LEG_FRACTION = 0.01  # stance fall rule: r below 1 % of r0
# hip torque on the body [N m], leg force along r [N] (Table 7), and the stiffness a
# variable hip spring adds to K_h [N m/rad] (S eq. (89) adapts K_h)
INPUT_NAMES = ("tau", "f", "dK_h")
NO_INPUT = (0.0, 0.0, 0.0)
MAX_ROTATION = 0.1  # rad: bound on the leg's rotation in one flight step


@njit(cache=True, inline="always", error_model="numpy")
def hip_torque(y, p, tau, dK_h=0.0):
    """Net torque of the hip on the body (the leg gets its opposite):
    τ − C_h (φ̇ − α̇) − (K_h + ΔK_h) (φ − α)."""
    return tau - p[P_CH] * (y[DPH] - y[DAL]) - (p[P_KH] + dK_h) * (y[PH] - y[AL])


@njit(cache=True, inline="always", error_model="numpy")
def stance_accelerations(y, p, tau=0.0, f=0.0, dK_h=0.0):
    """(α̈, φ̈, r̈, sin α, cos α) in stance, eq. (54) with damping and inputs."""
    m, K_r, r0, g = p[P_M], p[P_KR], p[P_R0], p[P_G]
    al, dal, r, dr = y[AL], y[DAL], y[R], y[DR]
    s, c = math.sin(al), math.cos(al)
    th = hip_torque(y, p, tau, dK_h)
    ddal = (m * g * r * s - 2.0 * m * r * dr * dal - th) / (p[P_JL] + m * r * r)
    ddph = th / p[P_JB]
    ddr = r * dal * dal + g * (1.0 - c) - K_r / m * (r - r0) + (f - p[P_CR] * dr) / m
    return ddal, ddph, ddr, s, c


@njit(cache=True, inline="always", error_model="numpy")
def dynamics(mode, t, y, p, u, dy):
    """Flight eq. (53) and stance eq. (54) with u = (τ, f, ΔK_h) and joint damping."""
    if mode == FLIGHT:
        th = hip_torque(y, p, u[0], u[2])
        dy[XC] = y[DXC]
        dy[DXC] = 0.0
        dy[ZC] = y[DZC]
        dy[DZC] = -p[P_G]
        dy[AL] = y[DAL]
        dy[DAL] = -th / p[P_JL]
        dy[PH] = y[DPH]
        dy[DPH] = th / p[P_JB]
        dy[R] = 0.0
        dy[DR] = 0.0
        return
    dal, r, dr = y[DAL], y[R], y[DR]
    ddal, ddph, ddr, s, c = stance_accelerations(y, p, u[0], u[1], u[2])
    dy[XC], dy[ZC] = com_rates(s, c, dal, r, dr)
    dy[DXC], dy[DZC] = com_acceleration(dal, r, dr, ddal, ddr, s, c)
    dy[AL] = dal
    dy[DAL] = ddal
    dy[PH] = y[DPH]
    dy[DPH] = ddph
    dy[R] = dr
    dy[DR] = ddr


@njit(cache=True, error_model="numpy")
def vector_field(mode, t, y, p, dy):
    """The passive robot: :func:`dynamics` with τ = f = 0."""
    dynamics(mode, t, y, p, NO_INPUT, dy)


@njit(cache=True, inline="always", error_model="numpy")
def ground_force(y, p, u):
    """Ground reaction force on the foot in stance, m (ẍ_c, z̈_c + g), inputs u."""
    ddal, _, ddr, s, c = stance_accelerations(y, p, u[0], u[1], u[2])
    xdd, zdd = com_acceleration(y[DAL], y[R], y[DR], ddal, ddr, s, c)
    return p[P_M] * xdd, p[P_M] * (zdd + p[P_G])


@njit(cache=True, inline="always", error_model="numpy")
def body_clearance(y, p):
    """Height of the body's lower end, z_c − l_b |sin φ|."""
    return y[ZC] - p[P_LB] * abs(math.sin(y[PH]))


@njit(cache=True, inline="always", error_model="numpy")
def actuated_guard(k, t, y, p, u):
    """Guard values with the inputs u = (τ, f, ΔK_h); see :data:`GUARDS`."""
    if k == TOUCHDOWN:  # foot height z_c − r0 cos α
        return foot_height(y[ZC], y[AL], p[P_R0])
    if k == APEX:
        return y[DZC]
    if k == COM_GROUND:
        return y[ZC]
    if k == BODY_GROUND:
        return body_clearance(y, p)
    if k == BODY_GROUND_STANCE:
        return body_clearance(y, p)
    if k == LIFTOFF:
        return y[R] - p[P_R0]
    if k == BOTTOM:
        return y[DR]
    if k == LEG_HORIZONTAL:
        return -math.cos(y[AL])
    if k == LEG_COLLAPSED:
        return y[R] - MIN_LEG_FRACTION * p[P_R0]
    # CONTACT_LOST: normal ground force
    return ground_force(y, p, u)[1]


@njit(cache=True, error_model="numpy")
def guard(k, t, y, p):
    """Guard values of the passive robot."""
    return actuated_guard(k, t, y, p, NO_INPUT)


@njit(cache=True, inline="always", error_model="numpy")
def mu_td(y, p):
    """Energy dissipation coefficient μ_TD = r0 α̇ + cos α ẋ_c + sin α ż_c, eq. (57)."""
    return p[P_R0] * y[DAL] + math.cos(y[AL]) * y[DXC] + math.sin(y[AL]) * y[DZC]


@njit(cache=True, error_model="numpy")
def reset(k, t, y, p, out):
    """Touchdown: eq. (56) with J_l (module docstring). Lift-off: eq. (55),
    ṙ⁺ = 0 with the COM from the stance kinematics. Others: identity."""
    out[:] = y
    if k == TOUCHDOWN:  # μ_TD of eq. (57) stopped by the impact
        out[DXC], out[DZC], out[DAL], out[DR] = touchdown_impact(
            p[P_M], p[P_JL], p[P_R0], y[AL], y[DXC], y[DZC], y[DAL]
        )
        out[R] = p[P_R0]
    elif k == LIFTOFF:
        out[ZC], out[DXC], out[DZC] = liftoff(y[AL], y[DAL], y[R], y[DR])
        out[R] = p[P_R0]
        out[DR] = 0.0


@njit(cache=True, error_model="numpy")
def max_step(mode, y, p):
    """In flight the leg may rotate at most 0.1 rad per step. With
    θ = φ − α oscillating at Ω_h (eq. (69)), |α̇| stays below
    |α̇| + 2|θ̇| + Ω_h|θ| (passive flight; re-evaluated at every step)."""
    if mode != FLIGHT:
        return np.inf
    omega = math.sqrt(p[P_KH] * (1.0 / p[P_JB] + 1.0 / p[P_JL]))
    th, dth = y[PH] - y[AL], y[DPH] - y[DAL]
    w = abs(y[DAL]) + 2.0 * abs(dth) + omega * abs(th)
    if w > 0.0:
        return MAX_ROTATION / w
    return np.inf


# ----------------------------------------------------------------- closed-form flight


@njit(cache=True, inline="always", error_model="numpy")
def _hip_oscillator(tau, psi0, dpsi0, c, w2):
    """(ψ, ψ̇)(τ) of ψ̈ + c ψ̇ + w² ψ = 0 (ψ = α − φ in passive flight, S eq. (93)
    with the damper: c = κ C_h, w² = κ K_h, κ = 1/J_l + 1/J_b); under-, critically
    and over-damped alike through C = cos βτ, S = sin βτ/β with β² = w² − c²/4
    (cosh, sinh for β² < 0; 1, τ for β = 0), each times e^{−cτ/2}; over-damped,
    e^{−cτ/2} cosh βτ = ½ e^{(β − c/2)τ} (1 + e^{−2βτ}) with β − c/2 = −w²/(β + c/2),
    so a large damping c does not overflow cosh into inf · 0."""
    b2 = w2 - 0.25 * c * c
    if b2 < 0.0:  # over-damped: e cosh βτ and e sinh βτ / β without overflow
        b = math.sqrt(-b2)
        e1 = math.exp(-w2 / (b + 0.5 * c) * tau)  # e^{(β − c/2) τ}, the slow root
        eC = 0.5 * e1 * (1.0 + math.exp(-2.0 * b * tau))
        eS = -0.5 * e1 * math.expm1(-2.0 * b * tau) / b
    else:
        e = math.exp(-0.5 * c * tau)
        if b2 > 0.0:
            b = math.sqrt(b2)
            eC, eS = e * math.cos(b * tau), e * math.sin(b * tau) / b
        else:
            eC, eS = e, e * tau
    psi = psi0 * eC + (dpsi0 + 0.5 * c * psi0) * eS
    dpsi = dpsi0 * eC - (w2 * psi0 + 0.5 * c * dpsi0) * eS
    return psi, dpsi


@njit(cache=True, inline="always", error_model="numpy")
def _flight_angles(tau, y0, p):
    """(α, α̇, φ, φ̇) at τ into a passive flight: σ = J_b φ + J_l α moves
    uniformly (no external torque, eq. (93)), ψ = α − φ oscillates
    (:func:`_hip_oscillator`); α = (σ + J_b ψ)/(J_b + J_l), φ = (σ − J_l ψ)/(J_b + J_l)."""
    J_l, J_b = p[P_JL], p[P_JB]
    kappa = 1.0 / J_l + 1.0 / J_b
    dsig = J_b * y0[DPH] + J_l * y0[DAL]
    sig = J_b * y0[PH] + J_l * y0[AL] + dsig * tau
    psi, dpsi = _hip_oscillator(
        tau, y0[AL] - y0[PH], y0[DAL] - y0[DPH], kappa * p[P_CH], kappa * p[P_KH]
    )
    J = J_b + J_l
    return (
        (sig + J_b * psi) / J,
        (dsig + J_b * dpsi) / J,
        (sig - J_l * psi) / J,
        (dsig - J_l * dpsi) / J,
    )


@njit(cache=True, error_model="numpy")
def flow(mode, tau, y0, p, out):
    """Closed-form passive flight: ballistic COM, r = r0, the angles of
    :func:`_flight_angles`."""
    out[:] = y0
    out[XC] = y0[XC] + y0[DXC] * tau
    out[ZC] = y0[ZC] + y0[DZC] * tau - 0.5 * p[P_G] * tau * tau
    out[DZC] = y0[DZC] - p[P_G] * tau
    out[AL], out[DAL], out[PH], out[DPH] = _flight_angles(tau, y0, p)


@njit(cache=True, inline="always", error_model="numpy")
def _rate_bounds(y0, p):
    """Bounds on |α̇|, |α̈| and |φ̇| over a passive flight: the hip oscillator's
    energy ½ψ̇² + ½w²ψ² never grows (c ≥ 0), so |ψ̇| ≤ v = sqrt(2 E0) and
    |ψ̈| ≤ w²|ψ| + c|ψ̇| ≤ (w + c) v."""
    J_l, J_b = p[P_JL], p[P_JB]
    kappa = 1.0 / J_l + 1.0 / J_b
    c, w2 = kappa * p[P_CH], kappa * p[P_KH]
    psi0, dpsi0 = y0[AL] - y0[PH], y0[DAL] - y0[DPH]
    v = math.sqrt(dpsi0 * dpsi0 + w2 * psi0 * psi0)
    dsig = abs(J_b * y0[DPH] + J_l * y0[DAL])
    J = J_b + J_l
    return (dsig + J_b * v) / J, J_b * (math.sqrt(w2) + c) * v / J, (dsig + J_l * v) / J


@njit(cache=True, inline="always", error_model="numpy")
def _foot_height(tau, y0, p):
    """Foot height h = z_c − r0 cos α and h' in passive flight."""
    g, r0 = p[P_G], p[P_R0]
    al, dal, _, _ = _flight_angles(tau, y0, p)
    h = y0[ZC] + y0[DZC] * tau - 0.5 * g * tau * tau - r0 * math.cos(al)
    return h, y0[DZC] - g * tau + r0 * math.sin(al) * dal


@njit(cache=True, inline="always", error_model="numpy")
def _body_clearance_at(tau, y0, p):
    """z_c − l_b |sin φ| at τ into a passive flight."""
    _, _, ph, _ = _flight_angles(tau, y0, p)
    return y0[ZC] + y0[DZC] * tau - 0.5 * p[P_G] * tau * tau - p[P_LB] * abs(math.sin(ph))


@njit(cache=True, error_model="numpy")
def _body_ground_time(y0, p):
    """Earliest τ at which z_c − l_b |sin φ| reaches 0: |sin φ| is not smooth, so
    safe steps use its Lipschitz bound l_b |φ̇|max on the lower bound
    b + (ż − L) s − g s²/2 of the clearance (never past a root)."""
    g, l_b = p[P_G], p[P_LB]
    L = l_b * _rate_bounds(y0, p)[2]
    tau_max = com_ground_time(y0[ZC], y0[DZC], g)
    tau = 0.0
    tol = 1e-16 * p[P_R0]
    b = body_clearance(y0, p)
    for _ in range(100000):
        rate = y0[DZC] - g * tau - L
        s = (rate + math.sqrt(rate * rate + 2.0 * g * max(b, 0.0))) / g
        if b <= tol or s <= 1e-15 * (1.0 + tau):  # at the root, to rounding
            break
        tau += s
        if tau > tau_max:
            return np.inf
        b = _body_clearance_at(tau, y0, p)
    for _ in range(64):  # report the post-trigger side (half-open rule)
        if b <= 0.0:
            break
        tau = np.nextafter(tau, np.inf)
        b = _body_clearance_at(tau, y0, p)
    return tau if tau > 0.0 else np.inf


@njit(error_model="numpy")  # cached within the kernels that bind it
def event_time(k, y0, p):
    """Exact firing times of the flight guards from the closed-form flight."""
    g, r0 = p[P_G], p[P_R0]
    if k == TOUCHDOWN:  # h'' in [−g − r0 (|α̈| + α̇²), r0 (|α̈| + α̇²) − g]
        dal_max, ddal_max, _ = _rate_bounds(y0, p)
        curvature = r0 * (ddal_max + dal_max * dal_max)
        return first_touchdown(_foot_height, y0, p, y0[ZC], y0[DZC], g, r0, curvature, r0)
    if k == APEX:
        return apex_time(y0[DZC], g)
    if k == COM_GROUND:
        return com_ground_time(y0[ZC], y0[DZC], g)
    if k == BODY_GROUND:
        return _body_ground_time(y0, p) if body_clearance(y0, p) > 0.0 else np.inf
    return np.inf


SYSTEM = HybridSystem(
    name="monopod",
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


# --------------------------------------------------------------------------- energy


@njit(cache=True, inline="always", error_model="numpy")
def energy_parts(mode, y, p, dK_h=0.0):
    """(translational kinetic, rotational kinetic, gravitational, leg spring,
    hip spring) energy; the leg spring with its preload, ½ K_r (r − r0 − m g/K_r)²,
    the hip spring ½ (K_h + ΔK_h) (φ − α)²."""
    m, K_r, r0, g, J_l, J_b, K_h = p[P_M], p[P_KR], p[P_R0], p[P_G], p[P_JL], p[P_JB], p[P_KH]
    al, dal, ph, dph, r = y[AL], y[DAL], y[PH], y[DPH], y[R]
    if mode == STANCE:
        return stance_energy_parts(m, K_r, r0, g, J_l, J_b, K_h, dK_h, al, dal, ph, dph, r, y[DR])
    trans = 0.5 * m * (y[DXC] * y[DXC] + y[DZC] * y[DZC])
    rot, leg, hip = _joint_parts(m, K_r, r0, g, J_l, J_b, K_h, dK_h, al, dal, ph, dph, r)
    return trans, rot, m * g * y[ZC], leg, hip


@njit(cache=True, inline="always", error_model="numpy")
def _joint_parts(m, K_r, r0, g, J_l, J_b, K_h, dK_h, alpha, alphad, phi, phid, r):
    """(rotational kinetic, leg spring, hip spring) energy, one formula in both
    phases."""
    rot = 0.5 * (J_l * alphad * alphad + J_b * phid * phid)
    deflection = r - r0 - m * g / K_r
    hip = phi - alpha
    return rot, 0.5 * K_r * deflection**2, 0.5 * (K_h + dK_h) * hip * hip


@njit(cache=True, inline="always", error_model="numpy")
def stance_energy_parts(m, K_r, r0, g, J_l, J_b, K_h, dK_h, alpha, alphad, phi, phid, r, rd):
    """:func:`energy_parts` in stance from named values (a controller passes
    them from its declared layout, :mod:`hopsim.control.layout`)."""
    trans = 0.5 * m * (rd * rd + r * r * alphad * alphad)
    rot, leg, hip = _joint_parts(m, K_r, r0, g, J_l, J_b, K_h, dK_h, alpha, alphad, phi, phid, r)
    return trans, rot, m * g * (r * math.cos(alpha)), leg, hip


@njit(cache=True, inline="always", error_model="numpy")
def stance_energy(m, K_r, r0, g, J_l, J_b, K_h, dK_h, alpha, alphad, phi, phid, r, rd):
    """Total energy E in stance (the sum of :func:`stance_energy_parts`)."""
    a, b, c, d, e = stance_energy_parts(
        m, K_r, r0, g, J_l, J_b, K_h, dK_h, alpha, alphad, phi, phid, r, rd
    )
    return a + b + c + d + e


@njit(cache=True, inline="always", error_model="numpy")
def energy(mode, y, p, dK_h=0.0):
    """Total energy E (the sum of :func:`energy_parts`)."""
    a, b, c, d, e = energy_parts(mode, y, p, dK_h)
    return a + b + c + d + e


@njit(cache=True, inline="always", error_model="numpy")
def foot_momentum(mode, y, p):
    """Angular momentum about the foot: (J_l + m r²) α̇ + J_b φ̇ in stance; in
    flight about the point where the foot would land,
    J_l α̇ + J_b φ̇ − m r0 (sin α ż_c + cos α ẋ_c), which touchdown conserves."""
    m, r0 = p[P_M], p[P_R0]
    rot = p[P_JB] * y[DPH]
    if mode == STANCE:
        return (p[P_JL] + m * y[R] * y[R]) * y[DAL] + rot
    s, c = math.sin(y[AL]), math.cos(y[AL])
    return p[P_JL] * y[DAL] + rot - m * r0 * (s * y[DZC] + c * y[DXC])


def touchdown_loss(y_minus: np.ndarray, p: np.ndarray) -> float:
    """Energy lost at a touchdown, eq. (58): m J_l μ_TD² / (2 (J_l + m r0²))."""
    m, J_l, r0 = p[P_M], p[P_JL], p[P_R0]
    mu = float(mu_td(np.asarray(y_minus, dtype=float), p))
    return 0.5 * m * J_l * mu * mu / (J_l + m * r0 * r0)


@njit(cache=True, error_model="numpy")
def _observe(y, mode, p, u):
    n = y.shape[0]
    out = np.empty((n, 10))
    for i in range(n):
        yi = y[i]
        a, b, c, d, e = energy_parts(mode[i], yi, p, u[i, 2])
        out[i, 0], out[i, 1], out[i, 2], out[i, 3], out[i, 4] = a, b, c, d, e
        out[i, 5] = foot_momentum(mode[i], yi, p)
        out[i, 6] = mu_td(yi, p)
        if mode[i] == STANCE:
            out[i, 7], out[i, 8] = ground_force(yi, p, u[i])
        else:
            out[i, 7], out[i, 8] = 0.0, 0.0
        out[i, 9] = hip_torque(yi, p, u[i, 0], u[i, 2])
    return out


# --------------------------------------------------------------------------- model


@dataclasses.dataclass(frozen=True)
class MonopodParams(Params):
    """S Table 6, the joint damping of S §5.3.6 (Table 10: C_h = 0.001,
    C_r = 0.01; 0 for the passive robot) and the body half-length (not in S)."""

    m: float = param(1.007, "kg", "total mass of body and leg, at the hip", max=MAX_MASS)
    J_l: float = param(0.002, "kg m^2", "leg inertia about the hip", max=MAX_INERTIA)
    J_b: float = param(0.008, "kg m^2", "body inertia about the hip", max=MAX_INERTIA)
    K_r: float = param(
        2000.0, "N/m", "leg spring stiffness (preloaded with m g)", max=MAX_STIFFNESS
    )
    K_h: float = param(1.0, "N m/rad", "hip spring stiffness", strict=False, max=MAX_STIFFNESS)
    r0: float = param(0.23124, "m", "leg rest length", max=MAX_LENGTH)
    g: float = param(9.81, "m/s^2", "gravitational acceleration", max=MAX_GRAVITY)
    C_h: float = param(0.0, "N m s/rad", "hip viscous damping", strict=False, max=MAX_DAMPING)
    C_r: float = param(0.0, "N s/m", "leg viscous damping (stance)", strict=False, max=MAX_DAMPING)
    l_b: float = param(
        0.16, "m", "body half-length (drawing and fall rule)", strict=False, max=MAX_LENGTH
    )


class Monopod(Model):
    name = "monopod"
    title = "planar one-legged robot with body and hip"
    source = "Stivala (2023) §5.1, eq. (53)–(58), Table 6"
    ParamsType = MonopodParams
    system = SYSTEM
    # the touchdown loss (58) is quadratic in μ_TD, which vanishes on a passive gait:
    # periodic gaits keep a multiplier 1 and form families (S Fig. 60)
    gait_families = True
    input_names = INPUT_NAMES
    param_slots = PARAM_SLOTS
    # f does work on ṙ; τ on the hip rate φ̇ − α̇ (the observable "hip_rate")
    input_rates: ClassVar[dict[str, str]] = {"f": "rd", "tau": "hip_rate"}
    dynamics = staticmethod(dynamics)
    actuated_guard = staticmethod(actuated_guard)
    # starts a scenario's [start] table may name (method -> the phase it starts in)
    starts: ClassVar[dict[str, str]] = {
        "approximate_passive_gait": "stance",
        "stance_state": "stance",
    }

    def pack(self) -> np.ndarray:
        pr = self.params
        p = np.zeros(N_P)
        p[P_M], p[P_JL], p[P_JB], p[P_KR], p[P_KH] = pr.m, pr.J_l, pr.J_b, pr.K_r, pr.K_h
        p[P_R0], p[P_G], p[P_CH], p[P_CR], p[P_LB] = pr.r0, pr.g, pr.C_h, pr.C_r, pr.l_b
        return p

    def default_state(self) -> dict[str, float]:
        pr = self.params
        return {
            "x_c": 0.0,
            "xd_c": 0.0,
            "z_c": 1.2 * pr.r0,
            "zd_c": 0.0,
            "alpha": 0.0,
            "alphad": 0.0,
            "phi": 0.0,
            "phid": 0.0,
            "r": pr.r0,
            "rd": 0.0,
        }

    # ------------------------------------------------------------------ §5.3.1
    def hip_frequency(self) -> float:
        """Ω_h = sqrt(K_h (1/J_b + 1/J_l)), eq. (69)."""
        pr = self.params
        return math.sqrt(pr.K_h * (1.0 / pr.J_b + 1.0 / pr.J_l))

    def approximate_touchdown_speed(self) -> float:
        """ż_c0 = −g π/2 (2/Ω_h − 1/Ω_r), eq. (71)–(74)."""
        pr = self.params
        omega_h = self.hip_frequency()
        if omega_h <= 0.0:
            raise ParameterError("the approximate passive gait needs a hip spring: K_h > 0")
        omega_r = math.sqrt(pr.K_r / pr.m)
        t_f = math.pi * (2.0 / omega_h - 1.0 / omega_r)
        if t_f <= 0.0:
            raise ParameterError(
                f"eq. (72) gives no flight (T_f = {t_f:.4g} s): the hip oscillation "
                "(Ω_h) must be slower than twice the leg's (Ω_r); lower K_h or raise J_b, J_l"
            )
        return -0.5 * pr.g * t_f

    def approximate_passive_gait(
        self, xd_c: float, alpha: float, zd_c: float | None = None
    ) -> np.ndarray:
        """The TD⁺ stance state of the approximate passive gait, eq. (69)–(78):
        r = r0, ż_c0 from eq. (74) (unless given), α̇0 from μ_TD = 0 (75),
        φ0 = −J_l α0/J_b (76), φ̇0 = −J_l α̇0/J_b (77), ṙ0 from (78); x_c = 0."""
        pr = self.params
        dz = self.approximate_touchdown_speed() if zd_c is None else float(zd_c)
        dx, al = float(xd_c), float(alpha)
        s, c = math.sin(al), math.cos(al)
        dal = -(dx * c + dz * s) / pr.r0
        return self.stance_state(
            alpha=al,
            alphad=dal,
            phi=-pr.J_l / pr.J_b * al,
            phid=-pr.J_l / pr.J_b * dal,
            rd=dz * c - dx * s,
        )

    def stance_state(
        self,
        alpha: float,
        alphad: float,
        phi: float,
        phid: float,
        rd: float,
        r: float | None = None,
        x_c: float = 0.0,
    ) -> np.ndarray:
        """A stance state from the leg and body coordinates (S Table 9 gives a
        start this way); the COM follows from the foot on the ground:
        z_c = r cos α, ẋ_c = −ṙ sin α − r α̇ cos α, ż_c = ṙ cos α − r α̇ sin α.
        ``r`` defaults to r0 (the state just after a touchdown)."""
        r = self.params.r0 if r is None else float(r)
        return self.state(
            x_c=x_c,
            **foot_on_ground(alpha, alphad, r, rd),
            alpha=alpha,
            alphad=alphad,
            phi=phi,
            phid=phid,
            r=r,
            rd=rd,
        )

    # ------------------------------------------------------------------ sections
    def sections(self) -> dict[str, Section]:
        """``apex``: ż_c = 0 in flight, reduced to (ẋ_c, z_c, α, α̇, φ, φ̇);
        ``touchdown``: after the impact (TD⁺, as S Fig. 60 uses), reduced to
        (α, α̇, φ, φ̇, ṙ) with r = r0 and the COM from the stance kinematics."""
        r0 = self.params.r0
        apex = Section(
            "apex",
            "apex",
            "flight",
            ("xd_c", "z_c", "alpha", "alphad", "phi", "phid"),
            {"x_c": 0.0, "zd_c": 0.0, "r": r0, "rd": 0.0},
            angles=("alpha", "phi"),
        )

        def stance_com(v: dict[str, float]) -> dict[str, float]:
            return foot_on_ground(v["alpha"], v["alphad"], r0, v["rd"])

        touchdown = Section(
            "touchdown",
            "touchdown",
            "stance",
            ("alpha", "alphad", "phi", "phid", "rd"),
            {"x_c": 0.0, "r": r0},
            after=True,
            angles=("alpha", "phi"),
            complete=stance_com,
        )
        return {"apex": apex, "touchdown": touchdown}

    def validate_state(self, y: np.ndarray, mode: int) -> None:
        pr = self.params
        p = self.pack()
        if body_clearance(y, p) < 0.0:
            raise ParameterError(
                f"initial state has the body below the ground (z_c − l_b |sin φ| = "
                f"{body_clearance(y, p):.4g} m); raise z_c or change phi"
            )
        if mode == FLIGHT:
            check_flight_leg(y[ZC], y[AL], y[R], y[DR], pr.r0)
        else:
            check_stance_leg(y, STATE_NAMES, y[AL], y[DAL], y[R], y[DR], pr.r0)

    def observables(
        self, y: np.ndarray, mode: np.ndarray, u: np.ndarray | None = None
    ) -> dict[str, np.ndarray]:
        """Foot, energy parts (:func:`energy_parts`), ground reaction force
        m (ẍ_c, z̈_c + g) in stance (0 in flight), l_f (:func:`foot_momentum`),
        μ_TD (eq. (57)), the hip deflection φ − α, its rate and the net hip torque
        on the body; ``u`` holds (τ, f, ΔK_h) per sample when a controller acts."""
        p = self.pack()
        y = np.ascontiguousarray(y, dtype=float)
        mode = np.asarray(mode, dtype=np.int64)
        u = np.zeros((len(y), 3)) if u is None else np.ascontiguousarray(u, dtype=float)
        if u.shape != (len(y), len(INPUT_NAMES)):
            raise ParameterError(
                f"inputs must be N × {len(INPUT_NAMES)} ({', '.join(INPUT_NAMES)}), got {u.shape}"
            )
        o = _observe(y, mode, p, u)
        x_foot, z_foot = foot_position(y[:, XC], y[:, ZC], y[:, AL], y[:, R])
        return {
            "x_foot": x_foot,
            "z_foot": z_foot,
            "E_kin_trans": o[:, 0],
            "E_kin_rot": o[:, 1],
            "E_grav": o[:, 2],
            "E_spring": o[:, 3],
            "E_hip": o[:, 4],
            "E_total": o[:, :5].sum(axis=1),
            "F_x": o[:, 7],
            "F_z": o[:, 8],
            "l_f": o[:, 5],
            "mu_TD": o[:, 6],
            "hip_angle": y[:, PH] - y[:, AL],
            "hip_rate": y[:, DPH] - y[:, DAL],
            "hip_torque": o[:, 9],
        }

    def drawing(self, y: np.ndarray, mode: int) -> dict[str, np.ndarray]:
        """Hip (= COM), foot, the two body ends and the hip spring's two anchors
        (a short arm on the body and one on the leg, a quarter of l_b long)."""
        pr = self.params
        s, c = math.sin(y[AL]), math.cos(y[AL])
        hip = np.array([y[XC], y[ZC]])
        body = np.array([math.cos(y[PH]), math.sin(y[PH])])
        leg = np.array([s, -c])
        arm = 0.25 * pr.l_b
        return {
            "com": hip,
            "hip": hip,
            "foot": hip + y[R] * leg,
            "body_front": hip + pr.l_b * body,
            "body_rear": hip - pr.l_b * body,
            "hip_spring_body": hip - arm * np.array([-body[1], body[0]]),
            "hip_spring_leg": hip + arm * leg,
        }
