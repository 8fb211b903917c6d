"""Declaring a hybrid system: phases, guards, resets (S eq. (1), P eq. (3.19)).

A model *declares*; the engines in :mod:`hopsim.hybrid.compiled` and
:mod:`hopsim.hybrid.reference` run it. The numerical pieces are numba-jitted
functions with one signature for both engines:

``vector_field(mode, t, y, p, dy)``
    writes dy/dt of the phase ``mode`` into ``dy``.
``guard(k, t, y, p) -> float``
    value of guard ``k``; it *fires* when it crosses zero in its direction.
``reset(k, t, y, p, y_out)``
    jump map of guard ``k``: writes the state after the event into ``y_out``.
``on_event(k, t, y, p)``
    event-based update (controllers write their states in ``y`` and their
    discrete states in ``p``); no-op by default.
``flow(mode, tau, y0, p, out)`` and ``event_time(k, y0, p) -> float``
    optional closed-form flow of a phase and the earliest time its guard ``k``
    fires from ``y0`` (``inf`` if never).

Discrete states
---------------
``discrete_names`` name values held between events (a controller's targets,
coefficients, corrections): the last ``len(discrete_names)`` entries of ``p``.
Only ``on_event`` writes them; they are not integrated, so they are not in
``state_names`` nor in the variational equations, and the engines record them
in every sample and before and after every event.

Trigger rule (half-open)
------------------------
Guard ``k`` with direction ``d`` fires on an integration interval (t_a, t_b] when
``d * g(t_a) < 0`` and ``d * g(t_b) >= 0``; the event time is the root of ``g`` on
the interpolant, reported at the end of the final bracket that lies on the
post-trigger side. Hence a guard that is exactly zero (or already past) at the
start of a phase is not armed, and a guard never fires again right after its own
event: an apex start with ż = 0 does not produce an apex event at t = 0, and the
lift-off guard r − r0 = 0 right after touchdown does not fire. The guard that
produced the event a phase starts from is disarmed at that start, whatever its
round-off sign; in a closed-form phase it stays disarmed for the whole phase
(no guard of the SLIP family can fire twice in one flight). A terminal guard
(``target`` None: a fall, a contact loss) that is on zero at the start of a
numerically integrated phase (within ``START_TOLERANCE``) and past zero at the
end of the phase's first step is violated from the start: the run ends there,
at the phase start (a touchdown after which the leg would at once pull on the
ground ends as contact lost at the touchdown). When several guards
fire in one interval the earliest root wins; roots within ``TIE_TIME`` go to the
guard declared first.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from ..jit import njit
from ..params import ParameterError
from .outcomes import REMEDY, Status

TIE_TIME = 1e-12  # s: roots closer than this count as simultaneous
# guard units (m, rad, N, N s): "strictly past the guard" at a phase start. Far
# above rounding: a ground force m (ÿ + g) that is zero in exact arithmetic (a
# SLIP-like leg at rest length at its touchdown) comes out as ±1e-12 N, and
# the compiled and reference paths round it differently; far below anything
# physical
START_TOLERANCE = 1e-9


@njit(cache=True)
def no_update(k, t, y, p):  # pragma: no cover - trivial
    """Default event-based parameter update: parameters stay as they are."""
    return None


@dataclass(frozen=True)
class Phase:
    """A mode of the hybrid system.

    ``closed_form``: the system provides ``flow`` and ``event_time`` for this phase
    (ballistic flight), so the compiled engine jumps straight to the event.
    ``max_duration``: a phase lasting longer ends the run with ``overrun``.
    """

    name: str
    closed_form: bool = False
    max_duration: float = np.inf
    overrun: Status = Status.NO_TOUCHDOWN


@dataclass(frozen=True)
class Guard:
    """An event: where it is watched, how it fires, and what follows.

    ``target`` is the phase entered after the reset; ``None`` makes the guard
    terminal and the run ends with ``outcome`` (e.g. ``Status.FELL``).
    ``start_violation``: if the guard is already strictly past zero when its phase
    starts (e.g. the foot below the ground at the start of flight), the run ends
    with this status instead of running on. ``remedy``: what to try when this
    guard ends a run (default: the remedy of its status), so a model declares
    the outcome of each of its endings with the guard itself. ``uses_input``:
    whether the value depends on the inputs u (a ground force does, a height
    does not); a closed loop evaluates its law for the guards that do alone.
    """

    name: str
    phase: str
    direction: int
    target: str | None
    kind: str = ""
    outcome: Status = Status.COMPLETED
    start_violation: Status | None = None
    description: str = ""
    remedy: str = ""
    uses_input: bool = True

    @classmethod
    def fall(
        cls,
        name: str,
        phase: str,
        direction: int,
        description: str,
        at_start: bool = False,
        remedy: str = "",
    ) -> Guard:
        """A terminal guard that ends the run as fallen; ``at_start``: also when
        it is already past zero as its phase starts."""
        return cls(name, phase, direction, None, kind="fall", outcome=Status.FELL,
                   start_violation=Status.FELL if at_start else None,
                   description=description, remedy=remedy)  # fmt: skip

    @classmethod
    def contact_lost(cls, phase: str = "stance") -> Guard:
        """The terminal guard on the normal ground force: below 0 the leg would
        pull on the ground (the run ends as contact lost; scenarios may disable
        it), whether it crosses 0 in stance or is already below 0 as the
        stance starts (the leg pulling from the touchdown on)."""
        return cls("contact_lost", phase, -1, None, kind="contact_lost",
                   outcome=Status.CONTACT_LOST, start_violation=Status.CONTACT_LOST,
                   description="normal ground force below 0")  # fmt: skip

    @classmethod
    def friction_cone(cls, phase: str = "stance", at_start: bool = False) -> Guard:
        """The terminal guard on the friction cone, μ F_N − |F_T|: below 0 the
        toe would slip (the run ends as slipped; scenarios may disable it);
        ``at_start``: also when the stance starts outside the cone (a model
        whose torques act from the touchdown on, with F^N > 0 there). Without
        it a stance that starts outside is watched from its first step inside:
        the ASLIP's starts with F = 0 at l = l_nat, where any hip torque is
        outside the cone for an instant."""
        return cls("friction_cone", phase, -1, None, kind="friction_cone",
                   outcome=Status.SLIPPED,
                   start_violation=Status.SLIPPED if at_start else None,
                   description="ground force outside the friction cone")  # fmt: skip

    def __post_init__(self) -> None:
        if self.direction not in (-1, 1):
            raise ValueError(f"guard {self.name!r}: direction must be +1 or -1")
        if not self.kind:
            object.__setattr__(self, "kind", self.name)

    def remedy_for(self, status: Status) -> str:
        """What to try when this guard ended a run with ``status``: its own
        remedy for its outcomes, else the status's."""
        if self.remedy and status in (self.outcome, self.start_violation):
            return self.remedy
        return REMEDY[status]


