"""The rimless wheel as a hopsim model, from the equations generated from its
Lagrangian (``spec.py`` → ``equations.py``): one stance phase with the foot
held by a constraint multiplier, a strike that moves the contact to the next
spoke (a rigid impact, then the spokes relabelled), and the ends of a run as
guards with their outcomes. Also a tiny controller, an ankle torque.
"""

from __future__ import annotations

import dataclasses
import math
from typing import ClassVar

import numpy as np

from hopsim.control import Controller
from hopsim.control.base import ControlFunctions
from hopsim.control.layout import Layout
from hopsim.hybrid.outcomes import Status
from hopsim.hybrid.sections import Section
from hopsim.hybrid.system import Guard, HybridSystem, Phase, indices
from hopsim.jit import njit
from hopsim.models import Model, register
from hopsim.params import (
    MAX_GRAVITY,
    MAX_INERTIA,
    MAX_LENGTH,
    MAX_MASS,
    ParameterError,
    Params,
    param,
)

from . import equations as eqs

N = len(eqs.COORDINATES)  # the state is q, then q̇
STATE_NAMES = (*eqs.COORDINATES, *(c + "d" for c in eqs.COORDINATES))
X, Y, TH = range(N)
P_ALPHA = eqs.PARAMETERS.index("alpha")  # pack() is the generated module's parameters

PHASES = (Phase("stance", max_duration=30.0, overrun=Status.STUCK),)
GUARDS = (
    Guard("strike", "stance", -1, "stance", kind="touchdown",
          description="the next spoke's foot reaches the ground"),
    Guard("rolled_back", "stance", +1, None, kind="stopped", outcome=Status.STUCK,
          description="θ̇ rises through 0: the wheel stopped before the next strike",
          remedy="start faster, steepen the slope or push with the ankle torque"),
    Guard.contact_lost(),
)  # fmt: skip
(STANCE,) = indices(PHASES, "stance")
STRIKE, ROLLED_BACK, CONTACT_LOST = indices(GUARDS, "strike", "rolled_back", "contact_lost")


@njit(cache=True, error_model="numpy")
def dynamics(mode, t, y, p, u, dy):
    """q̈ with the stance foot held (the generated multiplier system)."""
    qdd, _ = eqs.stance_constrained(y[:N], y[N : 2 * N], p, u)
    dy[:N] = y[N : 2 * N]
    dy[N : 2 * N] = qdd


@njit(cache=True, error_model="numpy")
def vector_field(mode, t, y, p, dy):
    dynamics(mode, t, y, p, (0.0,), dy)


@njit(cache=True, error_model="numpy")
def actuated_guard(k, t, y, p, u):
    if k == STRIKE:
        return eqs.next_foot_position(y[:N], p)[1]
    if k == ROLLED_BACK:
        return y[N + TH]
    _, force = eqs.stance_constrained(y[:N], y[N : 2 * N], p, u)
    return force[1]  # CONTACT_LOST: the normal force on the foot


@njit(cache=True, error_model="numpy")
def guard(k, t, y, p):
    return actuated_guard(k, t, y, p, (0.0,))


@njit(cache=True, error_model="numpy")
def reset(k, t, y, p, out):
    """Strike: the next foot comes to rest (the generated impact map), then it
    is the stance foot, θ + 2α."""
    out[:] = y
    if k == STRIKE:
        qd, _ = eqs.strike_impact(y[:N], y[N : 2 * N], p)
        out[N : 2 * N] = qd
        out[TH] = y[TH] + 2.0 * p[P_ALPHA]


SYSTEM = HybridSystem("rimless-wheel", STATE_NAMES, PHASES, GUARDS, vector_field, guard, reset)


@njit(cache=True, error_model="numpy")
def _observe(y, p, u):
    """Per sample: the energy parts and the ground force (F_T, F_N) on the foot."""
    out = np.empty((y.shape[0], 5))
    for i in range(y.shape[0]):
        q, qd = y[i, :N], y[i, N : 2 * N]
        out[i, 0] = eqs.energy_kin_trans(q, qd, p)
        out[i, 1] = eqs.energy_kin_rot(q, qd, p)
        out[i, 2] = eqs.energy_grav(q, qd, p)
        _, force = eqs.stance_constrained(q, qd, p, (u[i, 0],))
        out[i, 3], out[i, 4] = force[0], force[1]
    return out


