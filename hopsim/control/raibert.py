"""Raibert's hopping controller for the planar one-legged robot with a body,
Stivala (2023) §5.2, eq. (60)–(68), Table 8 (after Raibert's foot placement).

The hip spring is off in §5.2 (K_h = 0); the hip motor swings the leg in flight
and holds the body in stance. Three tasks (S §5.2.1):

* **Hopping height**, stance: the leg force regulates the "vertical energy"

      f = −γ_E (E_v − E_v,des) ṙ                                eq. (60)
      E_v = m g z_c + ½ m ż_c² + ½ K_r (r − r0 − m g/K_r)²        eq. (61)
      E_v,des = m g z_c,des + (m g)²/(2 K_r)                     eq. (62), see below

  saturated to f ≥ 0 as in the thesis's simulations (S Fig. 52). In flight f = 0.
* **Body attitude**, stance: τ = K_φ (φ_des − φ) − K_φ̇ φ̇               eq. (63).
* **Forward speed**, flight, by foot placement:

      x̄_des = K_ẋ (ẋ_c − ẋ_c,des) + x̄_CG                         eq. (64)
      x̄_CG = ½ ẋ_c T_s                                            eq. (65)
      α_TD,des = arcsin(x̄_des / r)                               eq. (66)
      τ = −(K_α (α_TD,des − α) − K_α̇ α̇)                          eq. (67), sign corrected

  with T_s the duration of the previous stance. The arcsin argument is clipped
  to [−1, 1] (a leg that cannot reach x̄_des is laid flat; the robot then falls
  and the run says so).
* **Point to point** (S §5.2.2.2): ẋ_c,des = clip(K_x (x_c,des − x_c), −ẋ_max,
  ẋ_max) (eq. (68), sign corrected); K_x = 0 keeps the constant ẋ_c,des of
  Table 8.

Errata (tests/test_raibert.py shows each in closed loop):

* **Eq. (62).** S takes E_v,des as "the gravitational potential energy at the
  desired apex height", as if E_v at an apex were m g z_c. But E_v of (61) at
  an apex (ż_c = 0, r = r0) is m g z_c + (m g)²/(2 K_r): the preloaded spring
  keeps the energy (m g)²/(2 K_r) through the flight ("in the computation of
  the elastic energy the spring preload is considered"). The two printed
  equations together aim the apex (m g)/(2 K_r) ≈ 2.5 mm below z_c,des.
  S §5.2.1 does the vertical task "in the same way as ... section 3", whose
  E_des (eq. (16)) counts the spring energy the robot keeps at the apex,
  (m_TO g)²/(2 K_r). With the term, the closed loop settles on S Table 9 (the
  converged gait's TD⁺ state) in all five entries to their four printed
  decimals; with the printed (62) it misses them by 1.2–1.7 % (and φ̇ by 90 %).
  ``E_v_des_preload = 1`` (the default) adds the term, 0 runs the printed (62).

* **Eq. (67).** The hip torque acts +τ on the body and −τ on the leg
  (S eq. (53), (93): J_b φ̈ + K_h (φ − α) = τ and J_l α̈ = −J_b φ̈), so in flight
  J_l α̈ = −τ. The printed τ = K_α (α_TD,des − α) − K_α̇ α̇ then gives
  J_l α̈ = −K_α (α_TD,des − α) + K_α̇ α̇: positive feedback on the leg angle,
  which runs away from α_TD,des (the robot falls at the next touchdown). The
  leg reaches α_TD,des with the opposite torque, τ = −K_α (α_TD,des − α) + K_α̇ α̇.
  ``sign_alpha = +1`` runs the printed law, −1 (the default) the corrected one.
* **Eq. (68).** The printed ẋ_c,des = min(K_x (x_c − x_c,des), ẋ_c,max) is
  negative while the robot is short of x_c,des and grows in magnitude as it
  moves away: the robot runs away from the target, while the text says it
  travels from x = 0 to x = 1 m. ẋ_c,des = clip(K_x (x_c,des − x_c), −ẋ_max,
  ẋ_max) brings it there and stops it. ``sign_x = −1`` runs the printed law.

Discrete controller states (held between events, written at touchdown and
lift-off; every sample and event records them, :mod:`hopsim.control.base`):

``z_des``
    the apex target z_c,des (constant; a state so reports put each apex beside it);
``xd_des``
    the speed target ẋ_c,des, eq. (68), sampled at every lift-off (the flight
    that follows uses it; with K_x = 0 it is the constant ẋ_c,des);
``alpha_des``
    the touchdown angle α_TD,des, eq. (64)–(66), computed at every lift-off:
    in flight ẋ_c, r = r0, T_s and ẋ_c,des are constant, so it is the value the
    continuous law would compute at any time of the flight;
``T_s``
    the duration of the last stance, measured as lift-off time − ``t_TD``;
``t_TD``
    the time of the last touchdown. A run that starts in stance starts at a
    touchdown at t = 0 (S Table 9 gives a TD⁺ state).

``K_h`` of the plant is 0 in S §5.2; another value is allowed (the hip spring
then adds its torque to the motor's) but is not the thesis's setting.
"""

