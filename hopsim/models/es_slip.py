"""The energy-stabilised SLIP (ES-SLIP), the target model of Poulakakis (2009)
§4.2, eq. (4.14)–(4.24): a point mass m on a massless leg with a linear spring
and a prismatic force source in parallel (Fig. 4.2), closed by its two laws.

* Stance, (4.17)–(4.19): the leg force along the toe→COM line is
  F_ES-SLIP = F_el + u^M with the spring F_el = k (r0 + Δr − r) (Δr a
  pretension; (4.18) should read F_el = −dV_el/dr, P_NOTES E2) and the energy
  feedback u^M = −K_P^E ṙ (E − Ē) (4.14), E the total energy including
  ½ k (r0 + Δr − r)² (4.61). Along stance dE/dt = u^M ṙ = −K_P^E ṙ² (E − Ē):
  E − Ē keeps its sign and decays; in flight E is constant.
* Lift-off at r = r0 (4.20)–(4.21), where the leg angle is set by the
  Raibert-type law ψ = ψ̄ + K_ẋ (ẋ⁻ − ẋ̄) (4.15) and held through the flight.
* Flight: ballistic, in closed form; touchdown when the COM height reaches
  r0 cos ψ (the transition maps are the identity on the COM state, (4.22)).

The equations are the SLIP family's (:mod:`.slip`), polar about the toe:
state (x_c, ẋ_c, z_c, ż_c, α, α̇, r, ṙ) with x_c = x_toe − r sin α and
z_c = r cos α, so α is P's ψ and the toe is ahead of the COM when α > 0
(P (3.6), P_NOTES A). With spring constant k and rest length r0 the SLIP's
stance (S eq. (24)) takes the leg force f = k Δr + u^M on top of its spring
k (r0 − r), which together give F_ES-SLIP.

Parameters P does not print (B4: α_s = (θ̄, k, r0, Δr), ψ̄, ẋ̄, Ē come from the
optimisation (4.77)–(4.78)): the defaults are **our choice**, made to match
the ASLIP of Table 4.1 with an upright torso: r0 = l0 + L = 1.15 m (the leg at
l0 = 0.9 m below a torso whose COM is L = 0.25 m above the hip), k = k_A =
7578 N/m and Δr = l_nat − l0 = 0.01 m (with a vertical leg F_el is then the
ASLIP's spring force k_A (l_nat − l)), ψ̄ = 0.2 rad, and (ẋ̄, Ē) the lift-off
speed and energy of the conservative SLIP gait with that touchdown angle and
ż = 1.2 m/s at lift-off (ẋ̄ ≈ 2.40 m/s, above the 1.4 m/s of P's largest
speed perturbation; Ē ≈ 396.26 J; its peak leg force, about 900 N, is that
of P's Fig. 4.5). On that gait E ≡ Ē, so u^M ≡ 0 and ψ ≡ ψ̄. K_P^E = 2 and
K_ẋ = 0.2 are P's (§4.6.3).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..hybrid.sections import Section
from ..hybrid.system import HybridSystem
from ..jit import njit
from ..params import (
    MAX_ENERGY,
    MAX_GAIN,
    MAX_GRAVITY,
    MAX_LENGTH,
    MAX_MASS,
    MAX_SPEED,
    MAX_STIFFNESS,
    ParameterError,
    Params,
    param,
)
from .base import Model
from .planar_leg import check_flight_leg
from .slip import SLIP
from .slip import equations as slip
from .slip.equations import AL, DAL, DR, DXC, DZC, FLIGHT, LIFTOFF, STANCE, STATE_NAMES, XC, ZC, R

# the SLIP family's slots (J_c = 0, no preload, the leg held in flight), then ours
P_M, P_K, P_R0, P_G = slip.P_M, slip.P_KR, slip.P_R0, slip.P_G
P_DR, P_EBAR, P_KE, P_PSIBAR, P_XDBAR, P_KXD = range(slip.N_P, slip.N_P + 6)
N_P = slip.N_P + 6
PARAM_SLOTS = (*slip.PARAM_SLOTS, "dr", "E_bar", "K_E", "psi_bar", "xd_bar", "K_xd")


@njit(cache=True, inline="always", error_model="numpy")
def spring_energy(r, p):
    """½ k (r0 + Δr − r)², the potential of the spring (4.19), (4.61)."""
    d = p[P_R0] + p[P_DR] - r
    return 0.5 * p[P_K] * d * d


@njit(cache=True, inline="always", error_model="numpy")
def energy(mode, y, p):
    """Total energy E of (4.14), (4.61): kinetic, gravitational and spring; in
    flight the leg is at r0 and holds ½ k Δr²."""
    m, g = p[P_M], p[P_G]
    if mode == STANCE:
        r = y[R]
        kin = 0.5 * m * (y[DR] * y[DR] + r * r * y[DAL] * y[DAL])
        return kin + m * g * r * math.cos(y[AL]) + spring_energy(r, p)
    kin = 0.5 * m * (y[DXC] * y[DXC] + y[DZC] * y[DZC])
    return kin + m * g * y[ZC] + spring_energy(p[P_R0], p)


@njit(cache=True, inline="always", error_model="numpy")
def energy_feedback(y, p):
    """u^M = −K_P^E ṙ (E − Ē), eq. (4.14) (ṙ = (x ẋ + y ẏ)/r about the toe)."""
    return -p[P_KE] * y[DR] * (energy(STANCE, y, p) - p[P_EBAR])


@njit(cache=True, inline="always", error_model="numpy")
def leg_force(y, p):
    """F_ES-SLIP = k (r0 + Δr − r) + u^M, eq. (4.17), (4.19), (4.60)."""
    return p[P_K] * (p[P_R0] + p[P_DR] - y[R]) + energy_feedback(y, p)


@njit(cache=True, inline="always", error_model="numpy")
def extra_force(y, p):
    """What the SLIP's stance (spring k (r0 − r)) needs on top: k Δr + u^M."""
    return p[P_K] * p[P_DR] + energy_feedback(y, p)


