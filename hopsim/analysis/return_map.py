"""The first-return (Poincaré) map of a section, S eq. (2): x_{k+1} = P(x_k).

A :class:`ReturnMap` is a pure function of a reduced point: it lifts the point
to a full state, runs the compiled engine until the section's guard fires again
and reduces the state found there. Physics that interrupts the stride (a fall,
no touchdown) comes back as the result's outcome, never as an exception.

Lift, map and reduce run in one compiled call (:mod:`.return_map_template`),
for one point (:meth:`ReturnMap.__call__`) or for N points
(:meth:`ReturnMap.batch`, one outcome per point as a status code, its
:class:`~hopsim.hybrid.outcomes.Outcome` built on demand).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..hybrid import kernel_cache
from ..hybrid.compiled import build_section_map
from ..hybrid.outcomes import REMEDY, Outcome, Status
from ..hybrid.sections import Section
from ..hybrid.validation import STATE_BOUND, check_positive, check_state, check_tolerances
from . import return_map_template

if TYPE_CHECKING:
    from ..models.base import Model

RETURNED = Outcome(Status.COMPLETED, "returned to the section")


def stride_outcome(status: int, t: float, section: str) -> Outcome:
    """The outcome of a stride that ended with ``status`` at time ``t``."""
    if status == Status.COMPLETED:
        return RETURNED
    status = Status(status)
    reason = f"{status.name.lower()} before returning to {section} (t = {t:.6g} s)"
    return Outcome(status, f"{reason}; {REMEDY[status]}")


@dataclass(frozen=True)
class MapResult:
    """P(x): the next reduced point, the return time and how the stride ended."""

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
    """

    def __init__(
        self,
        model: Model,
        section: Section | str,
        rtol: float = 1e-12,
        atol: float = 1e-13,
        t_max: float = 60.0,
    ) -> None:
        self.model = model
        self.section = sec = model.sections()[section] if isinstance(section, str) else section
        system = model.system
        self.mode0 = system.phase_index(sec.phase)
        disable = tuple(
            g.name for g in system.guards if g.target == g.phase and g.name != sec.guard
        )
        self._map = build_section_map(system, sec.guard, disable)
        self.p = model.pack()
        self.rtol, self.atol, self.t_max = float(rtol), float(atol), float(t_max)
        check_tolerances(self.rtol, self.atol)
        check_positive("t_max", self.t_max)
        names = model.state_names
        self._compiled = kernel_cache.load(
            return_map_template,
            {
                "SECTION_MAP": self._map,
                "MODE0": self.mode0,
                "IDX": np.array([names.index(c) for c in sec.coords], dtype=np.int64),
                "IS_ANGLE": np.array([c in sec.angles for c in sec.coords], dtype=np.bool_),
                "AFTER": bool(sec.after),
                "LIFT": sec.complete is None,
            },
        )
        # the lift of every point of a section without a complete function
        self._y_fixed = self.lift(np.zeros(len(sec.coords))) if sec.complete is None else None

    @property
    def coords(self) -> tuple[str, ...]:
        return self.section.coords

    def lift(self, x: np.ndarray) -> np.ndarray:
        return self.section.lift(self.model.state_names, x)

    def _run(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(next points, return times, status codes, section states) of the
        rows of ``X`` (N × d reduced points), in one compiled call."""
        X = np.ascontiguousarray(X, dtype=float)
        if X.ndim != 2 or X.shape[1] != len(self.coords):
            raise self.section.shape_error(X.shape[1:] if X.ndim == 2 else X.shape)
        bad = ~(np.abs(X) <= STATE_BOUND)  # also NaN
        if bad.any():
            i = int(np.flatnonzero(bad.any(axis=1))[0])
            check_state(X[i], self.coords, f"reduced point on section {self.section.name!r}")
        n = len(X)
        if self._y_fixed is not None:  # every point lifts to the same fixed values
            Y_lift = self._y_fixed[None, :]
        else:
            Y_lift = np.array([self.lift(x) for x in X]).reshape(n, self.model.system.n)
        X1, T = np.empty_like(X), np.empty(n)
        ST, Y = np.empty(n, np.int64), np.empty((n, self.model.system.n))
        self._compiled.batch_map(X, Y_lift, self.p, self.t_max, self.rtol, self.atol, X1, T, ST, Y)
        return X1, T, ST, Y

    def __call__(self, x: np.ndarray) -> MapResult:
        x = np.asarray(x, dtype=float)
        if x.ndim != 1:
            raise self.section.shape_error(x.shape)
        X1, T, ST, Y = self._run(x[None, :])
        t = float(T[0])
        return MapResult(X1[0], t, stride_outcome(int(ST[0]), t, self.section.name), Y[0])

    def batch(self, X: np.ndarray) -> MapBatch:
        """P at every row of ``X`` (N × d reduced points) in one compiled call;
        row i of the result equals ``self(X[i])`` bit for bit."""
        return MapBatch(*self._run(X), self.section.name)

    def residual(self, x: np.ndarray) -> np.ndarray:
        """P(x) − x (S eq. (3)); NaN where the stride does not return."""
        r = self(x)
        if not r.ok:
            return np.full(len(self.coords), np.nan)
        return r.x - np.asarray(x, dtype=float)
