"""A simulated run: dense samples, the event log, observables, export."""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .outcomes import Outcome

if TYPE_CHECKING:
    from ..models.base import Model


def _empty() -> np.ndarray:
    return np.zeros(0)


@dataclass(frozen=True)
class Event:
    """One event: time, guard, phases, and the state and the discrete state
    (:mod:`.system`) just before and after (after the reset and the update)."""

    t: float
    guard: str
    kind: str
    phase_before: str
    phase_after: str
    y_before: np.ndarray
    y_after: np.ndarray
    z_before: np.ndarray = field(default_factory=_empty)
    z_after: np.ndarray = field(default_factory=_empty)


@dataclass
class Trajectory:
    """Everything a run produced.

    ``t``, ``y``, ``mode`` are the samples (a uniform grid plus the states just
    before and after every event, so jumps show in plots; empty when the run was
    made with ``dt_sample=0``), ``z`` the discrete state at each sample;
    ``events`` is the log. ``t_start``, ``y_start``, ``phase_start`` and
    ``t_final`` bound the run whether or not it was sampled. :meth:`x` and
    :meth:`event_value` read state coordinates and discrete states alike, by name.
    """

    model: Model
    t: np.ndarray
    y: np.ndarray
    mode: np.ndarray
    events: list[Event]
    outcome: Outcome
    backend: str
    t_start: float
    phase_start: int
    t_final: float
    y_start: np.ndarray
    params: np.ndarray = field(repr=False, default_factory=_empty)
    z: np.ndarray = field(repr=False, default_factory=lambda: np.zeros((0, 0)))

    @property
    def state_names(self) -> tuple[str, ...]:
        return self.model.state_names

    @property
    def discrete_names(self) -> tuple[str, ...]:
        return self.model.discrete_names

    @property
    def phase_names(self) -> list[str]:
        return [ph.name for ph in self.model.system.phases]

    def x(self, name: str) -> np.ndarray:
        """Samples of one named state coordinate or discrete state."""
        if name in self.discrete_names:
            return self.z[:, self.discrete_names.index(name)]
        return self.y[:, self.state_names.index(name)]

    def has(self, name: str) -> bool:
        """Whether ``name`` is a state coordinate or a discrete state."""
        return name in self.state_names or name in self.discrete_names

    def event_value(self, event: Event, name: str, after: bool) -> float:
        """State coordinate or discrete state ``name`` just before or after
        ``event``."""
        if name in self.discrete_names:
            z = event.z_after if after else event.z_before
            return float(z[self.discrete_names.index(name)])
        y = event.y_after if after else event.y_before
        return float(y[self.state_names.index(name)])

    @cached_property
    def observables(self) -> dict[str, np.ndarray]:
        return self.model.observe(self.y, self.mode, self.t, self.z)

    def events_of(self, kind: str) -> list[Event]:
        return [e for e in self.events if e.kind == kind or e.guard == kind]

    def event_states(self, kind: str, after: bool = False) -> np.ndarray:
        evs = self.events_of(kind)
        if not evs:
            return np.zeros((0, len(self.state_names)))
        return np.array([e.y_after if after else e.y_before for e in evs])

    def event_values(self, kind: str, name: str, after: bool = False) -> np.ndarray:
        """State coordinate or discrete state ``name`` at every event of ``kind``."""
        return np.array([self.event_value(e, name, after) for e in self.events_of(kind)])

    def phase_intervals(self, phase: str) -> list[tuple[float, float]]:
        """(start, end) times of every occurrence of ``phase``."""
        out: list[tuple[float, float]] = []
        start = self.t_start if self.phase_names[self.phase_start] == phase else None
        for e in self.events:
            if e.phase_before == phase and e.phase_after != phase and start is not None:
                out.append((start, e.t))
                start = None
            elif e.phase_after == phase and e.phase_before != phase:
                start = e.t
        if start is not None:
            out.append((start, self.t_final))
        return out

    def step_durations(self) -> list[dict[str, float]]:
        """Flight time T_f and stance time T_s of each step (S Fig. 15): step i
        is the i-th stance phase with the flight before it. A run started at an
        apex therefore has a first T_f of half a flight, and a run that ends in
        stance a last T_s cut short."""
        flights = self.phase_intervals("flight")
        stances = self.phase_intervals("stance")
        rows = []
        for i, (s0, s1) in enumerate(stances):
            before = [f for f in flights if abs(f[1] - s0) < 1e-12]
            if not before or s1 <= s0:
                continue
            rows.append(
                {"step": i + 1, "T_f": float(before[0][1] - before[0][0]), "T_s": float(s1 - s0)}
            )
        return rows

    # --- export ---------------------------------------------------------------
    def columns(self) -> dict[str, np.ndarray]:
        cols: dict[str, np.ndarray] = {"t": self.t, "phase": self.mode.astype(np.int64)}
        for i, name in enumerate(self.state_names):
            cols[name] = self.y[:, i]
        for i, name in enumerate(self.discrete_names):
            cols[name] = self.z[:, i]
        cols.update(self.observables)
        return cols

    def to_parquet(self, path: str | Path) -> Path:
        import pyarrow as pa
        import pyarrow.parquet as pq

        path = Path(path)
        table = pa.table({k: np.asarray(v) for k, v in self.columns().items()})
        meta = {b"model": self.model.name.encode(), b"outcome": self.outcome.reason.encode()}
        pq.write_table(table.replace_schema_metadata(meta), path)
        return path

    def to_csv(self, path: str | Path) -> Path:
        path = Path(path)
        cols = self.columns()
        with path.open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(list(cols))
            w.writerows(zip(*(np.asarray(v).tolist() for v in cols.values()), strict=True))
        return path

    def events_to_csv(self, path: str | Path) -> Path:
        path = Path(path)
        names = (*self.state_names, *self.discrete_names)
        with path.open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(
                ["t", "guard", "kind", "phase_before", "phase_after"]
                + [f"{n}_before" for n in names]
                + [f"{n}_after" for n in names]
            )
            for e in self.events:
                before = np.concatenate([e.y_before, e.z_before])
                after = np.concatenate([e.y_after, e.z_after])
                w.writerow(
                    [repr(e.t), e.guard, e.kind, e.phase_before, e.phase_after]
                    + [repr(float(v)) for v in before]
                    + [repr(float(v)) for v in after]
                )
        return path
