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

import numpy as np
from numba import njit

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


def build_section_map(system: HybridSystem, section: str, disable: tuple[str, ...] = ()):
    """A jitted first-return map to the guard ``section``:
    ``f(y0, mode0, p, t_max, rtol, atol) -> (status, return_time, y_before, y_after)``
    with the state just before and just after the section event's reset.

    No samples, no event log: the lean path for fixed-point searches, Jacobians
    and sweeps (one call costs one kernel run)."""
    enabled = np.ones(len(system.guards), dtype=np.bool_)
    for name in disable:
        enabled[system.guard_index(name)] = False
    bindings = {
        "KERNEL": build_kernel(system),
        "STOP": system.guard_index(section),
        "ENABLED": enabled,
        "CAP": 4 * len(system.guards) + 64,  # events before the section comes back
        "N": system.n,
        "N_Z": system.n_discrete,
    }
    return kernel_cache.load(section_template, bindings).section_map
