"""The rigid target model (RTM) controller of Poulakakis (2009) §4.5 and
App. A on the ASLIP (:mod:`hopsim.models.aslip`): two virtual constraints, a
one-DOF hybrid zero dynamics, and an event-based LQR on the touchdown angle.

Stance, Γ_c (4.69)–(4.70): q_a = (l, θ) follows h_d(q_u) with
q_u = π/2 − φ − θ (the leg angle to the ground, increasing in forward
running), s = (q_u − q_u^min)/(q_u^max − q_u^min) (A.1):

    y = (l − l_d(s), θ − α7),   l_d a Bézier polynomial of order 6 in s
    (:mod:`.bezier`, coefficients α0 … α6), θ_d = α7 constant.

The outputs have relative degree two; with the stance dynamics (3.7) affine in
the total leg force u1 and the hip torque u2, q̈ = f0(q, q̇) + G(q) u (solved
from the generated equations at u = 0, e1, e2),

    ÿ = (−l_d'' ṡ², 0) + W q̈,   W = [[1, l_d'/Δ, l_d'/Δ], [0, 0, 1]],

Δ = q_u^max − q_u^min (since s̈ = −(φ̈ + θ̈)/Δ), and u solves
W G u = v − (−l_d'' ṡ², 0) − W f0 for v = −K_P/ε² y − K_V/ε ẏ: the output
error obeys ÿ = v exactly, for any state (P_NOTES D1). The ASLIP takes
u1ᵃ = u1 − k_A (l_nat − l) (4.79) and u2.

Touchdown, Γ_s (A.4), after the plant's (3.14): q_u^min ← q_u⁺ (so s⁺ = 0:
(A.4) puts the state on Z_α only then, P_NOTES D2 — P does not say it),
α0 ← l⁺, α1 ← α0 + l̇⁺/(M ṡ⁺); α2 … α6 keep their nominal values. These
three are discrete states. With α6 = l0 the lift-off configuration on Z
(l = l0 at s = 1, q_u = q_u^max, θ = α7) is unchanged; the re-set Δ scales
dl_d/dq_u there, so off the nominal orbit the lift-off rates on Z change
slightly (P §4.1.2 (i) then holds to first order only; the LQR below is
designed on the full-order map, which does not need it).

Lift-off on S'_s→f = {l = l0, l̇ > 0} (4.72) (the plant's rule
``extended_liftoff = 1``), Γ_f (4.74): the leg is held in flight at
l^td = l0 (the plant's ``l_td``) and

    φ^td = φ̄^td − K (x − x̄),

x the state just after lift-off reduced to (ẋ_cm, y_cm, ẏ_cm, θ, θ̇)
(:func:`liftoff_section`; the COM and pitch are continuous at lift-off, so
this is x_s⁻ in other coordinates, :func:`thesis_coordinates`). The gain
comes from :func:`hopsim.analysis.event_lqr.design_event_lqr` on this
controller's return map with ``K = 0`` and the event input ``phi_td_bar``,
carried to P's coordinates for the cost Q = I there by :func:`thesis_lqr`.
(It is applied here, not by :class:`~.event_lqr.EventLQRController`, because
that controller has no continuous law and controllers do not compose.)
The discrete state ``phi_td`` holds the last φ^td (for reports).

Saturation (P §4.6.3: the RTM "tends to violate the unilateral constraint
... it was necessary to include saturation on the control forces so that the
ground constraints are respected"; the scheme is in P's reference [45] only,
P_NOTES D4). Ours, with ``saturate = 1``: where the law's (u1, u2) would give
a normal ground force F^N = u1 cos ψ − (u2/l) sin ψ (3.9) below
``F_N_floor`` (1 N by default: the contact guard fires at F^N < 0), u1 is
raised to the value that gives F^N = ``F_N_floor``, u2 kept: the leg pushes
just enough to keep the toe on the ground, and the output error then leaves
ÿ = v until the law's force is feasible again. Off by default.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np

from ..analysis.event_lqr import EventLQR, dlqr
from ..hybrid.sections import Section
from ..jit import njit
from ..models.generated import aslip_eqs as eqs
from ..params import ParameterError
from .base import ControlFunctions, Controller
from .bezier import bezier
from .layout import Layout

M_ORDER = 6  # P §4.6.1: a sixth-order polynomial for the leg length
ALPHA_FIXED = ("alpha2", "alpha3", "alpha4", "alpha5", "alpha6")
SECTION_COORDS = ("xd_cm", "y_cm", "yd_cm", "theta", "thetad")
GAINS = ("K_xd", "K_y", "K_yd", "K_th", "K_thd")
X_BAR = ("xd_bar", "y_bar", "yd_bar", "th_bar", "thd_bar")

LAYOUT = Layout(
    reads=("xd_cm", "y_cm", "yd_cm", "theta", "thetad", "l", "ld", "phi", "phid"),
    plant_params=("m", "J", "L", "g", "l_nat", "k_A", "phi_td"),
    phases=("stance",),
    guards=("touchdown", "extended"),
    params=(
        *ALPHA_FIXED,
        "alpha0_bar",
        "alpha1_bar",
        "qu_min_bar",
        "theta_bar",
        "qu_max",
        "K_P",
        "K_V",
        "eps",
        "saturate",
        "F_N_floor",
        "phi_td_bar",
        *GAINS,
        *X_BAR,
    ),
    discrete=("alpha0", "alpha1", "qu_min", "phi_td"),
)
L_ = LAYOUT.slots
S, PL, Q, Z = L_.state, L_.plant, L_.param, L_.discrete


@njit(cache=True, inline="always", error_model="numpy")
def leg_constraint(y, p, at):
    """(l_d, l_d', l_d'', Δ) at the state's s: the Bézier polynomial (A.1)
    of α0, α1 (discrete states) and α2 … α6, and Δ = q_u^max − q_u^min."""
    c = np.empty(M_ORDER + 1)
    c[0], c[1] = p[at[Z.alpha0]], p[at[Z.alpha1]]
    c[2], c[3], c[4] = p[at[Q.alpha2]], p[at[Q.alpha3]], p[at[Q.alpha4]]
    c[5], c[6] = p[at[Q.alpha5]], p[at[Q.alpha6]]
    qu_min = p[at[Z.qu_min]]
    delta = p[at[Q.qu_max]] - qu_min
    s = (0.5 * math.pi - y[at[S.phi]] - y[at[S.theta]] - qu_min) / delta
    b, b1, b2 = bezier(c, s)
    return b, b1, b2, delta


@njit(cache=True, inline="always", error_model="numpy")
def outputs(y, p, at):
    """(y1, y2, ẏ1, ẏ2, l_d', l_d'', Δ, ṡ): the outputs (4.69) l − l_d(s),
    θ − α7, their rates, and the constraint's terms the law needs."""
    b, b1, b2, delta = leg_constraint(y, p, at)
    sd = -(y[at[S.phid]] + y[at[S.thetad]]) / delta
    return (y[at[S.l]] - b, y[at[S.theta]] - p[at[Q.theta_bar]], y[at[S.ld]] - b1 * sd,
            y[at[S.thetad]], b1, b2, delta, sd)  # fmt: skip


@njit(cache=True, inline="always", error_model="numpy")
def stance_forces(y, p, at):
    """(u1, u2), the total leg force and the hip torque of the input–output
    linearisation (module docstring), on the ASLIP's generated stance
    accelerations (3.7)–(3.8); with ``saturate`` u1 is raised where it would
    leave the normal ground force below ``F_N_floor`` (module docstring)."""
    accelerations = eqs.accelerations
    pm = (p[at[PL.m]], p[at[PL.J]], p[at[PL.L]], p[at[PL.g]])
    q = (y[at[S.l]], y[at[S.phi]], y[at[S.theta]])
    qd = (y[at[S.ld]], y[at[S.phid]], y[at[S.thetad]])
    f0 = accelerations(q, qd, pm, (0.0, 0.0))
    f1 = accelerations(q, qd, pm, (1.0, 0.0))
    f2 = accelerations(q, qd, pm, (0.0, 1.0))
    y1, y2, y1d, y2d, b1, b2, delta, sd = outputs(y, p, at)
    eps = p[at[Q.eps]]
    kp, kv = p[at[Q.K_P]] / (eps * eps), p[at[Q.K_V]] / eps
    w = b1 / delta
    # rows of W applied to f0 and to the columns of G
    r1 = -kp * y1 - kv * y1d + b2 * sd * sd - (f0[0] + w * (f0[1] + f0[2]))
    r2 = -kp * y2 - kv * y2d - f0[2]
    a11 = (f1[0] - f0[0]) + w * (f1[1] - f0[1] + f1[2] - f0[2])
    a12 = (f2[0] - f0[0]) + w * (f2[1] - f0[1] + f2[2] - f0[2])
    a21, a22 = f1[2] - f0[2], f2[2] - f0[2]
    det = a11 * a22 - a12 * a21
    u1, u2 = (a22 * r1 - a12 * r2) / det, (a11 * r2 - a21 * r1) / det
    if p[at[Q.saturate]] != 0.0:
        # F^N = u1 cos ψ − (u2/l) sin ψ (3.9, sign fixed) ≥ the floor: raise u1
        psi = y[at[S.theta]] + y[at[S.phi]]
        c, leg = math.cos(psi), y[at[S.l]]
        if c > 0.0 and u1 * c - u2 / leg * math.sin(psi) < p[at[Q.F_N_floor]]:
            u1 = (p[at[Q.F_N_floor]] + u2 / leg * math.sin(psi)) / c
    return u1, u2


@njit(cache=True, error_model="numpy")
def law(mode, t, y, p, at):
    """Stance: (u1ᵃ, u2) = (u1 − k_A (l_nat − l), u2) (4.79); flight: none."""
    if mode != at[L_.phase.stance]:
        return (0.0, 0.0)
    u1, u2 = stance_forces(y, p, at)
    return (u1 - p[at[PL.k_A]] * (p[at[PL.l_nat]] - y[at[S.l]]), u2)


@njit(cache=True, error_model="numpy")
def update(k, t, y, p, at):
    """Touchdown: (A.4) with q_u^min re-set (s⁺ = 0). Lift-off: φ^td of
    (4.74) into the plant's ``phi_td`` and the held leg."""
    if k == at[L_.guard.touchdown]:
        qu = 0.5 * math.pi - y[at[S.phi]] - y[at[S.theta]]
        p[at[Z.qu_min]] = qu
        sd = -(y[at[S.phid]] + y[at[S.thetad]]) / (p[at[Q.qu_max]] - qu)
        p[at[Z.alpha0]] = y[at[S.l]]
        p[at[Z.alpha1]] = y[at[S.l]] + y[at[S.ld]] / (M_ORDER * sd)
    elif k == at[L_.guard.extended]:
        phi = p[at[Q.phi_td_bar]]
        phi -= p[at[Q.K_xd]] * (y[at[S.xd_cm]] - p[at[Q.xd_bar]])
        phi -= p[at[Q.K_y]] * (y[at[S.y_cm]] - p[at[Q.y_bar]])
        phi -= p[at[Q.K_yd]] * (y[at[S.yd_cm]] - p[at[Q.yd_bar]])
        phi -= p[at[Q.K_th]] * (y[at[S.theta]] - p[at[Q.th_bar]])
        phi -= p[at[Q.K_thd]] * (y[at[S.thetad]] - p[at[Q.thd_bar]])
        p[at[PL.phi_td]] = phi
        y[at[S.phi]] = phi
        p[at[Z.phi_td]] = phi


class RigidTargetModel(Controller):
    name = "rtm"
    title = "rigid target model (Bézier virtual constraints on l and θ, event-based LQR)"
    source = "Poulakakis (2009) §4.5, App. A, eq. (4.69)–(4.74), (A.1)–(A.4)"
    input_names = ("u1a", "u2")
    layout = LAYOUT
    functions = ControlFunctions(law, update)

    @classmethod
    def for_plant(
        cls,
        plant,
        qu_min: float,
        qu_max: float,
        alpha: tuple[float, ...] | None = None,
        theta_bar: float = math.pi / 2,
        phi_td_bar: float | None = None,
        K_P: float = 100.0,
        K_V: float = 20.0,
        eps: float = 1.0,
        saturate: bool | float = False,
        F_N_floor: float = 1.0,
        **named: float,
    ) -> RigidTargetModel:
        """The controller on the ASLIP ``plant`` (built with
        ``extended_liftoff=1``, ``unloaded_liftoff=0`` and ``l_td = l0``):
        the nominal stance's leg angles ``qu_min``, ``qu_max``, Bézier
        coefficients ``alpha`` (α0 … α6, or ``alpha0`` … ``alpha6`` by name;
        α0, α1 are the nominal values of the discrete states (A.4) updates),
        θ_d = ``theta_bar`` (α7), φ̄^td (default the plant's ``phi_td``),
        P §4.6.3's gains K_P = 100, K_V = 20, ε = 1, and the LQR gain and
        point (``K_xd`` … ``K_thd``, ``xd_bar`` … ``thd_bar``; default 0:
        φ^td = φ̄^td); ``saturate`` and ``F_N_floor``: the saturation of the
        module docstring."""
        pr = plant.params
        if pr.extended_liftoff != 1.0 or pr.unloaded_liftoff != 0.0:
            raise ParameterError(
                "rtm lifts off on l = l0, l̇ > 0 (P (4.72)): build the ASLIP with "
                "extended_liftoff=1 and unloaded_liftoff=0"
            )
        if abs(pr.l_td - pr.l0) > 1e-12:
            raise ParameterError(f"rtm holds l^td = l0 (P §4.5.2): set l_td = {pr.l0}")
        named = dict(named)
        by_name = [named.pop(f"alpha{j}", None) for j in range(M_ORDER + 1)]
        if alpha is None:
            if any(a is None for a in by_name):
                raise ParameterError("rtm: give alpha (7 values) or alpha0 … alpha6")
            alpha = tuple(float(a) for a in by_name)
        if len(alpha) != M_ORDER + 1:
            raise ParameterError(f"rtm: alpha needs {M_ORDER + 1} values, got {len(alpha)}")
        unknown = sorted(set(named) - set(GAINS) - set(X_BAR))
        if unknown:
            raise ParameterError(
                f"rtm: unknown parameter(s) {', '.join(unknown)}; known: qu_min, qu_max, "
                f"alpha, alpha0 … alpha6, theta_bar, phi_td_bar, K_P, K_V, eps, saturate, "
                f"F_N_floor, "
                f"{', '.join((*GAINS, *X_BAR))}"
            )
        values = {n: float(named.get(n, 0.0)) for n in (*GAINS, *X_BAR)}
        return cls(
            **dict(zip(ALPHA_FIXED, map(float, alpha[2:]), strict=True)),
            alpha0_bar=alpha[0], alpha1_bar=alpha[1], qu_min_bar=qu_min, theta_bar=theta_bar,
            qu_max=qu_max, K_P=K_P, K_V=K_V, eps=eps, saturate=float(saturate),
            F_N_floor=F_N_floor, phi_td_bar=pr.phi_td if phi_td_bar is None else phi_td_bar,
            **values,
        )  # fmt: skip

    def validate(self) -> None:
        pr = self.params
        for n in ("K_P", "K_V", "eps"):
            if not pr[n] > 0.0:
                raise ParameterError(f"rtm: {n} must be > 0 (P §4.6.3), got {pr[n]}")
        if pr["saturate"] not in (0.0, 1.0):
            raise ParameterError(f"rtm: saturate is 0 or 1, got {pr['saturate']}")
        if not math.isfinite(pr["F_N_floor"]) or pr["F_N_floor"] < 0.0:
            raise ParameterError(f"rtm: F_N_floor must be >= 0 N, got {pr['F_N_floor']}")
        if not pr["qu_min_bar"] < pr["qu_max"]:
            raise ParameterError(
                f"rtm: need qu_min < qu_max (P (A.1)), got {pr['qu_min_bar']}, {pr['qu_max']}"
            )

    def alpha(self) -> np.ndarray:
        """The nominal α0 … α6."""
        pr = self.params
        return np.array([pr["alpha0_bar"], pr["alpha1_bar"], *(pr[n] for n in ALPHA_FIXED)])

    def initial_memory(self, plant_state: np.ndarray, plant: Any = None) -> dict[str, float]:
        """The nominal α0, α1, q_u^min and φ̄^td until the first update."""
        pr = self.params
        return {"alpha0": pr["alpha0_bar"], "alpha1": pr["alpha1_bar"],
                "qu_min": pr["qu_min_bar"], "phi_td": pr["phi_td_bar"]}  # fmt: skip

    def thesis_gain(self, plant) -> np.ndarray:
        """The applied LQR gain in P's coordinates (φ, θ, l̇, φ̇, θ̇)
        (:func:`thesis_coordinates`): K_P = K H⁻¹ with H = ∂x_s⁻/∂x at x̄,
        the inverse of :func:`thesis_lqr`'s K = K_P H."""
        pr = self.params
        x_bar = np.array([pr[n] for n in X_BAR])
        K = np.array([pr[n] for n in GAINS])
        return K @ np.linalg.inv(_thesis_jacobian(plant, x_bar))

    def metrics(self, plant) -> dict[str, float]:
        """``lqr_K_phi`` … ``lqr_K_thetad``: :meth:`thesis_gain` (P prints
        K = (0.1839, 0.4555, −0.0048, 0.0887, 0.1902), §4.6.3)."""
        names = (f"lqr_K_{c}" for c in THESIS_COORDS)
        return dict(zip(names, map(float, self.thesis_gain(plant)), strict=True))

    def with_lqr(self, design: Any) -> RigidTargetModel:
        """This controller with the gain of ``design``
        (:class:`~hopsim.analysis.event_lqr.EventLQR` on :func:`liftoff_section`
        with the input ``phi_td_bar``)."""
        if design.coords != SECTION_COORDS or design.inputs != ("phi_td_bar",):
            raise ParameterError(
                f"rtm: the design must be on {SECTION_COORDS} with input phi_td_bar, got "
                f"{design.coords} with {design.inputs}"
            )
        values = {**self.params, "phi_td_bar": float(design.beta_bar[0])}
        values.update(zip(GAINS, map(float, design.K[0]), strict=True))
        values.update(zip(X_BAR, map(float, design.x_bar), strict=True))
        return type(self)(**values)


def liftoff_section(plant) -> Section:
    """The state just after lift-off on S'_s→f = {l = l0, l̇ > 0} (4.72)
    reduced to (ẋ_cm, y_cm, ẏ_cm, θ, θ̇) with x_cm = 0: five-dimensional, as
    P's. The leg slots are the controller's (its lift-off update sets φ^td)."""
    pr = plant.params
    fixed = {"x_cm": 0.0, "l": pr.l_td, "ld": 0.0, "phi": pr.phi_td, "phid": 0.0}
    return Section("extended", "extended", "flight", SECTION_COORDS, fixed, angles=("theta",))


def thesis_coordinates(plant, x: np.ndarray) -> np.ndarray:
    """P's reduced coordinates x_s⁻ = (φ, θ, l̇, φ̇, θ̇) at l = l0 (P_NOTES D3's
    reading) of the lift-off point ``x`` = (ẋ_cm, y_cm, ẏ_cm, θ, θ̇): the COM
    height gives ψ = θ + φ on the branch ψ < 0 (toe behind the hip), the
    velocities (3.15) then l̇ and φ̇."""
    pr = plant.params
    xd, yc, yd, th, thd = (float(v) for v in x)
    c = (yc - pr.L * math.sin(th)) / pr.l0
    if not -1.0 <= c <= 1.0:
        raise ParameterError(f"no leg of length l0 reaches from the hip to the ground at {x}")
    psi = -math.acos(c)
    s, co = math.sin(psi), math.cos(psi)
    # (3.15): ẋ = −l̇ s − l co φ̇ − (l co + L sin θ) θ̇, ẏ = l̇ co − l s φ̇ + (L cos θ − l s) θ̇
    bx = xd + (pr.l0 * co + pr.L * math.sin(th)) * thd
    by = yd - (pr.L * math.cos(th) - pr.l0 * s) * thd
    ld = -s * bx + co * by
    phid = -(co * bx + s * by) / pr.l0
    return np.array([psi - th, th, ld, phid, thd])


THESIS_COORDS = ("phi", "theta", "ld", "phid", "thetad")


def _thesis_jacobian(plant, x_bar: np.ndarray, h: float = 1e-6) -> np.ndarray:
    """H = ∂x_s⁻/∂x of :func:`thesis_coordinates` at ``x_bar`` (central
    differences, step ``h``, on a closed-form map)."""
    d = len(x_bar)
    H = np.empty((d, d))
    for j in range(d):
        e = np.zeros(d)
        e[j] = h
        H[:, j] = (thesis_coordinates(plant, x_bar + e)
                   - thesis_coordinates(plant, x_bar - e)) / (2.0 * h)  # fmt: skip
    return H


def thesis_lqr(plant, design: Any, Q: np.ndarray | None = None, R: np.ndarray | None = None):
    """The LQR of P (4.73)–(4.74) in P's coordinates x_s⁻ = (φ, θ, l̇, φ̇, θ̇)
    (:func:`thesis_coordinates`) from ``design``, a linearisation on
    :func:`liftoff_section`: with H = ∂x_s⁻/∂x at x̄ (central differences,
    step 1e-6 on a closed-form map), A_P = H A H⁻¹, B_P = H B, the gain
    K_P of cost ``Q``, ``R`` (identities) on them. Returns (the design in
    P's coordinates, the same design on the section with K = K_P H: the gain
    the controller applies, :meth:`RigidTargetModel.with_lqr`)."""
    d = len(design.x_bar)
    H = _thesis_jacobian(plant, design.x_bar)
    A = H @ design.A @ np.linalg.inv(H)
    B = H @ design.B
    Q = np.eye(d) if Q is None else np.asarray(Q, dtype=float)
    R = np.eye(B.shape[1]) if R is None else np.atleast_2d(np.asarray(R, dtype=float))
    K, S = dlqr(A, B, Q, R)
    in_p = EventLQR(design.section, THESIS_COORDS, design.inputs, ("phi", "theta"),
                    thesis_coordinates(plant, design.x_bar), design.beta_bar, A, B, Q, R, S, K,
                    design.method)  # fmt: skip
    return in_p, replace(design, K=K @ H)
