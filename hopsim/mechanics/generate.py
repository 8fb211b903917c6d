"""Models from a Lagrangian: derive the equations symbolically, emit numba code.

A :class:`LagrangianSpec` names the generalized coordinates q, the parameters
(in the order of the model's flat parameter array), the kinetic energy
T(q, q̇), the potential V(q), the generalized forces Q(q, u) = B(q) u of the
inputs u, and the points of the model (contact points, drawn points). From it
:func:`derive` computes, without symbolic inversion and without blanket
simplification,

    M(q)      = ∂²T/∂q̇∂q̇                         (mass matrix)
    h(q, q̇)   = C(q, q̇) q̇ + G(q)
              = Σ_j ∂²T/∂q̇∂q_j q̇_j − ∂T/∂q + ∂V/∂q (so M q̈ + h = B u)
    B(q)      = ∂Q/∂u
    p(q), J(q) = ∂p/∂q, J̇q̇ = (∂(J q̇)/∂q) q̇     for every point p

(the spec's ``simplify``: ``"trigsimp"`` simplifies M and h entry by entry, for
small models whose entries collapse; ``"product_to_sum"`` writes M as sums of
sinusoids, derives h from it by the Christoffel symbols and emits every
sinusoid of an angle sum by the addition formulas, for chains whose trigsimp
takes minutes) and :func:`emit` writes them, after common-subexpression elimination
(``sympy.cse``), as module-level ``@njit`` functions of ``(q, qd, p)`` into a
module that imports only ``math``, ``numpy`` and ``numba``. Accelerations are
solved numerically there: M and B u − h are evaluated and M is factored
(unrolled L D Lᵀ) at run time, with no symbolic inverse and no allocation;
``accelerations_affine`` (and ``<point>_motion_affine`` for the spec's
``motion_points``) gives q̈ at u = 0 and its response to each input from
one factor.
With ``variational=True`` the partials the variational equations need come
with them: the forcing's
Jacobians with the accelerations held (∂(B u − h)/∂q − (∂M/∂q) q̈ and
−∂h/∂q̇), and ``acceleration_jacobians(q, qd, p, u)`` solving M X = those
numerically for ∂q̈/∂q, ∂q̈/∂q̇ and ∂q̈/∂u (differentiating M q̈ + h = B u).
For every contact set of the spec (points held fixed in a phase) it also
writes the multiplier system of the constrained accelerations and the rigid
impact that brings those points to rest, assembled from M, h, B and the
points' J and J̇q̇ and solved numerically (``<set>_constrained``,
``<set>_impact``).

:func:`write` puts the module where the spec says, or at a given path (a
model defined outside hopsim: docs/USER_MODELS.md).

Command line: ``python -m hopsim.mechanics.generate NAME`` rewrites the
checked-in module of the spec ``NAME`` (:data:`SPECS`); ``--check`` only
reports whether it is up to date (exit status 1 if not).
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import sympy as sp
from sympy.printing.pycode import PythonCodePrinter
from sympy.simplify.fu import TR8

from .lagrange import LagrangianSpec
from .specs import SPECS


@dataclass(frozen=True)
class Derived:
    M: sp.Matrix
    h: sp.Matrix
    B: sp.Matrix
    T: sp.Expr
    V: sp.Expr
    points: dict[str, tuple[sp.Matrix, sp.Matrix, sp.Matrix]]  # p, J, J̇q̇


def derive(spec: LagrangianSpec) -> Derived:
    """M, h, B, energies and point kinematics of ``spec`` (module docstring)."""
    q, qd = list(spec.q), list(spec.qd)
    n = len(q)
    dT = [sp.diff(spec.T, v) for v in qd]  # generalized momenta ∂T/∂q̇
    M = sp.Matrix(n, n, lambda i, j: sp.diff(dT[i], qd[j]))
    if spec.simplify == "product_to_sum":  # h from the simplified M, not from T
        M = M.applyfunc(_sum_of_sinusoids)
        _check_quadratic(spec, M)
        h = _bias_of(M, spec)
    else:
        h = sp.Matrix(
            [
                sum(sp.diff(dT[i], q[j]) * qd[j] for j in range(n))
                - sp.diff(spec.T, q[i])
                + sp.diff(spec.V, q[i])
                for i in range(n)
            ]
        )
    if spec.simplify == "trigsimp":  # opt-in, entry by entry (no blanket simplification)
        M, h = M.applyfunc(sp.trigsimp), h.applyfunc(sp.trigsimp)
    Q = sp.Matrix(list(spec.Q)) if spec.Q else sp.zeros(n, 0)
    B = Q.jacobian(list(spec.inputs)) if spec.inputs else sp.zeros(n, 0)
    if spec.inputs and (Q - B * sp.Matrix(list(spec.inputs))).expand() != sp.zeros(n, 1):
        raise ValueError(f"{spec.name}: generalized forces must be linear in the inputs")
    points = {}
    qdv = sp.Matrix(qd)
    for name, xy in spec.points.items():
        pos = sp.Matrix(list(xy))
        J = pos.jacobian(q)
        dJqd = (J * qdv).jacobian(q) * qdv
        points[name] = (pos, J, dJqd)
    return Derived(M=M, h=h, B=B, T=spec.T, V=spec.V, points=points)


def _sum_of_sinusoids(e: sp.Expr) -> sp.Expr:
    """``e``, a polynomial in sines and cosines, as Σ c_k sin/cos(a_k): every
    product of sines and cosines turned into a sum (sympy's ``TR8``), then
    collected by sinusoid with each coefficient factored. A mass-matrix entry
    of a chain in absolute angles collapses so to a few terms in the relative
    angles."""
    e = sp.expand(TR8(sp.expand(e)))
    terms = sp.collect(e, sorted(e.atoms(sp.sin, sp.cos), key=str), evaluate=False)
    return sum((sp.factor(c) * s for s, c in terms.items()), sp.S.Zero)


def _bias_of(M: sp.Matrix, spec: LagrangianSpec) -> sp.Matrix:
    """h = C(q, q̇) q̇ + G(q) from M by the Christoffel symbols,
    h_i = Σ_jk (∂M_ik/∂q_j − ½ ∂M_jk/∂q_i) q̇_j q̇_k + ∂V/∂q_i: the h of
    :func:`derive` for a kinetic energy T = ½ q̇ᵀ M q̇ (:func:`_check_quadratic`),
    as short as M."""
    q, qd = list(spec.q), list(spec.qd)
    n = len(q)
    half = sp.Rational(1, 2)
    return sp.Matrix(
        [
            sum(
                (sp.diff(M[i, k], q[j]) - half * sp.diff(M[j, k], q[i])) * qd[j] * qd[k]
                for j in range(n)
                for k in range(n)
            )
            + _sum_of_sinusoids(sp.diff(spec.V, q[i]))
            for i in range(n)
        ]
    )


def _check_quadratic(spec: LagrangianSpec, M: sp.Matrix, samples: int = 3) -> None:
    """T = ½ q̇ᵀ M q̇ at random states and parameters (relative 1e-10), so that
    :func:`_bias_of` holds: a T with terms linear in q̇ or explicit in t
    (moving frames) needs ``simplify="none"``."""
    rng = np.random.default_rng(0)
    args = (*spec.q, *spec.qd, *spec.params)
    qdv = sp.Matrix(list(spec.qd))
    T = sp.lambdify(args, spec.T, modules="math")
    T_M = sp.lambdify(args, (qdv.T * M * qdv)[0, 0] / 2, modules="math")
    for _ in range(samples):
        x = rng.uniform(0.5, 1.5, len(args))
        a, b = T(*x), T_M(*x)
        if not abs(a - b) <= 1e-10 * max(abs(a), 1.0):
            raise ValueError(
                f"{spec.name}: simplify='product_to_sum' needs T = ½ q̇ᵀ M q̇ (T quadratic in "
                f"the rates, not explicit in time); T = {a:.6g} but ½ q̇ᵀ M q̇ = {b:.6g} at "
                "a random state: use simplify='none'"
            )


def _in_coordinate_angles(e: sp.Expr) -> sp.Expr:
    """``e`` with every sine and cosine of a sum or multiple of coordinates
    expanded by the addition formulas into those of the coordinates
    themselves, so that a function calls sin and cos once per coordinate and
    the common-subexpression pass shares the products (a call of sin costs
    about as much as twenty multiplications)."""
    e = sp.sympify(e)
    compound = [a for a in e.atoms(sp.sin, sp.cos) if not a.args[0].is_Symbol]
    return e.xreplace({a: sp.expand_trig(a) for a in compound})


# ------------------------------------------------------------------ code emission


class _Printer(PythonCodePrinter):
    def __init__(self) -> None:
        super().__init__({"fully_qualified_modules": True, "standard": "python3"})


def _code(expr: sp.Expr) -> str:
    return _Printer().doprint(expr)


def _function(
    spec: LagrangianSpec,
    name: str,
    doc: str,
    exprs: list[sp.Expr],
    shape: tuple[int, ...] | str,
    args: tuple[tuple[str, tuple[sp.Symbol, ...]], ...],
    tail: list[str] | None = None,
) -> str:
    """One ``@njit`` function of ``args`` (argument name, the symbols it holds
    in order; ``p`` the parameters) returning ``exprs`` as an array of ``shape``,
    a float (shape ()) or a tuple (shape "tuple": no allocation). With ``tail``
    the expressions are bound to the names ``e0``, ``e1``, ... and the tail's
    lines compute and return the result. Only the symbols used are read."""
    if spec.simplify == "product_to_sum":
        exprs = [_in_coordinate_angles(e) for e in exprs]
    used = set().union(*(sp.sympify(e).free_symbols for e in exprs)) if exprs else set()
    subs, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("x"), order="canonical")
    names = ", ".join(arg for arg, _ in args)
    lines = ['@njit(cache=True, error_model="numpy")', f"def {name}({names}):", f'    """{doc}"""']
    for arg, symbols in args:
        for i, sym in enumerate(symbols):
            if sym in used:
                lines.append(f"    {sym} = {arg}[{i}]")
    for sym, e in subs:
        lines.append(f"    {sym} = {_code(e)}")
    if tail is not None:
        for i, e in enumerate(reduced):  # a number as a float: the tail may build tuples
            lines.append(f"    e{i} = {float(e) if e.is_Number else _code(e)}")
        lines.extend(f"    {line}" for line in tail)
    elif shape == ():
        lines.append(f"    return {_code(reduced[0])}")
    elif shape == "tuple":
        lines.append(f"    return ({', '.join(_code(e) for e in reduced)},)")
    else:
        lines.append(f"    out = np.zeros({shape if len(shape) > 1 else shape[0]})")
        for flat, e in enumerate(reduced):
            if e == 0:
                continue
            idx = f"{flat // shape[1]}, {flat % shape[1]}" if len(shape) == 2 else f"{flat}"
            lines.append(f"    out[{idx}] = {_code(e)}")
        lines.append("    return out")
    return "\n".join(lines)


def _ldl_factor(n: int, zero: frozenset[tuple[int, int]]) -> tuple[list[str], set]:
    """The factor lines of :func:`_ldl_solve` and the structurally nonzero
    entries of L below the diagonal."""
    m = {}
    k = 0
    for i in range(n):
        for j in range(i + 1):
            m[i, j] = f"e{k}"
            k += 1
    nz: set[tuple[int, int]] = set()
    out = []
    for i in range(n):  # w_ij = L_ij d_j, c_ij = L_ij, v_i = 1 / d_i
        for j in range(i):
            fill = [t for t in range(j) if (i, t) in nz and (j, t) in nz]
            if (i, j) in zero and not fill:
                continue
            nz.add((i, j))
            out.append(f"w{i}{j} = " + " - ".join([m[i, j]] + [f"w{i}{t} * c{j}{t}" for t in fill]))
            out.append(f"c{i}{j} = w{i}{j} * v{j}")
        acc = " - ".join([m[i, i]] + [f"w{i}{t} * c{i}{t}" for t in range(i) if (i, t) in nz])
        out.append(f"v{i} = 1.0 / ({acc})")
    return out, nz


def _ldl_substitute(n: int, nz: set, r: list[str], tag: str = "") -> list[str]:
    """The solve of L D Lᵀ a = r (the right-hand side's names ``r``) on the
    factor of :func:`_ldl_factor`, binding z{i}{tag} and a{i}{tag}."""
    out = []
    for i in range(n):  # L z = r
        acc = " - ".join([r[i]] + [f"c{i}{t} * z{t}{tag}" for t in range(i) if (i, t) in nz])
        out.append(f"z{i}{tag} = {acc}")
    for i in reversed(range(n)):  # D Lᵀ a = z
        back = [f"c{t}{i} * a{t}{tag}" for t in range(i + 1, n) if (t, i) in nz]
        out.append(f"a{i}{tag} = " + " - ".join([f"z{i}{tag} * v{i}", *back]))
    return out


def _ldl_solve(n: int, zero: frozenset[tuple[int, int]] = frozenset()) -> list[str]:
    """Unrolled M a = r for symmetric positive-definite M by M = L D Lᵀ (L unit
    lower triangular), computed numerically with one reciprocal per pivot (no
    square roots, n divisions: the short dependency chain keeps a stance
    right-hand side cheap). ``zero``: entries (i, j), i > j, of M that are
    identically zero; L's entries that stay zero through the factorisation
    are left out, so no term waits on a pivot it does not need. The lower
    triangle of M is e0 ... (row by row), then r. The lines end with a0 ...
    a(n−1) bound, without a return."""
    factor, nz = _ldl_factor(n, zero)
    r = [f"e{n * (n + 1) // 2 + i}" for i in range(n)]
    return [*factor, *_ldl_substitute(n, nz, r)]


def _accelerations_tail(n: int, zero: frozenset[tuple[int, int]]) -> list[str]:
    """:func:`_ldl_solve` returning the tuple q̈."""
    return [*_ldl_solve(n, zero), f"return ({', '.join(f'a{i}' for i in range(n))},)"]


def _point_acceleration(n: int, first: int, tag: str = "", bias: bool = False) -> list[str]:
    """A point's J q̈ (J row by row from e{first}) for q̈ = a{i}{tag}; with
    ``bias``, J q̈ + J̇ q̇ (J̇ q̇ the two expressions after J)."""
    rows = [" + ".join(f"e{first + r * n + i} * a{i}{tag}" for i in range(n)) for r in range(2)]
    return [f"e{first + 2 * n + r} + {row}" for r, row in enumerate(rows)] if bias else rows


def _kinematics_tail(n: int) -> list[str]:
    """The return of a point's position, J row by row, J q̇ and J̇ q̇ (from
    e0 on, in that order) as the nested tuple ((x, y), (J₀, J₁), (ẋ, ẏ),
    J̇ q̇)."""
    rows = [", ".join(f"e{2 + r * n + i}" for i in range(n)) for r in range(2)]
    v, b = 2 + 2 * n, 4 + 2 * n
    return [f"return ((e0, e1), (({rows[0]}), ({rows[1]})), (e{v}, e{v + 1}), (e{b}, e{b + 1}))"]


def _motion_tail(n: int, zero: frozenset[tuple[int, int]]) -> list[str]:
    """:func:`_ldl_solve`, then a point's J q̈ + J̇ q̇ from the next
    expressions (J q̇, J row by row, J̇ q̇), returning (q̈, J q̇, J q̈ + J̇ q̇)."""
    e = n * (n + 1) // 2 + n  # past M's lower triangle and the right-hand side
    acc = _point_acceleration(n, e + 2, bias=True)
    qdd = ", ".join(f"a{i}" for i in range(n))
    return [*_ldl_solve(n, zero), f"return ({qdd}, e{e}, e{e + 1}, {acc[0]}, {acc[1]},)"]


def _affine_tail(n: int, k: int, zero: frozenset[tuple[int, int]], point: bool) -> list[str]:
    """One factor of M, solved for −h and for each column of B: q̈ at u = 0
    and its response to each input, ∂q̈/∂u_j = M⁻¹ B e_j (q̈ is affine in u).
    The expressions: M's lower triangle, −h, B column by column, then (with
    ``point``) the point's J row by row and J̇ q̇, whose J q̈ + J̇ q̇ at u = 0
    and J ∂q̈/∂u_j follow each."""
    factor, nz = _ldl_factor(n, zero)
    e = n * (n + 1) // 2
    lines = [*factor, *_ldl_substitute(n, nz, [f"e{e + i}" for i in range(n)])]
    for j in range(k):
        column = [f"e{e + n + j * n + i}" for i in range(n)]
        lines += _ldl_substitute(n, nz, column, f"_{j}")
    first = e + n + k * n  # the point's J, then J̇ q̇
    values = [f"a{i}" for i in range(n)]
    if point:
        values += _point_acceleration(n, first, bias=True)
    for j in range(k):
        values += [f"a{i}_{j}" for i in range(n)]
        if point:
            values += _point_acceleration(n, first, f"_{j}")
    return [*lines, f"return ({', '.join(values)},)"]


def _acceleration_derivatives(
    spec: LagrangianSpec, d: Derived, rhs: list[sp.Expr], qdd: tuple[sp.Symbol, ...]
) -> list[str]:
    """What the variational equations need of the free system M q̈ = B u − h:
    the partials of the forcing with the accelerations held,
    ∂(B u − h)/∂q − (∂M/∂q) q̈ and −∂h/∂q̇ (symbolic, no inverse), and
    ``acceleration_jacobians`` solving M X = those (and B) numerically for
    ∂q̈/∂q, ∂q̈/∂q̇ and ∂q̈/∂u."""
    n, k = len(spec.q), len(spec.inputs)
    q, qd = list(spec.q), list(spec.qd)
    Q, QD, P = ("q", spec.q), ("qd", spec.qd), ("p", spec.params)
    U, QDD = ("u", spec.inputs), ("qdd", qdd)
    f = sp.Matrix(rhs)
    held = [
        sp.diff(f[i], q[j]) - sum(sp.diff(d.M[i, b], q[j]) * qdd[b] for b in range(n))
        for i in range(n)
        for j in range(n)
    ]
    rates = [sp.diff(f[i], qd[j]) for i in range(n) for j in range(n)]
    accelerations = ", ".join(f"a[{i}]" for i in range(n))
    qdv, qddv = sp.Matrix(qd), sp.Matrix(list(qdd))
    points = []
    for name, (_, J, dJqd) in d.points.items():
        acc = (J * qddv + dJqd).jacobian(q).row_join(dJqd.jacobian(qd))
        points += [
            _function(
                spec,
                f"{name}_velocity_partials",
                f"∂(J q̇)/∂q of {name}.",
                list((J * qdv).jacobian(q)),
                (2, n),
                (Q, QD, P),
            ),
            _function(
                spec,
                f"{name}_acceleration_partials",
                f"[∂(J q̈ + J̇ q̇)/∂q with q̈ held, ∂(J̇ q̇)/∂q̇] of {name}.",
                list(acc),
                (2, 2 * n),
                (Q, QD, QDD, P),
            ),
        ]
    return [
        *points,
        _function(
            spec,
            "forcing_position_jacobian",
            "∂(B u − h)/∂q − (∂M/∂q) q̈, the accelerations q̈ held.",
            held,
            (n, n),
            (Q, QD, QDD, P, U),
        ),
        _function(
            spec, "forcing_rate_jacobian", "∂(B u − h)/∂q̇ = −∂h/∂q̇.", rates, (n, n), (Q, QD, P, U)
        ),
        f'''@njit(cache=True, error_model="numpy")
def acceleration_jacobians(q, qd, p, u):
    """(∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂u) of M q̈ = B u − h for the variational
    equations: M X = (forcing_position_jacobian, forcing_rate_jacobian, B)
    solved numerically column by column."""
    a = accelerations(q, qd, p, u)
    qdd = np.array([{accelerations}])
    M = mass_matrix(q, p)
    rhs = np.zeros(({n}, {2 * n + k}))
    rhs[:, :{n}] = forcing_position_jacobian(q, qd, qdd, p, u)
    rhs[:, {n}:{2 * n}] = forcing_rate_jacobian(q, qd, p, u)
    rhs[:, {2 * n}:] = input_matrix(q, p)
    out = np.zeros(({n}, {2 * n + k}))
    for j in range({2 * n + k}):
        out[:, j] = solve(M.copy(), rhs[:, j].copy())
    return out[:, :{n}].copy(), out[:, {n}:{2 * n}].copy(), out[:, {2 * n}:].copy()''',
    ]


def _contact_functions(spec: LagrangianSpec, name: str, held: tuple[str, ...]) -> list[str]:
    """``<name>_constrained`` and ``<name>_impact`` of the points ``held``
    fixed: the block systems with their stacked Jacobian E (rows x, y per
    point), assembled and solved numerically (:func:`solve`), with λ (Λ) the
    force (impulse) on each point, (x, y) per point in order."""
    n, k, c = len(spec.q), len(spec.inputs), 2 * len(held)
    shown = ", ".join(held)
    head = [
        f"    A = np.zeros(({n + c}, {n + c}))",
        f"    b = np.zeros({n + c})",
        "    M = mass_matrix(q, p)",
        f"    A[:{n}, :{n}] = M",
    ]
    rows = []
    for i, pt in enumerate(held):
        lo, hi = n + 2 * i, n + 2 * i + 2
        rows += [
            f"    E = {pt}_jacobian(q, p)",
            f"    A[{lo}:{hi}, :{n}] = E",
            f"    A[:{n}, {lo}:{hi}] = -E.T",
        ]
    forced = [f"    b[:{n}] = -bias(q, qd, p)"]
    if k:
        forced += [
            "    Bu = input_matrix(q, p)",
            f"    for j in range({k}):",
            f"        b[:{n}] += Bu[:, j] * u[j]",
        ]
    forced += [
        f"    b[{n + 2 * i}:{n + 2 * i + 2}] = -{pt}_bias(q, qd, p)" for i, pt in enumerate(held)
    ]
    constrained = [
        '@njit(cache=True, error_model="numpy")',
        f"def {name}_constrained(q, qd, p, u):",
        f'    """(q̈, λ) with {shown} held: [M −Eᵀ; E 0] (q̈, λ) = (B u − h, −Ė q̇),',
        "    M q̈ + h = B u + Eᵀ λ; λ the force on each held point, (x, y) per point.",
        '    Assembled and solved numerically."""',
        *head,
        *rows,
        *forced,
        "    sol = solve(A, b)",
        f"    return sol[:{n}], sol[{n}:]",
    ]
    impact = [
        '@njit(cache=True, error_model="numpy")',
        f"def {name}_impact(q, qd, p):",
        f'    """(q̇⁺, Λ) of a rigid inelastic impact that brings {shown} to rest:',
        "    [M −Eᵀ; E 0] (q̇⁺, Λ) = (M q̇⁻, 0), so M (q̇⁺ − q̇⁻) = Eᵀ Λ and E q̇⁺ = 0;",
        '    Λ the impulse on each point, (x, y) per point."""',
        *head,
        *rows,
        f"    b[:{n}] = M @ qd",
        "    sol = solve(A, b)",
        f"    return sol[:{n}], sol[{n}:]",
    ]
    return ["\n".join(constrained), "\n".join(impact)]


