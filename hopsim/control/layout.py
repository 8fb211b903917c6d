"""A controller's declared layout: what it reads and owns, by name.

A controller does not import its plant's index constants. It declares, by
name, the plant state coordinates it reads, the plant parameters, phases and
guards it uses, and its own continuous states, parameters and discrete states.
:func:`resolve` turns the names into one tuple of integers for a given plant
(the *layout*, passed to the controller's jitted functions as ``at``), and
:attr:`Layout.slots` gives, at import, the position of every name in it, so a
law reads

    y[at[L.state.x_c]]       the plant's x_c
    p[at[L.plant.K_r]]       the plant's parameter K_r
    p[at[L.param.gamma_E]]   the controller's parameter gamma_E
    p[at[L.discrete.T_s]]    the controller's discrete state T_s
    y[at[L.memory.l_int]]    the controller's continuous state l_int
    mode == at[L.phase.stance], k == at[L.guard.liftoff]

with ``L = LAYOUT.slots`` a module-level constant (numba folds it). Positions
follow from the declared names alone, so they cannot drift from them; an
unknown name raises with the known ones when the loop is closed.

Where each kind points (:mod:`.closed_loop`): ``state`` and ``memory`` into the
closed-loop state y (plant state, then the controller's continuous states);
``plant``, ``param`` and ``discrete`` into the closed-loop parameter array p
(plant parameters, the controller's packed array, then its discrete state);
``phase`` and ``guard`` are the plant's phase and guard indices (a
controller's own guards after the plant's); ``tail`` is
the first entry of p after the controller's named parameters (where a
controller packs tables of variable length).
"""

from __future__ import annotations

from collections import namedtuple
from dataclasses import dataclass
from functools import cached_property
from typing import Any

from ..params import ParameterError

KINDS = ("state", "plant", "phase", "guard", "memory", "param", "discrete")


@dataclass(frozen=True)
class Layout:
    """The names a controller reads (``reads``: plant states; ``plant_params``;
    ``phases``; ``guards``) and owns (``memory``: continuous states, integrated
    with the plant; ``params``: constants; ``discrete``: values held between
    events, written by the event update, not integrated)."""

    reads: tuple[str, ...] = ()
    plant_params: tuple[str, ...] = ()
    phases: tuple[str, ...] = ()
    guards: tuple[str, ...] = ()
    memory: tuple[str, ...] = ()
    params: tuple[str, ...] = ()
    discrete: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        for kind, names in zip(KINDS, self._names(), strict=True):
            doubled = sorted({n for n in names if names.count(n) > 1})
            if doubled:
                raise ValueError(f"layout: {kind} name(s) {', '.join(doubled)} declared twice")
            bad = [n for n in names if not n.isidentifier()]
            if bad:
                raise ValueError(f"layout: {kind} names must be identifiers, got {bad}")

    def _names(self) -> tuple[tuple[str, ...], ...]:
        return (self.reads, self.plant_params, self.phases, self.guards, self.memory,
                self.params, self.discrete)  # fmt: skip

    @cached_property
    def slots(self) -> Any:
        """Positions in the layout: ``slots.KIND.NAME`` for every declared
        name (KIND one of :data:`KINDS`), and ``slots.tail``."""
        groups, start = [], 0
        for kind, names in zip(KINDS, self._names(), strict=True):
            groups.append(namedtuple(kind, names)(*range(start, start + len(names))))
            start += len(names)
        return namedtuple("Slots", (*KINDS, "tail"))(*groups, start)


def _offsets(kind: str, wanted: tuple[str, ...], known: tuple[str, ...], owner: str) -> list[int]:
    """Index of each of ``wanted`` in ``known``; an unknown name raises."""
    missing = [n for n in wanted if n not in known]
    if missing:
        raise ParameterError(
            f"{owner}: unknown {kind} {', '.join(missing)}; known: {', '.join(known) or 'none'}"
        )
    return [known.index(n) for n in wanted]


def resolve(
    layout: Layout, plant: Any, n_packed: int, controller: str, own_guards: tuple[str, ...] = ()
) -> tuple[int, ...]:
    """The layout of ``layout`` on ``plant`` (a :class:`~hopsim.models.base.Model`)
    for a controller named ``controller`` whose packed parameter array has
    ``n_packed`` entries and whose own guards (``own_guards``, after the
    plant's) are named: plant slots by name, the controller's own slots after
    the plant's (:mod:`.closed_loop`)."""
    sysm = plant.system
    owner = f"{controller} on {plant.name}"
    n_y, n_p = len(sysm.state_names), len(plant.pack())
    p_names = tuple(getattr(plant, "param_slots", ()))
    at = [
        *_offsets("state coordinate(s)", layout.reads, sysm.state_names, owner),
        *_offsets("plant parameter(s)", layout.plant_params, p_names, owner),
        *_offsets("phase(s)", layout.phases, tuple(ph.name for ph in sysm.phases), owner),
        *_offsets("guard(s)", layout.guards, (*(g.name for g in sysm.guards), *own_guards), owner),
        *(n_y + i for i in range(len(layout.memory))),
        *(n_p + i for i in range(len(layout.params))),
        *(n_p + n_packed + i for i in range(len(layout.discrete))),
        n_p + len(layout.params),
    ]
    return tuple(at)
