"""Event-based LQR: β = β̄ − K (x − x̄) once per stride, Poulakakis (2009)
(4.74), (6.73), on a gain designed by :func:`hopsim.analysis.event_lqr.design_event_lqr`.

The controller has no continuous law (all plant inputs are 0). At the event
of its section's guard (after the plant's reset) it reads the reduced point x
from the state, computes β and holds it as its discrete states
``beta_<input>`` (recorded before and after every event,
:attr:`hopsim.hybrid.trajectory.Trajectory.z`). How β reaches the plant:

* an input that is a plant parameter (the SLIP's touchdown angle ``alpha_TD``,
  read by its lift-off reset) is written into the plant's own parameter slot,
  declared by name in the layout (``plant_params``), so the plant's guards,
  resets and fields read it unchanged; a state coordinate the section ties to
  that parameter (the SLIP's leg angle in flight, :attr:`Section.tied`) is set
  with it (the massless leg is placed at once);
* an input that is a plant state coordinate not reduced on the section (the
  pitching-SLIP's leg rate in flight) is written into the state.

The layout is built per design from the section's names (reads: the reduced
coordinates and the coordinates written; plant_params: the parameter inputs;
guards: the section's), and the gain table is packed after it (``tail``):
guard position, d, m, x̄, β̄, K (row by row), angle flags, then per
coordinate its read position and per input its parameter and state write
positions (−1: none) and its discrete state's position, all positions in
``at``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit

from ..hybrid.sections import Section
from ..params import ParameterError
from .base import ControlFunctions, Controller
from .layout import Layout

TWO_PI = 2.0 * math.pi


@njit
def no_input_1(mode, t, y, p, at):  # pragma: no cover - trivial
    """No continuous input (one plant input)."""
    return (0.0,)


@njit
def no_input_2(mode, t, y, p, at):  # pragma: no cover - trivial
    """No continuous input (two plant inputs)."""
    return (0.0, 0.0)


@njit
def no_input_3(mode, t, y, p, at):  # pragma: no cover - trivial
    """No continuous input (three plant inputs)."""
    return (0.0, 0.0, 0.0)


LAWS = {1: no_input_1, 2: no_input_2, 3: no_input_3}


@njit
def update(k, t, y, p, at):
    """At the section event: β = β̄ − K (x − x̄) into the discrete states,
    then into the plant parameter or state coordinate each input sets."""
    tl = at[len(at) - 1]
    if k != at[int(p[tl])]:
        return
    d, m = int(p[tl + 1]), int(p[tl + 2])
    xb = tl + 3
    bb = xb + d
    gain = bb + m
    ang = gain + m * d
    rd = ang + d
    wp = rd + d
    wy = wp + m
    dz = wy + m
    for i in range(m):
        b = p[bb + i]
        for j in range(d):
            dx = y[at[int(p[rd + j])]] - p[xb + j]
            if p[ang + j] != 0.0:
                dx -= TWO_PI * round(dx / TWO_PI)
            b -= p[gain + i * d + j] * dx
        p[at[int(p[dz + i])]] = b
    for i in range(m):  # writes after all reads: no input reads another's value
        b = p[at[int(p[dz + i])]]
        if p[wp + i] >= 0.0:
            p[at[int(p[wp + i])]] = b
        if p[wy + i] >= 0.0:
            y[at[int(p[wy + i])]] = b


class EventLQRController(Controller):
    """β = β̄ − K (x − x̄) at every event of ``section``'s guard, for the
    ``design`` (:class:`~hopsim.analysis.event_lqr.EventLQR`) of a plant
    with inputs ``plant_inputs`` (its continuous inputs, all held at 0)."""

    name = "event-lqr"
    title = "event-based LQR"
    source = "Poulakakis (2009) (4.73)–(4.74), (6.73)"

    def __init__(self, design: Any, section: Section, plant_inputs: tuple[str, ...]) -> None:
        if design.coords != section.coords or design.section != section.name:
            raise ParameterError(
                f"the design is on section {design.section!r} {design.coords}, "
                f"not {section.name!r} {section.coords}"
            )
        if len(plant_inputs) not in LAWS:
            raise ParameterError(f"event-lqr drives plants with 1 to 3 inputs, got {plant_inputs}")
        self.design, self.section = design, section
        self.input_names = tuple(plant_inputs)
        writes: dict[str, str | None] = {}
        for name in design.inputs:
            tied = [c for c, v in section.tied.items() if v == name]
            if len(tied) > 1:
                raise ParameterError(f"{name!r} is tied to several coordinates {tied}")
            writes[name] = tied[0] if tied else None
        self._writes = writes
        self.params = {}
        self.state_names = ()
        self.param_names = ()
        self.discrete_names = tuple(f"beta_{name}" for name in design.inputs)
        self.functions = ControlFunctions(LAWS[len(plant_inputs)], update)
        self.layout = self._layout()

    def _layout(self) -> Layout:
        """Reads: the reduced coordinates and every coordinate written;
        plant parameters: the inputs that are not state coordinates."""
        d = self.design
        extra = [c for c in self._writes.values() if c is not None]
        param_inputs = tuple(n for n in d.inputs if n not in self._state_inputs())
        reads = tuple(dict.fromkeys((*d.coords, *self._state_inputs(), *extra)))
        return Layout(reads=reads, plant_params=param_inputs, guards=(self.section.guard,),
                      discrete=self.discrete_names)  # fmt: skip

    def _state_inputs(self) -> tuple[str, ...]:
        """The inputs that set a coordinate the section fixes."""
        return tuple(n for n in self.design.inputs if n in self.section.fixed)

    @classmethod
    def for_design(cls, plant: Any, design: Any, section: Section) -> EventLQRController:
        """The controller of ``design`` on ``plant`` (a plant of the section)."""
        return cls(design, section, tuple(plant.input_names))

    def pack(self) -> np.ndarray:
        d, L = self.design, self.layout.slots
        m, n_x = len(d.inputs), len(d.coords)
        state_inputs = self._state_inputs()
        read = [getattr(L.state, c) for c in d.coords]
        write_p, write_y = [], []
        for name in d.inputs:
            if name in state_inputs:
                write_p.append(-1)
                write_y.append(getattr(L.state, name))
            else:
                write_p.append(getattr(L.plant, name))
                tied = self._writes[name]
                write_y.append(-1 if tied is None else getattr(L.state, tied))
        discrete = [getattr(L.discrete, f"beta_{name}") for name in d.inputs]
        angles = [1.0 if c in d.angles else 0.0 for c in d.coords]
        return np.array(
            [L.guard[0], n_x, m, *d.x_bar, *d.beta_bar, *np.ravel(d.K), *angles, *read,
             *write_p, *write_y, *discrete],
            dtype=float,
        )  # fmt: skip

    def initial_memory(self, plant_state: np.ndarray, plant: Any = None) -> dict[str, float]:
        """β̄ until the first section event."""
        return {f"beta_{n}": float(b) for n, b in zip(self.design.inputs, self.design.beta_bar,
                                                        strict=True)}  # fmt: skip

    def describe(self) -> dict[str, Any]:
        return {"controller": self.name, **self.design.summary()}
