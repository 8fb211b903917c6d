"""Exact Jacobians of return maps: variational equations and saltation matrices.

The finite-difference Jacobian of :mod:`hopsim.analysis.stability` (S §2.3,
eq. (4)) is accurate to about rtol^(2/3). Here the same ∂P/∂x comes from the
linearised flow instead. Along one stride the sensitivity Φ = ∂y(t)/∂y0 obeys,
inside a phase with vector field f,

    Φ' = (∂f/∂y) Φ,   Φ(t_start) = I                      (variational equation)

and jumps at an event of guard g with reset y⁺ = R(y⁻) by the saltation matrix
(Aizerman & Gantmacher 1958; Leine & Nijmeijer, *Dynamics and Bifurcations of
Non-Smooth Mechanical Systems*, 2004, §7.1)

    S = ∂R/∂y + (f⁺ − ∂R/∂y f⁻) ∂g/∂y / (∂g/∂y f⁻),

with f⁻ = f(y⁻) before and f⁺ = f(R(y⁻)) after the event: the first term moves
the state, the second accounts for the event coming earlier or later. At the
section event that ends the stride the return time is free, so the variation is
projected onto the section along the flow,

    Φ ← (I − f⁻ ∂g/∂y / (∂g/∂y f⁻)) Φ,

and then taken through the reset if the section holds the state after it
(``Section.after``, e.g. TD⁺). With the lift L = ∂y0/∂x of the reduced point
(including the section's ``complete`` function) and the reduction E (the rows of
the reduced coordinates),

    ∂P/∂x = E Φ L.

The model supplies ∂f/∂y, ∂g/∂y and ∂R/∂y as a :class:`Derivatives` object
(and, for closed-form phases, the exact ∂flow/∂y0), declared as the model's
``derivatives`` attribute. Guards and vector fields must be autonomous
(∂g/∂t = 0, as for every model so far) and parameters must not change at
events (no event-based controller updates).

The event sequence, times and states come from :func:`hopsim.simulate` at the
map's tolerances; Φ is then integrated phase by phase between the logged events
with scipy's DOP853 on the augmented system (y, Φ). Speed is secondary.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from scipy.integrate import solve_ivp

from ..hybrid.derivatives import Derivatives
from ..hybrid.outcomes import Status
from ..hybrid.simulate import simulate
from ..params import ParameterError
from .return_map import ReturnMap

if TYPE_CHECKING:
    from ..hybrid.system import HybridSystem
    from ..models.base import Model


def derivatives_of(model: Model) -> Derivatives:
    """The :class:`~hopsim.hybrid.derivatives.Derivatives` the model declares."""
    der = getattr(model, "derivatives", None)
    if isinstance(der, Derivatives):
        return der
    raise ParameterError(
        f"{model.name} declares no exact derivatives; use hopsim.analysis.jacobian "
        "(central differences) instead"
    )


# --------------------------------------------------------------------------- pieces


def _field(system: HybridSystem, mode: int, t: float, y: np.ndarray, p: np.ndarray):
    dy = np.empty(len(y))
    system.vector_field(int(mode), float(t), y, p, dy)
    return dy


def saltation_matrix(
    system: HybridSystem,
    der: Derivatives,
    k: int,
    t: float,
    y_minus: np.ndarray,
    y_plus: np.ndarray,
    p: np.ndarray,
) -> np.ndarray:
    """S = ∂R/∂y + (f⁺ − ∂R/∂y f⁻) ∂g/∂y / (∂g/∂y f⁻) of an event of guard ``k``
    with the states ``y_minus`` before and ``y_plus`` after its reset. A terminal
    guard has no phase after it: f⁺ = 0."""
    guard = system.guards[k]
    mode_minus = system.phase_index(guard.phase)
    f_minus = _field(system, mode_minus, t, y_minus, p)
    if guard.target is None:
        f_plus = np.zeros(len(y_plus))
    else:
        f_plus = _field(system, system.phase_index(guard.target), t, y_plus, p)
    dR = np.asarray(der.dRdy(k, t, y_minus, p), dtype=float)
    dg = np.asarray(der.dgdy(k, t, y_minus, p), dtype=float)
    rate = float(dg @ f_minus)  # dg/dt along the flow; 0 means grazing
    return dR + np.outer(f_plus - dR @ f_minus, dg) / rate


def section_projection(
    system: HybridSystem, der: Derivatives, k: int, t: float, y_minus: np.ndarray, p: np.ndarray
) -> np.ndarray:
    """I − f⁻ ∂g/∂y / (∂g/∂y f⁻): a variation carried to the guard ``k`` along
    the flow (the return time is free), before that event's reset."""
    mode_minus = system.phase_index(system.guards[k].phase)
    f_minus = _field(system, mode_minus, t, y_minus, p)
    dg = np.asarray(der.dgdy(k, t, y_minus, p), dtype=float)
    return np.eye(len(y_minus)) - np.outer(f_minus, dg) / float(dg @ f_minus)


