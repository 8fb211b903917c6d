"""The SLIP family of Stivala (2023) §4: SLIP, pitching-SLIP and body-SLIP.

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

import dataclasses
import math
from typing import ClassVar

import numpy as np
from numba import njit

from ..hybrid.outcomes import Status
from ..hybrid.roots import first_downcrossing
from ..hybrid.sections import Section
from ..hybrid.system import START_TOLERANCE, Guard, HybridSystem, Phase
from ..params import (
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

# state (S eq. (27))
XC, DXC, ZC, DZC, AL, DAL, R, DR = range(8)
STATE_NAMES = ("x_c", "xd_c", "z_c", "zd_c", "alpha", "alphad", "r", "rd")

# flat parameter array
P_M, P_KR, P_R0, P_G, P_JC, P_PRELOAD, P_FIXED, P_ALPHA_TD = range(8)
PARAM_SLOTS = ("m", "K_r", "r0", "g", "J_c", "preload", "fixed_angle", "alpha_TD")  # pack()
N_P = 8

FLIGHT, STANCE = 0, 1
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
) = range(9)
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
def com_acceleration(y, ddal, ddr, s, c):
    """(ẍ_c, z̈_c) from x_c = x_f − r sin α, z_c = r cos α differentiated twice."""
    dal, r, dr = y[DAL], y[R], y[DR]
    xdd = -ddr * s - 2.0 * dr * dal * c - r * ddal * c + r * dal * dal * s
    zdd = ddr * c - 2.0 * dr * dal * s - r * ddal * s - r * dal * dal * c
    return xdd, zdd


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
    dy[XC] = -dr * s - r * dal * c
    dy[ZC] = dr * c - r * dal * s
    dy[DXC], dy[DZC] = com_acceleration(y, ddal, ddr, s, c)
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
        return y[ZC] - p[P_R0] * math.cos(y[AL])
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
    return p[P_M] * (com_acceleration(y, ddal, ddr, s, c)[1] + p[P_G])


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
    if k == TOUCHDOWN:
        m, J_c, r0 = p[P_M], p[P_JC], p[P_R0]
        s, c = math.sin(y[AL]), math.cos(y[AL])
        mu = r0 * y[DAL] + c * y[DXC] + s * y[DZC]  # eq. (52)
        inertia = J_c + m * r0 * r0
        out[DXC] = y[DXC] - J_c * c / inertia * mu
        out[DZC] = y[DZC] - J_c * s / inertia * mu
        out[DAL] = y[DAL] - m * r0 / inertia * mu
        out[R] = r0
        out[DR] = -s * out[DXC] + c * out[DZC]
    elif k == LIFTOFF:
        al, dal, r, dr = y[AL], y[DAL], y[R], y[DR]
        s, c = math.sin(al), math.cos(al)
        out[DXC] = -dr * s - r * dal * c
        out[DZC] = dr * c - r * dal * s
        out[ZC] = r * c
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


@njit(error_model="numpy")
def _first_touchdown(y0, p):
    """Earliest τ > 0 at which the foot height h(τ) crosses zero downwards
    (:func:`hopsim.hybrid.roots.first_downcrossing`): h'' lies in
    [−g − r0 α̇², r0 α̇² − g]."""
    g, r0 = p[P_G], p[P_R0]
    z0, dz0, da = y0[ZC], y0[DZC], y0[DAL]
    # past this time the COM is more than r0 below ground: the foot surely is too
    tau_max = (dz0 + math.sqrt(dz0 * dz0 + 2.0 * g * (abs(z0) + r0))) / g
    m = r0 * da * da
    return first_downcrossing(_foot_height, y0, p, g + m, max(m - g, 0.0), tau_max, r0)


@njit(error_model="numpy")  # cached within the kernels that bind it
def event_time(k, y0, p):
    """Exact firing times of the flight guards from the closed-form flight."""
    g = p[P_G]
    if k == TOUCHDOWN:
        return _first_touchdown(y0, p)
    if k == APEX:
        return y0[DZC] / g if y0[DZC] > 0.0 else np.inf
    if k == COM_GROUND:
        if y0[ZC] <= 0.0:
            return np.inf
        return (y0[DZC] + math.sqrt(y0[DZC] ** 2 + 2.0 * g * y0[ZC])) / g
    return np.inf


@njit(cache=True, error_model="numpy")
def max_step(mode, y, p):
    """In flight the leg may rotate at most 0.1 rad per step, so that no pair of
    foot-height roots hides inside one step of an integrated flight."""
    if mode == FLIGHT and y[DAL] != 0.0:
        return 0.1 / abs(y[DAL])
    return np.inf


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


# --------------------------------------------------------------------------- models


@njit(cache=True, inline="always", error_model="numpy")
def energy_parts(mode, y, p):
    """(translational kinetic, rotational kinetic, gravitational, spring) energy:
    S eq. (37) (with ½ m r² α̇², CONVENTIONS.md erratum), the leg inertia J_c of
    the body-SLIP and its spring preload, ½ K_r (r − r0 − m g/K_r)² (§4.3.1)."""
    m, K_r, r0, g, J_c, pre = p[P_M], p[P_KR], p[P_R0], p[P_G], p[P_JC], p[P_PRELOAD]
    if mode == STANCE:
        r = y[R]
        trans = 0.5 * m * (y[DR] * y[DR] + r * r * y[DAL] * y[DAL])
        height = r * math.cos(y[AL])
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
        return (J_c + m * y[R] * y[R]) * y[DAL]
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


@dataclasses.dataclass(frozen=True)
class PitchingSLIPParams(Params):
    """S Table 4 (also Table 3 of the SLIP)."""

    m: float = param(1.007, "kg", "point mass", max=MAX_MASS)
    K_r: float = param(2000.0, "N/m", "leg spring stiffness", max=MAX_STIFFNESS)
    r0: float = param(0.23124, "m", "leg rest length", max=MAX_LENGTH)
    g: float = param(9.81, "m/s^2", "gravitational acceleration", max=MAX_GRAVITY)


@dataclasses.dataclass(frozen=True)
class SLIPParams(PitchingSLIPParams):
    """S Table 3 plus the touchdown angle α_TD,des of eq. (23)."""

    alpha_TD: float = param(
        0.35, "rad", "leg angle held in flight", min=-1.5707963, max=1.5707963, strict=False
    )


@dataclasses.dataclass(frozen=True)
class BodySLIPParams(PitchingSLIPParams):
    """S Table 5 (J_c = 0.001 kg m²)."""

    J_c: float = param(0.001, "kg m^2", "leg inertia", strict=False, max=MAX_INERTIA)


class _SLIPFamily(Model):
    system = SYSTEM
    gait_families = True  # (body-SLIP too: its touchdown loss is quadratic in μ_TD)
    input_names = INPUT_NAMES
    param_slots = PARAM_SLOTS
    input_rates: ClassVar[dict[str, str]] = {"f": "rd", "tau": "alphad"}  # S eq. (38)
    dynamics = staticmethod(dynamics)
    actuated_guard = staticmethod(actuated_guard)

    @property
    def derivatives(self):
        """∂f/∂y, ∂g/∂y, ∂R/∂y for exact Jacobians (:mod:`.slip_derivatives`)."""
        from .slip_derivatives import DERIVATIVES

        return DERIVATIVES

    J_c_default = 0.0
    preload = 0.0
    fixed_angle = 0.0

    def pack(self) -> np.ndarray:
        pr = self.params
        p = np.zeros(N_P)
        p[P_M], p[P_KR], p[P_R0], p[P_G] = pr.m, pr.K_r, pr.r0, pr.g
        p[P_JC] = getattr(pr, "J_c", self.J_c_default)
        p[P_PRELOAD] = self.preload
        p[P_FIXED] = self.fixed_angle
        p[P_ALPHA_TD] = getattr(pr, "alpha_TD", 0.0)
        return p

    def default_state(self) -> dict[str, float]:
        pr = self.params
        return {
            "x_c": 0.0,
            "xd_c": 0.0,
            "z_c": 1.2 * pr.r0,
            "zd_c": 0.0,
            "alpha": getattr(pr, "alpha_TD", math.pi),
            "alphad": 0.0,
            "r": pr.r0,
            "rd": 0.0,
        }

    def sections(self) -> dict[str, Section]:
        """``apex``: S eq. (28) with the reduced state (29) (SLIP) or (35);
        ``touchdown``: just after the impact (TD⁺), reduced to the stance
        coordinates (α, α̇, ṙ) with r = r0 and the COM from the stance
        kinematics (α held at α_TD for the SLIP)."""
        r0 = self.params.r0
        leg = {"r": r0, "rd": 0.0}
        if self.fixed_angle:
            apex = Section(
                "apex",
                "apex",
                "flight",
                ("xd_c", "z_c"),
                {"x_c": 0.0, "zd_c": 0.0, "alpha": self.params.alpha_TD, "alphad": 0.0, **leg},
            )
            td_coords: tuple[str, ...] = ("alphad", "rd")
            td_fixed = {"x_c": 0.0, "alpha": self.params.alpha_TD, "r": r0}
        else:
            apex = Section(
                "apex",
                "apex",
                "flight",
                ("xd_c", "z_c", "alpha", "alphad"),
                {"x_c": 0.0, "zd_c": 0.0, **leg},
            )
            td_coords = ("alpha", "alphad", "rd")
            td_fixed = {"x_c": 0.0, "r": r0}

        def stance_com(v: dict[str, float]) -> dict[str, float]:
            s, c = math.sin(v["alpha"]), math.cos(v["alpha"])
            return {
                "z_c": r0 * c,
                "xd_c": -v["rd"] * s - r0 * v["alphad"] * c,
                "zd_c": v["rd"] * c - r0 * v["alphad"] * s,
            }

        touchdown = Section(
            "touchdown", "touchdown", "stance", td_coords, td_fixed, after=True, complete=stance_com
        )
        return {"apex": apex, "touchdown": touchdown}

    def validate_state(self, y: np.ndarray, mode: int) -> None:
        pr = self.params
        if mode == FLIGHT:
            foot = y[ZC] - pr.r0 * math.cos(y[AL])
            # one rule with the flight after a lift-off (:func:`no_foothold`): the
            # SLIP's foot may start below the ground if it rises above it in this flight
            rises = self.fixed_angle and y[DZC] > 0.0 and no_foothold(y, self.pack()) < 0.0
            if foot < 0.0 and not rises:
                raise ParameterError(
                    f"initial state has the foot {-foot:.4g} m below the ground "
                    f"(z_c = {y[ZC]:.4g} m, r0 cos alpha = {pr.r0 * math.cos(y[AL]):.4g} m) "
                    "and it does not rise above it in this flight; raise z_c or change alpha"
                )
            if y[R] != pr.r0 or y[DR] != 0.0:
                raise ParameterError("in flight the leg is at rest: r must be r0 and rd 0")
            if self.fixed_angle and y[DAL] != 0.0:
                raise ParameterError("the SLIP holds its leg in flight: alphad must be 0")
        else:
            if not 0.0 < y[R] <= pr.r0:
                raise ParameterError(f"stance needs 0 < r <= r0 = {pr.r0} m, got r = {y[R]}")
            # the COM slots must be the stance kinematics of (alpha, r) with the foot on the ground
            s, c = math.sin(y[AL]), math.cos(y[AL])
            want = {
                "z_c": y[R] * c,
                "xd_c": -y[DR] * s - y[R] * y[DAL] * c,
                "zd_c": y[DR] * c - y[R] * y[DAL] * s,
            }
            for name, value in want.items():
                if abs(y[STATE_NAMES.index(name)] - value) > 1e-9 * (1.0 + abs(value)):
                    raise ParameterError(
                        f"stance start: {name} = {y[STATE_NAMES.index(name)]:.6g} does not put "
                        f"the foot on the ground; with alpha, alphad, r, rd as given it must be "
                        f"{value:.12g} (z_c = r cos α, ẋ_c = −ṙ sin α − r α̇ cos α, "
                        f"ż_c = ṙ cos α − r α̇ sin α)"
                    )

    def observables(
        self, y: np.ndarray, mode: np.ndarray, u: np.ndarray | None = None
    ) -> dict[str, np.ndarray]:
        """COM and foot, energy parts (:func:`energy_parts`), ground reaction force
        m (ẍ_c, z̈_c + g) in stance, l_f (:func:`foot_momentum`) and μ_TD (eq. (52));
        ``u`` holds the stance inputs (f, τ) per sample when a controller acts."""
        p = self.pack()
        m, g = p[P_M], p[P_G]
        mode = np.asarray(mode, dtype=np.int64)
        u = np.zeros((len(y), 2)) if u is None else np.ascontiguousarray(u, dtype=float)
        acc, parts = _observe(np.ascontiguousarray(y), mode, p, u)
        stance = mode == STANCE
        s, c, r, dal = np.sin(y[:, AL]), np.cos(y[:, AL]), y[:, R], y[:, DAL]
        obs = {
            "x_foot": y[:, XC] + r * s,
            "z_foot": y[:, ZC] - r * c,
            "E_kin_trans": parts[:, 0],
            "E_kin_rot": parts[:, 1],
            "E_grav": parts[:, 2],
            "E_spring": parts[:, 3],
            "E_total": parts[:, :4].sum(axis=1),
            "F_x": np.where(stance, m * acc[:, DXC], 0.0),
            "F_z": np.where(stance, m * (acc[:, DZC] + g), 0.0),
            "l_f": parts[:, 4],
            # touchdown dissipation coefficient, eq. (52): the foot's velocity across
            # the leg; 0 in stance, and at touchdown 0 means no loss
            "mu_TD": r * dal + c * y[:, DXC] + s * y[:, DZC],
        }
        return obs

    def drawing(self, y: np.ndarray, mode: int) -> dict[str, np.ndarray]:
        s, c = math.sin(y[AL]), math.cos(y[AL])
        com = np.array([y[XC], y[ZC]])
        return {"com": com, "foot": com + y[R] * np.array([s, -c])}


class SLIP(_SLIPFamily):
    name = "slip"
    title = "SLIP, fixed touchdown angle"
    source = "Stivala (2023) §4.1, eq. (23)–(26), Table 3"
    ParamsType = SLIPParams
    fixed_angle = 1.0
    conservative = True


class PitchingSLIP(_SLIPFamily):
    name = "pitching-slip"
    title = "pitching-SLIP, leg keeps its rate in flight"
    source = "Stivala (2023) §4.2, eq. (30)–(33), Table 4"
    ParamsType = PitchingSLIPParams
    conservative = True


class BodySLIP(_SLIPFamily):
    name = "body-slip"
    title = "body-SLIP, leg inertia and touchdown loss"
    source = "Stivala (2023) §4.3, eq. (48)–(52), Table 5"
    ParamsType = BodySLIPParams
    preload = 1.0


def touchdown_loss(y_minus: np.ndarray, p: np.ndarray) -> float:
    """Kinetic energy lost at a body-SLIP touchdown, closed form of the reset
    (51): ΔE = m J_c μ_TD² / (2 (J_c + m r0²)), with μ_TD from eq. (52)."""
    m, J_c, r0 = p[P_M], p[P_JC], p[P_R0]
    s, c = math.sin(y_minus[AL]), math.cos(y_minus[AL])
    mu = r0 * y_minus[DAL] + c * y_minus[DXC] + s * y_minus[DZC]
    return 0.5 * m * J_c * mu * mu / (J_c + m * r0 * r0)
