"""A model with a controller is again a model: :func:`close_loop`.

The closed-loop state is the model state followed by the controller's
continuous states; the parameter array is the model's followed by the
controller's and, in a run, by the controller's discrete states
(:mod:`hopsim.hybrid.system`). The vector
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
from ..hybrid.sections import Section
from ..hybrid.system import Guard, HybridSystem
from ..hybrid.validation import check_state
from ..models.base import Model
from ..params import ParameterError
from . import closed_loop_template
from .base import Controller, no_law_and_dynamics
from .closed_loop_derivatives import closed_loop_derivatives
from .layout import resolve


def _guards(plant: Model, ctrl: Controller) -> tuple[Guard, ...]:
    """The plant's guards, then the controller's own (their targets must be
    the plant's phases)."""
    return (*plant.system.guards, *ctrl.guards)


def _closed_module(plant: Model, ctrl: Controller, at: tuple[int, ...]):
    """The rendered closed loop of ``plant`` under ``ctrl``'s functions on
    the layout ``at``."""
    fns = ctrl.functions
    phase = {ph.name: i for i, ph in enumerate(plant.system.phases)}
    return kernel_cache.load(
        closed_loop_template,
        {
            "DYN": plant.dynamics,
            "ACT_GUARD": plant.actuated_guard,
            "RESET": plant.system.reset,
            "LAW": fns.law,
            "LAW_DYN": fns.law_and_dynamics or no_law_and_dynamics,
            "FUSED": fns.law_and_dynamics is not None,
            "RATES": fns.memory_rates,
            "UPDATE": fns.update,
            "CTRL_GUARD": fns.guard,
            "AT": at,
            "GUARD_MODE": np.array([phase[g.phase] for g in _guards(plant, ctrl)], np.int64),
            "GUARD_INPUT": np.array([g.uses_input for g in plant.system.guards], np.bool_),
            "NO_INPUT": (0.0,) * len(ctrl.input_names),
            "N_G": len(plant.system.guards),
            "N_U": len(ctrl.input_names),
            "N_Z": len(ctrl.discrete_names),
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
        guards=_guards(plant, ctrl),
        vector_field=module.vector_field,
        guard=module.guard,
        reset=module.reset,  # copies every slot, then jumps the model's
        on_event=module.on_event,
        flow=None if acts_in_flight else sysm.flow,
        event_time=None if acts_in_flight else sysm.event_time,
        max_step=sysm.max_step,
        discrete_names=ctrl.discrete_names,
    )


class ClosedLoop(Model):
    """``plant`` driven by ``controller``; behaves as a :class:`Model`."""

    def __init__(self, plant: Model, controller: Controller) -> None:
        # the controller's names on this plant (an unknown one raises)
        self.layout = resolve(
            controller.layout, plant, len(controller.pack()), controller.name,
            tuple(g.name for g in controller.guards),
        )  # fmt: skip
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
        self.skeleton = plant.skeleton
        module = _closed_module(plant, controller, self.layout)
        self.system = _closed_system(plant, controller, module)
        self._observe_inputs = module.inputs
        self._p = np.concatenate([plant.pack(), controller.pack()])
        # named entries of pack(): the plant's slots, then the controller's parameters
        self.param_slots = (*getattr(plant, "param_slots", ()), *controller.param_names)

    def pack(self) -> np.ndarray:
        return self._p.copy()

    def _memory(self, y: np.ndarray) -> dict[str, float]:
        """The controller's starting values for the start ``y`` (the plant's
        state, or the closed loop's)."""
        y_plant = np.asarray(y, dtype=float)[: len(self.plant.state_names)]
        return self.controller.initial_memory(y_plant, self.plant)

    def default_state(self) -> dict[str, float]:
        base = self.plant.default_state()
        memory = self._memory(np.array([base[s] for s in self.plant.state_names]))
        return {**base, **{k: memory[k] for k in self.controller.state_names}}

    def state(self, **named: float) -> np.ndarray:
        """Plant coordinates and the controller's continuous states by name
        (its discrete states go to :meth:`discrete_state`)."""
        plant_names = set(self.plant.state_names)
        y_plant = self.plant.state(**{k: v for k, v in named.items() if k in plant_names})
        own = {k: v for k, v in named.items() if k not in plant_names}
        self._refuse(own, self.controller.state_names, "state coordinate", "discrete_state")
        memory = {**self._memory(y_plant), **own}
        y = np.concatenate([y_plant, [memory[s] for s in self.controller.state_names]])
        check_state(y, self.state_names)
        return y

    def discrete_state(self, y: np.ndarray, **named: float) -> np.ndarray:
        """The controller's discrete states for a run from ``y`` (the
        controller's starting values, with ``named`` ones)."""
        self._refuse(named, self.discrete_names, "discrete state", "state")
        values = {**self._memory(y), **named}
        z = np.array([float(values[s]) for s in self.discrete_names])
        check_state(z, self.discrete_names, "discrete state")
        return z

    def _refuse(self, named: dict, known: tuple[str, ...], what: str, other: str) -> None:
        """Raise for names in ``named`` that are not in ``known``."""
        unknown = sorted(set(named) - set(known))
        if not unknown:
            return
        elsewhere = [
            k for k in unknown if k in (*self.controller.state_names, *self.discrete_names)
        ]
        hint = f" ({', '.join(elsewhere)}: pass to {other}())" if elsewhere else ""
        raise ParameterError(
            f"unknown {what}(s) {', '.join(unknown)} for {self.name}{hint}; known: "
            f"{', '.join(known) or 'none'}"
        )

    def validate_state(self, y: np.ndarray, mode: int) -> None:
        self.plant.validate_state(y[: len(self.plant.state_names)], mode)

    def inputs(
        self,
        y: np.ndarray,
        mode: np.ndarray,
        t: np.ndarray | None = None,
        z: np.ndarray | None = None,
    ) -> np.ndarray:
        """The control inputs at every sample (N × number of inputs) taken at
        times ``t`` with discrete states ``z`` (N × number of discrete
        states); a controller whose law reads the time (``uses_time``: flight
        torque profiles, schedules) needs ``t``, one with discrete states ``z``."""
        if t is None:
            if self.controller.uses_time:
                raise ParameterError(
                    f"{self.controller.name}'s law depends on time: pass the sample times t"
                )
            t = np.zeros(len(y))
        if z is None:
            if self.discrete_names:
                raise ParameterError(
                    f"{self.controller.name}'s law reads its discrete states "
                    f"{', '.join(self.discrete_names)}: pass them as z"
                )
            z = np.zeros((len(y), 0))
        t = np.broadcast_to(np.asarray(t, dtype=float), (len(y),))
        z = np.broadcast_to(np.asarray(z, dtype=float), (len(y), len(self.discrete_names)))
        return self._observe_inputs(
            np.ascontiguousarray(y), np.asarray(mode, np.int64), np.ascontiguousarray(t),
            np.ascontiguousarray(z), self._p,
        )  # fmt: skip

    def observables(
        self,
        y: np.ndarray,
        mode: np.ndarray,
        t: np.ndarray | None = None,
        z: np.ndarray | None = None,
    ) -> dict[str, np.ndarray]:
        """The plant's observables with the inputs, for samples at times ``t``
        with discrete states ``z`` (see :meth:`inputs`)."""
        n = len(self.plant.state_names)
        u = self.inputs(y, mode, t, z)
        obs = self.plant.observables(y[:, :n], mode, u)
        for i, name in enumerate(self.controller.input_names):
            obs[name] = u[:, i]
        return obs

    def observe(
        self, y: np.ndarray, mode: np.ndarray, t: np.ndarray, z: np.ndarray | None = None
    ) -> dict[str, np.ndarray]:
        return self.observables(y, mode, t, z)

    def drawing(self, y: np.ndarray, mode: int) -> dict[str, np.ndarray]:
        return self.plant.drawing(y[: len(self.plant.state_names)], mode)

    def with_controller_params(self, **changes: float) -> ClosedLoop:
        """The same plant under the controller with the named parameters
        changed (a controller built from its ``params``)."""
        ctrl = self.controller
        return ClosedLoop(self.plant, type(ctrl)(**{**ctrl.params, **changes}))

    @property
    def derivatives(self):
        """Exact ∂f/∂y, ∂g/∂y, ∂R/∂y and the update's ∂U/∂y of the closed loop
        (:mod:`.closed_loop_derivatives`), or ``None`` where the plant or the
        controller declares none."""
        return closed_loop_derivatives(self)

    def sections(self) -> dict[str, Section]:
        """The plant's sections with the controller's continuous states as
        further reduced coordinates. A return map of the closed loop starts
        from the state at the section event before the controller's update
        and applies it (:class:`hopsim.analysis.return_map.ReturnMap`): a
        continuous state the update resets there (the set-point integral of
        :mod:`.momentum` at touchdown) has no influence on the next point."""
        memory = self.controller.state_names
        return {
            name: dataclasses.replace(sec, coords=(*sec.coords, *memory))
            for name, sec in self.plant.sections().items()
        }


def close_loop(plant: Model, controller: Controller) -> ClosedLoop:
    """The closed-loop model of ``plant`` under ``controller``."""
    return ClosedLoop(plant, controller)
