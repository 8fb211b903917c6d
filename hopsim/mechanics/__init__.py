"""Symbolic mechanics (sympy) for deriving and cross-checking model equations.

Only tests and tools import this package; the simulation code never does, so
sympy stays out of every simulation run.
"""

from .impact import (
    contact_jacobian,
    impact_map,
    projection_impact_map,
    velocity_constraint_jacobian,
)
from .lagrange import (
    CanonicalForm,
    euler_lagrange,
    lambdify_expr,
    lambdify_rhs,
    total_derivative,
)

__all__ = [
    "CanonicalForm",
    "contact_jacobian",
    "euler_lagrange",
    "impact_map",
    "lambdify_expr",
    "lambdify_rhs",
    "projection_impact_map",
    "total_derivative",
    "velocity_constraint_jacobian",
]
