"""The Thumper model: phases, guards, parameters, states and observables."""

from __future__ import annotations

import math
from dataclasses import replace
from typing import ClassVar

import numpy as np

from ...hybrid.outcomes import Status
from ...hybrid.sections import Section
from ...hybrid.system import Guard, HybridSystem, Phase
from ...params import ParameterError
from ..base import Model
from ..generated import thumper_eqs as eqs
from . import dynamics as dyn
from .params import ThumperParams

PHASES = (
    Phase("flight", max_duration=60.0, overrun=Status.NO_TOUCHDOWN),
    Phase("stance", max_duration=60.0, overrun=Status.STUCK),
)


def _check(name: str, phase: str, outcome: Status, description: str) -> Guard:
    """An impact validity check: a terminal guard on a record slot, violated
    only at its phase's start (the slot is constant during the phase)."""
    return Guard(name, phase, -1, None, outcome=outcome, start_violation=outcome,
                 description=description)  # fmt: skip


_GUARDS = (  # order = the indices of dynamics.actuated_guard
    Guard("touchdown", "flight", -1, "stance", description="toe height reaches 0"),
    Guard.fall("com_ground", "flight", -1, "COM below ground", at_start=True),
    Guard.fall("torso_flight", "flight", -1, "torso pitched past horizontal", at_start=True),
    Guard.fall("knee_flight", "flight", +1, "knee straight (q_LS = 0)"),
    _check("stopper_pulls", "flight", Status.FELL, "hard-stop impulse not > 0 (Remark 5.6)"),
    _check("toe_sinks", "flight", Status.FELL, "toe not rising after the hard stop (Remark 5.6)"),
    Guard(
        "stopper",
        "stance",
        +1,
        "flight",
        kind="liftoff",
        description="spring back at its hard stop, theta_B = 0 (5.77)",
    ),
    Guard.fall("hip_ground", "stance", -1, "hip below ground"),
    Guard.fall("torso_stance", "stance", -1, "torso pitched past horizontal", at_start=True),
    Guard.fall("knee_stance", "stance", +1, "knee straight (q_LS = 0)"),
    _check(
        "impulse_pulls",
        "stance",
        Status.CONTACT_LOST,
        "touchdown impulse would pull on the ground (Remark 5.5)",
    ),
    _check(
        "impulse_slips",
        "stance",
        Status.SLIPPED,
        "touchdown impulse outside the friction cone (Remark 5.5)",
    ),
    _check(
        "impact_extends_spring",
        "stance",
        Status.FELL,
        "touchdown impact would extend the spring past its stop",
    ),
    Guard(
        "unloaded",
        "stance",
        -1,
        "flight",
        kind="liftoff",
        start_violation=Status.CONTACT_LOST,
        description="F^N = 0: lift-off with the spring compressed, its energy lost in the "
        "actuator (P §6.7); F^N below 0 as a stance starts: the leg would pull",
    ),
    Guard.friction_cone(at_start=True),  # the touchdown's torques act at once
    Guard.fall(
        "stop_releases",
        "flight",
        -1,
        "the hard stop would have to pull: the spring leaves its stop in flight, "
        "outside P's flight model (5.16)",
        remedy="the flight's torques need the stop to pull on the motor, and a flight with "
        "the spring free is not modelled: ask less of the leg-shape motor in flight, or pass "
        "disable=('stop_releases',) to read the stop's torque as the observable stop_torque",
    ),
)

# the guards whose values depend on the inputs u: the stop's torque in flight,
# the ground force in stance (a closed loop evaluates its law for these alone)
INPUT_GUARDS = ("stop_releases", "unloaded", "friction_cone")
GUARDS = tuple(replace(g, uses_input=g.name in INPUT_GUARDS) for g in _GUARDS)
SYSTEM = HybridSystem(
    name="thumper",
    state_names=dyn.STATE_NAMES,
    phases=PHASES,
    guards=GUARDS,
    vector_field=dyn.vector_field,
    guard=dyn.guard,
    reset=dyn.reset,
)
assert [g.name for g in GUARDS][dyn.FRICTION_CONE] == "friction_cone"
assert [g.name for g in GUARDS][dyn.STOP_HOLDS] == "stop_releases"


