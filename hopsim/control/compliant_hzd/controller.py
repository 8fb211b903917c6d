"""The compliant hybrid-zero-dynamics controller of Poulakakis (2009) ch. 6
on Thumper (:mod:`hopsim.models.thumper`): stance and flight virtual
constraints enforced by input–output linearisation (:mod:`.outputs`), the
phases sc → si → sd → f with the inner-loop updates (:mod:`.updates`)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ...hybrid.outcomes import Status
from ...hybrid.system import Guard
from ...models.generated import thumper_eqs as eqs
from ...params import ParameterError
from ..base import ControlFunctions, Controller
from ..layout import resolve
from . import updates
from .outputs import law
from .slots import LAYOUT, G

START_TOLERANCE = 1e-9  # m, m/s: a start with the toe on the ground and at rest is a stance start

GUARDS = (  # order = updates.MAX_COMPRESSION, updates.INJECTION_END
    Guard(
        "max_compression",
        "stance",
        +1,
        "stance",
        kind="subphase",
        description="sc -> si: spring at maximum compression, theta_B rate = 0 (6.32)",
    ),
    Guard(
        "injection_end",
        "stance",
        +1,
        "stance",
        kind="subphase",
        start_violation=Status.FELL,
        description="si -> sd: theta reaches beta_s,set (6.32); violated at the start of "
        "injection when the spring's maximum compression comes after beta_s,set",
        remedy="maximum compression came after the settling angle beta_s,set: raise set_range",
    ),
)


class CompliantHZD(Controller):
    """The compliant HZD controller (P §6.2–6.5) with β fixed (the outer
    loop's nominal β̄): virtual constraints on (q_Tor, q_mLS) in stance and on
    (p_toe^h − x_cm, q_LS) in flight, events sc → si → sd → f."""

    name = "compliant-hzd"
    title = "compliant hybrid zero dynamics (stance and flight virtual constraints)"
    source = "Poulakakis (2009) §6.2-6.5, eq. (6.2)-(6.70)"
    input_names = ("u_LA", "u_LS")
    layout = LAYOUT
    guards = GUARDS
    functions = ControlFunctions(law, updates.update, acts_in_flight=True, guard=updates.guard)

    def validate(self) -> None:
        pr = self.params
        for n in ("K_P", "K_V", "eps", "l_max", "set_range"):
            if not pr[n] > 0.0:
                raise ParameterError(f"compliant-hzd: {n} must be > 0, got {pr[n]}")
        if not pr["theta_mLS_min_bar"] > pr["theta_min_bar"]:
            raise ParameterError(
                "compliant-hzd: the nominal maximum compression theta_mLS_min_bar must come "
                f"after the touchdown angle theta_min_bar (6.54), got {pr['theta_mLS_min_bar']} "
                f"<= {pr['theta_min_bar']}"
            )

    def initial_memory(self, plant_state: np.ndarray, plant: Any = None) -> dict[str, float]:
        """The discrete states of a start: the touchdown update (6.59)–(6.63)
        for a stance start (the toe on the ground and at rest), else the
        lift-off update (6.69)–(6.70) (the flight outputs zero at the start)."""
        if plant is None:
            raise ParameterError("compliant-hzd: the starting values need the plant")
        own = tuple(g.name for g in self.guards)
        at = resolve(self.layout, plant, len(self.pack()), self.name, own)
        y = np.array(plant_state, dtype=float)
        pp = plant.pack()
        q, qd = y[:6], y[6:12]
        toe, toe_rate = eqs.toe_position(q, pp), eqs.toe_velocity(q, qd, pp)
        stance = max(abs(toe[1]), abs(toe_rate[0]), abs(toe_rate[1])) <= START_TOLERANCE
        p = np.concatenate([pp, self.pack(), np.zeros(len(self.discrete_names))])
        k = at[G.touchdown] if stance else at[G.stopper]
        updates.update(k, 0.0, y, p, at)
        z = p[len(p) - len(self.discrete_names) :]
        return dict(zip(self.discrete_names, map(float, z), strict=True))
