"""The compliant hybrid-zero-dynamics controller of Poulakakis (2009) ch. 6
on Thumper (:mod:`hopsim.models.thumper`): stance and flight virtual
constraints enforced by input–output linearisation (:mod:`.outputs`), the
phases sc → si → sd → f with the inner-loop updates and the outer loop
(6.73) at touchdown (:mod:`.updates`)."""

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
from .outputs import law, law_and_dynamics
from .slots import LAYOUT, OUTER_COORDS, OUTER_GAIN, OUTER_INPUTS, OUTER_X_BAR, G, Z

START_TOLERANCE = 1e-9  # m, m/s: a start with the toe on the ground and at rest is a stance start

GUARDS = (  # order = updates.MAX_COMPRESSION, updates.INJECTION_END, updates.LEG_REVERSES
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
    Guard.fall(
        "leg_reverses",
        "stance",
        +1,
        "the leg angle theta (6.3) stops increasing in stance; violated at a touchdown "
        "with theta rate <= 0",
        at_start=True,
        remedy="the stance constraints are functions of theta, which must increase through "
        "stance: touch down with the leg sweeping backward (q_LAd + q_Tord > 0)",
    ),
)


class CompliantHZD(Controller):
    """The compliant HZD controller (P §6.2–6.5): virtual constraints on
    (q_Tor, q_mLS) in stance and on (p_toe^h − x_cm, q_LS) in flight, events
    sc → si → sd → f, and the outer loop β_LQR = β̄_LQR − K (x − x̄) at
    touchdown; the gain K and x̄ default to zero (β fixed at β̄), and
    :meth:`with_outer_loop` sets them from an event-based LQR design;
    ``saturate`` defaults to 0 (P's law), :meth:`with_saturation`."""

    name = "compliant-hzd"
    title = "compliant hybrid zero dynamics (stance and flight virtual constraints)"
    source = "Poulakakis (2009) §6.2-6.5, eq. (6.2)-(6.70)"
    input_names = ("u_LA", "u_LS")
    layout = LAYOUT
    guards = GUARDS
    functions = ControlFunctions(
        law,
        updates.update,
        acts_in_flight=True,
        guard=updates.guard,
        law_and_dynamics=law_and_dynamics,
    )

    def __init__(self, **params: float) -> None:
        defaults = {**dict.fromkeys((*OUTER_GAIN, *OUTER_X_BAR), 0.0), "saturate": 0.0}
        super().__init__(**{**defaults, **params})

    def with_saturation(self, saturate: bool = True) -> CompliantHZD:
        """This design with the motors saturated at the plant's limits
        (:func:`~hopsim.control.compliant_hzd.outputs.saturated`) or, with
        ``saturate`` false, P's unsaturated law."""
        return CompliantHZD(**{**self.params, "saturate": float(saturate)})

    def with_outer_loop(self, design: Any) -> CompliantHZD:
        """This design with the outer loop of ``design`` (an
        :class:`~hopsim.analysis.event_lqr.EventLQR` on the closed loop's
        touchdown section with the inputs β_s,Tor, β_s,mLS, β_f, designed with
        β fixed): its gain and fixed point; β̄ must be this design's."""
        if tuple(design.coords) != OUTER_COORDS or tuple(design.inputs) != OUTER_INPUTS:
            raise ParameterError(
                f"compliant-hzd: the outer loop needs a design on {OUTER_COORDS} with the "
                f"inputs {OUTER_INPUTS}, got {tuple(design.coords)} and {tuple(design.inputs)}"
            )
        beta = np.array([self.params[b] for b in OUTER_INPUTS])
        if not np.allclose(design.beta_bar, beta, rtol=0.0, atol=1e-12):
            raise ParameterError(
                f"compliant-hzd: the design's beta_bar {design.beta_bar} is not this "
                f"controller's {beta}"
            )
        gain = dict(zip(OUTER_GAIN, map(float, np.ravel(design.K)), strict=True))
        x_bar = dict(zip(OUTER_X_BAR, map(float, design.x_bar), strict=True))
        return CompliantHZD(**{**self.params, **gain, **x_bar})

    def validate(self) -> None:
        pr = self.params
        if pr["saturate"] not in (0.0, 1.0):
            raise ParameterError(
                f"compliant-hzd: saturate is 0 (P's law) or 1 (the motors saturated at the "
                f"plant's limits), got {pr['saturate']}"
            )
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
        for b in OUTER_INPUTS:  # β̄ until the first touchdown (a flight start)
            p[at[getattr(Z, f"{b}_lqr")]] = self.params[b]
        k = at[G.touchdown] if stance else at[G.stopper]
        updates.update(k, 0.0, y, p, at)
        z = p[len(p) - len(self.discrete_names) :]
        return dict(zip(self.discrete_names, map(float, z), strict=True))
