"""The first-return (Poincaré) map of a section, S eq. (2): x_{k+1} = P(x_k).

A :class:`ReturnMap` is a pure function of a reduced point: it lifts the point
to a full state, runs the compiled engine until the section's guard fires again
and reduces the state found there. Physics that interrupts the stride (a fall,
no touchdown) comes back as the result's outcome, never as an exception.

Lift, map and reduce run in one compiled call (:mod:`.return_map_template`),
for one point (:meth:`ReturnMap.__call__`) or for N points
(:meth:`ReturnMap.batch`, one outcome per point as a status code, its
:class:`~hopsim.hybrid.outcomes.Outcome` built on demand).

**Event inputs.** ``ReturnMap(model, section, inputs=names)`` is P(x, β): β
are the values an event update at the section would set (P (4.73)), each a
model parameter (a plant slot such as the SLIP's ``alpha_TD``, a controller
parameter or discrete state of a closed loop) or a state coordinate that is
not reduced (the leg rate in flight, set at apex). A coordinate the section
ties to a parameter input (:attr:`Section.tied`) is lifted with β too.

**Closed loops.** A model whose events update a controller
(:attr:`HybridSystem.on_event`) is mapped from the state *at* the section
event before the controller's update: the lift applies the update of the
section event, and the stride ends on the state after the event's reset but
before its update. Discrete states the update writes at the section are thus
functions of the point; the others are held at their values in ``z0`` (fixed
parameters of the map; by default the controller's starting values).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from ..hybrid import kernel_cache
from ..hybrid.compiled import build_section_map
from ..hybrid.outcomes import REMEDY, Outcome, Status
from ..hybrid.sections import Section
from ..hybrid.system import no_update
from ..hybrid.validation import STATE_BOUND, check_positive, check_state, check_tolerances
from ..params import ParameterError
from . import return_map_template

if TYPE_CHECKING:
    from ..models.base import Model

RETURNED = Outcome(Status.COMPLETED, "returned to the section")
_COMPLETED = int(Status.COMPLETED)


def parameter_index(model: Model, name: str) -> int:
    """The slot of the parameter ``name`` in a run's parameter array of
    ``model``: a named entry of ``model.pack()`` (:attr:`Model.param_slots`)
    or a discrete state (after them)."""
    slots = tuple(getattr(model, "param_slots", ()))
    if name in slots:
        return slots.index(name)
    if name in model.discrete_names:
        return len(model.pack()) + model.discrete_names.index(name)
    raise ParameterError(
        f"{name!r} is no parameter of {model.name}; known: "
        f"{', '.join((*slots, *model.discrete_names)) or 'none'}"
    )


def observing_guards(model: Model, sec: Section) -> tuple[str, ...]:
    """The guards a map from ``sec`` disables: those that only observe (a
    phase to itself, such as the apex), except the section's own and a
    closed loop's controller guards (they switch its law: the stance
    subphases of :mod:`hopsim.control.compliant_hzd`)."""
    own = {g.name for g in getattr(getattr(model, "controller", None), "guards", ())}
    return tuple(
        g.name
        for g in model.system.guards
        if g.target == g.phase and g.name != sec.guard and g.name not in own
    )


def stride_outcome(status: int, t: float, section: str) -> Outcome:
    """The outcome of a stride that ended with ``status`` at time ``t``."""
    if status == _COMPLETED:
        return RETURNED
    status = Status(status)
    reason = f"{status.name.lower()} before returning to {section} (t = {t:.6g} s)"
    return Outcome(status, f"{reason}; {REMEDY[status]}")


class MapResult(NamedTuple):
    """P(x): the next reduced point, the return time and how the stride ended
    (a named tuple: cheap to build on every call)."""

    x: np.ndarray
    T: float
    outcome: Outcome
    y: np.ndarray

    @property
    def ok(self) -> bool:
        return self.outcome.ok


@dataclass(frozen=True)
class MapBatch:
    """P at N points: next reduced points ``x`` (N × d), return times ``T``,
    status codes ``status`` (:class:`~hopsim.hybrid.outcomes.Status` values)
    and states on the section ``y`` (N × n); row i is what the map gives the
    i-th point alone."""

    x: np.ndarray
    T: np.ndarray
    status: np.ndarray
    y: np.ndarray
    section: str

    @property
    def ok(self) -> np.ndarray:
        """Per point: whether the stride returned to the section."""
        return self.status == Status.COMPLETED

    def __len__(self) -> int:
        return len(self.status)

    def outcome(self, i: int) -> Outcome:
        return stride_outcome(int(self.status[i]), float(self.T[i]), self.section)

    def outcomes(self) -> list[Outcome]:
        return [self.outcome(i) for i in range(len(self))]

    def __getitem__(self, i: int) -> MapResult:
        return MapResult(self.x[i], float(self.T[i]), self.outcome(i), self.y[i])


class ReturnMap:
    """P of ``section`` for ``model`` at integrator tolerances ``rtol``, ``atol``.

    Observation guards (apex, bottom: events that return to their own phase)
    other than the section's are switched off: they do not change the flow.
    ``inputs``: names of the event inputs β (module docstring); ``z0``: the
    discrete state a stride starts with (a closed loop's; default its
    controller's starting values); ``disable``: further guards to ignore
    (e.g. ``("contact_lost",)`` for a law that pulls on the ground, as the
    thesis's runs of S §4.2.4 do).

    ``section_map`` is the system's compiled map to the section
    (:func:`hopsim.hybrid.compiled.build_section_map`), for code that runs
    its own loop of strides on it (the basin study); ``coord_index`` and
    ``coord_is_angle`` give each reduced coordinate's index in the state and
    whether it is an angle.
    """

    def __init__(
        self,
        model: Model,
        section: Section | str,
        rtol: float = 1e-12,
        atol: float = 1e-13,
        t_max: float = 60.0,
        inputs: tuple[str, ...] = (),
        z0: np.ndarray | None = None,
        disable: tuple[str, ...] = (),
    ) -> None:
        self.model = model
        self.section = sec = model.sections()[section] if isinstance(section, str) else section
        system = model.system
        self.mode0 = system.phase_index(sec.phase)
        observing = observing_guards(model, sec)
        self.disable = (*observing, *(g for g in disable if g not in observing))
        self.section_map = build_section_map(system, sec.guard, self.disable)
        self.rtol, self.atol, self.t_max = float(rtol), float(atol), float(t_max)
        check_tolerances(self.rtol, self.atol)
        check_positive("t_max", self.t_max)
        names = model.state_names
        self.inputs = tuple(inputs)
        self._set_p, self._set_y = set_p, set_y = self._resolve_inputs()
        tie_y = [names.index(c) for c in sec.tied]
        tie_p = [parameter_index(model, v) for v in sec.tied.values()]
        self.event_update = system.on_event is not no_update
        if z0 is None:
            z0 = model.discrete_state(sec.lift(names, np.zeros(len(sec.coords))))
        z0 = np.asarray(z0, dtype=float)
        if z0.shape != (len(model.discrete_names),) or not np.all(np.isfinite(z0)):
            raise ParameterError(
                f"z0 must hold {len(model.discrete_names)} finite discrete state(s) "
                f"({', '.join(model.discrete_names) or 'none'}) for {model.name}, got {z0}"
            )
        self.p = np.concatenate([model.pack(), z0])
        # state index of each reduced coordinate, and which of them are angles
        self.coord_index = np.array([names.index(c) for c in sec.coords], dtype=np.int64)
        self.coord_is_angle = np.array([c in sec.angles for c in sec.coords], dtype=np.bool_)
        self._compiled = kernel_cache.load(
            return_map_template,
            {
                "SECTION_MAP": self.section_map.compiled,
                "UPDATE": system.on_event,
                "RESET": system.reset,
                "N": system.n,
                "EVENT_UPDATE": self.event_update,
                "BOUND": STATE_BOUND,
            },
        )
        self._plan = (  # the section, an argument of the system's compiled map
            np.int64(self.mode0),
            np.int64(self.section_map.stop),
            self.section_map.enabled,
            self.coord_index,
            self.coord_is_angle,
            np.array(set_p, dtype=np.int64),
            np.array(set_y, dtype=np.int64),
            np.array(tie_y, dtype=np.int64),
            np.array(tie_p, dtype=np.int64),
            bool(sec.after),
            sec.complete is None,
        )
        # the lift of every point of a section without a complete function
        self._y_fixed = self.lift(np.zeros(len(sec.coords))) if sec.complete is None else None
        # one-row views shared by every call (p is changed in place, never replaced)
        self._p_row = self.p[None, :]
        self._y_row = None if self._y_fixed is None else self._y_fixed[None, :]
        self._no_inputs = np.empty((1, 0))

    def _resolve_inputs(self) -> tuple[list[int], list[int]]:
        """Per input, its parameter slot and its state coordinate (−1: none)."""
        names, sec = self.model.state_names, self.section
        set_p, set_y = [], []
        for name in self.inputs:
            if name in sec.coords:
                raise ParameterError(
                    f"event input {name!r} is a reduced coordinate of section {sec.name!r}; "
                    "an input sets a parameter or a coordinate the section fixes"
                )
            if self.inputs.count(name) > 1:
                raise ParameterError(f"event input {name!r} given twice")
            if name in names:
                set_p.append(-1)
                set_y.append(names.index(name))
            else:
                set_p.append(parameter_index(self.model, name))
                set_y.append(-1)
        return set_p, set_y

    @property
    def coords(self) -> tuple[str, ...]:
        return self.section.coords

    def input_values(self) -> np.ndarray:
        """β of the map's own parameters and fixed coordinates (the inputs'
        values when none are given)."""
        y = self._y_fixed if self._y_fixed is not None else None
        out = []
        for name, ip, iy in zip(self.inputs, self._set_p, self._set_y, strict=True):
            if ip >= 0:
                out.append(self.p[ip])
            else:
                out.append(self.section.fixed[name] if y is None else y[iy])
        return np.array(out, dtype=float)

    def _lift_values(self, beta: np.ndarray | None) -> dict[str, float]:
        """Coordinates an input sets (tied ones with their parameter's value)."""
        sec = self.section
        by_param = {}
        values = {}
        if beta is not None:
            for name, b in zip(self.inputs, np.asarray(beta, dtype=float).tolist(), strict=True):
                if name in self.model.state_names:
                    values[name] = b
                else:
                    by_param[name] = b
        for coord, param in sec.tied.items():
            values[coord] = by_param.get(param, float(self.p[parameter_index(self.model, param)]))
        return values

    def lift(self, x: np.ndarray, beta: np.ndarray | None = None) -> np.ndarray:
        """The full state of the reduced point ``x`` with the inputs ``beta``
        (default: the map's own values)."""
        return self.section.lift(self.model.state_names, x, self._lift_values(beta))

    def _inputs(self, B: np.ndarray | None, n: int) -> np.ndarray:
        m = len(self.inputs)
        if B is None:
            if not m:
                return self._no_inputs if n == 1 else np.empty((n, 0))
            return np.ascontiguousarray(np.tile(self.input_values(), (n, 1)).reshape(n, m))
        B = np.ascontiguousarray(np.atleast_2d(np.asarray(B, dtype=float)))
        if B.shape != (n, m):
            raise ParameterError(
                f"event inputs {self.inputs}: need {n} rows of {m} values, got shape {B.shape}"
            )
        if not np.all(np.isfinite(B)):
            raise ParameterError(f"event inputs {self.inputs} must be finite")
        return B

    def _run(
        self, X: np.ndarray, B: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(next points, return times, status codes, section states) of the
        rows of ``X`` (N × d reduced points) with the inputs of the rows of
        ``B`` (N × number of inputs; default the map's own values), in one
        compiled call."""
        X = np.ascontiguousarray(X, dtype=float)
        if X.ndim != 2 or X.shape[1] != len(self.coords):
            raise self.section.shape_error(X.shape[1:] if X.ndim == 2 else X.shape)
        n = len(X)
        Bn = self._inputs(B, n)
        if self._y_row is not None:  # every point lifts to the same fixed values
            Y_lift = self._y_row
        else:
            bad = ~(np.abs(X) <= STATE_BOUND)  # also NaN; checked before the lift in Python
            if bad.any():
                self._reject(X, int(np.flatnonzero(bad.any(axis=1))[0]))
            rows = [self.lift(x, None if B is None else b) for x, b in zip(X, Bn, strict=True)]
            Y_lift = np.array(rows).reshape(n, self.model.system.n)
        X1, T = np.empty_like(X), np.empty(n)
        ST, Y = np.empty(n, np.int64), np.empty((n, self.model.system.n))
        bad = self._compiled.batch_map(
            X, Bn, Y_lift, self._p_row, self.t_max, self.rtol, self.atol, X1, T, ST, Y, self._plan
        )
        if bad >= 0:  # checked in compiled code before any stride runs
            self._reject(X, bad)
        return X1, T, ST, Y

    def _reject(self, X: np.ndarray, i: int) -> None:
        """Raise the error that row ``i`` of ``X`` is out of bounds or not finite."""
        check_state(X[i], self.coords, f"reduced point on section {self.section.name!r}")

    def __call__(self, x: np.ndarray, beta: np.ndarray | None = None) -> MapResult:
        """P(x) (or P(x, β) with the event inputs ``beta``)."""
        x = np.asarray(x, dtype=float)
        if x.ndim != 1:
            raise self.section.shape_error(x.shape)
        B = None if beta is None else np.asarray(beta, dtype=float)[None, :]
        X1, T, ST, Y = self._run(x[None, :], B)
        t = float(T[0])
        return MapResult(X1[0], t, stride_outcome(int(ST[0]), t, self.section.name), Y[0])

    def batch(self, X: np.ndarray, B: np.ndarray | None = None) -> MapBatch:
        """P at every row of ``X`` (N × d reduced points), with the event
        inputs of the rows of ``B``, in one compiled call; row i of the
        result equals ``self(X[i], B[i])`` bit for bit."""
        return MapBatch(*self._run(X, B), self.section.name)

    def residual(self, x: np.ndarray) -> np.ndarray:
        """P(x) − x (S eq. (3)); NaN where the stride does not return."""
        r = self(x)
        if not r.ok:
            return np.full(len(self.coords), np.nan)
        return r.x - np.asarray(x, dtype=float)