@dataclasses.dataclass(frozen=True)
class RimlessWheelParams(Params):
    """The wheel; the first six are the generated module's parameters."""

    m: float = param(1.0, "kg", "hub mass", max=MAX_MASS)
    J: float = param(0.1, "kg m^2", "inertia about the hub", min=0.0, strict=False, max=MAX_INERTIA)
    L: float = param(1.0, "m", "spoke length", max=MAX_LENGTH)
    g: float = param(9.81, "m/s^2", "gravitational acceleration", max=MAX_GRAVITY)
    gamma: float = param(0.08, "rad", "slope, downhill towards +x", min=0.0, strict=False, max=0.5)
    alpha: float = param(math.pi / 8, "rad", "half the angle between spokes", max=math.pi / 3)


@register
class RimlessWheel(Model):
    name = "rimless-wheel"
    title = "rimless wheel with a massive hub, from its Lagrangian"
    source = "examples/rimless_wheel (McGeer 1990)"
    ParamsType = RimlessWheelParams
    system = SYSTEM
    initial_phase = "stance"
    input_names = ("u",)
    input_rates: ClassVar[dict[str, str]] = {"u": "thetad"}
    param_slots = eqs.PARAMETERS
    dynamics = staticmethod(dynamics)
    actuated_guard = staticmethod(actuated_guard)

    def pack(self) -> np.ndarray:
        return np.array([getattr(self.params, n) for n in eqs.PARAMETERS])

    def strike_state(self, thetad: float) -> dict[str, float]:
        """Just after a strike: the stance foot at the origin, θ = α, the hub
        turning about the foot at θ̇."""
        pr = self.params
        s, c = math.sin(pr.alpha), math.cos(pr.alpha)
        return {"x": -pr.L * s, "y": pr.L * c, "theta": pr.alpha,
                "xd": -pr.L * c * thetad, "yd": -pr.L * s * thetad, "thetad": thetad}  # fmt: skip

    def default_state(self) -> dict[str, float]:
        return self.strike_state(-1.5)

    def sections(self) -> dict[str, Section]:
        """``strike``: just after a strike, reduced to θ̇."""
        return {"strike": Section("strike", "strike", "stance", ("thetad",), {}, angles=(),
                                  complete=lambda v: self.strike_state(v["thetad"]))}  # fmt: skip

    def validate_state(self, y: np.ndarray, mode: int) -> None:
        foot = eqs.foot_position(y[:N], self.pack())
        rate = eqs.foot_jacobian(y[:N], self.pack()) @ y[N:]
        if abs(foot[1]) > 1e-9 or np.abs(rate).max() > 1e-9:
            raise ParameterError(
                f"the stance foot must rest on the ground (height {foot[1]:.3g} m, speed "
                f"{np.abs(rate).max():.3g} m/s); start from RimlessWheel.strike_state"
            )

    def observables(self, y, mode, u=None) -> dict[str, np.ndarray]:
        """Energies, the ground force on the foot and where the foot is."""
        y = np.ascontiguousarray(y, dtype=float)
        u = np.zeros((len(y), 1)) if u is None else np.ascontiguousarray(u, dtype=float)
        parts = _observe(y, self.pack(), u)
        pr = self.params
        energies = {"E_kin_trans": parts[:, 0], "E_kin_rot": parts[:, 1], "E_grav": parts[:, 2]}
        return {"x_foot": y[:, X] + pr.L * np.sin(y[:, TH]),
                "z_foot": y[:, Y] - pr.L * np.cos(y[:, TH]),
                **energies, "E_total": parts[:, :3].sum(axis=1),
                "F_T": parts[:, 3], "F_N": parts[:, 4]}  # fmt: skip

    def drawing(self, y: np.ndarray, mode: int) -> dict[str, np.ndarray]:
        """The hub, the stance foot and the other spokes' feet."""
        pr = self.params
        hub = np.array([y[X], y[Y]])
        spokes = round(math.pi / pr.alpha)
        feet = [hub + pr.L * np.array([math.sin(a), -math.cos(a)])
                for a in y[TH] + 2.0 * pr.alpha * np.arange(spokes)]  # fmt: skip
        return {"com": hub, "foot": feet[0], **{f"spoke{i}": f for i, f in enumerate(feet[1:], 1)}}


# ---------------------------------------------------------------- a tiny controller

LAYOUT = Layout(reads=("thetad",), params=("tau", "K", "thetad_bar"))
L = LAYOUT.slots


@njit
def law(mode, t, y, p, at):
    """u = τ + K (θ̇_bar − θ̇): a constant push plus speed feedback."""
    rate = y[at[L.state.thetad]]
    return (p[at[L.param.tau]] + p[at[L.param.K]] * (p[at[L.param.thetad_bar]] - rate),)


@njit
def update(k, t, y, p, at):
    return None


class AnkleTorque(Controller):
    name = "ankle-torque"
    title = "ankle torque"
    source = "examples/rimless_wheel"
    input_names = ("u",)
    layout = LAYOUT
    functions = ControlFunctions(law, update)