from __future__ import annotations

import math
from typing import Any, ClassVar

import numpy as np

from ..jit import njit
from ..params import ParameterError
from .base import ControlFunctions, Controller
from .layout import Layout, resolve

# S Table 8 (the constant-speed run of §5.2.2.1); K_x = 0: constant speed mode
TABLE_8: dict[str, float] = {
    "gamma_E": 30.0,
    "K_xd": 0.008,
    "K_phi": 6.0,
    "K_phid": 0.9,
    "K_alpha": 50.0,
    "K_alphad": 3.0,
    "z_c_des": 0.3,
    "phi_des": 0.0,
    "xd_c_des": 1.3,
}
GAINS = ("gamma_E", "K_xd", "K_phi", "K_phid", "K_alpha", "K_alphad", "K_x")


# --------------------------------------------------------------------------- the law


@njit(cache=True, inline="always", error_model="numpy")
def vertical_energy(m, g, K_r, r0, z_c, zd_c, r):
    """E_v = m g z_c + ½ m ż_c² + ½ K_r (r − r0 − m g/K_r)², S eq. (61)."""
    deflection = r - r0 - m * g / K_r
    return m * g * z_c + 0.5 * m * zd_c * zd_c + 0.5 * K_r * deflection * deflection


@njit(cache=True, inline="always", error_model="numpy")
def desired_vertical_energy(z_c_des, m, g, K_r, preload):
    """E_v,des = m g z_c,des + ``preload`` (m g)²/(2 K_r), S eq. (62): with
    ``preload`` = 1, E_v of eq. (61) at an apex at z_c,des (ż_c = 0, r = r0, the
    spring keeps its preload energy in flight); with 0 the printed (62)."""
    mg = m * g
    return mg * z_c_des + preload * mg * mg / (2.0 * K_r)


@njit(cache=True, inline="always", error_model="numpy")
def leg_force(E_v, rd, gamma_E, E_v_des, saturated):
    """f = −γ_E (E_v − E_v,des) ṙ, S eq. (60); f ≥ 0 if ``saturated``."""
    f = -gamma_E * (E_v - E_v_des) * rd
    if saturated != 0.0:
        f = max(f, 0.0)
    return f


@njit(cache=True, inline="always", error_model="numpy")
def attitude_torque(phi, phid, phi_des, K_phi, K_phid):
    """τ = K_φ (φ_des − φ) − K_φ̇ φ̇, S eq. (63) (+τ acts on the body)."""
    return K_phi * (phi_des - phi) - K_phid * phid


@njit(cache=True, inline="always", error_model="numpy")
def desired_speed(x_c, xd_c_des, K_x, x_c_des, xd_c_max, sign_x):
    """ẋ_c,des: the constant ``xd_c_des`` if K_x = 0; else, S eq. (68),
    clip(K_x (x_c,des − x_c), −ẋ_max, ẋ_max) (``sign_x`` = +1, corrected) or
    min(K_x (x_c − x_c,des), ẋ_max) (``sign_x`` = −1, as printed)."""
    if K_x == 0.0:
        return xd_c_des
    if sign_x < 0.0:
        return min(K_x * (x_c - x_c_des), xd_c_max)
    return min(max(K_x * (x_c_des - x_c), -xd_c_max), xd_c_max)


@njit(cache=True, inline="always", error_model="numpy")
def foot_offset(xd_c, xd_des, T_s, K_xd):
    """x̄_des = K_ẋ (ẋ_c − ẋ_c,des) + ½ ẋ_c T_s, S eq. (64)–(65): the foot's
    desired position at touchdown relative to the COM."""
    return K_xd * (xd_c - xd_des) + 0.5 * xd_c * T_s


