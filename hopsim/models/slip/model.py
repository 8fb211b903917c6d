"""The SLIP, pitching-SLIP and body-SLIP models of Stivala (2023) §4.1–4.3 on
the shared equations of :mod:`.equations`, with the exact derivatives of
:mod:`.derivatives` for exact Jacobians."""

from __future__ import annotations

import dataclasses
import math
from typing import ClassVar

import numpy as np

from ...hybrid.derivatives import ActuatedDerivatives, Derivatives
from ...hybrid.sections import Section
from ...params import (
    MAX_GRAVITY,
    MAX_INERTIA,
    MAX_LENGTH,
    MAX_MASS,
    MAX_STIFFNESS,
    ParameterError,
    Params,
    param,
)
from ..base import Model
from ..planar_leg import check_flight_leg, check_stance_leg, foot_on_ground, foot_position
from .derivatives import ACTUATED, DERIVATIVES
from .equations import (
    AL,
    DAL,
    DR,
    DXC,
    DZC,
    FLIGHT,
    INPUT_NAMES,
    N_P,
    P_ALPHA_TD,
    P_FIXED,
    P_G,
    P_JC,
    P_KR,
    P_M,
    P_PRELOAD,
    P_R0,
    PARAM_SLOTS,
    STANCE,
    STATE_NAMES,
    SYSTEM,
    XC,
    ZC,
    R,
    _observe,
    actuated_guard,
    dynamics,
    no_foothold,
)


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

    # ∂f/∂y, ∂g/∂y, ∂R/∂y for exact Jacobians (:mod:`.derivatives`)
    derivatives: ClassVar[Derivatives] = DERIVATIVES
    # the same with inputs, for closed loops
    actuated_derivatives: ClassVar[ActuatedDerivatives] = ACTUATED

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
        kinematics (α held at α_TD for the SLIP: tied to that parameter)."""
        r0 = self.params.r0
        leg = {"r": r0, "rd": 0.0}
        if self.fixed_angle:
            apex = Section(
                "apex",
                "apex",
                "flight",
                ("xd_c", "z_c"),
                {"x_c": 0.0, "zd_c": 0.0, "alpha": self.params.alpha_TD, "alphad": 0.0, **leg},
                tied={"alpha": "alpha_TD"},
            )
            td_coords: tuple[str, ...] = ("alphad", "rd")
            td_fixed = {"x_c": 0.0, "alpha": self.params.alpha_TD, "r": r0}
            tied = {"alpha": "alpha_TD"}  # the leg is held at α_TD in flight (eq. (23))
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
            tied = {}

        def stance_com(v: dict[str, float]) -> dict[str, float]:
            return foot_on_ground(v["alpha"], v["alphad"], r0, v["rd"])

        touchdown = Section(
            "touchdown", "touchdown", "stance", td_coords, td_fixed, after=True,
            complete=stance_com, tied=tied,
        )  # fmt: skip
        return {"apex": apex, "touchdown": touchdown}

    def energy_section(self, E: float, fixed: dict[str, float] | None = None) -> Section:
        """The apex section (S eq. (28)) on the energy level ``E`` of a
        conservative model: z_c from E = ½ m ẋ_c² + ½ J_c α̇² + m g z_c (the
        spring at rest length, with its preload energy), so the energy
        direction, the trivial multiplier 1, is left out. Reduced
        coordinates: the apex section's without z_c and without those held
        at the values ``fixed`` (a coordinate an event input sets)."""
        apex = self.sections()["apex"]
        fixed = dict(fixed or {})
        unknown = sorted(set(fixed) - set(apex.coords))
        if unknown or "z_c" in fixed:
            raise ParameterError(
                f"fixed coordinates must be reduced apex coordinates other than z_c "
                f"({', '.join(c for c in apex.coords if c != 'z_c')}), got {sorted(fixed)}"
            )
        p = self.pack()
        m, K_r, g, J_c, pre = p[P_M], p[P_KR], p[P_G], p[P_JC], p[P_PRELOAD]
        spring = 0.5 * K_r * (pre * m * g / K_r) ** 2

        def level(v: dict[str, float]) -> dict[str, float]:
            kinetic = 0.5 * m * v["xd_c"] ** 2 + 0.5 * J_c * v["alphad"] ** 2
            return {"z_c": (E - kinetic - spring) / (m * g)}

        coords = tuple(c for c in apex.coords if c != "z_c" and c not in fixed)
        return Section("apex_E", "apex", "flight", coords, {**apex.fixed, **fixed},
                       angles=apex.angles, complete=level, tied=apex.tied)  # fmt: skip

    def validate_state(self, y: np.ndarray, mode: int) -> None:
        pr = self.params
        if mode == FLIGHT:
            # one rule with the flight after a lift-off (:func:`.equations.no_foothold`):
            # the SLIP's foot may start below the ground if it rises above it in this flight
            rises = bool(self.fixed_angle and y[DZC] > 0.0 and no_foothold(y, self.pack()) < 0.0)
            check_flight_leg(y[ZC], y[AL], y[R], y[DR], pr.r0, rises)
            if self.fixed_angle and y[DAL] != 0.0:
                raise ParameterError("the SLIP holds its leg in flight: alphad must be 0")
        else:
            check_stance_leg(y, STATE_NAMES, y[AL], y[DAL], y[R], y[DR], pr.r0)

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
        x_foot, z_foot = foot_position(y[:, XC], y[:, ZC], y[:, AL], r)
        obs = {
            "x_foot": x_foot,
            "z_foot": z_foot,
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
