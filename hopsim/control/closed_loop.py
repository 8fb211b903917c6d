"""A model with a controller is again a model: :func:`close_loop`.

The closed-loop state is the model state followed by the controller's states;
the parameter array is the model's followed by the controller's. The vector
field, the guards (the ground force depends on the inputs) and the event
update are composed by rendering :mod:`.closed_loop_template` with the plant's
and the controller's module-level functions (:mod:`hopsim.hybrid.kernel_cache`),
so the engine runs a controlled robot exactly like a passive one and its
kernels compile once per machine.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..hybrid import kernel_cache
from ..hybrid.system import HybridSystem
from ..models.base import Model
from ..params import ParameterError
from . import closed_loop_template
from .base import Controller
from .layout import resolve


def _closed_module(plant: Model, ctrl: Controller, at: tuple[int, ...]):
    """The rendered closed loop of ``plant`` under ``ctrl``'s functions on
    the layout ``at``."""
    fns = ctrl.functions
    return kernel_cache.load(
        closed_loop_template,
        {
            "DYN": plant.dynamics,
            "ACT_GUARD": plant.actuated_guard,
            "LAW": fns.law,
            "RATES": fns.memory_rates,
            "UPDATE": fns.update,
            "AT": at,
            "GUARD_MODE": plant.system.tables()["g_phase"],
            "N_U": len(ctrl.input_names),
        },
    )


def _closed_system(plant: Model, ctrl: Controller, module) -> HybridSystem:
    """The plant's phases and guards with the rendered closed loop's functions
    (``module``); a law acting in flight gives up the closed-form flight."""
    sysm = plant.system
    acts_in_flight = ctrl.functions.acts_in_flight
    phases = sysm.phases
    if acts_in_flight:  # inputs in flight: the closed-form flight no longer holds
        phases = tuple(dataclasses.replace(ph, closed_form=False) for ph in phases)
    return HybridSystem(
        name=f"{sysm.name}+{ctrl.name}",
        state_names=sysm.state_names + ctrl.state_names,
        phases=phases,
        guards=sysm.guards,
        vector_field=module.vector_field,
        guard=module.guard,
        reset=sysm.reset,  # copies every slot, then jumps the model's
        on_event=module.on_event,
        flow=None if acts_in_flight else sysm.flow,
        event_time=None if acts_in_flight else sysm.event_time,
        max_step=sysm.max_step,
    )


class ClosedLoop(Model):
    """``plant`` driven by ``controller``; behaves as a :class:`Model`."""

    def __init__(self, plant: Model, controller: Controller) -> None:
        # the controller's names on this plant (an unknown one raises)
        self.layout = resolve(controller.layout, plant, len(controller.pack()), controller.name)
        if tuple(controller.input_names) != tuple(plant.input_names):
            raise ParameterError(
                f"{controller.name} drives inputs {controller.input_names}, but {plant.name} "
                f"takes {plant.input_names}"
            )
        self.plant = plant
        self.controller = controller
        self.params = plant.params
        self.name = f"{plant.name}+{controller.name}"
        self.title = f"{plant.title}, {controller.title}"
        self.source = f"{plant.source}; {controller.source}"
        self.conservative = False
        self.initial_phase = plant.initial_phase
        module = _closed_module(plant, controller, self.layout)
        self.system = _closed_system(plant, controller, module)
        self._observe_inputs = module.inputs
        self._p = np.concatenate([plant.pack(), controller.pack()])

    def pack(self) -> np.ndarray:
        return self._p.copy()

    def default_state(self) -> dict[str, float]:
        base = self.plant.default_state()
        y = np.array([base[s] for s in self.plant.state_names])
        return {**base, **self.controller.initial_memory(y, self.plant)}

    def state(self, **named: float) -> np.ndarray:
        plant_names = set(self.plant.state_names)
        y_plant = self.plant.state(**{k: v for k, v in named.items() if k in plant_names})
        memory = {
            **self.controller.initial_memory(y_plant, self.plant),
            **{k: v for k, v in named.items() if k not in plant_names},
        }
        unknown = sorted(set(memory) - set(self.controller.state_names))
        if unknown:
            raise ParameterError(
                f"unknown state coordinate(s) {', '.join(unknown)} for {self.name}; known: "
                f"{', '.join(self.state_names)}"
            )
        return np.concatenate([y_plant, [memory[s] for s in self.controller.state_names]])

    def validate_state(self, y: np.ndarray, mode: int) -> None:
        self.plant.validate_state(y[: len(self.plant.state_names)], mode)

    def inputs(self, y: np.ndarray, mode: np.ndarray, t: np.ndarray | None = None) -> np.ndarray:
        """The control inputs at every sample (N × number of inputs) taken at
        times ``t``; a controller whose law reads the time (``uses_time``:
        flight torque profiles, schedules) needs them."""
        if t is None:
            if self.controller.uses_time:
                raise ParameterError(
                    f"{self.controller.name}'s law depends on time: pass the sample times t"
                )
            t = np.zeros(len(y))
        t = np.broadcast_to(np.asarray(t, dtype=float), (len(y),))
        return self._observe_inputs(
            np.ascontiguousarray(y), np.asarray(mode, np.int64), np.ascontiguousarray(t), self._p
        )

    def observables(
        self, y: np.ndarray, mode: np.ndarray, t: np.ndarray | None = None
    ) -> dict[str, np.ndarray]:
        """The plant's observables with the inputs, for samples at times ``t``
        (see :meth:`inputs`)."""
        n = len(self.plant.state_names)
        u = self.inputs(y, mode, t)
        obs = self.plant.observables(y[:, :n], mode, u)
        for i, name in enumerate(self.controller.input_names):
            obs[name] = u[:, i]
        return obs

    def observe(self, y: np.ndarray, mode: np.ndarray, t: np.ndarray) -> dict[str, np.ndarray]:
        return self.observables(y, mode, t)

    def drawing(self, y: np.ndarray, mode: int) -> dict[str, np.ndarray]:
        return self.plant.drawing(y[: len(self.plant.state_names)], mode)

    def sections(self):  # the plant's sections do not fix the controller's states
        return {}


def close_loop(plant: Model, controller: Controller) -> ClosedLoop:
    """The closed-loop model of ``plant`` under ``controller``."""
    return ClosedLoop(plant, controller)