def phase_sensitivity(
    system: HybridSystem,
    der: Derivatives,
    mode: int,
    t0: float,
    t1: float,
    y0: np.ndarray,
    p: np.ndarray,
    rtol: float,
    atol: float,
) -> tuple[np.ndarray, np.ndarray]:
    """(Φ, y(t1)) of phase ``mode`` from (t0, y0) to t1: the exact flow Jacobian
    of a closed-form phase, else y' = f, Φ' = (∂f/∂y) Φ by DOP853."""
    n = len(y0)
    if system.phases[mode].closed_form and der.dflow is not None:
        y1 = np.empty(n)
        system.flow(int(mode), float(t1 - t0), y0, p, y1)
        return np.asarray(der.dflow(int(mode), float(t1 - t0), y0, p), dtype=float), y1

    def rhs(t, z):
        y = z[:n]
        A = np.asarray(der.dfdy(int(mode), float(t), y, p), dtype=float)
        return np.concatenate([_field(system, mode, t, y, p), (A @ z[n:].reshape(n, n)).ravel()])

    z0 = np.concatenate([y0, np.eye(n).ravel()])
    if t1 == t0:
        return np.eye(n), y0.copy()
    sol = solve_ivp(rhs, (t0, t1), z0, method="DOP853", rtol=rtol, atol=atol)
    if not sol.success:  # pragma: no cover - smooth phases of finite length
        raise RuntimeError(f"variational equations in phase {mode}: {sol.message}")
    z1 = sol.y[:, -1]
    return z1[n:].reshape(n, n), z1[:n]


def lift_jacobian(rmap: ReturnMap, x: np.ndarray, h_rel: float = 1e-3) -> np.ndarray:
    """L = ∂y0/∂x of the section's lift (n × d): unit columns for the reduced
    coordinates, plus, when the section has a ``complete`` function, its
    derivatives by a fourth-order central difference (error ~ h⁴, roundoff
    ~ ε/h: about 1e-12 for the smooth kinematics of the sections so far)."""
    x = np.asarray(x, dtype=float)
    names = rmap.model.state_names
    d = len(x)
    L = np.zeros((len(names), d))
    if rmap.section.complete is None:
        for j, c in enumerate(rmap.coords):
            L[names.index(c), j] = 1.0
        return L
    for j in range(d):
        h = h_rel * max(1.0, abs(x[j]))
        e = np.zeros(d)
        e[j] = h
        lift = rmap.lift
        L[:, j] = (8.0 * (lift(x + e) - lift(x - e)) - (lift(x + 2 * e) - lift(x - 2 * e))) / (
            12.0 * h
        )
    return L


# --------------------------------------------------------------------------- result


