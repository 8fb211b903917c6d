"""The compiled hybrid engine, bound to a system: :func:`build_kernel` and
:func:`build_section_map`.

The loops themselves are templates (:mod:`.kernel_template`,
:mod:`.section_template`) rendered per system into content-addressed modules
(:mod:`.kernel_cache`): the system's functions are bound by import, its tables
as constants, so numba compiles each kernel once per machine and every later
process loads it from the cache. Binding, not passing functions per call, keeps
a call at ~1 µs.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..jit import njit
from . import kernel_cache, kernel_template, section_template
from .system import HybridSystem


@njit(cache=True)
def unbounded_step(mode, y, p):  # pragma: no cover - trivial
    """Default step bound: none."""
    return np.inf


@njit(cache=True)
def no_flow(mode, tau, y0, p, out):  # pragma: no cover - never called
    """Placeholder flow of a system without closed-form phases."""
    out[:] = y0


@njit(cache=True)
def no_event_time(k, y0, p):  # pragma: no cover - never called
    """Placeholder event time of a system without closed-form phases."""
    return np.inf


def build_kernel(system: HybridSystem):
    """The jitted simulation loop of ``system`` (:mod:`.kernel_template`'s
    ``kernel``), compiled once per machine."""
    bindings = {
        "VF": system.vector_field,
        "GUARD": system.guard,
        "RESET": system.reset,
        "UPDATE": system.on_event,
        "FLOW": system.flow if system.flow is not None else no_flow,
        "EVENT_TIME": system.event_time if system.event_time is not None else no_event_time,
        "MAX_STEP": system.max_step if system.max_step is not None else unbounded_step,
        **{name.upper(): table for name, table in system.tables().items()},
        "N_GUARDS": len(system.guards),
        "N_Z": system.n_discrete,
    }
    return kernel_cache.load(kernel_template, bindings).kernel


@dataclass(frozen=True, eq=False)  # holds an array: compared by identity
class SectionMap:
    """A first-return map to one guard: ``f(y0, mode0, p, t_max, rtol, atol)
    -> (status, return_time, y_before, y_after)`` with the state just before
    and just after the section event's reset. ``compiled`` is the system's
    map (:func:`section_map_of`), shared by every section and every set of
    disabled guards; ``stop`` and ``enabled`` are what it is called with
    (compiled templates that run it, e.g. a return map, pass them too)."""

    compiled: Callable
    stop: int
    enabled: np.ndarray

    def __call__(self, y0, mode0, p, t_max, rtol, atol):
        return self.compiled(y0, mode0, p, t_max, rtol, atol, self.stop, self.enabled)


def section_map_of(system: HybridSystem):
    """The jitted first-return map of ``system`` (:mod:`.section_template`'s
    ``section_map(y0, mode0, p, t_max, rtol, atol, stop, enabled)``),
    compiled once per machine and system: the section's guard and the
    watched guards are arguments, not constants, so the sections of a
    system and their ``disable`` sets share one compiled map (each variant
    would otherwise compile the whole kernel into its own)."""
    bindings = {
        "KERNEL": build_kernel(system),
        "CAP": 4 * len(system.guards) + 64,  # events before the section comes back
        "N": system.n,
        "N_Z": system.n_discrete,
    }
    return kernel_cache.load(section_template, bindings).section_map


def build_section_map(
    system: HybridSystem, section: str, disable: tuple[str, ...] = ()
) -> SectionMap:
    """The first-return map to the guard ``section`` with the guards
    ``disable`` not watched (:class:`SectionMap`).

    No samples, no event log: the lean path for fixed-point searches, Jacobians
    and sweeps (one call costs one kernel run)."""
    enabled = np.ones(len(system.guards), dtype=np.bool_)
    for name in disable:
        enabled[system.guard_index(name)] = False
    return SectionMap(section_map_of(system), system.guard_index(section), enabled)
