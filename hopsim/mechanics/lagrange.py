"""Euler–Lagrange equations in canonical form M(q) q̈ = F(q, q̇, t).

For generalized coordinates q, kinetic energy T(q, q̇, t), potential V(q, t) and
generalized (non-conservative) forces Q, the Lagrangian L = T − V gives

    d/dt ∂L/∂q̇ − ∂L/∂q = Q                                   (Euler–Lagrange)

which is linear in q̈ (Goldstein, *Classical Mechanics*, §1.4; the same
canonical form as :class:`sympy.physics.mechanics.LagrangesMethod`):

    mass_matrix  M = ∂/∂q̈ (d/dt ∂L/∂q̇)  = ∂²T/∂q̇∂q̇,
    forcing      F = Q + ∂L/∂q − (d/dt ∂L/∂q̇)|_{q̈=0}.

This module is symbolic (sympy) and is meant for tests and tools only; the
simulation code never imports it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import sympy as sp


def _plain(q, qd, t):
    """Plain symbols for coordinates given either as dynamicsymbols q(t) (rates
    derived) or as plain symbols with their rates ``qd``; also the substitution
    that turns expressions in q(t), q̇(t) into expressions in the plain symbols."""
    q = list(q)
    if all(isinstance(qi, sp.Symbol) for qi in q):
        if qd is None or len(qd) != len(q):
            raise ValueError("plain-symbol coordinates need their rates qd (one per q)")
        return q, list(qd), {}
    if t is None:
        t = sp.Symbol("t")
    names = [str(qi.func) for qi in q]
    qs = [sp.Symbol(n) for n in names]
    qds = [sp.Symbol(n + "d") for n in names]
    subs = {}  # derivatives first, so that q(t) inside them is not replaced alone
    for qi, qdi in zip(q, qds, strict=True):
        subs[qi.diff(t)] = qdi
    for qi, qsi in zip(q, qs, strict=True):
        subs[qi] = qsi
    return qs, qds, subs


def total_derivative(expr, q, qd, qdd, t=None):
    """d/dt of ``expr(q, q̇, t)`` by the chain rule: ∂/∂t + Σ ∂/∂q q̇ + Σ ∂/∂q̇ q̈."""
    expr = sp.sympify(expr)
    out = sp.diff(expr, t) if t is not None else sp.S.Zero
    for a, b in zip(list(q) + list(qd), list(qd) + list(qdd), strict=True):
        out += sp.diff(expr, a) * b
    return out


@dataclass(frozen=True)
class CanonicalForm:
    """M(q) q̈ = F(q, q̇, t) with plain symbols ``q``, ``qd`` (rates), ``qdd``
    (accelerations) and optional time ``t``."""

    q: tuple[sp.Symbol, ...]
    qd: tuple[sp.Symbol, ...]
    qdd: tuple[sp.Symbol, ...]
    mass_matrix: sp.Matrix
    forcing: sp.Matrix
    t: sp.Symbol | None = None

    def accelerations(self, simplify: bool = True) -> sp.Matrix:
        """q̈ = M⁻¹ F symbolically (fine for the small systems of this project)."""
        acc = self.mass_matrix.LUsolve(self.forcing)
        return sp.simplify(acc) if simplify else acc

    def time_derivative(self, expr, order: int = 1, accelerations: sp.Matrix | None = None):
        """d^order/dt^order of ``expr(q, q̇, t)`` along the flow: every q̈ that
        appears is replaced by M⁻¹F, so the result depends on (q, q̇, t) only."""
        acc = self.accelerations() if accelerations is None else accelerations
        on_flow = dict(zip(self.qdd, acc, strict=True))
        out = sp.sympify(expr)
        for _ in range(order):
            out = total_derivative(out, self.q, self.qd, self.qdd, self.t).subs(on_flow)
        return out


def euler_lagrange(q, T, V=0, Q=None, qd=None, t=None) -> CanonicalForm:
    """Canonical form M q̈ = F of the Euler–Lagrange equations (module docstring).

    ``q``: dynamicsymbols q(t) (then ``T``, ``V``, ``Q`` may use q(t) and their
    derivatives, and ``t`` is the time symbol, ``dynamicsymbols._t`` by default)
    or plain symbols together with their rates ``qd``. ``Q``: generalized forces,
    one per coordinate (virtual work Σ Q_i δq_i), default zero.
    Returns plain-symbol ``mass_matrix`` and ``forcing``.
    """
    if t is None and not all(isinstance(qi, sp.Symbol) for qi in q):
        from sympy.physics.mechanics import dynamicsymbols

        t = dynamicsymbols._t
    qs, qds, subs = _plain(q, qd, t)
    n = len(qs)
    qdds = [sp.Symbol(str(s) + "_dd") for s in qds]
    Q = sp.zeros(n, 1) if Q is None else sp.Matrix(Q).reshape(n, 1)
    T, V, Q = (sp.sympify(e).subs(subs) for e in (T, V, Q))
    L = T - V
    p = [sp.diff(L, v) for v in qds]  # generalized momenta ∂L/∂q̇
    lhs = sp.Matrix(
        [total_derivative(p[i], qs, qds, qdds, t) - sp.diff(L, qs[i]) for i in range(n)]
    )
    M = lhs.jacobian(qdds)
    F = Q - lhs.subs(dict.fromkeys(qdds, 0))
    return CanonicalForm(
        q=tuple(qs),
        qd=tuple(qds),
        qdd=tuple(qdds),
        mass_matrix=sp.simplify(M),
        forcing=sp.simplify(sp.expand(F)),
        t=t,
    )


def lambdify_expr(
    expr, form: CanonicalForm, params: Sequence[sp.Symbol] = ()
) -> Callable[..., np.ndarray]:
    """Numeric ``f(q, qd, p)`` (``f(q, qd, p, t)`` if the form has time) of an
    expression in the form's symbols; ``p`` holds ``params`` in order."""
    args = [list(form.q), list(form.qd), list(params)]
    if form.t is not None:
        args.append(form.t)
    fn = sp.lambdify(args, expr, modules="numpy", cse=True)

    def f(q, qd, p=(), t=0.0):
        extra = (t,) if form.t is not None else ()
        return np.asarray(fn(list(q), list(qd), list(p), *extra), dtype=float)

    f.__doc__ = f"numeric value of {expr}"
    return f


