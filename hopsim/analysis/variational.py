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
events (no event-based controller updates: a closed loop's ∂P/∂x is
``A − B K`` of :mod:`.event_lqr` where its update is a gain on the point).

**Event inputs** β of the map (P(x, β), :class:`ReturnMap` ``inputs``): a
parameter input is appended to the state as a constant, y_a = (y, β) with
β' = 0 and β⁺ = β, so the same equations give ∂P/∂β from the model's
∂f/∂p, ∂g/∂p, ∂R/∂p (``Derivatives.params``); an input that sets a state
coordinate (or a coordinate the section ties to a parameter) enters through
the lift, L = ∂y0/∂(x, β).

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
from .return_map import ReturnMap, parameter_index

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


def lift_jacobian(
    rmap: ReturnMap, x: np.ndarray, beta: np.ndarray | None = None, h_rel: float = 1e-3
) -> np.ndarray:
    """L = ∂y0/∂(x, β) of the section's lift (n × (d + number of inputs)):
    unit columns for the reduced coordinates and for the coordinates an
    input sets (itself, or tied to its parameter), plus, when the section
    has a ``complete`` function, its derivatives by a fourth-order central
    difference (error ~ h⁴, roundoff ~ ε/h: about 1e-12 for the smooth
    kinematics of the sections so far)."""
    x = np.asarray(x, dtype=float)
    beta = rmap.input_values() if beta is None else np.asarray(beta, dtype=float)
    names, sec = rmap.model.state_names, rmap.section
    d, m = len(x), len(beta)
    L = np.zeros((len(names), d + m))
    if sec.complete is None:
        for j, c in enumerate(rmap.coords):
            L[names.index(c), j] = 1.0
        for j, name in enumerate(rmap.inputs):
            for c in (name, *(c for c, v in sec.tied.items() if v == name)):
                if c in names:
                    L[names.index(c), d + j] = 1.0
        return L
    v = np.concatenate([x, beta])
    for j in range(d + m):
        h = h_rel * max(1.0, abs(v[j]))
        e = np.zeros(d + m)
        e[j] = h

        def lift(w: np.ndarray) -> np.ndarray:
            return rmap.lift(w[:d], w[d:])

        L[:, j] = (8.0 * (lift(v + e) - lift(v - e)) - (lift(v + 2 * e) - lift(v - 2 * e))) / (
            12.0 * h
        )
    return L


class _WithInputs:
    """The system and its derivatives on y_a = (y, β): the parameter inputs
    (slots ``slots``, derivative columns ``cols`` of ``Derivatives.params``)
    appended to the state as constants (β' = 0, β⁺ = β). The parameter array
    passed in already holds β."""

    def __init__(self, system: HybridSystem, der: Derivatives, cols: list[int]) -> None:
        self.base, self.der, self.cols = system, der, cols
        self.guards, self.phases, self.phase_index = (
            system.guards,
            system.phases,
            system.phase_index,
        )
        self.n, self.m = system.n, len(cols)

    def _grow(self, top: np.ndarray, right: np.ndarray) -> np.ndarray:
        """[[top, right], [0, I]] (∂ of a map that keeps β)."""
        n, m = self.n, self.m
        out = np.zeros((n + m, n + m))
        out[:n, :n], out[:n, n:], out[n:, n:] = top, right[:, self.cols], np.eye(m)
        return out

    def vector_field(self, mode, t, y, p, dy):
        self.base.vector_field(mode, t, y[: self.n], p, dy[: self.n])
        dy[self.n :] = 0.0

    def flow(self, mode, tau, y0, p, out):
        self.base.flow(mode, tau, y0[: self.n], p, out[: self.n])
        out[self.n :] = y0[self.n :]

    def dfdy(self, mode, t, y, p):
        A = self._grow(
            self.der.dfdy(mode, t, y[: self.n], p), self.der.dfdp(mode, t, y[: self.n], p)
        )
        A[self.n :, self.n :] = 0.0  # β' = 0
        return A

    def dgdy(self, k, t, y, p):
        g = np.asarray(self.der.dgdp(k, t, y[: self.n], p), dtype=float)[self.cols]
        return np.concatenate([self.der.dgdy(k, t, y[: self.n], p), g])

    def dRdy(self, k, t, y, p):
        return self._grow(self.der.dRdy(k, t, y[: self.n], p), self.der.dRdp(k, t, y[: self.n], p))

    def dflow(self, mode, tau, y0, p):
        return self._grow(
            self.der.dflow(mode, tau, y0[: self.n], p), self.der.dflowdp(mode, tau, y0[: self.n], p)
        )

    @property
    def derivatives(self) -> Derivatives:
        return Derivatives(self.dfdy, self.dgdy, self.dRdy, self.dflow if self.der.dflow else None)


def _parameter_inputs(rmap: ReturnMap, der: Derivatives) -> tuple[list[int], list[int], list[int]]:
    """(positions among the inputs, parameter slots, derivative columns) of
    the inputs that set parameters; an input without exact derivatives raises."""

    where, slots, cols = [], [], []
    for j, name in enumerate(rmap.inputs):
        if name in rmap.model.state_names:
            continue
        if name not in der.params or der.dfdp is None or der.dgdp is None or der.dRdp is None:
            raise ParameterError(
                f"{rmap.model.name} declares no exact derivatives in {name!r} "
                f"(known: {', '.join(der.params) or 'none'}); use central differences"
            )
        where.append(j)
        slots.append(parameter_index(rmap.model, name))
        cols.append(der.params.index(name))
    return where, slots, cols


