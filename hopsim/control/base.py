"""Controllers: a continuous law with parameters, plus updates at events.

Every controller of the theses has this shape (DESIGN.md): the energy
regulator's E_des, the set points of the angular-momentum regulator, Raibert's
stance time, Hyon–Emura's torques ... are parameters of a continuous law that
change only at events. A :class:`Controller` names, in :attr:`Controller.functions`,
three module-level jitted functions (so compiled closed loops can bind them by
import and be cached on disk, :mod:`hopsim.hybrid.kernel_cache`); ``at`` is the
pair (first controller state in ``y``, first controller parameter in ``p``):

``law(mode, t, y, p, at) -> u``
    the inputs (a tuple, one entry per model input) in phase ``mode``;
``memory_rates(mode, t, y, p, u, dy, at)``
    time derivatives of the controller's own states (set-point integrals ...);
``update(k, t, y, p, at)``
    the update at event ``k`` (after the model's reset): writes the
    controller's states in ``y``.

Anything that changes during a run lives in the controller's states (appended
to the model state), so every sample of a trajectory carries it and plots and
observables never have to replay the updates; ``p`` holds constants only.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from ..params import ParameterError


@dataclass(frozen=True)
class ControlFunctions:
    """A controller's module-level jitted law, memory rates and update;
    ``acts_in_flight``: the law gives inputs in flight (then the closed-form
    flight of the plant no longer holds)."""

    law: Callable
    memory_rates: Callable
    update: Callable
    acts_in_flight: bool = False


class Controller:
    """Base class: subclasses set ``name``, ``input_names``, ``state_names``,
    ``param_names`` and ``functions``."""

    name: str = "controller"
    input_names: tuple[str, ...] = ()
    state_names: tuple[str, ...] = ()
    param_names: tuple[str, ...] = ()
    uses_time: bool = False  # the law reads t (then observables need the sample times)
    functions: ClassVar[ControlFunctions]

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
        """Starting values of the controller's states for the plant's start
        ``plant_state``; ``plant`` is the plant :class:`~hopsim.models.base.Model`."""
        return dict.fromkeys(self.state_names, 0.0)

    def describe(self) -> dict[str, Any]:
        return {"controller": self.name, **self.params}
