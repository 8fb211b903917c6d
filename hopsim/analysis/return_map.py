"""The first-return (Poincaré) map of a section, S eq. (2): x_{k+1} = P(x_k).

A :class:`ReturnMap` is a pure function of a reduced point: it lifts the point
to a full state, runs the compiled engine until the section's guard fires again
and reduces the state found there. Physics that interrupts the stride (a fall,
no touchdown) comes back as the result's outcome, never as an exception.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..hybrid.compiled import build_section_map
from ..hybrid.outcomes import REMEDY, Outcome, Status
from ..hybrid.sections import Section
from ..hybrid.validation import check_state

if TYPE_CHECKING:
    from ..models.base import Model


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
        self.section = model.sections()[section] if isinstance(section, str) else section
        system = model.system
        self.mode0 = system.phase_index(self.section.phase)
        disable = tuple(
            g.name for g in system.guards if g.target == g.phase and g.name != self.section.guard
        )
        self._map = build_section_map(system, self.section.guard, disable)
        self.p = model.pack()
        self.rtol, self.atol, self.t_max = float(rtol), float(atol), float(t_max)

    @property
    def coords(self) -> tuple[str, ...]:
        return self.section.coords

    def lift(self, x: np.ndarray) -> np.ndarray:
        return self.section.lift(self.model.state_names, x)

    def __call__(self, x: np.ndarray) -> MapResult:
        x = np.asarray(x, dtype=float)
        check_state(x, self.coords, f"reduced point on section {self.section.name!r}")
        y0 = self.lift(x)
        status, t, y_before, y_after = self._map(
            y0, self.mode0, self.p.copy(), self.t_max, self.rtol, self.atol
        )
        status = Status(status)
        y = y_after if self.section.after else y_before
        x1 = self.section.reduce(self.model.state_names, y, reference=x)
        if status == Status.COMPLETED:
            return MapResult(x1, float(t), Outcome(status, "returned to the section"), y)
        reason = f"{status.name.lower()} before returning to {self.section.name} (t = {t:.6g} s)"
        return MapResult(x1, float(t), Outcome(status, f"{reason}; {REMEDY[status]}"), y)

    def residual(self, x: np.ndarray) -> np.ndarray:
        """P(x) − x (S eq. (3)); NaN where the stride does not return."""
        r = self(x)
        if not r.ok:
            return np.full(len(self.coords), np.nan)
        return r.x - np.asarray(x, dtype=float)
