"""The one-dimensional hopper of Stivala (2023) §3.1, eq. (5)–(12), Table 2.

Three point masses on a vertical line: the trunk m0 at the base height z_b, the
thigh m1 at z_b − l/2 (moving with the trunk) and the shank m2 at
z_b − q − 3l/2, which carries the foot z_f = z_b − q − 2l (eq. (7)). The
prismatic joint q holds a spring that acts on r = z_c − z_f, the distance from
the centre of mass (eq. (6)) to the foot, r = J_rq q + 2l − (l m1/2 + 3l m2/2)/m
with J_rq = ∂r/∂q = (m0 + m1)/m (eq. (8)), a damper C_q q̇ that acts in flight
only (S §3.1 and §3.3.1) and an actuator force f along q (the input u = (f,)).

State y = [z_b, ż_b, q, q̇] in both phases.

* Flight: eq. (5) corrected (below), M [z̈_b, q̈] = [−m g, m2 g + F_j] with
  F_j = f − C_q q̇ − F_el the joint force and F_el = J_rq K_r (r − r0).
* Stance: the foot is fixed, so z_b = q + 2l + z_f with z_f = 0 and ż_b = q̇;
  q follows eq. (9) and z_b is integrated with the same rates (ż_b = q̇,
  z̈_b = q̈), which keeps the foot on the ground and ż_b = q̇ along the whole
  stance (the slots stay consistent; energies and forces use one formula).
* Touchdown: z_f = 0 falling, jump map eq. (11): q̇⁺ = ż_b⁻, ż_b⁺ = ż_b⁻ (the
  shank stops, ż_f⁺ = ż_b⁺ − q̇⁺ = 0), losing ½ m2 (ż_f⁻)² (eq. (12)).
* Lift-off: the ground force N_z = m2 g − F_el + f (eq. (10)) reaches 0.

False landings and chattering (S §3.2, eq. (19)). A touchdown with N_z⁺ < 0 is
a *false landing*: the ground would have to pull, so the hopper cannot enter
stance; with the trunk falling (q̇⁺ = ż_b⁻ < 0) it cannot take off either, since
in flight f = 0 and the damper push the foot back into the ground. The phases
would switch at one instant without end (chattering, Zeno behaviour). The
half-open trigger rule lets no guard fire at the very start of a phase, so the
engine cannot log that switching; it is caught where it starts instead: the
stance guard ``false_landing`` is violated at the start of such a stance and the
run ends with ``Status.CHATTERING``, the reason naming the false landing. A
lift-off after which the flight forces push the foot back (possible when the
controller pulls at lift-off) is caught by the flight guard ``foot_sinks`` (the
foot 1 nm below the ground), with the same status.

Grazing lift-offs. Without input the exact model never quite stops: once the
energy nears the lift-off threshold every hop is shorter than the one before
(the excess energy shrinks by a few percent per hop). Lift-offs are found at the
integrator's step ends, so hops shorter than about one step (≈ 1 ms at the
default tolerances) go unresolved and the hopper stays in stance with a residual
oscillation, as in S Fig. 3–4; in that last stance N_z may dip below 0 by a few
mN (the missed hop).

Errata (re-derived from eq. (6)–(10), see the symbolic test): eq. (5) as printed
has +m2 off the diagonal of the mass matrix and +m2 g in its second row; the
kinematics (6)–(7), the stance equation (9) and the ground force (10) require
−m2 and −m2 g (the shank moves with ż_b − q̇). Eq. (12) gives the size of the
impact loss; E⁺ − E⁻ = −½ m2 (q̇⁻ − ż_b⁻)².
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

import numpy as np

from ..hybrid.outcomes import Status
from ..hybrid.system import Guard, HybridSystem, Phase, indices
from ..jit import njit
from ..params import (
    MAX_DAMPING,
    MAX_GRAVITY,
    MAX_LENGTH,
    MAX_MASS,
    MAX_STIFFNESS,
    ParameterError,
    Params,
    param,
)
from .base import Model

# state
ZB, DZB, Q, DQ = range(4)
STATE_NAMES = ("z_b", "zd_b", "q", "qd")

# flat parameter array
P_M0, P_M1, P_M2, P_KR, P_CQ, P_R0, P_L, P_G = range(8)
PARAM_SLOTS = ("m0", "m1", "m2", "K_r", "C_q", "r0", "l", "g")  # names of pack()
N_P = 8

PHASES = (
    Phase("flight", max_duration=60.0, overrun=Status.NO_TOUCHDOWN),
    # no damping in stance: a hopper without energy to lift off stays in stance for good
    Phase("stance", max_duration=np.inf, overrun=Status.STUCK),
)

GUARDS = (
    Guard("touchdown", "flight", -1, "stance", description="foot height z_f reaches 0"),
    Guard("apex", "flight", -1, "flight", description="ż_c = 0, top of the flight"),
    Guard(
        "foot_sinks",
        "flight",
        -1,
        None,
        kind="chattering",
        outcome=Status.CHATTERING,
        description="the hopper cannot leave stance (S §3.2): after lift-off f = 0 and the "
        "damper push the foot back below the ground",
    ),
    Guard("liftoff", "stance", -1, "flight", description="ground force N_z = 0 (S eq. (10))"),
    Guard("bottom", "stance", +1, "stance", description="q̇ = 0, maximum compression"),
    Guard.fall("leg_collapsed", "stance", -1, "leg compressed below 1 % of r0"),
    Guard(
        "false_landing",
        "stance",
        -1,
        None,
        kind="false_landing",
        outcome=Status.CHATTERING,
        start_violation=Status.CHATTERING,
        description="false landing (S §3.2, eq. (19)): the hopper cannot enter stance, as N_z < 0",
    ),
)
# index constants by name, so they follow the declarations above
FLIGHT, STANCE = indices(PHASES, "flight", "stance")
(
    TOUCHDOWN,
    APEX,
    FOOT_SINKS,
    LIFTOFF,
    BOTTOM,
    LEG_COLLAPSED,
    FALSE_LANDING,
) = indices(
    GUARDS,
    "touchdown",
    "apex",
    "foot_sinks",
    "liftoff",
    "bottom",
    "leg_collapsed",
    "false_landing",
)
INPUT_NAMES = ("f",)  # force on the prismatic joint [N], positive along q
NO_INPUT = (0.0,)
SINK_DEPTH = 1e-9  # m: a foot this far below the ground in flight cannot take off
MIN_LEG_FRACTION = 0.01  # stance fall rule: r below 1 % of r0


# A function ``name_of`` takes named values (a controller passes them from its
# declared layout, :mod:`hopsim.control.layout`); ``name(y, p)`` reads them
# from this model's state and parameter arrays.


@njit(cache=True, inline="always")
def leg_length_of(m0, m1, m2, link, q):
    """r = z_c − z_f from eq. (6)–(7): J_rq q + 2l − (l m1/2 + 3 l m2/2)/m."""
    m = m0 + m1 + m2
    return (m0 + m1) / m * q + 2.0 * link - (0.5 * link * m1 + 1.5 * link * m2) / m


@njit(cache=True, inline="always")
def leg_length(y, p):
    """:func:`leg_length_of` this state."""
    return leg_length_of(p[P_M0], p[P_M1], p[P_M2], p[P_L], y[Q])


@njit(cache=True, inline="always")
def com_height_of(m0, m1, m2, link, z_b, q):
    """z_c, eq. (6)."""
    return z_b - (0.5 * link * m1 + (1.5 * link + q) * m2) / (m0 + m1 + m2)


@njit(cache=True, inline="always")
def com_height(y, p):
    """:func:`com_height_of` this state."""
    return com_height_of(p[P_M0], p[P_M1], p[P_M2], p[P_L], y[ZB], y[Q])


@njit(cache=True, inline="always")
def foot_height(y, p):
    """z_f = z_b − q − 2l, eq. (7)."""
    return y[ZB] - y[Q] - 2.0 * p[P_L]


@njit(cache=True, inline="always")
def spring_force_of(m0, m1, m2, K_r, r0, link, q):
    """F_el = J_rq K_r (r − r0), the spring force along q (eq. (5), (8))."""
    return (m0 + m1) / (m0 + m1 + m2) * K_r * (leg_length_of(m0, m1, m2, link, q) - r0)


@njit(cache=True, inline="always")
def spring_force(y, p):
    """:func:`spring_force_of` this state."""
    return spring_force_of(p[P_M0], p[P_M1], p[P_M2], p[P_KR], p[P_R0], p[P_L], y[Q])


@njit(cache=True, inline="always")
def ground_force(y, p, f):
    """N_z = m2 g − F_el + f, eq. (10) (meaningful in stance)."""
    return p[P_M2] * p[P_G] - spring_force(y, p) + f


@njit(cache=True, inline="always")
def dynamics(mode, t, y, p, u, dy):
    """Flight: eq. (5) corrected (module docstring) with the damper; stance:
    eq. (9) with C_q = 0 and z_b moving with q (ż_b = q̇, z̈_b = q̈)."""
    m0, m1, m2, g = p[P_M0], p[P_M1], p[P_M2], p[P_G]
    f = u[0]
    m_up = m0 + m1
    f_el = spring_force(y, p)
    if mode == FLIGHT:
        f_j = f - p[P_CQ] * y[DQ] - f_el  # joint force: up on the trunk, down on the shank
        dy[ZB] = y[DZB]
        dy[DZB] = -g + f_j / m_up
        dy[Q] = y[DQ]
        dy[DQ] = f_j * (1.0 / m_up + 1.0 / m2)
        return
    qdd = (f - f_el) / m_up - g
    dy[ZB] = y[DQ]
    dy[DZB] = qdd
    dy[Q] = y[DQ]
    dy[DQ] = qdd


@njit(cache=True)
def vector_field(mode, t, y, p, dy):
    """The passive hopper: :func:`dynamics` with f = 0."""
    dynamics(mode, t, y, p, NO_INPUT, dy)


@njit(cache=True, inline="always")
def actuated_guard(k, t, y, p, u):
    """Guard values with the joint force u = (f,); see :data:`GUARDS`."""
    if k == TOUCHDOWN:
        return foot_height(y, p)
    if k == APEX:  # ż_c = ż_b − m2 q̇ / m
        return y[DZB] - p[P_M2] / (p[P_M0] + p[P_M1] + p[P_M2]) * y[DQ]
    if k == FOOT_SINKS:
        return foot_height(y, p) + SINK_DEPTH
    if k == LIFTOFF:
        return ground_force(y, p, u[0])
    if k == BOTTOM:
        return y[DQ]
    if k == LEG_COLLAPSED:
        return leg_length(y, p) - MIN_LEG_FRACTION * p[P_R0]
    # FALSE_LANDING: never crosses (≤ 0 throughout); strictly past only if N_z < 0
    return min(ground_force(y, p, u[0]), 0.0)


@njit(cache=True)
def guard(k, t, y, p):
    """Guard values of the passive hopper."""
    return actuated_guard(k, t, y, p, NO_INPUT)


@njit(cache=True)
def reset(k, t, y, p, out):
    """Touchdown: eq. (11), q̇⁺ = ż_b⁻ and ż_b⁺ = ż_b⁻. Lift-off: the state is
    continuous (ż_f = 0 at lift-off). Apex and bottom are observations."""
    out[:] = y
    if k == TOUCHDOWN:
        out[DQ] = y[DZB]
        out[DZB] = y[DZB]


SYSTEM = HybridSystem(
    name="hopper1d",
    state_names=STATE_NAMES,
    phases=PHASES,
    guards=GUARDS,
    vector_field=vector_field,
    guard=guard,
    reset=reset,
)


# --------------------------------------------------------------------------- energy


@njit(cache=True, inline="always")
def energy_parts_of(m0, m1, m2, K_r, r0, link, g, z_b, zd_b, q, qd):
    """(kinetic, gravitational, spring) energy: ½(m0 + m1) ż_b² + ½ m2 (ż_b − q̇)²,
    m g z_c (eq. (6)) and ½ K_r (r − r0)². One formula for both phases (in
    stance ż_b = q̇ and the shank is at rest)."""
    vs = zd_b - qd
    kin = 0.5 * (m0 + m1) * zd_b * zd_b + 0.5 * m2 * vs * vs
    grav = (m0 + m1 + m2) * g * com_height_of(m0, m1, m2, link, z_b, q)
    dr = leg_length_of(m0, m1, m2, link, q) - r0
    return kin, grav, 0.5 * K_r * dr * dr


@njit(cache=True, inline="always")
def energy_of(m0, m1, m2, K_r, r0, link, g, z_b, zd_b, q, qd):
    """Total energy E (the sum of :func:`energy_parts_of`)."""
    a, b, c = energy_parts_of(m0, m1, m2, K_r, r0, link, g, z_b, zd_b, q, qd)
    return a + b + c


@njit(cache=True, inline="always")
def energy_parts(y, p):
    """:func:`energy_parts_of` this state."""
    return energy_parts_of(p[P_M0], p[P_M1], p[P_M2], p[P_KR], p[P_R0], p[P_L], p[P_G],
                           y[ZB], y[DZB], y[Q], y[DQ])  # fmt: skip


@njit(cache=True, inline="always")
def energy(y, p):
    """Total energy E (the sum of :func:`energy_parts`)."""
    a, b, c = energy_parts(y, p)
    return a + b + c


def impact_loss(y_minus: np.ndarray, p: np.ndarray) -> float:
    """Energy lost at a touchdown, eq. (12) in closed form: E⁻ − E⁺ =
    ½ m2 (q̇⁻ − ż_b⁻)² (the kinetic energy of the shank, which stops)."""
    return 0.5 * p[P_M2] * (y_minus[DQ] - y_minus[DZB]) ** 2


@njit(cache=True)
def desired_energy(p, z_des):
    """E_des of eq. (16)–(18): the energy at lift-off that, once the damper has
    removed the joint oscillation, gives an apex with z_c = z_des:
    (m + m_r*) g z_des − m_r* g (r0 + m_TO g / K_r) + m_TO² g² / (2 K_r),
    m_r* = m_TO = m2 m / (m0 + m1)."""
    m0, m1, m2, K_r, r0, g = p[P_M0], p[P_M1], p[P_M2], p[P_KR], p[P_R0], p[P_G]
    m = m0 + m1 + m2
    m_to = m2 * m / (m0 + m1)
    return (m + m_to) * g * z_des - m_to * g * (r0 + m_to * g / K_r) + (m_to * g) ** 2 / (2 * K_r)


@njit(cache=True)
def _observe(y, mode, p, u):
    n = y.shape[0]
    out = np.empty((n, 8))
    for i in range(n):
        yi = y[i]
        kin, grav, spring = energy_parts(yi, p)
        out[i, 0], out[i, 1], out[i, 2] = kin, grav, spring
        out[i, 3] = com_height(yi, p)
        out[i, 4] = foot_height(yi, p)
        out[i, 5] = leg_length(yi, p)
        out[i, 6] = spring_force(yi, p)
        out[i, 7] = ground_force(yi, p, u[i, 0]) if mode[i] == STANCE else 0.0
    return out


# --------------------------------------------------------------------------- model


@dataclasses.dataclass(frozen=True)
class Hopper1DParams(Params):
    """S Table 2."""

    m0: float = param(0.957, "kg", "trunk mass", max=MAX_MASS)
    m1: float = param(0.0, "kg", "thigh mass (moves with the trunk)", strict=False, max=MAX_MASS)
    m2: float = param(0.05, "kg", "shank mass (moves with the foot)", max=MAX_MASS)
    K_r: float = param(2000.0, "N/m", "spring stiffness along r", max=MAX_STIFFNESS)
    C_q: float = param(
        15.0, "N s/m", "joint damping, active in flight only", strict=False, max=MAX_DAMPING
    )
    r0: float = param(0.23124, "m", "spring rest length", max=MAX_LENGTH)
    l: float = param(0.12, "m", "link length", max=MAX_LENGTH)  # noqa: E741 - the thesis's name
    g: float = param(9.81, "m/s^2", "gravitational acceleration", max=MAX_GRAVITY)


class Hopper1D(Model):
    name = "hopper1d"
    title = "1D hopper, three masses, spring and flight damper"
    source = "Stivala (2023) §3.1, eq. (5)–(12), Table 2"
    ParamsType = Hopper1DParams
    system = SYSTEM
    input_names = INPUT_NAMES
    param_slots = PARAM_SLOTS
    dynamics = staticmethod(dynamics)
    actuated_guard = staticmethod(actuated_guard)
    # the rate each input does work on: the input power is f q̇ (eq. (14))
    input_rates: ClassVar[dict[str, str]] = {"f": "qd"}

    def pack(self) -> np.ndarray:
        pr = self.params
        p = np.zeros(N_P)
        p[P_M0], p[P_M1], p[P_M2], p[P_KR] = pr.m0, pr.m1, pr.m2, pr.K_r
        p[P_CQ], p[P_R0], p[P_L], p[P_G] = pr.C_q, pr.r0, pr.l, pr.g
        return p

    def default_state(self) -> dict[str, float]:
        """The start of S §3.3.2 and §3.3.3: at rest in flight, z_b = 0.34 m, q = 0."""
        return {"z_b": 0.34, "zd_b": 0.0, "q": 0.0, "qd": 0.0}

    def desired_energy(self, z_des: float) -> float:
        """E_des for an apex at z_c = z_des, eq. (16)–(18)."""
        return float(desired_energy(self.pack(), float(z_des)))

    def validate_state(self, y: np.ndarray, mode: int) -> None:
        p = self.pack()
        z_f = float(foot_height(y, p))
        if mode == FLIGHT:
            if z_f < 0.0:
                raise ParameterError(
                    f"initial state has the foot {-z_f:.4g} m below the ground "
                    f"(z_f = z_b − q − 2l); raise z_b to at least {y[Q] + 2 * p[P_L]:.6g} m"
                )
        else:
            if abs(z_f) > 1e-12:
                raise ParameterError(
                    f"stance start: the foot must be on the ground, z_b = q + 2l = "
                    f"{y[Q] + 2 * p[P_L]:.12g} m, got z_b = {y[ZB]:.12g} m"
                )
            if y[DZB] != y[DQ]:
                raise ParameterError(
                    f"stance start: the foot must be at rest, zd_b = qd; got zd_b = "
                    f"{y[DZB]:.6g}, qd = {y[DQ]:.6g}"
                )
        if leg_length(y, p) <= MIN_LEG_FRACTION * p[P_R0]:
            raise ParameterError("initial state has the leg collapsed (r <= 1 % of r0)")

    def observables(
        self, y: np.ndarray, mode: np.ndarray, u: np.ndarray | None = None
    ) -> dict[str, np.ndarray]:
        """COM, foot, r, energy parts (:func:`energy_parts`), the spring force
        F_el, the flight damper force C_q q̇ and the ground force N_z (eq. (10),
        0 in flight; also as F_z); ``u`` holds f per sample under a controller."""
        p = self.pack()
        mode = np.asarray(mode, dtype=np.int64)
        u = np.zeros((len(y), 1)) if u is None else np.ascontiguousarray(u, dtype=float)
        o = _observe(np.ascontiguousarray(y, dtype=float), mode, p, u)
        flight = mode == FLIGHT
        return {
            "z_c": o[:, 3],
            "z_foot": o[:, 4],
            "r": o[:, 5],
            "E_kin_trans": o[:, 0],
            "E_grav": o[:, 1],
            "E_spring": o[:, 2],
            "E_total": o[:, :3].sum(axis=1),
            "F_el": o[:, 6],
            "F_damper": np.where(flight, p[P_CQ] * y[:, DQ], 0.0),
            "N_z": o[:, 7],
            "F_z": o[:, 7],
        }

    def drawing(self, y: np.ndarray, mode: int) -> dict[str, np.ndarray]:
        p = self.pack()
        return {
            "com": np.array([0.0, float(com_height(y, p))]),
            "foot": np.array([0.0, float(foot_height(y, p))]),
            "base": np.array([0.0, float(y[ZB])]),
        }