@njit(cache=True, inline="always", error_model="numpy")
def touchdown_angle(xd, p):
    """ψ = ψ̄ + K_ẋ (ẋ⁻ − ẋ̄), eq. (4.15), from the speed ẋ⁻ at lift-off."""
    return p[P_PSIBAR] + p[P_KXD] * (xd - p[P_XDBAR])


@njit(cache=True, error_model="numpy")
def vector_field(mode, t, y, p, dy):
    """Flight: ballistic (leg held). Stance: (4.17) in polar coordinates."""
    f = extra_force(y, p) if mode == STANCE else 0.0
    slip.dynamics(mode, t, y, p, (f, 0.0), dy)


@njit(cache=True, error_model="numpy")
def guard(k, t, y, p):
    """The SLIP family's guards (:data:`GUARDS`) under the ES-SLIP leg force;
    the ground force m (z̈ + g) includes u^M."""
    f = extra_force(y, p) if k == slip.CONTACT_LOST else 0.0
    return slip.actuated_guard(k, t, y, p, (f, 0.0))


@njit(cache=True, error_model="numpy")
def reset(k, t, y, p, out):
    """Touchdown: the polar coordinates of the COM about the new toe (the
    identity on the COM state, (4.22)). Lift-off: the COM state from the polar
    one, r = r0, and the leg set to ψ of (4.15)."""
    slip.reset(k, t, y, p, out)
    if k == LIFTOFF:
        out[AL] = touchdown_angle(out[DXC], p)


GUARDS = slip.GUARDS
SYSTEM = HybridSystem(
    name="es-slip",
    state_names=STATE_NAMES,
    phases=slip.PHASES,
    guards=GUARDS,
    vector_field=vector_field,
    guard=guard,
    reset=reset,
    flow=slip.flow,
    event_time=slip.event_time,
    max_step=slip.max_step,
)


