"""Nominal orbits by optimisation, Poulakakis (2009) §4.6.1, eq. (4.77)–(4.78).

A periodic orbit of a model (a closed loop, usually) is found by *shooting*:
the decision variables are model parameters and the reduced start
coordinates x on a Poincaré section, both by name; one stride from x is
simulated with the compiled engine and the problem is

    minimise  J(stride) [+ σ² for a peak term]
    subject to  P(x) − x = 0            (periodicity, (4.78))
                c_eq(stride) = 0, c_in(stride) ≥ 0   (e.g. speed, F^N ≥ 0)

solved with ``scipy.optimize`` (SLSQP or trust-constr, :func:`optimise`).

**The stride.** From x the model's own section lifts the point (with its
``complete`` function, evaluated with the parameters being tried), the
section event's controller update is applied as in
:class:`~hopsim.analysis.return_map.ReturnMap`, and the run goes to the next
section event: its state there, reduced, is P(x). The phase ``phase``
(stance) is then run again from its start with the sample grid at
``n_samples`` fixed *fractions* of its duration T_s (the last sample is the
state at its end event), so that every sampled quantity is a smooth function
of the decision variables and the number of constraints never changes.

**The max in (4.77)** (max_t [u1ᵃ(t)]², non-smooth) is handled by an
epigraph variable σ: the cost gets σ² and the inequality constraints
σ − q(t_i) ≥ 0 and σ + q(t_i) ≥ 0 at every sample t_i, so that at a solution
σ = max_i |q(t_i)| and σ² = max_i q(t_i)². Every function the optimiser sees
is then smooth; a p-norm or a log-sum-exp would also be smooth but biased
(it equals the max only as p → ∞, where it is as ill-conditioned as the max),
and the epigraph is exact on the samples.

**Gradients** are central finite differences on the simulated stride
(2 runs per decision variable; a run of a stride is some 0.2 ms compiled).
Exact sensitivities (:mod:`.variational`) exist only for models that declare
derivatives and have no event-based controller updates, which excludes the
SLIP-embedding closed loop (its lift-off update sets the leg); and a
:class:`ReturnMap` with the parameters as event inputs would lift the point
with the *base* model's ``complete`` function (the ES-SLIP's touchdown
angle is computed from its own ψ̄), so each finite-difference point is a
model built for its parameters and simulated (from the lifted point
without the model's start checks, as a return map does: a perturbed lift-off
point may have its toe a hair below the ground). The optimised orbit is then
checked on the model's :class:`ReturnMap` (a fixed point to 1e-9, its
multipliers; :func:`hopsim.studies.nominal_orbits.polish` solves the
periodicity again by Levenberg–Marquardt).

**Strides that do not return** (a fall, a slip) during a line search get a
cost and constraint values far from any solution, so that the solver steps
back; a finite difference next to one is taken one-sided.

**Solvers.** SLSQP and trust-constr are measured on the SLIP-embedding
problem by bench/bench_orbit_optimisation.py: the same optimum, SLSQP some
20 times faster (trust-constr's cost is its own linear algebra with a BFGS
Hessian per constraint block, not strides), so SLSQP is the default. CasADi
with IPOPT is not used: it needs the stride as a CasADi expression graph
(or a callback with finite differences, which is what SLSQP already gets),
and the problem has 13 variables, where an interior-point method's
advantage for large sparse problems does not show.

Decision variables are scaled: the optimiser moves w with value = start +
scale · w, so that a unit step means as much for a spring constant as for an
angle.
"""

from __future__ import annotations

import inspect
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from scipy.optimize import BFGS, Bounds, NonlinearConstraint, minimize

from ..hybrid.outcomes import Status
from ..hybrid.simulate import simulate
from ..hybrid.system import no_update
from ..params import ParameterError
from .return_map import observing_guards

if TYPE_CHECKING:
    from ..hybrid.sections import Section
    from ..models.base import Model