class Thumper(Model):
    """Thumper (Poulakakis 2009, ch. 5, App. B): torso, thigh and shin, the
    cable-differential transmission with a unilateral series spring on the leg
    shape, ground and hard-stop impacts. Inputs u = (u_LA, u_LS) (5.14)."""

    name = "thumper"
    title = "Thumper, torso and two-link leg with a compliant transmission"
    source = "Poulakakis (2009) ch. 5, eq. (5.1)-(5.87), App. B"
    ParamsType = ThumperParams
    system = SYSTEM
    conservative = False  # impacts dissipate; each phase conserves energy for u = 0
    input_names = ("u_LA", "u_LS")
    input_rates: ClassVar[dict[str, str]] = {"u_LA": "q_LAd", "u_LS": "q_mLSd"}
    skeleton: ClassVar[tuple[tuple[str, ...], ...]] = (
        ("foot", "knee", "hip"),
        ("hip", "torso_top"),
    )
    dynamics = staticmethod(dyn.dynamics)
    actuated_guard = staticmethod(dyn.actuated_guard)
    param_slots = (*eqs.PARAMETERS, "mu_s", "u_LA_max", "u_LS_max")
    starts: ClassVar[dict[str, str]] = {"drop": "flight"}

    def pack(self) -> np.ndarray:
        pr = self.params
        return np.array([float(getattr(pr, n)) for n in self.param_slots])

    @property
    def mu(self) -> float:
        """μ = μ1/μ2 (5.16): q_mLS = μ q_LS with the spring at its stop."""
        return self.params.mu1 / self.params.mu2

    def flight_state(
        self,
        q_LA: float,
        q_LS: float,
        q_Tor: float,
        x_cm: float,
        y_cm: float,
        rates: tuple[float, float, float, float, float] = (0.0,) * 5,
    ) -> np.ndarray:
        """Full state of a flight configuration q_f with rates q̇_f (spring at
        its stop, q_mLS = μ q_LS)."""
        q = [q_LA, q_LS, self.mu * q_LS, q_Tor, x_cm, y_cm]
        r = rates
        qd = [r[0], r[1], self.mu * r[1], r[2], r[3], r[4]]
        return np.array(q + qd + [0.0, 0.0, 0.0, 1.0])

    def leg_shape(self, length: float) -> float:
        """q_LS < 0 (knee ahead) of a hip–toe distance l = 2 d cos q_LS (5.3)."""
        if not 0.0 < length < 2.0 * self.params.d:
            raise ParameterError(
                f"leg length {length:g} m out of reach: it must be in (0, 2 d = "
                f"{2 * self.params.d:g}) m (5.3)"
            )
        return -math.acos(length / (2.0 * self.params.d))

    def drop(
        self, height: float = 0.1, leg_length: float = 0.9, psi: float = 0.0, q_Tor: float = 0.0
    ) -> np.ndarray:
        """At rest in flight with the toe ``height`` above the ground: leg
        length l (5.3), leg angle ψ = q_Tor + q_LA from the vertical, pitch q_Tor."""
        if height < 0.0:
            raise ParameterError(f"height must be >= 0 (the toe above the ground), got {height}")
        y = self.flight_state(psi - q_Tor, self.leg_shape(leg_length), q_Tor, 0.0, 0.0)
        y[dyn.Y_CM] = height - eqs.toe_position(y[: dyn.N_Q], self.pack())[1]
        return y

    def default_state(self) -> dict[str, float]:
        """An apex at 1.5 m/s: torso upright, the leg at 90 % of its reach
        (0.9 m for d = 0.5 m) with the toe ahead (ψ = −0.3 rad), the toe 5 cm
        above the ground."""
        q_ls, q_la = self.leg_shape(1.8 * self.params.d), -0.3
        y = self.flight_state(q_la, q_ls, 0.0, 0.0, 0.0, (0.0, 0.0, 0.0, 1.5, 0.0))
        y[dyn.Y_CM] = 0.05 - eqs.toe_position(y[: dyn.N_Q], self.pack())[1]
        return dict(zip(self.state_names, y, strict=True))

    def stance_state(self, q_s: tuple[float, ...], qd_s: tuple[float, ...]) -> np.ndarray:
        """Full state of a stance configuration q_s = (q_LA, q_LS, q_mLS, q_Tor)
        with rates q̇_s and the toe at rest at the origin: the COM from
        Υ_toe (5.36), its velocity Υ_q q̇_s (5.75); the record slots those of
        a valid touchdown (a pushing impulse, the spring not extended)."""
        p = self.pack()
        q = np.array([*q_s, 0.0, 0.0], dtype=float)
        qd = np.array([*qd_s, 0.0, 0.0], dtype=float)
        q[4:] = -eqs.toe_position(q, p)
        qd[4:] = -np.array(eqs.toe_velocity(q, qd, p))
        return np.concatenate([q, qd, [0.0, 1.0, 0.0, 0.0]])

    def sections(self) -> dict[str, Section]:
        """``touchdown``: just after Δ_f→s (TD⁺) with the toe at the origin,
        reduced to (q_LA, q_LS, q_Tor) and the rates q̇_s; θ_B = 0 there
        (the spring leaves flight on its stop), so q_mLS = μ q_LS, and the
        COM and its velocity follow from the pinned toe (:meth:`stance_state`)."""
        coords = ("q_LA", "q_LS", "q_Tor", "q_LAd", "q_LSd", "q_mLSd", "q_Tord")

        def complete(v: dict[str, float]) -> dict[str, float]:
            q_s = (v["q_LA"], v["q_LS"], self.mu * v["q_LS"], v["q_Tor"])
            y = self.stance_state(q_s, (v["q_LAd"], v["q_LSd"], v["q_mLSd"], v["q_Tord"]))
            return {n: float(y[i]) for i, n in enumerate(self.state_names) if n not in coords}

        touchdown = Section(
            "touchdown",
            "touchdown",
            "stance",
            coords,
            {},
            after=True,
            angles=("q_LA", "q_Tor"),
            complete=complete,
        )
        return {"touchdown": touchdown}

    def validate_state(self, y: np.ndarray, mode: int) -> None:
        p = self.pack()
        q, qd = y[: dyn.N_Q], y[dyn.N_Q : 2 * dyn.N_Q]
        if not q[dyn.Q_LS] < 0.0:
            raise ParameterError(f"q_LS must be < 0 (knee ahead, THUMPER.md), got {q[1]:.4g}")
        toe = eqs.toe_position(q, p)
        if mode == dyn.FLIGHT:
            if toe[1] < 0.0:
                raise ParameterError(f"initial state has the toe {-toe[1]:.4g} m below ground")
            if abs(dyn.spring_deflection(q, p)) > 1e-9 or abs(dyn.spring_deflection(qd, p)) > 1e-9:
                raise ParameterError(
                    "in flight the spring is at its stop (5.16): q_mLS = mu q_LS and "
                    "q_mLSd = mu q_LSd; use Thumper.flight_state"
                )
            return
        v = eqs.toe_velocity(q, qd, p)
        if max(abs(toe[1]), abs(v[0]), abs(v[1])) > 1e-9:
            raise ParameterError("stance start: the toe must be on the ground and at rest")
        if dyn.spring_deflection(q, p) > 1e-12:
            raise ParameterError("theta_B > 0: the spring is past its hard stop (5.4)")

    def observables(
        self, y: np.ndarray, mode: np.ndarray, u: np.ndarray | None = None
    ) -> dict[str, np.ndarray]:
        """Energies by part (torso, links, transmission, spring, gravity), the
        ground reaction (F^T, F^N) (corrected (5.57)) in stance, the spring
        deflection θ_B (5.4) and its rate, the toe and its velocity, in
        flight the stop's torque on the motor shaft (≥ 0 while the stop
        holds the spring, (5.16); 0 in stance), and the angular momentum
        about the COM p_Tor = ∂L/∂q̇_Tor (constant in flight for any torques,
        P_NOTES G4)."""
        y = np.ascontiguousarray(y, dtype=float)
        mode = np.asarray(mode, dtype=np.int64)
        u = np.zeros((len(y), 2)) if u is None else np.ascontiguousarray(u, dtype=float)
        o = dyn.observe(y, mode, self.pack(), u)
        return {
            "E_torso": o[:, 0],
            "E_links": o[:, 1],
            "E_transmission": o[:, 2],
            "E_spring": o[:, 3],
            "E_grav": o[:, 4],
            "E_total": o[:, :5].sum(axis=1),
            "F_T": o[:, 5],
            "F_N": o[:, 6],
            "theta_B": o[:, 7],
            "theta_Bd": o[:, 10],
            "x_foot": o[:, 8],
            "z_foot": o[:, 9],
            "xd_foot": o[:, 11],
            "zd_foot": o[:, 12],
            "stop_torque": o[:, 13],
            "p_Tor": o[:, 14],
        }

    def drawing(self, y: np.ndarray, mode: int) -> dict[str, np.ndarray]:
        q, p = np.ascontiguousarray(y[: dyn.N_Q]), self.pack()
        hip = eqs.hip_position(q, p)
        return {
            "com": np.array([q[dyn.X_CM], q[dyn.Y_CM]]),
            "hip": hip,
            "torso_top": hip + 2.0 * (eqs.torso_position(q, p) - hip),
            "knee": eqs.knee_position(q, p),
            "foot": eqs.toe_position(q, p),
        }
