"""The raw record of a run, as both engines produce it."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .outcomes import Status


@dataclass(frozen=True)
class RunOptions:
    """When a run stops and how it integrates, as both engines take it
    (see :func:`hopsim.hybrid.simulate.simulate` for the meaning of each)."""

    t0: float
    t_end: float
    max_events: int
    stop_guard: int
    stop_count: int
    enabled: np.ndarray
    rtol: float
    atol: float
    max_steps: int
    dt_sample: float
    chatter_n: int
    chatter_window: float


@dataclass
class RawRun:
    """Samples, event log and end state of one run, before it becomes a
    :class:`~.trajectory.Trajectory`; ``z`` is the run's discrete state (a
    view of the tail of its parameter array, :mod:`.system`), recorded with
    every sample and event."""

    sampling: bool
    z: np.ndarray = field(default_factory=lambda: np.zeros(0))
    s_t: list[float] = field(default_factory=list)
    s_y: list[np.ndarray] = field(default_factory=list)
    s_mode: list[int] = field(default_factory=list)
    s_z: list[np.ndarray] = field(default_factory=list)
    e_t: list[float] = field(default_factory=list)
    e_k: list[int] = field(default_factory=list)
    e_yb: list[np.ndarray] = field(default_factory=list)
    e_ya: list[np.ndarray] = field(default_factory=list)
    e_zb: list[np.ndarray] = field(default_factory=list)
    e_za: list[np.ndarray] = field(default_factory=list)
    status: Status = Status.COMPLETED
    k_end: int = -1
    t: float = 0.0
    y: np.ndarray = field(default_factory=lambda: np.zeros(0))
    mode: int = 0

    @classmethod
    def start(cls, t0: float, y0: np.ndarray, mode0: int, sampling: bool, z: np.ndarray) -> RawRun:
        run = cls(sampling=sampling, z=z)
        run.sample(t0, y0, mode0)
        return run

    def sample(self, t: float, y: np.ndarray, mode: int, z: np.ndarray | None = None) -> None:
        """A sample at ``t``; ``z``: its discrete state (the current one if None)."""
        if self.sampling:
            self.s_t.append(float(t))
            self.s_y.append(np.array(y, dtype=float))
            self.s_mode.append(int(mode))
            self.s_z.append(np.array(self.z if z is None else z, dtype=float))

    def event(
        self,
        t: float,
        k: int,
        yb: np.ndarray,
        ya: np.ndarray,
        mode_b: int,
        mode_a: int,
        zb: np.ndarray,
    ) -> None:
        """Event ``k`` at ``t`` from (``yb``, ``zb``) in ``mode_b`` to
        (``ya``, the current discrete state) in ``mode_a``."""
        za = self.z.copy()
        self.e_t.append(float(t))
        self.e_k.append(int(k))
        self.e_yb.append(np.array(yb, dtype=float))
        self.e_ya.append(np.array(ya, dtype=float))
        self.e_zb.append(np.array(zb, dtype=float))
        self.e_za.append(za)
        self.sample(t, yb, mode_b, zb)
        if mode_a != mode_b or not (np.array_equal(ya, yb) and np.array_equal(za, zb)):
            self.sample(t, ya, mode_a)

    def finish(self, status: Status, k_end: int, t: float, y: np.ndarray, mode: int) -> RawRun:
        self.status, self.k_end, self.t, self.mode = Status(status), k_end, float(t), mode
        self.y = np.array(y, dtype=float)
        if self.sampling and (not self.s_t or self.s_t[-1] < t):
            self.sample(t, y, mode)
        return self
