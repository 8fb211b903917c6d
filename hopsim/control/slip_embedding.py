"""The SLIP-embedding controller of Poulakakis (2009) §4.3–4.4 (Thm 4.3,
Lemmas 4.9–4.13): on the ASLIP (:mod:`hopsim.models.aslip`) it makes the
centre-of-mass motion on Z = {θ = θ̄, θ̇ = 0} *equal* to the ES-SLIP's
(:mod:`hopsim.models.es_slip`).

Stance, in the coordinates of Lemma 4.9, z = (l, φ, γ1, γ2):

* pitch output y = θ − θ̄ (4.33), with (4.35) L_f² h = 0,
  L_g1 L_f h = −L cos φ / J, L_g2 L_f h = (L sin φ − l)/(J l);
* the hip torque (4.42)–(4.43)
  u2 = [v^ε − L_g1 L_f h · u1] / L_g2 L_f h, v^ε = −K_P^θ/ε² (θ − θ̄) − K_V^θ/ε θ̇,
  so that θ̈ = v^ε whatever u1 is: the pitch error obeys η̇ = A(ε) η (4.47),
  (4.49). On Z, u2 = u2* = L l cos φ u1 / (L sin φ − l) (4.36);
* the leg force (4.59)–(4.61), the ES-SLIP force projected on the leg,
  u1 = cos χ · F_ES-SLIP(z), cos χ = (z1 − L sin z2)/r(z) (4.65), with
  r(z), ṙ(z), y_z(z) of (4.56)–(4.58) and E(z) of (4.61); γ1 = l̇ + L cos φ θ̇
  (4.40) and γ2 = φ̇ + [1 − L sin φ / l + J/(m l (l − L sin φ))] θ̇ ((4.41)
  with its bracket's sign fixed, P_NOTES E3: as printed L_g2 γ2 ≠ 0; on Z,
  θ̇ = 0, it makes no difference). The restriction dynamics then is (4.53)
  with g_z of (4.55) corrected (P_NOTES E4: L sin z2 − z1 in the denominator),
  and (4.64) holds: the COM moves as the ES-SLIP's.

The ASLIP takes u1ᵃ = u1 − k_A (l_nat − l) (the actuator beside the spring,
(4.79)) and u2.

Lift-off (the plant's r = r0, (3.12); the plant must not also lift off when
its spring unloads, ``unloaded_liftoff = 0``): the touchdown angle
ψ = ψ̄ + K_ẋ (ẋ⁻ − ẋ̄) (4.66) and the leg held in flight at (4.67)–(4.68),

    l^td = √(L² + r0² + 2 L r0 sin(ψ − θ̄)),
    sin φ^td = ((l^td)² + L² − r0²)/(2 L l^td),

which puts the COM at r0 (−sin ψ, cos ψ) from the toe at touchdown when the
torso is at θ̄. The arcsin's branch is fixed by that geometry
(:func:`touchdown_leg`): cos φ^td = r0 cos(ψ − θ̄)/l^td, so it is the branch
cos φ > 0 of P_NOTES C3 whenever |ψ − θ̄| < π/2 (with an upright torso: the
toe lands ahead of the COM, ψ > 0), the other branch otherwise. With ``enlarged = 1`` the rule is
(4.75)–(4.76): θ̄ replaced by the actual pitch. P writes l^td(x_f, x_s⁻), a
function of the flight state; we take the pitch the torso will have at
touchdown, θ⁻ + θ̇⁻ T_f, with T_f the ES-SLIP's flight time to y_cm = r0 cos ψ
(the torso turns at constant rate in flight, (3.3)), so that the COM lands
r0 (−sin ψ, cos ψ) from the toe off Z too; on Z it is (4.67)–(4.68)
(Remark 4.14).

The discrete state ``psi`` holds the last ψ of (4.66) (for reports).

:func:`liftoff_section` is P's Poincaré section S_s→f of the closed loop
(text after (4.31)), five-dimensional against the ES-SLIP's three: Cor. 4.4
says its map restricted to Z is the ES-SLIP's.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..hybrid.sections import Section
from ..jit import njit
from ..models import es_slip as es
from ..models.es_slip import ESSLIP, ESSLIPParams
from ..params import ParameterError
from .base import ControlFunctions, Controller
from .layout import Layout

LAYOUT = Layout(
    reads=("xd_cm", "y_cm", "yd_cm", "theta", "thetad", "l", "ld", "phi", "phid"),
    plant_params=("m", "J", "L", "g", "l_nat", "k_A", "r0"),
    phases=("stance",),
    guards=("liftoff",),
    params=(
        "theta_bar",
        "k",
        "dr",
        "E_bar",
        "K_E",
        "psi_bar",
        "xd_bar",
        "K_xd",
        "K_P",
        "K_V",
        "eps",
        "enlarged",
    ),
    discrete=("psi",),
)
L_ = LAYOUT.slots
S, PL, Q = L_.state, L_.plant, L_.param
TARGET = ("k", "dr", "E_bar", "K_E", "psi_bar", "xd_bar", "K_xd")  # the ES-SLIP's own


@njit(cache=True, inline="always", error_model="numpy")
def zero_dynamics_coordinates(leg, phi, ld, phid, thd, m, J, L):
    """z = (l, φ, γ1, γ2), Lemma 4.9 (4.39)–(4.41), γ2 with E3's sign."""
    s = math.sin(phi)
    g1 = ld + L * math.cos(phi) * thd
    g2 = phid + (1.0 - L * s / leg + J / (m * leg * (leg - L * s))) * thd
    return leg, phi, g1, g2


