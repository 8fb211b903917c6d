"""Energy and angular-momentum regulation of the pitching-SLIP and body-SLIP,
Stivala (2023) §4.2.4 and §4.3.3, eq. (41)–(47).

In stance a leg force f and a leg torque τ act (eq. (36), (49)):

    f = −γ_E (E − E_des) ṙ                       eq. (42)
    τ = −D_l (l_f − l_f,des)                     eq. (41), sign corrected

with E the total energy and l_f the angular momentum about the foot. The set
points come from a passive gait (eq. (43)–(44)): E_des = E_nom and l_f,des the
flight value l_f,nom; with ``tracking`` the set point follows the passive stance
trajectory, l_f,des(t̃) = l_f,nom^TD+ + ∫ m g r sin α dt̃ (eq. (45)–(47)), the
integral being a controller state reset to 0 at every touchdown.

Sign of eq. (41): with l̇_f = m g r sin α + τ (eq. (40)), the printed
τ = +D_l (l_f − l_f,des) would make the momentum error grow as e^{D_l t};
only τ = −D_l (l_f − l_f,des) regulates it (tests/test_control.py shows both).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..models.slip.derivatives import stance_denergy, stance_dfoot_momentum
from ..models.slip.equations import stance_energy, stance_foot_momentum
from ..params import ParameterError
from .base import ControlFunctions, Controller
from .layout import Layout

LAYOUT = Layout(
    reads=("alpha", "alphad", "r", "rd"),
    plant_params=("m", "K_r", "r0", "g", "J_c", "preload"),
    phases=("stance",),
    guards=("touchdown",),
    memory=("l_int",),
    params=("gamma_E", "D_l", "E_des", "l_f_des", "tracking", "sign"),
)
L = LAYOUT.slots
Y, PL = L.state, L.plant
ENERGY_PARTS = ("E_kin_trans", "E_kin_rot", "E_grav", "E_spring")  # the plant's observables


@njit(inline="always")
def _stance(y, p, at):
    """(m, K_r, r0, g, J_c, preload, α, α̇, r, ṙ) read through the layout, the
    arguments of the plant's stance energy."""
    return (p[at[PL.m]], p[at[PL.K_r]], p[at[PL.r0]], p[at[PL.g]], p[at[PL.J_c]],
            p[at[PL.preload]],
            y[at[Y.alpha]], y[at[Y.alphad]], y[at[Y.r]], y[at[Y.rd]])  # fmt: skip


@njit(inline="always")
def _energy(y, p, at):
    """E in stance (S eq. (37) with J_c and the preload)."""
    m, K_r, r0, g, J_c, pre, al, ald, r, rd = _stance(y, p, at)
    return stance_energy(m, K_r, r0, g, J_c, pre, al, ald, r, rd)


@njit(inline="always")
def _foot_momentum(y, p, at):
    """l_f in stance (S eq. (39))."""
    return stance_foot_momentum(p[at[PL.m]], p[at[PL.J_c]], y[at[Y.r]], y[at[Y.alphad]])


@njit
def law(mode, t, y, p, at):
    """Stance: eq. (41) (sign by ``sign``) and (42), with the tracked target
    of eq. (45)–(47) when ``tracking``; flight: no inputs."""
    if mode != at[L.phase.stance]:
        return (0.0, 0.0)
    target = p[at[L.param.l_f_des]]
    if p[at[L.param.tracking]] != 0.0:
        target += y[at[L.memory.l_int]]
    tau = p[at[L.param.sign]] * p[at[L.param.D_l]] * (_foot_momentum(y, p, at) - target)
    f = -p[at[L.param.gamma_E]] * (_energy(y, p, at) - p[at[L.param.E_des]]) * y[at[L.state.rd]]
    return (f, tau)


@njit
def memory_rates(mode, t, y, p, u, dy, at):
    """Eq. (45): the passive rate of l_f, m g r sin α, integrated over stance."""
    rate = 0.0
    if mode == at[L.phase.stance]:
        m, g = p[at[L.plant.m]], p[at[L.plant.g]]
        rate = m * g * y[at[L.state.r]] * math.sin(y[at[L.state.alpha]])
    dy[at[L.memory.l_int]] = rate


@njit
def update(k, t, y, p, at):
    """t̃ = 0 at the start of every stance, eq. (46)."""
    if k == at[L.guard.touchdown]:
        y[at[L.memory.l_int]] = 0.0