@njit(cache=True, inline="always", error_model="numpy")
def touchdown_angle(x_bar, r):
    """α_TD,des = arcsin(x̄_des / r), S eq. (66), the argument clipped to [−1, 1]."""
    return math.asin(min(max(x_bar / r, -1.0), 1.0))


@njit(cache=True, inline="always", error_model="numpy")
def swing_torque(alpha, alphad, alpha_des, K_alpha, K_alphad, sign_alpha):
    """Hip torque that swings the leg in flight, S eq. (67):
    τ = s (K_α (α_TD,des − α) − K_α̇ α̇) with s = −1 (corrected: the leg gets −τ)
    or s = +1 (as printed)."""
    return sign_alpha * (K_alpha * (alpha_des - alpha) - K_alphad * alphad)


# --------------------------------------------------------------------------- controller


LAYOUT = Layout(
    reads=("x_c", "xd_c", "z_c", "zd_c", "alpha", "alphad", "phi", "phid", "r", "rd"),
    plant_params=("m", "g", "K_r", "r0"),
    phases=("stance",),
    guards=("touchdown", "liftoff"),
    discrete=("z_des", "xd_des", "alpha_des", "T_s", "t_TD"),
    params=(
        *GAINS,
        "z_c_des",
        "phi_des",
        "xd_c_des",
        "x_c_des",
        "xd_c_max",
        "T_s0",
        "saturated",
        "E_v_des_preload",
        "sign_alpha",
        "sign_x",
    ),
)
L = LAYOUT.slots
# short names: plant state, plant parameter, own parameter, discrete state
Y, PL, Q, Z = L.state, L.plant, L.param, L.discrete


@njit
def law(mode, t, y, p, at):
    """Stance: eq. (60)–(63); flight: the swing torque of eq. (67)."""
    if mode == at[L.phase.stance]:  # eq. (60)–(63)
        m, g, K_r = p[at[PL.m]], p[at[PL.g]], p[at[PL.K_r]]
        E_v_des = desired_vertical_energy(p[at[Z.z_des]], m, g, K_r, p[at[Q.E_v_des_preload]])
        E_v = vertical_energy(
            m, g, K_r, p[at[PL.r0]], y[at[Y.z_c]], y[at[Y.zd_c]], y[at[Y.r]]
        )  # (61)
        f = leg_force(E_v, y[at[Y.rd]], p[at[Q.gamma_E]], E_v_des, p[at[Q.saturated]])
        tau = attitude_torque(
            y[at[Y.phi]], y[at[Y.phid]], p[at[Q.phi_des]], p[at[Q.K_phi]], p[at[Q.K_phid]]
        )
        return (tau, f, 0.0)
    tau = swing_torque(
        y[at[Y.alpha]],
        y[at[Y.alphad]],
        p[at[Z.alpha_des]],
        p[at[Q.K_alpha]],
        p[at[Q.K_alphad]],
        p[at[Q.sign_alpha]],
    )  # (67)
    return (tau, 0.0, 0.0)


@njit
def update(k, t, y, p, at):
    """Touchdown: its time; lift-off: the flight's targets, eq. (64)–(66), (68)."""
    if k == at[L.guard.touchdown]:
        p[at[Z.t_TD]] = t
    elif k == at[L.guard.liftoff]:
        p[at[Z.T_s]] = t - p[at[Z.t_TD]]
        p[at[Z.xd_des]] = desired_speed(
            y[at[Y.x_c]], p[at[Q.xd_c_des]], p[at[Q.K_x]], p[at[Q.x_c_des]],
            p[at[Q.xd_c_max]], p[at[Q.sign_x]],
        )  # fmt: skip
        x_bar = foot_offset(y[at[Y.xd_c]], p[at[Z.xd_des]], p[at[Z.T_s]], p[at[Q.K_xd]])
        p[at[Z.alpha_des]] = touchdown_angle(x_bar, p[at[PL.r0]])