@njit(cache=True, inline="always", error_model="numpy")
def target_force(z1, z2, z3, z4, m, L, g, r0, theta_bar, k, dr, E_bar, K_E):
    """(F_ES-SLIP, cos χ) of z, P (4.56)–(4.61), (4.65)."""
    s, c = math.sin(z2), math.cos(z2)
    r = math.sqrt(L * L + z1 * z1 - 2.0 * L * z1 * s)
    cos_chi = (z1 - L * s) / r
    rd = cos_chi * z3 - L * z1 * c / r * z4
    y_z = z1 * math.cos(z2 + theta_bar) + L * math.sin(theta_bar)
    spring = r0 + dr - r
    E = 0.5 * m * (z3 * z3 + z1 * z1 * z4 * z4) + m * g * y_z + 0.5 * k * spring * spring
    return k * spring - K_E * rd * (E - E_bar), cos_chi


@njit(cache=True, inline="always", error_model="numpy")
def decoupling(leg, phi, J, L):
    """(L_g1 L_f h, L_g2 L_f h) of the pitch output, P (4.35)."""
    return -L * math.cos(phi) / J, (L * math.sin(phi) - leg) / (J * leg)


@njit(cache=True, inline="always", error_model="numpy")
def pitch_input(th, thd, theta_bar, K_P, K_V, eps):
    """v^ε = −K_P^θ/ε² (θ − θ̄) − K_V^θ/ε θ̇, P (4.43)."""
    return -K_P / (eps * eps) * (th - theta_bar) - K_V / eps * thd


@njit(cache=True, inline="always", error_model="numpy")
def hip_torque(u1, leg, phi, th, thd, J, L, theta_bar, K_P, K_V, eps):
    """u2 of P (4.42): θ̈ = v^ε for any leg force u1. Singular where
    l = L sin φ (L_g2 L_f h = 0), which Thm 4.3 excludes and a leg longer than
    L never reaches (Remark 4.5)."""
    a1, a2 = decoupling(leg, phi, J, L)
    return (pitch_input(th, thd, theta_bar, K_P, K_V, eps) - a1 * u1) / a2


@njit(cache=True, inline="always", error_model="numpy")
def stance_forces(y, p, at):
    """(u1, u2): the leg force (4.59) and the hip torque (4.42)."""
    m, J, L, g = p[at[PL.m]], p[at[PL.J]], p[at[PL.L]], p[at[PL.g]]
    leg, phi, th, thd = y[at[S.l]], y[at[S.phi]], y[at[S.theta]], y[at[S.thetad]]
    theta_bar = p[at[Q.theta_bar]]
    z1, z2, z3, z4 = zero_dynamics_coordinates(leg, phi, y[at[S.ld]], y[at[S.phid]], thd, m, J, L)
    F, cos_chi = target_force(
        z1, z2, z3, z4, m, L, g, p[at[PL.r0]], theta_bar, p[at[Q.k]], p[at[Q.dr]],
        p[at[Q.E_bar]], p[at[Q.K_E]],
    )  # fmt: skip
    u1 = cos_chi * F
    u2 = hip_torque(u1, leg, phi, th, thd, J, L, theta_bar, p[at[Q.K_P]], p[at[Q.K_V]],
                    p[at[Q.eps]])  # fmt: skip
    return u1, u2