@njit
def dudy(mode, t, y, p, at):
    """∂(f, τ)/∂y of :func:`law`: in stance ∂f = −γ_E (ṙ ∂E + (E − E_des) ∂ṙ),
    ∂τ = sign D_l (∂l_f − tracking ∂l_int); 0 in flight."""
    J = np.zeros((2, y.shape[0]))
    if mode != at[L.phase.stance]:
        return J
    gamma, D = p[at[L.param.gamma_E]], p[at[L.param.sign]] * p[at[L.param.D_l]]
    m, K_r, r0, g, J_c, pre, al, ald, r, rd = _stance(y, p, at)
    dE = stance_denergy(m, K_r, r0, g, J_c, pre, al, ald, r, rd)
    for i, slot in enumerate((Y.alpha, Y.alphad, Y.r, Y.rd)):
        J[0, at[slot]] = -gamma * rd * dE[i]
    J[0, at[Y.rd]] -= gamma * (_energy(y, p, at) - p[at[L.param.E_des]])
    dl_dalphad, dl_dr = stance_dfoot_momentum(m, J_c, r, ald)
    J[1, at[Y.alphad]], J[1, at[Y.r]] = D * dl_dalphad, D * dl_dr
    if p[at[L.param.tracking]] != 0.0:
        J[1, at[L.memory.l_int]] -= D
    return J


@njit
def dudp(mode, t, y, p, at):
    """∂(f, τ)/∂(γ_E, D_l, E_des, l_f,des, tracking, sign) of :func:`law`
    (``tracking`` is a switch: its column is 0)."""
    J = np.zeros((2, 6))
    if mode != at[L.phase.stance]:
        return J
    P = L.param
    gamma, D, sign = p[at[P.gamma_E]], p[at[P.D_l]], p[at[P.sign]]
    rd, e = y[at[L.state.rd]], _energy(y, p, at) - p[at[P.E_des]]
    err = _foot_momentum(y, p, at) - p[at[P.l_f_des]]
    if p[at[P.tracking]] != 0.0:
        err -= y[at[L.memory.l_int]]
    J[0, 0], J[0, 2] = -e * rd, gamma * rd
    J[1, 1], J[1, 3], J[1, 5] = sign * err, -sign * D, D * err
    return J


@njit
def drates(mode, t, y, p, at):
    """∂/∂y of :func:`memory_rates`: of m g r sin α in stance."""
    J = np.zeros((1, y.shape[0]))
    if mode == at[L.phase.stance]:
        mg = p[at[L.plant.m]] * p[at[L.plant.g]]
        al, r = y[at[L.state.alpha]], y[at[L.state.r]]
        J[0, at[L.state.alpha]] = mg * r * math.cos(al)
        J[0, at[L.state.r]] = mg * math.sin(al)
    return J


@njit
def dupdate(k, t, y, p, at):
    """∂/∂y of :func:`update`: l_int ← 0 at touchdown."""
    J = np.eye(y.shape[0])
    if k == at[L.guard.touchdown]:
        J[at[L.memory.l_int], at[L.memory.l_int]] = 0.0
    return J


class EnergyMomentumController(Controller):
    name = "energy-momentum"
    title = "energy and angular-momentum regulation"
    source = "Stivala (2023) §4.2.4, eq. (41)–(47)"
    input_names = ("f", "tau")
    layout = LAYOUT
    functions = ControlFunctions(law, update, memory_rates, dudy=dudy, drates=drates,
                                 dupdate=dupdate, dudp=dudp)  # fmt: skip

    def __init__(
        self,
        gamma_E: float,
        D_l: float,
        E_des: float,
        l_f_des: float,
        tracking: bool = False,
        sign: float = -1.0,
    ) -> None:
        super().__init__(
            gamma_E=gamma_E,
            D_l=D_l,
            E_des=E_des,
            l_f_des=l_f_des,
            tracking=float(tracking),
            sign=sign,
        )

    @classmethod
    def for_gait(cls, plant, stride, **gains: float) -> EnergyMomentumController:
        """Set points from one simulated stride of a passive gait (eq. (43)–(44)):
        E_des its energy, l_f,des its angular momentum about the foot at TD⁺
        (= LO⁻ on a passive gait). ``gains``: gamma_E, D_l and optionally tracking,
        sign, or E_des / l_f_des to override the gait's values."""
        td = stride.events_of("touchdown")
        if not td:
            raise ParameterError("the nominal stride has no touchdown to read l_f from")
        flight, stance = (plant.system.phase_index(ph) for ph in ("flight", "stance"))
        E_des = float("nan")
        if stride.y.size:  # the flight formula; the parts summed in the order of E
            start = plant.observables(stride.y[:1], np.array([flight]))
            E_des = float(sum(start[k][0] for k in ENERGY_PARTS))
        after = plant.observables(td[0].y_after[None, :], np.array([stance]))
        set_points = {"E_des": E_des, "l_f_des": float(after["l_f"][0])}
        return cls(**{**set_points, **gains})

    def validate(self) -> None:
        if self.params["gamma_E"] < 0 or self.params["D_l"] < 0:
            raise ParameterError("gamma_E and D_l must be >= 0 (S eq. (41)–(42): positive gains)")
        if self.params["sign"] not in (-1.0, 1.0):
            raise ParameterError("sign must be -1 (regulating) or +1 (eq. (41) as printed)")