def indices(declared: Sequence[Phase] | Sequence[Guard], *names: str) -> tuple[int, ...]:
    """The positions of ``names`` in a model's declared phases or guards, by
    name: index constants written as ``TOUCHDOWN, APEX = indices(GUARDS,
    "touchdown", "apex")`` follow the declaration and cannot drift from its
    order. An undeclared name raises and lists the declared ones."""
    position = {d.name: i for i, d in enumerate(declared)}
    missing = [n for n in names if n not in position]
    if missing:
        raise ValueError(f"not declared: {', '.join(missing)}; declared: {', '.join(position)}")
    return tuple(position[n] for n in names)


@dataclass(frozen=True)
class HybridSystem:
    """Everything an engine needs to run a model (with its controller)."""

    name: str
    state_names: tuple[str, ...]
    phases: tuple[Phase, ...]
    guards: tuple[Guard, ...]
    vector_field: Callable
    guard: Callable
    reset: Callable
    on_event: Callable = no_update
    flow: Callable | None = None
    event_time: Callable | None = None
    max_step: Callable | None = None
    discrete_names: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        names = [ph.name for ph in self.phases]
        for g in self.guards:
            if g.phase not in names:
                raise ValueError(f"guard {g.name!r} watches unknown phase {g.phase!r}")
            if g.target is not None and g.target not in names:
                raise ValueError(f"guard {g.name!r} targets unknown phase {g.target!r}")
        if any(ph.closed_form for ph in self.phases) and (
            self.flow is None or self.event_time is None
        ):
            raise ValueError("closed-form phases need both flow and event_time")

    @property
    def n(self) -> int:
        return len(self.state_names)

    @property
    def n_discrete(self) -> int:
        return len(self.discrete_names)

    def phase_index(self, name: str) -> int:
        for i, ph in enumerate(self.phases):
            if ph.name == name:
                return i
        known = ", ".join(ph.name for ph in self.phases)
        raise ParameterError(f"unknown phase {name!r}; known phases: {known}")

    def guard_index(self, name: str) -> int:
        for i, g in enumerate(self.guards):
            if g.name == name:
                return i
        known = ", ".join(g.name for g in self.guards)
        raise ParameterError(f"unknown guard {name!r}; known guards: {known}")

    def guards_of(self, mode: int) -> list[int]:
        name = self.phases[mode].name
        return [k for k, g in enumerate(self.guards) if g.phase == name]

    def tables(self) -> dict[str, np.ndarray]:
        """Flat arrays describing phases and guards, for compiled code."""
        ph = {p.name: i for i, p in enumerate(self.phases)}
        return {
            "g_phase": np.array([ph[g.phase] for g in self.guards], dtype=np.int64),
            "g_dir": np.array([float(g.direction) for g in self.guards]),
            "g_target": np.array(
                [-1 if g.target is None else ph[g.target] for g in self.guards],
                dtype=np.int64,
            ),
            "g_outcome": np.array([int(g.outcome) for g in self.guards], dtype=np.int64),
            "g_violation": np.array(
                [-1 if g.start_violation is None else int(g.start_violation) for g in self.guards],
                dtype=np.int64,
            ),
            "ph_closed": np.array([p.closed_form for p in self.phases], dtype=np.bool_),
            "ph_max_duration": np.array([p.max_duration for p in self.phases]),
            "ph_overrun": np.array([int(p.overrun) for p in self.phases], dtype=np.int64),
        }