class RaibertController(Controller):
    """Raibert's three-part controller of S §5.2.1 for the monopod (module
    docstring): energy regulation (60)–(62) and body attitude (63) in stance,
    foot placement (64)–(67) in flight, and the point-to-point speed (68).

    Eq. (62) is applied as E_v,des = m g z_c,des + (m g)²/(2 K_r), E_v (61) at
    the desired apex (``E_v_des_preload = 1``; the printed (62) contradicts its
    own definition and S eq. (16), and misses S Table 9). Eq. (67) is applied
    with the sign that swings the leg to α_TD,des,
    τ = −(K_α (α_TD,des − α) − K_α̇ α̇) (``sign_alpha = −1``): the motor's torque
    acts −τ on the leg. Eq. (68) is applied as
    ẋ_c,des = clip(K_x (x_c,des − x_c), −ẋ_max, ẋ_max) (``sign_x = +1``).
    ``sign_alpha = +1`` / ``sign_x = −1`` run the printed laws
    (tests/test_raibert.py: the robot falls / runs away), ``E_v_des_preload = 0``
    the printed (62) (it settles short of Table 9).
    """

    name = "raibert"
    title = "Raibert foot placement with energy and body-attitude control"
    source = "Stivala (2023) §5.2, eq. (60)–(68), Table 8"
    input_names = ("tau", "f", "dK_h")
    layout = LAYOUT
    functions = ControlFunctions(law, update, acts_in_flight=True)
    state_units: ClassVar[dict[str, str]] = {
        "z_des": "m",
        "xd_des": "m/s",
        "alpha_des": "rad",
        "T_s": "s",
        "t_TD": "s",
    }
    # controller state -> the quantity it is the target of
    target_of: ClassVar[dict[str, str]] = {
        "z_des": "z_c",
        "xd_des": "xd_c",
        "alpha_des": "alpha",
    }

    def __init__(
        self,
        gamma_E: float = TABLE_8["gamma_E"],
        K_xd: float = TABLE_8["K_xd"],
        K_phi: float = TABLE_8["K_phi"],
        K_phid: float = TABLE_8["K_phid"],
        K_alpha: float = TABLE_8["K_alpha"],
        K_alphad: float = TABLE_8["K_alphad"],
        z_c_des: float = TABLE_8["z_c_des"],
        phi_des: float = TABLE_8["phi_des"],
        xd_c_des: float = TABLE_8["xd_c_des"],
        K_x: float = 0.0,
        x_c_des: float = 0.0,
        xd_c_max: float = 1.0,
        T_s0: float = 0.0,
        saturated: bool | float = True,
        E_v_des_preload: bool | float = True,
        sign_alpha: float = -1.0,
        sign_x: float = 1.0,
    ) -> None:
        """Gains and set points (S Table 8 by default; K_x = 0: constant speed
        ``xd_c_des``; K_x > 0: go to ``x_c_des`` at most at ``xd_c_max``, eq. (68)).
        ``T_s0`` is the stance duration assumed before the first lift-off (only
        a run that starts in flight uses it). ``E_v_des_preload`` = False runs
        the printed eq. (62) (module docstring)."""
        super().__init__(
            gamma_E=gamma_E,
            K_xd=K_xd,
            K_phi=K_phi,
            K_phid=K_phid,
            K_alpha=K_alpha,
            K_alphad=K_alphad,
            K_x=K_x,
            z_c_des=z_c_des,
            phi_des=phi_des,
            xd_c_des=xd_c_des,
            x_c_des=x_c_des,
            xd_c_max=xd_c_max,
            T_s0=T_s0,
            saturated=float(saturated),
            E_v_des_preload=float(E_v_des_preload),
            sign_alpha=sign_alpha,
            sign_x=sign_x,
        )

    @classmethod
    def for_plant(cls, plant: Any, **gains: float) -> RaibertController:
        """The controller for a monopod ``plant``: ``gains`` as in
        :meth:`__init__` (S Table 8 for those not given); ``T_s0`` defaults to
        half the period of the leg spring, π sqrt(m/K_r)."""
        try:
            resolve(cls.layout, plant, 0, cls.name)
        except ParameterError as err:
            raise ParameterError(
                f"the raibert controller drives the monopod (S §5.1); got "
                f"{getattr(plant, 'name', plant)!r} ({err})"
            ) from None
        unknown = sorted(set(gains) - set(cls.param_names))
        if unknown:
            raise ParameterError(
                f"raibert: unknown parameter(s) {', '.join(unknown)}; known: "
                f"{', '.join(cls.param_names)}"
            )
        pr = plant.params
        gains = {"T_s0": math.pi * math.sqrt(pr.m / pr.K_r), **gains}
        return cls(**gains)

    # ------------------------------------------------------------------ checks
    def validate(self) -> None:
        q = self.params
        bad = [k for k in self.param_names if not math.isfinite(q[k])]
        if bad:
            raise ParameterError(f"raibert: {', '.join(bad)} must be finite")
        negative = [k for k in GAINS if q[k] < 0.0]
        if negative:
            raise ParameterError(
                "raibert: gains must be >= 0 (S §5.2.1: positive gains), got "
                + ", ".join(f"{k} = {q[k]:g}" for k in negative)
            )
        if q["z_c_des"] <= 0.0:
            raise ParameterError(f"raibert: z_c_des must be > 0 m, got {q['z_c_des']:g}")
        if q["K_x"] > 0.0 and q["xd_c_max"] <= 0.0:
            raise ParameterError(
                f"raibert: point-to-point mode (K_x > 0) needs xd_c_max > 0 m/s (eq. (68)), "
                f"got {q['xd_c_max']:g}"
            )
        if q["T_s0"] < 0.0:
            raise ParameterError(f"raibert: T_s0 must be >= 0 s, got {q['T_s0']:g}")
        for k in ("saturated", "E_v_des_preload"):
            if q[k] not in (0.0, 1.0):
                raise ParameterError(f"raibert: {k} must be true/false (1 or 0)")
        for k, what in (("sign_alpha", "eq. (67)"), ("sign_x", "eq. (68)")):
            if q[k] not in (-1.0, 1.0):
                raise ParameterError(
                    f"raibert: {k} must be -1 or +1 (the corrected or the printed {what}), "
                    f"got {q[k]:g}"
                )

    @property
    def mode(self) -> str:
        """Either "constant speed" (K_x = 0) or "point to point" (eq. (68))."""
        return "point to point" if self.params["K_x"] > 0.0 else "constant speed"

    # ------------------------------------------------------------------ states
    def initial_memory(self, plant_state: np.ndarray, plant: Any = None) -> dict[str, float]:
        """The targets from the initial state (eq. (64)–(66) with the leg at
        the plant's r0); T_s = ``T_s0``, t_TD = 0 (a stance start is a
        touchdown at t = 0)."""
        if plant is None:
            raise ParameterError(f"{self.name} needs the plant to set up its states")
        q, y = self.params, plant.named(np.asarray(plant_state, dtype=float))
        xd_des = float(
            desired_speed(
                y["x_c"], q["xd_c_des"], q["K_x"], q["x_c_des"], q["xd_c_max"], q["sign_x"]
            )
        )
        r = float(plant.params.r0)
        x_bar = float(foot_offset(y["xd_c"], xd_des, q["T_s0"], q["K_xd"]))
        return {
            "z_des": q["z_c_des"],
            "xd_des": xd_des,
            "alpha_des": float(touchdown_angle(x_bar, r)),
            "T_s": q["T_s0"],
            "t_TD": 0.0,
        }

    def describe(self) -> dict[str, Any]:
        q = self.params
        return {
            "controller": self.name,
            "mode": self.mode,
            **{k: q[k] for k in (*GAINS, "z_c_des", "phi_des")},
            **(
                {"x_c_des": q["x_c_des"], "xd_c_max": q["xd_c_max"]}
                if self.mode == "point to point"
                else {"xd_c_des": q["xd_c_des"]}
            ),
            "T_s0": q["T_s0"],
            "saturated": bool(q["saturated"]),
            "eq_62": "E_v,des = m g z_c,des + (m g)^2/(2 K_r): E_v (61) at the desired apex"
            if q["E_v_des_preload"]
            else "as printed: E_v,des = m g z_c,des",
            "eq_67": "corrected: tau = -(K_alpha (alpha_des - alpha) - K_alphad alphad)"
            if q["sign_alpha"] < 0
            else "as printed: tau = K_alpha (alpha_des - alpha) - K_alphad alphad",
            "eq_68": "corrected: clip(K_x (x_c_des - x_c), -xd_c_max, xd_c_max)"
            if q["sign_x"] > 0
            else "as printed: min(K_x (x_c - x_c_des), xd_c_max)",
        }