@dataclass(frozen=True)
class Sensitivity:
    """The linearised stride from a reduced point ``x``.

    ``jacobian``: ∂P/∂x (NaN if the stride does not return); ``phi``: the full
    state sensitivity from the lifted start to the section state (projected, and
    after the reset if the section is after it); ``lift``: ∂y0/∂x; ``events``:
    the guards passed, in order; ``T``: return time; ``y``: the section state
    reached; ``status`` and ``reason``: how the stride ended.
    """

    x: np.ndarray
    jacobian: np.ndarray
    phi: np.ndarray
    lift: np.ndarray
    T: float
    y: np.ndarray
    status: Status
    reason: str = ""
    events: tuple[str, ...] = ()
    saltations: tuple[np.ndarray, ...] = field(default=(), repr=False)

    @property
    def ok(self) -> bool:
        return self.status == Status.COMPLETED


def stride_sensitivity(rmap: ReturnMap, x: np.ndarray) -> Sensitivity:
    """Variational equations along one stride of ``rmap`` from ``x`` (module
    docstring); the stride's event log comes from :func:`hopsim.simulate`."""
    x = np.asarray(x, dtype=float)
    model, section = rmap.model, rmap.section
    system = model.system
    der = derivatives_of(model)
    n, d = system.n, len(x)
    nan = np.full((d, d), np.nan)
    y0 = rmap.lift(x)
    L = lift_jacobian(rmap, x)
    disable = tuple(
        g.name for g in system.guards if g.target == g.phase and g.name != section.guard
    )
    try:
        tr = simulate(model, y0, phase=section.phase, t_end=rmap.t_max, stop_at=section.guard,
                      disable=disable, rtol=rmap.rtol, atol=rmap.atol, dt_sample=0.0)  # fmt: skip
    except ParameterError as err:  # the lifted point is no admissible start
        return Sensitivity(x, nan, np.full((n, n), np.nan), L, np.nan, y0, Status.FELL, str(err))
    k_section = system.guard_index(section.guard)
    last = tr.events[-1] if tr.events else None
    if tr.outcome.status != Status.COMPLETED or last is None or last.guard != section.guard:
        y_end = last.y_after if last is not None else y0
        return Sensitivity(x, nan, np.full((n, n), np.nan), L, tr.t_final, y_end,
                           tr.outcome.status, tr.outcome.reason,
                           tuple(e.guard for e in tr.events))  # fmt: skip
    p = rmap.p.copy()
    Phi = np.eye(n)
    mode, t, y = rmap.mode0, 0.0, y0
    saltations = []
    for i, ev in enumerate(tr.events):
        k = system.guard_index(ev.guard)
        Phi_phase, _ = phase_sensitivity(system, der, mode, t, ev.t, y, p, rmap.rtol, rmap.atol)
        Phi = Phi_phase @ Phi
        if i < len(tr.events) - 1:
            S = saltation_matrix(system, der, k, ev.t, ev.y_before, ev.y_after, p)
        else:  # the section: free return time, then the reset if the section is after it
            S = section_projection(system, der, k_section, ev.t, ev.y_before, p)
            if section.after:
                S = np.asarray(der.dRdy(k_section, ev.t, ev.y_before, p), dtype=float) @ S
        saltations.append(S)
        Phi = S @ Phi
        mode = system.phase_index(ev.phase_after)
        t, y = ev.t, ev.y_after
    rows = [model.state_names.index(c) for c in section.coords]
    J = (Phi @ L)[rows]
    y_sec = last.y_after if section.after else last.y_before
    return Sensitivity(x, J, Phi, L, last.t, y_sec, Status.COMPLETED, tr.outcome.reason,
                       tuple(e.guard for e in tr.events), tuple(saltations))  # fmt: skip


def exact_jacobian(rmap: ReturnMap, x: np.ndarray) -> np.ndarray:
    """∂P/∂x of the return map ``rmap`` at the reduced point ``x`` from the
    variational equations with saltation matrices at every event (module
    docstring). NaN where the stride does not return, like
    :func:`hopsim.analysis.stability.jacobian`."""
    return stride_sensitivity(rmap, x).jacobian