METHODS = ("SLSQP", "trust-constr")
FD_STEP = 1e-6  # central differences in the scaled variables (rtol 1e-12 runs)
FAILED = 1e6  # cost and constraint size of a stride that does not return


@dataclass(frozen=True)
class Variable:
    """A decision variable: a model parameter or a reduced section coordinate,
    its starting value, its scale (a typical change) and bounds."""

    name: str
    value: float
    scale: float
    lower: float = -math.inf
    upper: float = math.inf

    def __post_init__(self) -> None:
        if not self.scale > 0.0:
            raise ParameterError(f"variable {self.name}: scale must be > 0, got {self.scale}")
        if not self.lower <= self.value <= self.upper:
            raise ParameterError(
                f"variable {self.name}: start {self.value} outside [{self.lower}, {self.upper}]"
            )


@dataclass(frozen=True)
class Stride:
    """One stride from the section point ``x`` of a model built with the
    decision ``values``: the next point ``x_next`` (P(x)), the period ``T``,
    the duration ``T_s`` of the sampled phase and, at its ``n_samples``
    instants ``t`` (from its start), the state coordinates, discrete states
    and observables ``samples`` by name. ``ok`` is False (with ``reason``) if the stride did
    not return to the section."""

    values: dict[str, float]
    x: np.ndarray
    x_next: np.ndarray
    T: float
    T_s: float
    t: np.ndarray
    samples: dict[str, np.ndarray]
    ok: bool = True
    reason: str = ""

    def mean_square(self, name: str) -> float:
        """(1/T_s) ∫ q² dt over the sampled phase (trapezoid rule)."""
        q = self.samples[name]
        return float(np.trapezoid(q * q, self.t) / self.T_s)

    def peak_samples(self, peak: str | Callable[[Stride], np.ndarray]) -> np.ndarray:
        """The samples of ``peak``: a sampled quantity's name or a function."""
        return np.asarray(self.samples[peak] if isinstance(peak, str) else peak(self), float)

    def peak_abs(self, peak: str | Callable[[Stride], np.ndarray]) -> float:
        """max_i |q(t_i)| of the samples of ``peak``."""
        return float(np.max(np.abs(self.peak_samples(peak))))


@dataclass(frozen=True)
class Constraint:
    """``fun(stride)`` = 0 (``kind = "eq"``) or ≥ 0 (``"ineq"``), an array."""

    name: str
    kind: str
    fun: Callable[[Stride], Any]

    def __post_init__(self) -> None:
        if self.kind not in ("eq", "ineq"):
            raise ParameterError(f"constraint {self.name}: kind is 'eq' or 'ineq'")


def at_least(name: str, bound: float = 0.0) -> Constraint:
    """The sampled quantity ``name`` ≥ ``bound`` at every sample (e.g. F^N ≥ 0)."""
    return Constraint(f"{name} >= {bound:g}", "ineq", lambda s: s.samples[name] - bound)


def equal(a: str, b: str | float) -> Constraint:
    """Decision variable ``a`` equals variable ``b`` (or the number ``b``)."""

    def fun(s: Stride) -> float:
        return s.values[a] - (s.values[b] if isinstance(b, str) else float(b))

    return Constraint(f"{a} = {b}", "eq", fun)