def lambdify_rhs(
    form: CanonicalForm, params: Sequence[sp.Symbol] = ()
) -> Callable[..., np.ndarray]:
    """Numeric accelerations ``rhs(q, qd, p[, t]) -> q̈`` solving M q̈ = F."""
    M = lambdify_expr(form.mass_matrix, form, params)
    F = lambdify_expr(form.forcing, form, params)

    def rhs(q, qd, p=(), t=0.0):
        return np.linalg.solve(M(q, qd, p, t), F(q, qd, p, t).ravel())

    return rhs


SIMPLIFY = ("none", "trigsimp", "product_to_sum")  # LagrangianSpec.simplify


@dataclass(frozen=True)
class LagrangianSpec:
    """A planar model's Lagrangian, inputs and points: what
    :mod:`hopsim.mechanics.generate` derives and emits a module from."""

    name: str
    source: str  # what the equations are from (for the generated header)
    spec: str  # the module and function defining this spec
    q: tuple[sp.Symbol, ...]
    qd: tuple[sp.Symbol, ...]
    params: tuple[sp.Symbol, ...]
    T: sp.Expr
    V: sp.Expr
    inputs: tuple[sp.Symbol, ...] = ()
    Q: tuple[sp.Expr, ...] = ()  # generalized forces, linear in the inputs
    points: dict[str, tuple[sp.Expr, sp.Expr]] = field(default_factory=dict)
    module: str = ""  # dotted name of the generated module
    # named parts of the energy (e.g. by body), each emitted as energy_<name>(q, qd, p)
    energies: dict[str, sp.Expr] = field(default_factory=dict)
    # contact sets: name -> the points held fixed (e.g. {"stance": ("toe",)}),
    # each emitted as <name>_constrained(q, qd, p, u) and <name>_impact(q, qd, p)
    contacts: dict[str, tuple[str, ...]] = field(default_factory=dict)
    # the command that rewrites the generated module (default: hopsim's generator)
    regenerate: str = ""
    # also emit the partials the variational equations need (acceleration_jacobians)
    variational: bool = False
    # points whose velocity and acceleration are also emitted fused with the
    # accelerations, as <name>_motion(q, qd, p, u) (a stance right-hand side)
    motion_points: tuple[str, ...] = ()
    # how M and h are simplified (SIMPLIFY; hopsim.mechanics.generate.derive): "none";
    # "trigsimp", sympy's trigsimp entry by entry (a small model's right-hand
    # side gets much shorter; a large model's entries take minutes); or
    # "product_to_sum", M as sums of sines and cosines with h from it (seconds)
    simplify: str = "none"

    def __post_init__(self) -> None:
        if self.simplify not in SIMPLIFY:
            raise ValueError(
                f"{self.name}: simplify must be one of {', '.join(SIMPLIFY)}, got {self.simplify!r}"
            )
        unknown = [pt for pt in self.motion_points if pt not in self.points]
        if unknown:
            raise ValueError(
                f"{self.name}: motion_points must be declared points; "
                f"unknown: {unknown}, declared: {', '.join(self.points)}"
            )
        for name, held in self.contacts.items():
            unknown = [pt for pt in held if pt not in self.points]
            if unknown or not held:
                raise ValueError(
                    f"{self.name}: contact set {name!r} must hold declared points; "
                    f"unknown: {unknown}, declared: {', '.join(self.points)}"
                )

    @property
    def path(self) -> Path:
        """Where :attr:`module` lives in this repository (hopsim's own specs)."""
        root = Path(__file__).resolve().parents[2]
        return root.joinpath(*self.module.split(".")).with_suffix(".py")
