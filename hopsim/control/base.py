"""Controllers: a continuous law with parameters, plus updates at events.

Every controller of the theses has this shape (DESIGN.md): the energy
regulator's E_des, the set points of the angular-momentum regulator, Raibert's
stance time, Hyon–Emura's torques ... are parameters of a continuous law that
change only at events. A :class:`Controller` names, in :attr:`Controller.functions`,
three module-level jitted functions (so compiled closed loops can bind them by
import and be cached on disk, :mod:`hopsim.hybrid.kernel_cache`), and declares
in :attr:`Controller.layout` (:class:`~.layout.Layout`) every plant slot, phase
and guard it uses and every value it owns, by name; ``at`` is that layout
resolved on the plant (:func:`~.layout.resolve`):

``law(mode, t, y, p, at) -> u``
    the inputs (a tuple, one entry per model input) in phase ``mode``;
``update(k, t, y, p, at)``
    the update at event ``k`` (after the model's reset): writes the
    controller's continuous states in ``y`` and its discrete states in ``p``;
``memory_rates(mode, t, y, p, u, dy, at)``
    time derivatives of the controller's continuous states (set-point
    integrals ...); :func:`no_memory` for a controller without any;
``guard(j, t, y, p, at) -> float``
    the value of the controller's own guard ``j`` (:attr:`Controller.guards`:
    phase events of the closed loop only, such as the stance subphases of
    Poulakakis (2009) (6.32)); :func:`no_guard` for a controller without any.

A controller's own guards follow the plant's in the closed loop; their jump
on the plant state is the identity (P (6.33)), and the controller's update
at them writes its discrete states (the subphase, coefficients).

A controller's continuous states (``layout.memory``) are appended to the model
state and integrated with it. Its discrete states (``layout.discrete``) are
held between events and live at the end of the parameter array: not
integrated, not in the variational equations, recorded in the event log
before and after every event and in every sample
(:attr:`hopsim.hybrid.trajectory.Trajectory.z`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from ..hybrid.system import Guard
from ..jit import njit
from ..params import ParameterError
from .layout import Layout


@njit(cache=True)
def no_memory(mode, t, y, p, u, dy, at):  # pragma: no cover - trivial
    """Memory rates of a controller without continuous states."""
    return None


@njit(cache=True)
def no_law_and_dynamics(mode, t, y, p, dy, at):  # pragma: no cover - never called
    """Stands in for ``law_and_dynamics`` of a controller without one (the
    closed loop then runs its law and the plant's dynamics)."""
    return (0.0,)


@njit(cache=True)
def no_guard(j, t, y, p, at):  # pragma: no cover - never called
    """Guard values of a controller without guards of its own."""
    return 1.0


@dataclass(frozen=True)
class ControlFunctions:
    """A controller's module-level jitted law, update and memory rates;
    ``acts_in_flight``: the law gives inputs in flight (then the closed-form
    flight of the plant no longer holds). Optional first derivatives, for
    exact Jacobians of its closed loops
    (:attr:`hopsim.control.closed_loop.ClosedLoop.derivatives`):
    ``dudy(mode, t, y, p, at) -> (n_u, n)`` of the law, ``drates(mode, t, y,
    p, at) -> (n_memory, n)`` of the memory rates (which must not read the
    inputs or the controller's parameters), ``dupdate(k, t, y, p, at) -> (n, n)``
    of the update's action on the state (an update that writes discrete
    states read by the law is not differentiated) and ``dudp(mode, t, y, p,
    at) -> (n_u, number of params)`` of the law in the controller's named
    parameters (for event inputs that set them). ``guard``: the values of the
    controller's own guards (module docstring). ``law_and_dynamics(mode, t,
    y, p, dy, at) -> u``: for a controller of one plant whose law computes
    that plant's affine response q̈ = f0 + G u, the law with the plant's
    rates under it written into ``dy`` from the same response, so that the
    closed loop's vector field does not solve the plant's dynamics again; it
    must equal the law followed by the plant's ``dynamics`` up to rounding."""

    law: Callable
    update: Callable
    memory_rates: Callable = no_memory
    acts_in_flight: bool = False
    guard: Callable = no_guard
    dudy: Callable | None = None
    drates: Callable | None = None
    dupdate: Callable | None = None
    dudp: Callable | None = None
    law_and_dynamics: Callable | None = None


class Controller:
    """Base class: subclasses set ``name``, ``input_names``, ``layout`` and
    ``functions``; ``state_names``, ``param_names`` and ``discrete_names``
    follow from the layout."""

    name: str = "controller"
    input_names: tuple[str, ...] = ()
    layout: ClassVar[Layout] = Layout()
    guards: ClassVar[tuple[Guard, ...]] = ()  # phase events of its own (module docstring)
    state_names: ClassVar[tuple[str, ...]] = ()
    param_names: ClassVar[tuple[str, ...]] = ()
    discrete_names: ClassVar[tuple[str, ...]] = ()
    uses_time: bool = False  # the law reads t (then observables need the sample times)
    functions: ClassVar[ControlFunctions]

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        cls.state_names = cls.layout.memory
        cls.param_names = cls.layout.params
        cls.discrete_names = cls.layout.discrete

    def __init__(self, **params: float) -> None:
        unknown = sorted(set(params) - set(self.param_names))
        missing = sorted(set(self.param_names) - set(params))
        if unknown or missing:
            raise ParameterError(
                f"{self.name}: parameters are {', '.join(self.param_names)}; "
                f"unknown: {unknown}, missing: {missing}"
            )
        self.params = {k: float(params[k]) for k in self.param_names}
        self.validate()

    def validate(self) -> None:
        """Raise :class:`ParameterError` for values the law cannot use."""

    def pack(self) -> np.ndarray:
        return np.array([self.params[k] for k in self.param_names])

    def initial_memory(self, plant_state: np.ndarray, plant: Any = None) -> dict[str, float]:
        """Starting values of the controller's continuous and discrete states
        for the plant's start ``plant_state``; ``plant`` is the plant
        :class:`~hopsim.models.base.Model`."""
        return dict.fromkeys((*self.state_names, *self.discrete_names), 0.0)

    def metrics(self, plant: Any) -> dict[str, float]:
        """Numbers of the controller itself that a scenario's ``[[compare]]``
        rows may read beside the run's (e.g. a gain in a thesis's
        coordinates); none by default."""
        return {}

    def describe(self) -> dict[str, Any]:
        return {"controller": self.name, **self.params}