@dataclass
class OrbitProblem:
    """Shooting problem for a periodic orbit (module docstring).

    ``build(params)``: the model for the parameter decision variables (a dict
    by name); ``section(model)``: its Poincaré section; ``params`` and
    ``coords``: the decision variables (``coords`` name reduced coordinates of
    the section; the others are ``held`` at given values); ``cost(stride)``:
    the smooth part of the cost; ``peak``: a sampled quantity (by name, or a
    function of the stride giving its samples) whose max² is added through an
    epigraph variable (or None); ``phase``: the phase whose
    duration is sampled (``None``: the whole stride, from the section point
    to its return; the samples then carry the phase index ``mode``);
    ``disable``: guards the strides ignore (a terminal check replaced by a
    constraint, so that the solver sees how far it is violated);
    ``constraints``: further equalities and inequalities.
    """

    build: Callable[[dict[str, float]], Model]
    section: Callable[[Model], Section]
    params: Sequence[Variable]
    coords: Sequence[Variable]
    cost: Callable[[Stride], float]
    peak: str | Callable[[Stride], np.ndarray] | None = None
    phase: str | None = "stance"
    constraints: Sequence[Constraint] = ()
    held: dict[str, float] = field(default_factory=dict)
    n_samples: int = 41
    disable: tuple[str, ...] = ()
    rtol: float = 1e-12
    atol: float = 1e-13
    t_max: float = 20.0

    def __post_init__(self) -> None:
        self.variables = (*self.params, *self.coords)
        names = [v.name for v in self.variables]
        if len(set(names)) != len(names):
            raise ParameterError(f"decision variables named twice: {names}")
        sec = self.section(self.build({v.name: v.value for v in self.params}))
        wanted = {v.name for v in self.coords} | set(self.held)
        if wanted != set(sec.coords):
            raise ParameterError(
                f"coords and held must name exactly the section's coordinates {sec.coords}; "
                f"got {sorted(wanted)}"
            )
        if self.n_samples < 3:
            raise ParameterError("n_samples must be at least 3")
        self.start = np.array([v.value for v in self.variables])
        self.scale = np.array([v.scale for v in self.variables])
        self._cache: dict[bytes, Stride] = {}
        self._shape: tuple[int, int] | None = None
        self._jac: tuple[bytes, tuple[np.ndarray, np.ndarray, np.ndarray]] | None = None
        self.strides = 0  # strides simulated so far (finite differences included)

    # ------------------------------------------------------------------ strides

    def values(self, w: np.ndarray) -> dict[str, float]:
        """Decision values of the scaled vector ``w`` (without σ)."""
        v = self.start + self.scale * np.asarray(w[: len(self.variables)], dtype=float)
        return {var.name: float(x) for var, x in zip(self.variables, v, strict=True)}

    def stride(self, values: dict[str, float]) -> Stride:
        """One stride of the model built with ``values`` from their section point."""
        model = self.build({v.name: values[v.name] for v in self.params})
        sec = self.section(model)
        named = {**self.held, **{v.name: values[v.name] for v in self.coords}}
        x = np.array([named[c] for c in sec.coords])
        return run_stride(model, sec, x, values, self.phase, self.n_samples, self.rtol,
                          self.atol, self.t_max, self.disable)  # fmt: skip

    def _stride_w(self, w: np.ndarray) -> Stride:
        key = np.asarray(w[: len(self.variables)], dtype=float).tobytes()
        s = self._cache.get(key)
        if s is None:
            if len(self._cache) > 4096:
                self._cache.clear()
            s = self._cache[key] = self.stride(self.values(w))
            self.strides += 1
        return s

    # ------------------------------------------------------------------ functions

    def parts(self, w: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
        """(cost, equality residuals, inequality values ≥ 0) at ``w``
        (with σ last when there is a peak term)."""
        s = self._stride_w(w)
        if not s.ok:
            return self._failed_parts(s)
        J = float(self.cost(s))
        eq = [s.x_next - s.x]
        ineq = []
        if self.peak is not None:
            sigma = float(w[-1])
            J += sigma * sigma
            q = s.peak_samples(self.peak)
            ineq += [sigma - q, sigma + q]
        for c in self.constraints:
            (eq if c.kind == "eq" else ineq).append(np.atleast_1d(c.fun(s)).astype(float))
        return J, np.concatenate(eq), np.concatenate(ineq) if ineq else np.zeros(0)

    def returns(self, w: np.ndarray) -> bool:
        """Whether the stride at the scaled point ``w`` returns to the section."""
        return self._stride_w(w).ok

    def _failed_parts(self, s: Stride) -> tuple[float, np.ndarray, np.ndarray]:
        """A stride that does not return: a cost and constraint values far
        from any solution (sized like the start's), so that a line search
        steps back."""
        if self._shape is None:
            raise ParameterError(f"the start does not return to the section: {s.reason}")
        n_eq, n_in = self._shape
        return FAILED, np.full(n_eq, FAILED), np.full(n_in, -FAILED)

    def jacobians(self, w: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Central-difference gradients of :meth:`parts` (one-sided next to a
        stride that does not return; σ enters exactly)."""
        key = np.asarray(w, dtype=float).tobytes()
        if self._jac is not None and self._jac[0] == key:
            return self._jac[1]
        n, m = len(self.variables), len(w)
        _, e0, i0 = self.parts(w)
        gJ, ge, gi = np.zeros(m), np.zeros((len(e0), m)), np.zeros((len(i0), m))
        for j in range(n):
            step = np.zeros(m)
            step[j] = FD_STEP
            ends = [w + step, w - step]
            ok = [self._stride_w(v).ok for v in ends]
            if not any(ok):
                raise ParameterError(
                    f"finite differences in {self.variables[j].name}: neither neighbour of the "
                    "point returns to the section; start nearer a periodic orbit"
                )
            if not all(ok):  # one-sided, from w
                ends, h = ([ends[0], w], FD_STEP) if ok[0] else ([w, ends[1]], FD_STEP)
            else:
                h = 2.0 * FD_STEP
            (Jp, ep, ip), (Jm, em, im) = self.parts(ends[0]), self.parts(ends[1])
            gJ[j], ge[:, j], gi[:, j] = (Jp - Jm) / h, (ep - em) / h, (ip - im) / h
        if self.peak is not None:  # d/dσ: exact
            gJ[-1] = 2.0 * w[-1]
            q = self._stride_w(w).peak_samples(self.peak)
            gi[:, -1] = 0.0
            gi[: 2 * len(q), -1] = 1.0
        self._jac = (key, (gJ, ge, gi))
        return gJ, ge, gi

    def initial(self) -> np.ndarray:
        """The scaled start: w = 0 (and σ = max |peak| of the start's stride)."""
        w = np.zeros(len(self.variables))
        if self.peak is None:
            _, e, i = self.parts(w)
            self._shape = (len(e), len(i))
            return w
        s = self._stride_w(w)
        if not s.ok:
            raise ParameterError(f"the start does not return to the section: {s.reason}")
        w = np.append(w, s.peak_abs(self.peak))
        _, e, i = self.parts(w)
        self._shape = (len(e), len(i))
        return w

    def bounds(self) -> list[tuple[float | None, float | None]]:
        out = []
        for v in self.variables:
            lo = None if math.isinf(v.lower) else (v.lower - v.value) / v.scale
            hi = None if math.isinf(v.upper) else (v.upper - v.value) / v.scale
            out.append((lo, hi))
        if self.peak is not None:
            out.append((0.0, None))
        return out


def lift_at_event(model: Model, sec: Section, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(state, discrete state) a stride from the point ``x`` of ``sec``
    starts with: the lift, then the section event's update as a return map
    applies it (the point is the state before the update)."""
    system = model.system
    y0 = sec.lift(model.state_names, x)
    z0 = model.discrete_state(y0)
    if system.on_event is not no_update:
        q = np.concatenate([model.pack(), z0])
        system.on_event(system.guard_index(sec.guard), 0.0, y0, q)
        z0 = q[len(q) - len(z0) :]
    return y0, z0


def run_stride(
    model: Model,
    sec: Section,
    x: np.ndarray,
    values: dict[str, float],
    phase: str | None,
    n_samples: int,
    rtol: float,
    atol: float,
    t_max: float,
    disable: tuple[str, ...] = (),
) -> Stride:
    """:class:`Stride` of ``model`` from the point ``x`` of ``sec`` (module
    docstring): lift, the section event's update (as a return map does), run
    to the next section event, then the phase ``phase`` again on a grid of
    ``n_samples`` fractions of its duration (``None``: the whole stride),
    with the guards ``disable`` ignored."""
    system = model.system
    names = model.state_names
    y0, z0 = lift_at_event(model, sec, x)
    opts = {"rtol": rtol, "atol": atol, "t_end": t_max, "check_start": False,
            "disable": (*observing_guards(model, sec), *disable)}  # fmt: skip
    first = simulate(model, y0, z0=z0, phase=sec.phase, stop_at=sec.guard, dt_sample=0.0, **opts)

    def failed(reason: str) -> Stride:
        nan = np.full(len(x), np.nan)
        return Stride(values, x, nan, math.nan, math.nan, np.zeros(0), {}, False, reason)

    if first.outcome.status != Status.COMPLETED or not first.events:
        return failed(first.outcome.reason)
    end = first.events[-1]
    if end.guard != sec.guard:
        return failed(f"the stride ended at {end.guard}, not at {sec.guard}")
    y_end = end.y_after if sec.after else end.y_before
    x_next = sec.reduce(names, y_end, reference=x)
    if phase is None:  # the whole stride, from the section point to its return
        t_s, y_s, z_s, stop, T_s = 0.0, y0, z0, end, float(end.t)
        start_phase = sec.phase
    else:
        starts = [e for e in first.events if e.phase_after == phase and e.phase_before != phase]
        if not starts:
            return failed(f"the stride has no {phase} phase")
        e0 = starts[0]
        leaving = [
            e for e in first.events if e.t > e0.t and e.phase_before == phase != e.phase_after
        ]
        if not leaving:
            return failed(f"the {phase} phase does not end within the stride")
        t_s, y_s, z_s, stop = e0.t, e0.y_after, e0.z_after, leaving[0]
        T_s, start_phase = stop.t - e0.t, phase
    what = "the stride" if phase is None else f"the {phase} phase"
    dt = T_s / (n_samples - 1)
    run = simulate(model, y_s, z0=z_s, phase=start_phase, t0=0.0, dt_sample=dt,
                   stop_at=stop.guard, stop_count=_count(first, stop, t_s), **opts)  # fmt: skip
    lo = run.events[-1] if run.events else None
    if lo is None or lo.guard != stop.guard or abs(lo.t - T_s) > 1e-9 * (1.0 + T_s):
        return failed(f"{what} did not end as in the stride on the sampling run")
    # the grid samples (not those at events inside: a controller's subphase switches)
    on_grid = np.abs(run.t / dt - np.round(run.t / dt)) < 1e-6
    in_phase = np.ones(len(run.t), bool) if phase is None else run.mode == system.phase_index(phase)
    grid = in_phase & on_grid & (run.t < T_s - 0.5 * dt)
    grid &= np.append(True, np.diff(run.t) > 0.0)  # an event on the grid is sampled twice
    if int(grid.sum()) != n_samples - 1:
        return failed(f"sampling {what}: {int(grid.sum())} grid samples, not {n_samples - 1}")
    t = np.append(run.t[grid], lo.t)
    Y = np.vstack([run.y[grid], lo.y_before])
    Z = np.vstack([run.z[grid], lo.z_before])
    modes = np.append(run.mode[grid], system.phase_index(lo.phase_before))
    obs = model.observables(Y, modes, t, Z) if _takes_time(model) else model.observables(Y, modes)
    held = {c: Z[:, i] for i, c in enumerate(system.discrete_names)}
    samples = {**{c: Y[:, i] for i, c in enumerate(names)}, **held, **obs,
               "mode": modes.astype(float)}  # fmt: skip
    return Stride(values, x, np.asarray(x_next, dtype=float), float(end.t), float(T_s), t, samples)


def _count(first, stop, t_start: float) -> int:
    """How many events of ``stop``'s guard a run from ``t_start`` meets up to ``stop``."""
    return sum(1 for e in first.events if e.guard == stop.guard and t_start < e.t <= stop.t)


def _takes_time(model: Model) -> bool:
    """Whether ``model.observables`` takes sample times (a closed loop's)."""
    return "t" in inspect.signature(model.observables).parameters


@dataclass(frozen=True)
class OrbitResult:
    """An optimised orbit: decision ``values``, its ``stride``, the cost and
    the peak term's max |q|, the largest constraint violation and how the
    solver went (``evaluations``: strides simulated, finite differences
    included)."""

    method: str
    values: dict[str, float]
    stride: Stride
    cost: float
    peak: float
    violation: float
    iterations: int
    evaluations: int
    seconds: float
    success: bool
    message: str
    history: list[tuple[int, float, float]] = field(default_factory=list, repr=False)


def optimise(
    problem: OrbitProblem,
    method: str = "SLSQP",
    max_iter: int = 200,
    tol: float = 1e-10,
    log: Callable[[str], None] | None = print,
) -> OrbitResult:
    """Solve ``problem`` with ``scipy.optimize.minimize`` (``method`` SLSQP or
    trust-constr), one ``log`` line per iteration (cost, largest violation)."""
    if method not in METHODS:
        raise ParameterError(f"method must be one of {METHODS}, got {method!r}")
    w0 = problem.initial()
    strides0 = problem.strides

    def parts(w):
        return problem.parts(np.asarray(w, dtype=float))

    def fun(w):
        return parts(w)[0]

    def grad(w):
        return problem.jacobians(np.asarray(w, dtype=float))[0]

    def eq(w):
        return parts(w)[1]

    def eq_jac(w):
        return problem.jacobians(np.asarray(w, dtype=float))[1]

    def ineq(w):
        return parts(w)[2]

    def ineq_jac(w):
        return problem.jacobians(np.asarray(w, dtype=float))[2]

    history: list[tuple[int, float, float]] = []

    def violation(w) -> float:
        _, e, i = problem.parts(np.asarray(w, dtype=float))
        return float(max(np.max(np.abs(e)), -np.min(i, initial=0.0), 0.0))

    def progress(w, *_):
        k = len(history) + 1
        J, v = fun(w), violation(w)
        history.append((k, J, v))
        if log is None:
            return
        if problem.returns(w):
            log(f"{method} iteration {k:3d}: cost {J:.10g}, max constraint violation {v:.3e}")
        else:
            log(f"{method} iteration {k:3d}: the stride does not return (penalised)")

    has_ineq = len(problem.parts(w0)[2]) > 0
    bounds = problem.bounds()
    t0 = time.perf_counter()
    if method == "SLSQP":
        cons = [{"type": "eq", "fun": eq, "jac": eq_jac}]
        if has_ineq:
            cons.append({"type": "ineq", "fun": ineq, "jac": ineq_jac})
        options = {"maxiter": max_iter, "ftol": tol}
        sol = minimize(fun, w0, jac=grad, method="SLSQP", bounds=bounds, constraints=cons,
                       callback=progress, options=options)  # fmt: skip
    else:
        cons = [NonlinearConstraint(eq, 0.0, 0.0, jac=eq_jac, hess=BFGS())]
        if has_ineq:
            cons.append(NonlinearConstraint(ineq, 0.0, np.inf, jac=ineq_jac, hess=BFGS()))
        lo = [-np.inf if b[0] is None else b[0] for b in bounds]
        hi = [np.inf if b[1] is None else b[1] for b in bounds]
        options = {"maxiter": max_iter, "gtol": tol, "xtol": tol}
        sol = minimize(fun, w0, jac=grad, hess=BFGS(), method="trust-constr",
                       bounds=Bounds(lo, hi), constraints=cons, callback=progress,
                       options=options)  # fmt: skip
    seconds = time.perf_counter() - t0
    w = np.asarray(sol.x, dtype=float)
    values = problem.values(w)
    stride = problem.stride(values)
    peak = stride.peak_abs(problem.peak) if problem.peak is not None else math.nan
    cost = float(problem.cost(stride)) + (peak * peak if problem.peak is not None else 0.0)
    return OrbitResult(method, values, stride, cost, peak, violation(w), int(sol.nit),
                       problem.strides - strides0, seconds, bool(sol.success), str(sol.message),
                       history)  # fmt: skip