# --------------------------------------------------------------------------- result


@dataclass(frozen=True)
class Sensitivity:
    """The linearised stride from a reduced point ``x``.

    ``jacobian``: ∂P/∂x (NaN if the stride does not return); ``input_jacobian``:
    ∂P/∂β in the map's event inputs (d × number of inputs); ``phi``: the full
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
    input_jacobian: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))

    @property
    def ok(self) -> bool:
        return self.status == Status.COMPLETED


def stride_sensitivity(
    rmap: ReturnMap, x: np.ndarray, beta: np.ndarray | None = None
) -> Sensitivity:
    """Variational equations along one stride of ``rmap`` from ``x`` with the
    event inputs ``beta`` (default: the map's own values; module docstring);
    the stride's event log comes from :func:`hopsim.simulate`."""
    x = np.asarray(x, dtype=float)
    model, section = rmap.model, rmap.section
    if rmap.event_update:
        raise ParameterError(
            f"{model.name} updates a controller at events; exact Jacobians hold for a fixed "
            "parameter array (for an event-based gain use hopsim.analysis.event_lqr)"
        )
    system = model.system
    der = derivatives_of(model)
    beta = rmap.input_values() if beta is None else np.asarray(beta, dtype=float)
    where, slots, cols = _parameter_inputs(rmap, der)
    n, d, m = system.n, len(x), len(beta)
    nan = np.full((d, d), np.nan)
    nan_b = np.full((d, m), np.nan)
    y0 = rmap.lift(x, beta)
    L = lift_jacobian(rmap, x, beta)
    changes = {rmap.inputs[j]: float(beta[j]) for j in where}
    run_model = type(model)(model.params.replace(**changes)) if changes else model
    try:
        tr = simulate(run_model, y0, phase=section.phase, t_end=rmap.t_max,
                      stop_at=section.guard, disable=rmap.disable, rtol=rmap.rtol, atol=rmap.atol,
                      dt_sample=0.0)  # fmt: skip
    except ParameterError as err:  # the lifted point is no admissible start
        return Sensitivity(x, nan, np.full((n, n), np.nan), L, np.nan, y0, Status.FELL, str(err),
                           input_jacobian=nan_b)  # fmt: skip
    k_section = system.guard_index(section.guard)
    last = tr.events[-1] if tr.events else None
    if tr.outcome.status != Status.COMPLETED or last is None or last.guard != section.guard:
        y_end = last.y_after if last is not None else y0
        return Sensitivity(x, nan, np.full((n, n), np.nan), L, tr.t_final, y_end,
                           tr.outcome.status, tr.outcome.reason,
                           tuple(e.guard for e in tr.events), input_jacobian=nan_b)  # fmt: skip
    p = rmap.p.copy()
    p[slots] = beta[where]
    if slots:  # β appended to the state as constants
        aug = _WithInputs(system, der, cols)
        sys_a, der_a = aug, aug.derivatives
        L_a = np.zeros((n + len(slots), d + m))
        L_a[:n] = L
        for i, j in enumerate(where):
            L_a[n + i, d + j] = 1.0

        def grow(v: np.ndarray) -> np.ndarray:
            return np.concatenate([v, beta[where]])
    else:
        sys_a, der_a, L_a = system, der, L

        def grow(v: np.ndarray) -> np.ndarray:
            return v

    n_a = n + len(slots)
    Phi = np.eye(n_a)
    mode, t, y = rmap.mode0, 0.0, grow(y0)
    saltations = []
    for i, ev in enumerate(tr.events):
        k = system.guard_index(ev.guard)
        Phi_phase, _ = phase_sensitivity(sys_a, der_a, mode, t, ev.t, y, p, rmap.rtol, rmap.atol)
        Phi = Phi_phase @ Phi
        yb, ya = grow(ev.y_before), grow(ev.y_after)
        if i < len(tr.events) - 1:
            S = saltation_matrix(sys_a, der_a, k, ev.t, yb, ya, p)
        else:  # the section: free return time, then the reset if the section is after it
            S = section_projection(sys_a, der_a, k_section, ev.t, yb, p)
            if section.after:
                S = np.asarray(der_a.dRdy(k_section, ev.t, yb, p), dtype=float) @ S
        saltations.append(S)
        Phi = S @ Phi
        mode = system.phase_index(ev.phase_after)
        t, y = ev.t, ya
    rows = [model.state_names.index(c) for c in section.coords]
    J = (Phi @ L_a)[rows]
    y_sec = last.y_after if section.after else last.y_before
    return Sensitivity(x, J[:, :d], Phi[:n, :n], L, last.t, y_sec, Status.COMPLETED,
                       tr.outcome.reason, tuple(e.guard for e in tr.events), tuple(saltations),
                       J[:, d:])  # fmt: skip


def exact_jacobian(rmap: ReturnMap, x: np.ndarray) -> np.ndarray:
    """∂P/∂x of the return map ``rmap`` at the reduced point ``x`` from the
    variational equations with saltation matrices at every event (module
    docstring). NaN where the stride does not return, like
    :func:`hopsim.analysis.stability.jacobian`."""
    return stride_sensitivity(rmap, x).jacobian


def exact_input_jacobian(
    rmap: ReturnMap, x: np.ndarray, beta: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """(∂P/∂x, ∂P/∂β) of ``rmap`` at ``(x, beta)`` from the variational
    equations (module docstring); NaN where the stride does not return."""
    sens = stride_sensitivity(rmap, x, beta)
    return sens.jacobian, sens.input_jacobian
