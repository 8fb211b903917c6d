"""Poincaré sections with reduced coordinates (S §2.2, eq. (28)–(29), (35)).

A section is the set of states at one guard's event (apex, touchdown before or
after the impact, lift-off ...). Its *reduced* coordinates are the ones that
vary from point to point; every other coordinate is either fixed on the section
(ż_c = 0 at an apex, r = r0 in flight) or not periodic (x_c) and is set by the
lift map. Angles are compared modulo 2π: a somersault takes α from π to −π.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..params import ParameterError
from .validation import check_state


@dataclass(frozen=True)
class Section:
    """Reduced coordinates on the section of guard ``guard``.

    ``phase``: the phase a map starts in from a point of the section.
    ``after``: the section holds the state after the event's reset (TD⁺) or
    before it (TD⁻). ``fixed``: values every section point has (the lift map).
    ``complete``: optional function filling coordinates that depend on the
    reduced ones (e.g. z_c = r0 cos α at touchdown). ``angles``: coordinates
    compared modulo 2π. ``tied``: coordinates that equal a model parameter on
    the section (coordinate -> parameter slot name; the SLIP's leg angle at
    apex is α_TD): their ``fixed`` value is the parameter's, and a return map
    whose event input sets that parameter lifts them with the input's value
    (:class:`hopsim.analysis.return_map.ReturnMap`).
    """

    name: str
    guard: str
    phase: str
    coords: tuple[str, ...]
    fixed: dict[str, float]
    after: bool = True
    angles: tuple[str, ...] = ("alpha",)
    complete: Callable[[dict[str, float]], dict[str, float]] | None = field(
        default=None, compare=False
    )
    tied: dict[str, str] = field(default_factory=dict)

    def lift(
        self, state_names: tuple[str, ...], x: np.ndarray, values: dict[str, float] | None = None
    ) -> np.ndarray:
        """Full state of the reduced point ``x``; ``values`` replace fixed
        coordinates (an event input's: a tied coordinate, a coordinate the
        input sets) before ``complete`` fills the dependent ones."""
        x = np.asarray(x, dtype=float)
        if x.shape != (len(self.coords),):
            raise self.shape_error(x.shape)
        check_state(x, self.coords, f"reduced point on section {self.name!r}")
        given = dict(zip(self.coords, x.tolist(), strict=True))
        values = {**self.fixed, **(values or {}), **given}
        if self.complete is not None:
            values.update(self.complete(values))
        missing = [s for s in state_names if s not in values]
        if missing:
            raise ParameterError(f"section {self.name!r} does not set {', '.join(missing)}")
        return np.array([values[s] for s in state_names])

    def shape_error(self, shape: tuple[int, ...]) -> ParameterError:
        """The error for a reduced point of the wrong ``shape``."""
        return ParameterError(
            f"section {self.name!r} has {len(self.coords)} reduced coordinates "
            f"{self.coords}, got shape {shape}"
        )

    def reduce(
        self, state_names: tuple[str, ...], y: np.ndarray, reference: np.ndarray | None = None
    ) -> np.ndarray:
        """Reduced coordinates of the full state ``y``; angles are shifted by
        whole turns to lie nearest ``reference`` (a reduced point)."""
        x = np.array([y[state_names.index(c)] for c in self.coords])
        if reference is not None:
            for i, c in enumerate(self.coords):
                if c in self.angles:
                    x[i] -= 2.0 * math.pi * round((x[i] - reference[i]) / (2.0 * math.pi))
        return x

    def index(self, coord: str) -> int:
        if coord not in self.coords:
            raise ParameterError(
                f"{coord!r} is not a reduced coordinate of section {self.name!r}; "
                f"known: {', '.join(self.coords)}"
            )
        return self.coords.index(coord)