@njit(cache=True, error_model="numpy")
def law(mode, t, y, p, at):
    """Stance: (u1ᵃ, u2) = (u1 − k_A (l_nat − l), u2) of (4.59), (4.42), (4.79);
    flight: no inputs (the massless leg is placed at lift-off)."""
    if mode != at[L_.phase.stance]:
        return (0.0, 0.0)
    u1, u2 = stance_forces(y, p, at)
    return (u1 - p[at[PL.k_A]] * (p[at[PL.l_nat]] - y[at[S.l]]), u2)


@njit(cache=True, inline="always", error_model="numpy")
def touchdown_leg(psi, theta, L, r0):
    """(l^td, φ^td) of P (4.67)–(4.68) for the pitch ``theta``: the leg that
    puts the COM at r0 (−sin ψ, cos ψ) from the toe. φ^td = atan2(...) − θ
    from the toe's position relative to the hip; cos φ^td = r0 cos(ψ − θ)/l^td,
    so it is (4.68)'s arcsin on its branch cos φ > 0 where |ψ − θ| < π/2 and
    −π − arcsin elsewhere."""
    leg = math.sqrt(L * L + r0 * r0 + 2.0 * L * r0 * math.sin(psi - theta))
    ahead = r0 * math.sin(psi) + L * math.cos(theta)  # toe − hip, (3.6)
    below = r0 * math.cos(psi) - L * math.sin(theta)
    return leg, math.atan2(ahead, below) - theta


@njit(cache=True, inline="always", error_model="numpy")
def touchdown_pitch(th, thd, yc, ydc, psi, r0, g):
    """θ at the touchdown of the flight from (y_cm, ẏ_cm, θ, θ̇) if the COM
    lands at y_cm = r0 cos ψ: θ + θ̇ T_f (the enlarged rule (4.75)–(4.76));
    θ if the COM never comes down to that height."""
    disc = ydc * ydc + 2.0 * g * (yc - r0 * math.cos(psi))
    if disc < 0.0:
        return th
    return th + thd * (ydc + math.sqrt(disc)) / g


@njit(cache=True, error_model="numpy")
def update(k, t, y, p, at):
    """At lift-off (after the plant's (3.15)): ψ of (4.66) and the leg of
    (4.67)–(4.68), or of (4.75)–(4.76) with ``enlarged``."""
    if k != at[L_.guard.liftoff]:
        return
    psi = p[at[Q.psi_bar]] + p[at[Q.K_xd]] * (y[at[S.xd_cm]] - p[at[Q.xd_bar]])
    L, r0 = p[at[PL.L]], p[at[PL.r0]]
    theta = p[at[Q.theta_bar]]
    if p[at[Q.enlarged]] != 0.0:
        theta = touchdown_pitch(y[at[S.theta]], y[at[S.thetad]], y[at[S.y_cm]],
                                y[at[S.yd_cm]], psi, r0, p[at[PL.g]])  # fmt: skip
    leg, phi = touchdown_leg(psi, theta, L, r0)
    y[at[S.l]], y[at[S.phi]] = leg, phi
    y[at[S.ld]], y[at[S.phid]] = 0.0, 0.0
    p[at[L_.discrete.psi]] = psi