@njit(cache=True, error_model="numpy")
def _observe(y, mode, p):
    """Per sample: derivative rows, energy, u^M, F_ES-SLIP (0 in flight) and
    the angular momentum about the toe (:func:`~.slip.foot_momentum`)."""
    n = y.shape[0]
    acc = np.empty_like(y)
    out = np.empty((n, 4))
    for i in range(n):
        vector_field(mode[i], 0.0, y[i], p, acc[i])
        out[i, 0] = energy(mode[i], y[i], p)
        stance = mode[i] == STANCE
        out[i, 1] = energy_feedback(y[i], p) if stance else 0.0
        out[i, 2] = leg_force(y[i], p) if stance else 0.0
        out[i, 3] = slip.foot_momentum(mode[i], y[i], p)
    return acc, out


@dataclasses.dataclass(frozen=True)
class ESSLIPParams(Params):
    """The ES-SLIP of P §4.2. m and g as the ASLIP (Table 4.1, g = 9.81);
    K_E and K_xd as P §4.6.3; k, r0, dr, psi_bar, xd_bar and E_bar are our
    choice (P does not print them, see the module docstring)."""

    m: float = param(27.0, "kg", "point mass (the ASLIP's torso, Table 4.1)", max=MAX_MASS)
    g: float = param(9.81, "m/s^2", "gravitational acceleration", max=MAX_GRAVITY)
    k: float = param(7578.0, "N/m", "leg spring constant (4.19); ours: k_A", max=MAX_STIFFNESS)
    r0: float = param(1.15, "m", "leg length at touchdown and lift-off (4.21); ours: l0 + L",
                      max=MAX_LENGTH)  # fmt: skip
    dr: float = param(0.01, "m", "spring pretension Δr (4.19); ours: l_nat − l0",
                      min=-MAX_LENGTH, max=MAX_LENGTH)  # fmt: skip
    E_bar: float = param(396.263948739509, "J", "energy set point Ē of (4.14); ours",
                         min=-MAX_ENERGY, max=MAX_ENERGY)  # fmt: skip
    K_E: float = param(2.0, "s/m^2", "energy gain K_P^E of (4.14) (P §4.6.3)", strict=False,
                      max=MAX_GAIN)  # fmt: skip
    psi_bar: float = param(0.2, "rad", "nominal touchdown angle ψ̄ of (4.15); ours",
                           min=-1.5707963, max=1.5707963)  # fmt: skip
    xd_bar: float = param(2.402410503915, "m/s", "nominal lift-off speed of (4.15); ours",
                          min=-MAX_SPEED, max=MAX_SPEED)  # fmt: skip
    K_xd: float = param(0.2, "rad s/m", "speed gain K_ẋ of (4.15) (P §4.6.3)", strict=False,
                       max=MAX_GAIN)  # fmt: skip


