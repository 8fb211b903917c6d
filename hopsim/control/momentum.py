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

from ..models.slip import energy, foot_momentum
from ..models.slip.derivatives import denergy, dfoot_momentum
from ..params import ParameterError
from .base import ControlFunctions, Controller
from .layout import Layout

LAYOUT = Layout(
    reads=("alpha", "r", "rd"),
    plant_params=("m", "g"),
    phases=("stance",),
    guards=("touchdown",),
    memory=("l_int",),
    params=("gamma_E", "D_l", "E_des", "l_f_des", "tracking", "sign"),
)
L = LAYOUT.slots


@njit
def law(mode, t, y, p, at):
    """Stance: eq. (41) (sign by ``sign``) and (42), with the tracked target
    of eq. (45)–(47) when ``tracking``; flight: no inputs."""
    if mode != at[L.phase.stance]:
        return (0.0, 0.0)
    target = p[at[L.param.l_f_des]]
    if p[at[L.param.tracking]] != 0.0:
        target += y[at[L.memory.l_int]]
    tau = p[at[L.param.sign]] * p[at[L.param.D_l]] * (foot_momentum(mode, y, p) - target)
    f = -p[at[L.param.gamma_E]] * (energy(mode, y, p) - p[at[L.param.E_des]]) * y[at[L.state.rd]]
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
    rd = y[at[L.state.rd]]
    dE, dl = denergy(mode, y, p), dfoot_momentum(mode, y, p)
    J[0, : dE.shape[0]] = -gamma * rd * dE
    J[0, at[L.state.rd]] -= gamma * (energy(mode, y, p) - p[at[L.param.E_des]])
    J[1, : dl.shape[0]] = D * dl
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
    rd, e = y[at[L.state.rd]], energy(mode, y, p) - p[at[P.E_des]]
    err = foot_momentum(mode, y, p) - p[at[P.l_f_des]]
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
        p = plant.pack()
        set_points = {
            "E_des": float(energy(0, stride.y[0], p)) if stride.y.size else float("nan"),
            "l_f_des": float(foot_momentum(plant.system.phase_index("stance"), td[0].y_after, p)),
        }
        return cls(**{**set_points, **gains})

    def validate(self) -> None:
        if self.params["gamma_E"] < 0 or self.params["D_l"] < 0:
            raise ParameterError("gamma_E and D_l must be >= 0 (S eq. (41)–(42): positive gains)")
        if self.params["sign"] not in (-1.0, 1.0):
            raise ParameterError("sign must be -1 (regulating) or +1 (eq. (41) as printed)")
