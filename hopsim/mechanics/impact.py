"""Impact maps of a planar system whose contact point becomes a fixed pivot.

At a rigid, perfectly inelastic impact the configuration q is continuous and
the velocities jump. With the contact impulse Λ acting through the Jacobian J of
the constrained velocities (J q̇ = 0 after the impact), integrating the
equations of motion M q̈ = F + Jᵀλ over the vanishing impact time gives
(Hurmuzlu & Marghitu 1994; Westervelt et al., *Feedback Control of Dynamic
Bipedal Robot Locomotion*, 2007, §3.4.2)

    [ M   −Jᵀ ] [ q̇⁺ ]   [ M q̇⁻ ]
    [ J    0  ] [ Λ  ] = [  0   ]                                      (I)

i.e. generalized momentum changes only by the contact impulse, and the contact
point is at rest afterwards. For a sticking foot J is the Jacobian ∂p/∂q of the
foot position p(q) (tangential and normal rows). M may be singular (massless
coordinates such as the SLIP leg length) as long as it is positive definite on
the admissible velocities {J q̇ = 0}; then (I) is uniquely solvable.

Equivalently (II), q̇⁺ is the projection of q̇⁻ onto the admissible velocity
space spanned by the columns of G(q) (J G = 0) in the kinetic-energy metric M:

    q̇⁺ = G v⁺,   (Gᵀ M G) v⁺ = Gᵀ M q̇⁻,

the conservation of the generalized momenta conjugate to the post-impact
coordinates v (e.g. the angular momentum about the new pivot).

Symbolic input (sympy), numeric output (numpy); tests and tools only.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import sympy as sp


def contact_jacobian(point, q) -> sp.Matrix:
    """J = ∂p/∂q of a contact point p(q) (a sympy column of its coordinates)."""
    return sp.Matrix(point).jacobian(list(q))


def velocity_constraint_jacobian(constraint, qd) -> sp.Matrix:
    """J of velocity constraints c(q, q̇) = J(q) q̇ (linear in the rates ``qd``),
    e.g. only the component of a point's velocity normal to a leg."""
    c = sp.Matrix(constraint)
    J = c.jacobian(list(qd))
    if sp.simplify(c - J * sp.Matrix(list(qd))) != sp.zeros(*c.shape):
        raise ValueError("velocity constraints must be linear and homogeneous in qd")
    return J


def impact_map(
    mass_matrix, jacobian, q, params: Sequence[sp.Symbol] = ()
) -> Callable[..., tuple[np.ndarray, np.ndarray]]:
    """Numeric ``impact(q, qd_minus, p) -> (qd_plus, Lambda)`` solving (I).

    ``mass_matrix`` M(q) (n × n) and ``jacobian`` J(q) (k × n) are sympy matrices
    in the symbols ``q`` and ``params``; Λ is the contact impulse (k values)
    in the directions of the rows of J, so M (q̇⁺ − q̇⁻) = Jᵀ Λ.
    """
    args = [list(q), list(params)]
    M_fn = sp.lambdify(args, sp.Matrix(mass_matrix), modules="numpy", cse=True)
    J_fn = sp.lambdify(args, sp.Matrix(jacobian), modules="numpy", cse=True)
    n = sp.Matrix(mass_matrix).shape[0]
    k = sp.Matrix(jacobian).shape[0]

    def impact(q_num, qd_minus, p=()):
        M = np.asarray(M_fn(list(q_num), list(p)), dtype=float)
        J = np.asarray(J_fn(list(q_num), list(p)), dtype=float)
        A = np.zeros((n + k, n + k))
        A[:n, :n], A[:n, n:], A[n:, :n] = M, -J.T, J
        b = np.concatenate([M @ np.asarray(qd_minus, dtype=float), np.zeros(k)])
        sol = np.linalg.solve(A, b)
        return sol[:n], sol[n:]

    return impact


def projection_impact_map(
    mass_matrix, basis, q, params: Sequence[sp.Symbol] = ()
) -> Callable[..., tuple[np.ndarray, np.ndarray]]:
    """Numeric ``impact(q, qd_minus, p) -> (qd_plus, v_plus)`` by (II): the
    M-orthogonal projection onto the columns of ``basis`` G(q) (n × m)."""
    M = sp.Matrix(mass_matrix)
    G = sp.Matrix(basis)
    args = [list(q), list(params)]
    GtM_fn = sp.lambdify(args, G.T * M, modules="numpy", cse=True)
    G_fn = sp.lambdify(args, G, modules="numpy", cse=True)

    def impact(q_num, qd_minus, p=()):
        GtM = np.asarray(GtM_fn(list(q_num), list(p)), dtype=float)
        Gn = np.asarray(G_fn(list(q_num), list(p)), dtype=float)
        v = np.linalg.solve(GtM @ Gn, GtM @ np.asarray(qd_minus, dtype=float))
        return Gn @ v, v

    return impact