class SLIPEmbedding(Controller):
    name = "slip-embedding"
    title = "SLIP embedding (pitch by input-output linearisation, ES-SLIP leg force)"
    source = "Poulakakis (2009) §4.3–4.4, eq. (4.33)–(4.68), (4.75)–(4.76), Thm 4.3"
    input_names = ("u1a", "u2")
    layout = LAYOUT
    functions = ControlFunctions(law, update)

    @classmethod
    def for_plant(
        cls,
        plant,
        theta_bar: float = math.pi / 2,
        eps: float = 1.2,
        K_P: float = 300.0,
        K_V: float = 2.0 * math.sqrt(300.0),
        enlarged: bool | float = False,
        **target: float,
    ) -> SLIPEmbedding:
        """The controller on the ASLIP ``plant`` embedding the ES-SLIP with
        ``target`` parameters (k, dr, E_bar, K_E, psi_bar, xd_bar, K_xd;
        defaults :class:`~hopsim.models.es_slip.ESSLIPParams`), m, g and r0
        the plant's. Gains: P §4.6 (K_P^θ = 300, K_V^θ = 2√300, ε = 1.2)."""
        unknown = sorted(set(target) - set(TARGET))
        if unknown:
            raise ParameterError(
                f"slip-embedding: unknown target parameter(s) {', '.join(unknown)}; "
                f"known: {', '.join(TARGET)} and theta_bar, eps, K_P, K_V, enlarged"
            )
        pr = plant.params
        if getattr(pr, "unloaded_liftoff", 0.0) != 0.0:
            raise ParameterError(
                "slip-embedding lifts off at r = r0 (3.12) only: build the ASLIP with "
                "unloaded_liftoff=0 (HGA6: in closed loop lift-off is a control decision)"
            )
        defaults = ESSLIPParams()
        values = {n: float(target.get(n, getattr(defaults, n))) for n in TARGET}
        return cls(theta_bar=theta_bar, eps=eps, K_P=K_P, K_V=K_V, enlarged=float(enlarged),
                   **values)  # fmt: skip

    def validate(self) -> None:
        pr = self.params
        for n in ("K_P", "K_V", "eps"):
            if not pr[n] > 0.0:
                raise ParameterError(f"slip-embedding: {n} must be > 0 (P (4.43)), got {pr[n]}")
        if pr["K_E"] < 0.0:
            raise ParameterError("slip-embedding: K_E must be >= 0 (P (4.14))")
        if pr["enlarged"] not in (0.0, 1.0):
            raise ParameterError(
                "slip-embedding: enlarged is 0 ((4.67)–(4.68)) or 1 ((4.75)–(4.76))"
            )

    def target(self, plant) -> ESSLIP:
        """The ES-SLIP this controller embeds in ``plant`` (m, g, r0 the plant's)."""
        pr = plant.params
        return ESSLIP(m=pr.m, g=pr.g, r0=pr.r0, **{n: self.params[n] for n in TARGET})

    def initial_memory(self, plant_state: np.ndarray, plant: Any = None) -> dict[str, float]:
        return {"psi": self.params["psi_bar"]}

    def embedded_state(self, plant, target_state: np.ndarray, phase: str) -> np.ndarray:
        """The ASLIP state on Z (θ = θ̄, θ̇ = 0) with the COM state of the
        ES-SLIP state ``target_state`` in ``phase``: in flight the leg held at
        (4.67)–(4.68) for the target's ψ, in stance the leg from the hip to the
        target's toe (the map Φ_z⁻¹ of (4.63))."""
        pr, th = plant.params, self.params["theta_bar"]
        x, xd, yc, yd = (float(target_state[i]) for i in (es.XC, es.DXC, es.ZC, es.DZC))
        al, r = float(target_state[es.AL]), float(target_state[es.R])
        if phase == "flight":
            leg, phi = touchdown_leg(al, th, pr.L, pr.r0)
            return plant.state(x_cm=x, xd_cm=xd, y_cm=yc, yd_cm=yd, theta=th, thetad=0.0,
                               l=leg, ld=0.0, phi=phi, phid=0.0)  # fmt: skip
        if phase != "stance":
            raise ParameterError(f"phase must be 'flight' or 'stance', got {phase!r}")
        x_toe = x + r * math.sin(al)
        hx = x - pr.L * math.cos(th) - x_toe  # hip relative to the toe
        hy = yc - pr.L * math.sin(th)
        leg = math.hypot(hx, hy)
        psi = math.atan2(-hx, hy)  # hip = l (−sin ψ, cos ψ) from the toe, (3.6)
        s, c = math.sin(psi), math.cos(psi)
        ld = -xd * s + yd * c  # (3.15) with θ̇ = 0
        phid = -(xd * c + yd * s) / leg
        return plant.stance_state(leg, psi - th, th, ld, phid, 0.0, x_toe=x_toe)


def liftoff_section(plant) -> Section:
    """P's section S_s→f = {r = r0} (3.13) of the ASLIP under this controller,
    taken just after lift-off (the COM and pitch states are continuous there)
    and reduced to (ẋ_cm, y_cm, ẏ_cm, θ, θ̇) with x_cm = 0: five-dimensional,
    the ES-SLIP's lift-off section (ẋ_c, z_c, ż_c) plus the pitch. The leg
    slots are the controller's to set: a closed-loop return map applies its
    lift-off update to the lifted point (:mod:`hopsim.analysis.return_map`)."""
    pr = plant.params
    fixed = {"x_cm": 0.0, "l": pr.l_td, "ld": 0.0, "phi": pr.phi_td, "phid": 0.0}
    return Section("liftoff", "liftoff", "flight", ("xd_cm", "y_cm", "yd_cm", "theta", "thetad"),
                   fixed, angles=("theta",))  # fmt: skip