def emit(spec: LagrangianSpec) -> str:
    """The text of the generated module of ``spec``."""
    d = derive(spec)
    n, k = len(spec.q), len(spec.inputs)
    qn = ", ".join(str(s) for s in spec.q)
    params = ", ".join(str(s) for s in spec.params)
    inputs = ", ".join(str(s) for s in spec.inputs)
    command = spec.regenerate or f"python -m hopsim.mechanics.generate {spec.name}"
    header = (
        f'''"""Equations of motion of {spec.name}: GENERATED, do not edit.

From: {spec.source}
Lagrangian and points: {spec.spec}
Written by hopsim.mechanics.generate; regenerate with\n    {command}

Coordinates q = ({qn}); rates qd in the same order; p is the model's flat
parameter array, whose first entries are ({params}).
M(q) q̈ + h(q, q̇) = B(q) u with h = C(q, q̇) q̇ + G(q); inputs u = ({inputs}).
"""

import math  # noqa: F401

import numpy as np
from numba import njit

COORDINATES = {tuple(str(s) for s in spec.q)!r}
PARAMETERS = {tuple(str(s) for s in spec.params)!r}
INPUTS = {tuple(str(s) for s in spec.inputs)!r}
POINTS = {tuple(spec.points)!r}
'''
        + (f"ENERGIES = {tuple(spec.energies)!r}\n" if spec.energies else "")
        + (f"CONTACTS = {dict(spec.contacts)!r}\n" if spec.contacts else "")
    )
    Q, QD, P = ("q", spec.q), ("qd", spec.qd), ("p", spec.params)
    qdd = tuple(sp.Symbol(f"{v}d", real=True) for v in spec.qd)
    U, QDD = ("u", spec.inputs), ("qdd", qdd)
    funcs = [
        _function(spec, "mass_matrix", "M(q), ∂²T/∂q̇∂q̇.", list(d.M), (n, n), (Q, P)),
        _function(spec, "bias", "h(q, q̇) = C(q, q̇) q̇ + G(q).", list(d.h), (n,), (Q, QD, P)),
        _function(spec, "input_matrix", "B(q) = ∂Q/∂u.", list(d.B), (n, k), (Q, P)),
        _function(spec, "kinetic_energy", "T(q, q̇).", [d.T], (), (Q, QD, P)),
        _function(spec, "potential_energy", "V(q).", [d.V], (), (Q, P)),
    ]
    for name, (pos, J, dJqd) in d.points.items():
        funcs += [
            _function(spec, f"{name}_position", f"Position of {name}.", list(pos), (2,), (Q, P)),
            _function(spec, f"{name}_jacobian", f"J = ∂p/∂q of {name}.", list(J), (2, n), (Q, P)),
            _function(spec, f"{name}_bias", f"J̇ q̇ of {name}.", list(dJqd), (2,), (Q, QD, P)),
            _function(
                spec,
                f"{name}_velocity",
                f"J q̇ of {name}, a tuple.",
                list(J * sp.Matrix(spec.qd)),
                "tuple",
                (Q, QD, P),
            ),
            _function(
                spec,
                f"{name}_acceleration",
                f"J q̈ + J̇ q̇ of {name}, a tuple.",
                list(J * sp.Matrix(qdd) + dJqd),
                "tuple",
                (Q, QD, QDD, P),
            ),
            _function(
                spec,
                f"{name}_kinematics",
                f"((x, y), J by rows, J q̇, J̇ q̇) of {name}, nested tuples from one\n"
                "    common-subexpression pass: for compiled code that creates no arrays.",
                [*pos, *J, *(J * sp.Matrix(spec.qd)), *dJqd],
                "tuple",
                (Q, QD, P),
                tail=_kinematics_tail(n),
            ),
        ]
    for name, e in spec.energies.items():
        funcs.append(_function(spec, f"energy_{name}", f"Energy part {name}.", [e], (), (Q, QD, P)))
    lower = [d.M[i, j] for i in range(n) for j in range(i + 1)]
    zero = frozenset((i, j) for i in range(n) for j in range(i) if d.M[i, j] == 0)
    rhs = list(d.B * sp.Matrix(list(spec.inputs)) - d.h) if k else list(-d.h)
    funcs.append(
        _function(
            spec,
            "accelerations",
            "q̈ from M q̈ = B u − h, a tuple: M and the right-hand side evaluated, then\n"
            "    M factored (L D Lᵀ, M positive definite) and solved numerically.",
            lower + rhs,
            "tuple",
            (Q, QD, P, U),
            tail=_accelerations_tail(n, zero),
        )
    )
    for name in spec.motion_points:
        _, J, dJqd = d.points[name]
        funcs.append(
            _function(
                spec,
                f"{name}_motion",
                f"(q̈, J q̇, J q̈ + J̇ q̇) of {name}, a tuple: :func:`accelerations`\n"
                f"    and {name}'s velocity and acceleration from one common-subexpression pass\n"
                "    (a right-hand side that needs all three evaluates each term once).",
                lower + rhs + list(J * sp.Matrix(spec.qd)) + list(J) + list(dJqd),
                "tuple",
                (Q, QD, P, U),
                tail=_motion_tail(n, zero),
            )
        )
    columns = [d.B[i, j] for j in range(k) for i in range(n)]  # B column by column
    if k:
        funcs.append(
            _function(
                spec,
                "accelerations_affine",
                "(q̈ at u = 0, then ∂q̈/∂u_j = M⁻¹ B e_j for each input j), a tuple: q̈\n"
                "    is affine in u, so one factor of M serves 1 + k right-hand sides\n"
                "    (an input–output linearising law needs them all).",
                lower + list(-d.h) + columns,
                "tuple",
                (Q, QD, P),
                tail=_affine_tail(n, k, zero, point=False),
            )
        )
    for name in spec.motion_points if k else ():
        _, J, dJqd = d.points[name]
        funcs.append(
            _function(
                spec,
                f"{name}_motion_affine",
                f"(q̈ and {name}'s J q̈ + J̇ q̇ at u = 0, then for each input j ∂q̈/∂u_j and\n"
                f"    J ∂q̈/∂u_j), a tuple: :func:`accelerations_affine` with {name}'s\n"
                "    acceleration.",
                lower + list(-d.h) + columns + list(J) + list(dJqd),
                "tuple",
                (Q, QD, P),
                tail=_affine_tail(n, k, zero, point=True),
            )
        )
    if spec.variational:
        funcs += _acceleration_derivatives(spec, d, rhs, qdd)
    for name, held in spec.contacts.items():
        funcs += _contact_functions(spec, name, held)
    funcs.append(
        '''@njit(cache=True, error_model="numpy")
def solve(A, b):
    """x with A x = b by Gaussian elimination with partial pivoting, in place
    on A and b (small dense systems such as impact maps; no LAPACK call)."""
    n = b.shape[0]
    for c in range(n):
        piv = c
        for r in range(c + 1, n):
            if abs(A[r, c]) > abs(A[piv, c]):
                piv = r
        if piv != c:
            for j in range(n):
                A[c, j], A[piv, j] = A[piv, j], A[c, j]
            b[c], b[piv] = b[piv], b[c]
        for r in range(c + 1, n):
            f = A[r, c] / A[c, c]
            for j in range(c, n):
                A[r, j] -= f * A[c, j]
            b[r] -= f * b[c]
    for c in range(n - 1, -1, -1):
        acc = b[c]
        for j in range(c + 1, n):
            acc -= A[c, j] * b[j]
        b[c] = acc / A[c, c]
    return b'''
    )
    return header + "\n\n" + "\n\n\n".join(funcs) + "\n"


def write(spec: LagrangianSpec, path: Path | None = None, check: bool = False) -> bool:
    """Write the generated module of ``spec`` to ``path`` (default: hopsim's
    own :attr:`LagrangianSpec.path`); with ``check`` write nothing. Returns
    whether the file was (``check``: is) up to date."""
    path = spec.path if path is None else Path(path)
    text = emit(spec)
    same = path.exists() and path.read_text() == text
    if not check and not same:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return same


def main(argv: list[str] | None = None) -> int:
    specs = SPECS
    ap = argparse.ArgumentParser(prog="python -m hopsim.mechanics.generate", description=__doc__)
    ap.add_argument("name", choices=sorted(specs))
    ap.add_argument("--check", action="store_true", help="only compare with the checked-in file")
    a = ap.parse_args(argv)
    spec = specs[a.name]()
    same = write(spec, check=a.check)
    if a.check:
        print(f"{spec.module}: {'up to date' if same else 'OUT OF DATE'}")
        return 0 if same else 1
    print(f"wrote {spec.module}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
