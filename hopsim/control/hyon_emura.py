"""Non-dissipative touchdown control of the planar monopod (after Hyon and
Emura), Stivala (2023) §5.3.2–§5.3.6, eq. (79)–(97), App. B.

At every lift-off (the k-th jump starts) the controller plans the flight:

* touchdown angle from past lift-off angles, eq. (79):
  α_td,des(k) = −½ (α_lo(k) + α_lo(k − p)) if k > p, else −α_lo(k);
  p = 0 mirrors the last lift-off, p = 1 converges to periodic gaits, p = 2 to
  two-periodic ones;
* plus a deviation α_err for velocity control, eq. (95): a time schedule
  (eq. (96)) and/or the PI law (97) on the flight speed,
  α_err = K̂_p (ẋ_lo − ẋ_des) + K̂_i ∫ (ẋ_c − ẋ_des) dt over the flights so far;
* flight time T_f* = 2 ż_lo/g + Δt, eq. (85)–(86), from the ballistic COM and
  the heights r0 cos α at lift-off and touchdown;
* touchdown rate for μ_TD = 0 (no touchdown loss), eq. (80)–(88):
  α̇_td,des = −(ẋ_lo cos α_td,des − (ż_lo + g Δt) sin α_td,des)/r0;
* the flight torque profile's two coefficients (τ₁, τ₂ or τ_A, τ_B) that reach
  (α_td,des, α̇_td,des) at T_f: :mod:`.flight_torque` (App. B.1, B.2, eq. (94));
* adaptation with Δτ(k − 1) = τ₂(k − 1) − τ₁(k − 1) of the previous flight
  (eq. (90)), from lift-off time ``t_adapt`` on: the hip frequency
  Ω_h(k) = Ω_h(k − 1) + γ_Ω Δτ(k − 1) (eq. (89)) realised by the variable hip
  stiffness K_h = Ω_h²/(1/J_b + 1/J_l) (the input ΔK_h), and/or the stance leg
  force f = γ_f sign(Δτ) Δτ = γ_f |Δτ| (eq. (91)).

In stance the leg force is that of eq. (91) plus, with γ_E > 0, the energy
regulator f = −γ_E (E − E_des) ṙ of eq. (13) (S §5.3.6.2; E the total energy
with the adapted hip spring). The plan of each flight and the adapted values
are discrete states (held between lift-offs, recorded in every sample and
event); only the speed-error integral of eq. (97) is a continuous state.

With joint damping the feed-forward flight torques no longer reach their target
(S §5.3.6.1); the PI law and the energy regulator compensate (S §5.3.6.2).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, ClassVar

import numpy as np
from numba import njit

from ..models.monopod import stance_energy
from ..params import ParameterError
from .base import ControlFunctions, Controller
from .flight_torque import PROFILES, profile_value, solve_profile
from .layout import Layout

DISCRETE = (
    "jump",  # k: lift-offs so far
    "t_lo",  # time of the last lift-off (start of the flight profile)
    "T_f",  # planned flight time, eq. (85)
    "tau_1",  # profile coefficients: τ₁, τ₂ (constant, Fourier) or τ_A, τ_B (triangular)
    "tau_2",
    "alpha_td_des",  # commanded touchdown angle (with α_err), eq. (79), (95)
    "alphad_td_des",  # commanded touchdown rate, eq. (88)
    "alpha_lo_0",  # α_lo(k), α_lo(k − 1), α_lo(k − 2)
    "alpha_lo_1",
    "alpha_lo_2",
    "alpha_err",  # eq. (95)–(97)
    "K_h",  # hip stiffness, adapted by eq. (89)
    "f_adapt",  # stance leg force of eq. (91)
    "E_des",  # energy set point of the stance regulator (13)
    "xd_des",  # speed set point of eq. (97)
)


# After the named parameters the packed array holds the schedule of eq. (96):
# its length, times and values (``tail`` onwards).
LAYOUT = Layout(
    reads=("xd_c", "zd_c", "alpha", "alphad", "phi", "phid", "r", "rd"),
    plant_params=("m", "K_r", "J_l", "J_b", "K_h", "r0", "g"),
    phases=("flight",),
    guards=("liftoff",),
    memory=("xd_err_int",),  # ∫ (ẋ_c − ẋ_des) dt over flights, eq. (97)
    discrete=DISCRETE,
    params=(
        "p",
        "profile",
        "order",
        "gamma_Omega",
        "gamma_f",
        "t_adapt",
        "gamma_E",
        "K_p_alpha",
        "K_i_alpha",
    ),
)
L = LAYOUT.slots
ENERGY_PARTS = ("E_kin_trans", "E_kin_rot", "E_grav", "E_spring", "E_hip")  # the plant's
# short names: plant state, plant parameter, own parameter, continuous and discrete state
Y, PL, Q, S, Z = L.state, L.plant, L.param, L.memory, L.discrete


@njit
def law(mode, t, y, p, at):
    """Flight: the planned torque profile; stance: the adapted leg force with
    the energy regulator of eq. (13); always the hip stiffness change."""
    dK = p[at[Z.K_h]] - p[at[PL.K_h]]
    if mode == at[L.phase.flight]:
        tau = profile_value(
            int(p[at[Q.profile]]),
            p[at[Z.tau_1]],
            p[at[Z.tau_2]],
            p[at[Z.T_f]],
            t - p[at[Z.t_lo]],
            int(p[at[Q.order]]),
        )
        return (tau, 0.0, dK)
    f = p[at[Z.f_adapt]]
    gamma_E = p[at[Q.gamma_E]]
    if gamma_E > 0.0:  # eq. (13) with the total energy
        E = stance_energy(p[at[PL.m]], p[at[PL.K_r]], p[at[PL.r0]], p[at[PL.g]], p[at[PL.J_l]],
                          p[at[PL.J_b]], p[at[PL.K_h]], dK, y[at[Y.alpha]], y[at[Y.alphad]],
                          y[at[Y.phi]], y[at[Y.phid]], y[at[Y.r]], y[at[Y.rd]])  # fmt: skip
        f -= gamma_E * (E - p[at[Z.E_des]]) * y[at[Y.rd]]
    return (0.0, f, dK)


@njit
def memory_rates(mode, t, y, p, u, dy, at):
    """The speed-error integral of eq. (97) runs in flight."""
    rate = 0.0
    if mode == at[L.phase.flight]:
        rate = y[at[Y.xd_c]] - p[at[Z.xd_des]]
    dy[at[S.xd_err_int]] = rate


@njit
def scheduled_error(t, p, tail):
    """α_err of the time schedule (eq. (96)): the value of the last time ≤ t;
    ``tail`` is where the schedule starts in ``p`` (its length, times, values)."""
    n = int(p[tail])
    value = 0.0
    for j in range(n):
        if t >= p[tail + 1 + j]:
            value = p[tail + 1 + n + j]
    return value


@njit
def update(k, t, y, p, at):
    """At lift-off: adapt (eq. (89)–(91)), choose the touchdown angle and rate
    (eq. (79), (85)–(88), (95)–(97)) and solve the flight profile."""
    if k != at[L.guard.liftoff]:
        return
    p[at[Z.jump]] += 1.0
    jump = p[at[Z.jump]]
    alpha = y[at[Y.alpha]]
    lo0, lo1 = p[at[Z.alpha_lo_0]], p[at[Z.alpha_lo_1]]
    p[at[Z.alpha_lo_2]], p[at[Z.alpha_lo_1]], p[at[Z.alpha_lo_0]] = lo1, lo0, alpha
    J_l, J_b = p[at[PL.J_l]], p[at[PL.J_b]]
    kappa = 1.0 / J_l + 1.0 / J_b
    if jump > 1.0 and t >= p[at[Q.t_adapt]]:  # eq. (89)–(91) with Δτ(k − 1)
        d_tau = p[at[Z.tau_2]] - p[at[Z.tau_1]]
        omega = math.sqrt(p[at[Z.K_h]] * kappa) + p[at[Q.gamma_Omega]] * d_tau
        p[at[Z.K_h]] = omega * omega / kappa
        p[at[Z.f_adapt]] = p[at[Q.gamma_f]] * abs(d_tau)
    pp = int(p[at[Q.p]])
    lo0 = p[at[Z.alpha_lo_0]]
    past = lo0 if pp == 0 else (p[at[Z.alpha_lo_1]] if pp == 1 else p[at[Z.alpha_lo_2]])
    a_td = -0.5 * (lo0 + past) if jump > pp else -lo0  # eq. (79)
    err = scheduled_error(t, p, at[L.tail])  # eq. (96)
    xd, xd_des = y[at[Y.xd_c]], p[at[Z.xd_des]]
    err += p[at[Q.K_p_alpha]] * (xd - xd_des) + p[at[Q.K_i_alpha]] * y[at[S.xd_err_int]]  # (97)
    p[at[Z.alpha_err]] = err
    a_td += err  # eq. (95)
    g, r0 = p[at[PL.g]], p[at[PL.r0]]
    dz = y[at[Y.zd_c]]
    disc = dz * dz - 2.0 * g * r0 * (math.cos(a_td) - math.cos(alpha))
    dt = (-dz + math.sqrt(max(disc, 0.0))) / g  # eq. (86); 0 under the root: apex
    T_f = 2.0 * dz / g + dt  # eq. (85)
    da_td = -(xd * math.cos(a_td) - (dz + g * dt) * math.sin(a_td)) / r0  # (88)
    p[at[Z.t_lo]], p[at[Z.T_f]] = t, T_f
    p[at[Z.alpha_td_des]], p[at[Z.alphad_td_des]] = a_td, da_td
    c1, c2 = solve_profile(
        int(p[at[Q.profile]]),
        T_f,
        alpha,
        y[at[Y.alphad]],
        y[at[Y.phi]],
        y[at[Y.phid]],
        a_td,
        da_td,
        J_l,
        J_b,
        p[at[Z.K_h]],
    )
    p[at[Z.tau_1]], p[at[Z.tau_2]] = c1, c2


class HyonEmuraController(Controller):
    name = "hyon-emura"
    title = "non-dissipative touchdown control"
    source = "Stivala (2023) §5.3.2–§5.3.6, eq. (79)–(97), App. B"
    input_names = ("tau", "f", "dK_h")
    layout = LAYOUT
    uses_time = True  # the flight torque is a profile in the time since lift-off
    functions = ControlFunctions(law, update, memory_rates, acts_in_flight=True)
    state_units: ClassVar[dict[str, str]] = {
        "tau_1": "N m",
        "tau_2": "N m",
        "K_h": "N m/rad",
        "T_f": "s",
        "alpha_td_des": "rad",
        "alphad_td_des": "rad/s",
        "alpha_err": "rad",
        "f_adapt": "N",
        "E_des": "J",
        "xd_des": "m/s",
    }
    # what the viz plots per step (the value after each lift-off) and against time
    step_states: ClassVar[tuple[str, ...]] = ("tau_1", "tau_2")
    time_states: ClassVar[tuple[str, ...]] = ("K_h", "alpha_err")

    def __init__(
        self,
        p: int = 1,
        profile: str | float = "constant",
        order: int = 4,
        gamma_Omega: float = 0.0,
        gamma_f: float = 0.0,
        t_adapt: float = 0.0,
        gamma_E: float = 0.0,
        E_des: float | None = None,
        K_p_alpha: float = 0.0,
        K_i_alpha: float = 0.0,
        xd_des: float | None = None,
        alpha_err_times: Sequence[float] = (),
        alpha_err_values: Sequence[float] = (),
    ) -> None:
        if isinstance(profile, str):
            if profile not in PROFILES:
                raise ParameterError(
                    f"profile must be one of {', '.join(PROFILES)}, got {profile!r}"
                )
            profile = float(PROFILES.index(profile))
        self.E_des = E_des
        self.xd_des = xd_des
        self.schedule_t = np.array(alpha_err_times, dtype=float).ravel()
        self.schedule_v = np.array(alpha_err_values, dtype=float).ravel()
        super().__init__(
            p=p,
            profile=profile,
            order=order,
            gamma_Omega=gamma_Omega,
            gamma_f=gamma_f,
            t_adapt=t_adapt,
            gamma_E=gamma_E,
            K_p_alpha=K_p_alpha,
            K_i_alpha=K_i_alpha,
        )

    @classmethod
    def for_plant(cls, plant, **settings: Any) -> HyonEmuraController:
        """From a scenario's [controller] table (the plant is not needed: the
        set points E_des and xd_des default to the start's energy and speed)."""
        return cls(**settings)

    @property
    def target_of(self) -> dict[str, str]:
        """Set points in use -> the quantity they are the target of (figures)."""
        pr, out = self.params, {}
        if pr["K_p_alpha"] > 0.0 or pr["K_i_alpha"] > 0.0:
            out["xd_des"] = "xd_c"
        if pr["gamma_E"] > 0.0:
            out["E_des"] = "E_total"
        return out

    @property
    def profile(self) -> str:
        return PROFILES[int(self.params["profile"])]

    def validate(self) -> None:
        pr = self.params
        if pr["p"] not in (0.0, 1.0, 2.0):
            raise ParameterError(f"p must be 0, 1 or 2 (S eq. (79)), got {pr['p']:g}")
        if pr["profile"] not in (0.0, 1.0, 2.0):
            raise ParameterError(f"profile code must be 0, 1 or 2 ({', '.join(PROFILES)})")
        if pr["order"] < 0 or pr["order"] != int(pr["order"]):
            raise ParameterError("order (the Fourier order N of eq. (94)) must be an integer >= 0")
        for gain in ("gamma_Omega", "gamma_f", "gamma_E", "K_p_alpha", "K_i_alpha"):
            if not pr[gain] >= 0.0:
                raise ParameterError(f"{gain} must be >= 0 (S eq. (89)–(97): positive gains)")
        if not math.isfinite(pr["t_adapt"]):
            raise ParameterError("t_adapt (when the adaptation starts) must be finite")
        for name in ("E_des", "xd_des"):
            v = getattr(self, name)
            if v is not None and not math.isfinite(v):
                raise ParameterError(f"{name} must be finite (or left out: the start's value)")
        t, v = self.schedule_t, self.schedule_v
        if t.size != v.size:
            raise ParameterError(
                f"alpha_err_times and alpha_err_values need one value per time; got {t.size} "
                f"and {v.size}"
            )
        if np.any(np.diff(t) <= 0.0) or not (np.all(np.isfinite(t)) and np.all(np.isfinite(v))):
            raise ParameterError("alpha_err_times must be finite and increasing (S eq. (96))")

    def pack(self) -> np.ndarray:
        n = self.schedule_t.size
        return np.concatenate([super().pack(), [float(n)], self.schedule_t, self.schedule_v])

    def initial_memory(self, plant_state: np.ndarray, plant: Any = None) -> dict[str, float]:
        """Nothing planned yet (no torque before the first lift-off); K_h the
        plant's; E_des and xd_des the start's energy and speed unless given (on a
        passive gait started at TD⁺ with μ_TD = 0 the speed is the flight speed)."""
        if plant is None:
            raise ParameterError(f"{self.name} needs the plant to set up its states")
        y = np.asarray(plant_state, dtype=float)
        memory = dict.fromkeys((*self.state_names, *self.discrete_names), 0.0)
        memory["K_h"] = float(plant.params.K_h)
        # the flight formula holds in stance too for a state with the foot on the ground;
        # the plant's energy parts summed in the order of its total
        flight = plant.system.phase_index("flight")
        parts = plant.observables(y[None, :], np.array([flight]))
        E = float(sum(parts[k][0] for k in ENERGY_PARTS))
        memory["E_des"] = E if self.E_des is None else self.E_des
        memory["xd_des"] = plant.named(y)["xd_c"] if self.xd_des is None else self.xd_des
        return memory

    def describe(self) -> dict[str, Any]:
        return {
            "controller": self.name,
            **{k: v for k, v in self.params.items() if k != "profile"},
            "profile": self.profile,
            "E_des": self.E_des,
            "xd_des": self.xd_des,
            "alpha_err_times": self.schedule_t.tolist(),
            "alpha_err_values": self.schedule_v.tolist(),
        }
