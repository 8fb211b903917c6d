"""What every model offers on top of its hybrid system: parameters, named
initial states, observables and drawing kinematics."""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from ..hybrid.sections import Section
from ..hybrid.system import HybridSystem
from ..hybrid.validation import check_state
from ..params import ParameterError, Params


class Model:
    """A running model: a :class:`HybridSystem` plus a parameter set.

    Subclasses set ``name``, ``title``, ``source``, ``ParamsType`` and ``system``
    and implement :meth:`pack`, :meth:`observables` and :meth:`drawing`.
    """

    name: ClassVar[str]
    title: ClassVar[str]
    source: ClassVar[str]
    ParamsType: ClassVar[type[Params]]
    system: ClassVar[HybridSystem]
    initial_phase: ClassVar[str] = "flight"
    conservative: ClassVar[bool] = False  # energy is conserved
    gait_families: ClassVar[bool] = False  # periodic gaits form families (a multiplier 1)
    input_names: ClassVar[tuple[str, ...]] = ()  # what a controller can drive
    # the name of every entry of pack(), in order (controllers read them by name)
    param_slots: ClassVar[tuple[str, ...]] = ()
    # input -> the rate it does work on: a state coordinate or an observable
    input_rates: ClassVar[dict[str, str]] = {}
    # with inputs: dynamics(mode, t, y, p, u, dy) and actuated_guard(k, t, y, p, u),
    # u a tuple with one entry per input (jitted; the passive system uses u = 0)
    dynamics: ClassVar = None
    actuated_guard: ClassVar = None
    # named starting states a scenario's [start] table may use: method -> its phase
    starts: ClassVar[dict[str, str]] = {}
    # how the points of drawing() are joined in a picture: chains of point
    # names, the first the leg (from the foot), the others the body; empty:
    # the leg from "foot" to "com" and a line from "com" to every other point
    skeleton: ClassVar[tuple[tuple[str, ...], ...]] = ()

    def __init__(self, params: Params | None = None, **changes: float) -> None:
        base = params if params is not None else self.ParamsType()
        if not isinstance(base, self.ParamsType):
            raise ParameterError(
                f"{self.name} takes {self.ParamsType.__name__}, got {type(base).__name__}"
            )
        self.params = base.replace(**changes) if changes else base

    # --- to be provided by subclasses -------------------------------------------
    def pack(self) -> np.ndarray:
        """Flat float64 parameter array for the compiled functions."""
        raise NotImplementedError

    def observables(self, y: np.ndarray, mode: np.ndarray) -> dict[str, np.ndarray]:
        """Quantities computed uniformly across phases (COM, foot, energies and
        their parts, ground reaction forces ...) for samples ``y`` (N × n)."""
        raise NotImplementedError

    def drawing(self, y: np.ndarray, mode: int) -> dict[str, np.ndarray]:
        """Named points of the model's picture for one state."""
        raise NotImplementedError

    def observe(
        self, y: np.ndarray, mode: np.ndarray, t: np.ndarray, z: np.ndarray | None = None
    ) -> dict[str, np.ndarray]:
        """:meth:`observables` of samples taken at times ``t`` with discrete
        states ``z`` (N × number of discrete states); a plant is autonomous and
        has none, a closed loop's inputs may depend on both."""
        return self.observables(y, mode)

    def default_state(self) -> dict[str, float]:
        """Named initial coordinates used where a scenario gives none."""
        raise NotImplementedError

    def sections(self) -> dict[str, Section]:
        """The model's standard Poincaré sections by name."""
        return {}

    def validate_state(self, y: np.ndarray, mode: int) -> None:
        """Raise :class:`ParameterError` if ``y`` is no admissible start."""

    def discrete_state(self, y: np.ndarray, **named: float) -> np.ndarray:
        """The discrete state (:attr:`discrete_names`) a run from ``y``
        starts with, with ``named`` values; a plant has none."""
        if named:
            raise ParameterError(f"{self.name} has no discrete states; got {', '.join(named)}")
        return np.zeros(0)

    # --- shared -----------------------------------------------------------------
    @property
    def state_names(self) -> tuple[str, ...]:
        return self.system.state_names

    @property
    def discrete_names(self) -> tuple[str, ...]:
        """Values held between events, not integrated (:mod:`hopsim.hybrid.system`)."""
        return self.system.discrete_names

    def state(self, **named: float) -> np.ndarray:
        """A full state vector from named coordinates (others from
        :meth:`default_state`); unknown names raise and list the known ones."""
        unknown = sorted(set(named) - set(self.state_names))
        if unknown:
            raise ParameterError(
                f"unknown state coordinate(s) {', '.join(unknown)} for {self.name}; "
                f"known: {', '.join(self.state_names)}"
            )
        values = {**self.default_state(), **named}
        y = np.array([float(values[s]) for s in self.state_names])
        check_state(y, self.state_names)
        return y

    def named(self, y: np.ndarray) -> dict[str, float]:
        return {s: float(v) for s, v in zip(self.state_names, y, strict=True)}