class ESSLIP(Model):
    name = "es-slip"
    title = "energy-stabilised SLIP, energy feedback and Raibert-type touchdown angle"
    source = "Poulakakis (2009) §4.2, eq. (4.14)–(4.24)"
    ParamsType = ESSLIPParams
    system = SYSTEM
    param_slots = PARAM_SLOTS

    def pack(self) -> np.ndarray:
        pr = self.params
        p = np.zeros(N_P)
        p[P_M], p[P_K], p[P_R0], p[P_G] = pr.m, pr.k, pr.r0, pr.g
        p[slip.P_FIXED] = 1.0  # the leg is held in flight
        p[slip.P_ALPHA_TD] = pr.psi_bar  # overwritten by (4.15) at every lift-off
        p[P_DR], p[P_EBAR], p[P_KE] = pr.dr, pr.E_bar, pr.K_E
        p[P_PSIBAR], p[P_XDBAR], p[P_KXD] = pr.psi_bar, pr.xd_bar, pr.K_xd
        return p

    def touchdown_angle(self, xd: float) -> float:
        """ψ of (4.15) for the lift-off speed ``xd``."""
        return float(touchdown_angle(xd, self.pack()))

    def default_state(self) -> dict[str, float]:
        """The apex of the nominal gait (lift-off speed ẋ̄, ż = 1.2 m/s at
        r0 cos ψ̄), the leg at ψ̄."""
        pr = self.params
        return {
            "x_c": 0.0,
            "xd_c": pr.xd_bar,
            "z_c": pr.r0 * math.cos(pr.psi_bar) + 1.2**2 / (2.0 * pr.g),
            "zd_c": 0.0,
            "alpha": pr.psi_bar,
            "alphad": 0.0,
            "r": pr.r0,
            "rd": 0.0,
        }

    def flight_state(self, xd_c: float, z_c: float, zd_c: float, x_c: float = 0.0) -> np.ndarray:
        """A flight state with the leg at ψ of (4.15) for the speed ``xd_c`` (the
        state after a lift-off with these COM values)."""
        return self.state(x_c=x_c, xd_c=xd_c, z_c=z_c, zd_c=zd_c,
                          alpha=self.touchdown_angle(xd_c), alphad=0.0)  # fmt: skip

    def sections(self) -> dict[str, Section]:
        """``liftoff``: P's section S^M_s→f (4.20), taken just after lift-off
        (the COM state is continuous there), reduced to (ẋ_c, z_c, ż_c), the leg
        at ψ of (4.15) and x_c = 0: three-dimensional like P's. ``apex``: ż_c = 0
        in flight, reduced to (ẋ_c, z_c), the leg at ψ of (4.15)."""
        r0 = self.params.r0
        leg = {"x_c": 0.0, "r": r0, "rd": 0.0, "alphad": 0.0}

        def angle(v: dict[str, float]) -> dict[str, float]:
            return {"alpha": self.touchdown_angle(v["xd_c"])}

        liftoff = Section("liftoff", "liftoff", "flight", ("xd_c", "z_c", "zd_c"), leg,
                          complete=angle)  # fmt: skip
        apex = Section("apex", "apex", "flight", ("xd_c", "z_c"), {**leg, "zd_c": 0.0},
                       complete=angle)  # fmt: skip
        return {"liftoff": liftoff, "apex": apex}

    def validate_state(self, y: np.ndarray, mode: int) -> None:
        """The SLIP's checks (:meth:`.SLIP.validate_state`), except that a
        flight start may have its foot on the ground to round-off: the state
        just after a lift-off (the ``liftoff`` section) has it there."""
        pr = self.params
        if mode == FLIGHT:
            check_flight_leg(y[ZC], y[AL], y[R], y[DR], pr.r0, tolerance=1e-12 * pr.r0)
            if y[DAL] != 0.0:
                raise ParameterError("in flight the leg is held at r0: alphad must be 0")
            return
        _slip_checker(self).validate_state(y, mode)

    def observables(self, y: np.ndarray, mode: np.ndarray) -> dict[str, np.ndarray]:
        """Toe, the total energy E (4.61), the energy feedback u^M (4.14), the
        leg force F_ES-SLIP (4.60), the ground force m (ẍ, z̈ + g) in stance and
        the angular momentum l_f about the toe."""
        p = self.pack()
        m, g = p[P_M], p[P_G]
        mode = np.asarray(mode, dtype=np.int64)
        acc, out = _observe(np.ascontiguousarray(y, dtype=float), mode, p)
        stance = mode == STANCE
        s, c, r = np.sin(y[:, AL]), np.cos(y[:, AL]), y[:, R]
        return {
            "x_foot": y[:, XC] + r * s,
            "z_foot": y[:, ZC] - r * c,
            "E_total": out[:, 0],
            "u_M": out[:, 1],
            "F_leg": out[:, 2],
            "l_f": out[:, 3],
            "F_x": np.where(stance, m * acc[:, DXC], 0.0),
            "F_z": np.where(stance, m * (acc[:, DZC] + g), 0.0),
        }

    def drawing(self, y: np.ndarray, mode: int) -> dict[str, np.ndarray]:
        s, c = math.sin(y[AL]), math.cos(y[AL])
        com = np.array([y[XC], y[ZC]])
        return {"com": com, "foot": com + y[R] * np.array([s, -c])}


def _slip_checker(model: ESSLIP) -> SLIP:
    """The SLIP with the ES-SLIP's leg (r0, ψ̄): its stance checks are ours."""
    pr = model.params
    return SLIP(m=pr.m, K_r=pr.k, r0=pr.r0, g=pr.g, alpha_TD=pr.psi_bar)
