"""Event-based LQR on a linearised return map, Poulakakis (2009) (4.73)–(4.74), (6.73).

At a fixed point x̄ of the return map P(x, β) for the event input β̄
(:class:`~hopsim.analysis.return_map.ReturnMap` with ``inputs``), the stride
to stride deviations obey, to first order (P (4.73)),

    δx[k+1] = A δx[k] + B δβ[k],    A = ∂P/∂x,  B = ∂P/∂β  at (x̄, β̄).

The discrete LQR minimises Σ δxᵀ Q δx + δβᵀ R δβ: with S the stabilising
solution of the discrete algebraic Riccati equation
(:func:`scipy.linalg.solve_discrete_are`)

    S = Aᵀ S A − Aᵀ S B (R + Bᵀ S B)⁻¹ Bᵀ S A + Q,
    K = (R + Bᵀ S B)⁻¹ Bᵀ S A,

and the update applied once per stride at the section event is

    β[k] = β̄ − K (x[k] − x̄)                                  (4.74), (6.73)

(P writes β̄ + K (x − x̄) with K of the opposite sign, as MATLAB's ``dlqr``
returns it for u = −K x). The closed-loop multipliers are the eigenvalues of
A − B K; :class:`hopsim.control.event_lqr.EventLQRController` applies the
update in a simulation.

A and B come from the variational equations where the model declares exact
derivatives in the inputs (:mod:`.variational`), else by central differences
(:func:`~hopsim.analysis.stability.input_jacobians`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.linalg import solve_discrete_are

from ..params import ParameterError
from .return_map import ReturnMap
from .stability import input_jacobians
from .variational import exact_input_jacobian


def linearise(
    rmap: ReturnMap, x_bar: np.ndarray, beta_bar: np.ndarray | None = None, method: str = "auto"
) -> tuple[np.ndarray, np.ndarray, str]:
    """(A, B, method used) of P (4.73) at (x̄, β̄); ``method``: "exact"
    (variational equations), "fd" (central differences) or "auto" (exact
    where the model declares derivatives in every input)."""
    if method not in ("auto", "exact", "fd"):
        raise ValueError(f"method must be 'auto', 'exact' or 'fd', got {method!r}")
    if method in ("auto", "exact"):
        try:
            A, B = exact_input_jacobian(rmap, x_bar, beta_bar)
            return A, B, "exact"
        except ParameterError:
            if method == "exact":
                raise
    A, B = input_jacobians(rmap, x_bar, beta_bar)
    return A, B, "fd"


def dlqr(
    A: np.ndarray, B: np.ndarray, Q: np.ndarray, R: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(K, S): the discrete LQR gain K = (R + Bᵀ S B)⁻¹ Bᵀ S A with S the
    stabilising solution of the Riccati equation (module docstring)."""
    try:
        S = solve_discrete_are(A, B, Q, R)
    except (ValueError, np.linalg.LinAlgError) as err:
        raise ParameterError(
            f"no stabilising LQR gain: {err}; the linearised map is not stabilisable "
            "by these inputs (choose other inputs or another section)"
        ) from err
    K = np.linalg.solve(R + B.T @ S @ B, B.T @ S @ A)
    return K, S


def _by_modulus(lam: np.ndarray) -> np.ndarray:
    return lam[np.argsort(-np.abs(lam))]


@dataclass(frozen=True)
class EventLQR:
    """A discrete LQR designed on the return map of ``section`` (reduced
    coordinates ``coords``) with event inputs ``inputs`` at the fixed point
    ``x_bar`` for ``beta_bar``: the linearisation ``A``, ``B`` (by
    ``method``), the cost ``Q``, ``R``, the Riccati solution ``S``, the gain
    ``K`` and the multipliers of the open and the closed loop."""

    section: str
    coords: tuple[str, ...]
    inputs: tuple[str, ...]
    angles: tuple[str, ...]
    x_bar: np.ndarray
    beta_bar: np.ndarray
    A: np.ndarray
    B: np.ndarray
    Q: np.ndarray
    R: np.ndarray
    S: np.ndarray
    K: np.ndarray
    method: str
    open_loop_multipliers: np.ndarray = field(init=False)
    multipliers: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "open_loop_multipliers", _by_modulus(np.linalg.eigvals(self.A)))
        closed = _by_modulus(np.linalg.eigvals(self.A - self.B @ self.K))
        object.__setattr__(self, "multipliers", closed)

    @property
    def max_abs(self) -> float:
        """max |λ| of A − B K."""
        return float(np.max(np.abs(self.multipliers)))

    def deviation(self, x: np.ndarray) -> np.ndarray:
        """x − x̄, angles by the whole turns nearest x̄."""
        dx = np.asarray(x, dtype=float) - self.x_bar
        for i, c in enumerate(self.coords):
            if c in self.angles:
                dx[i] -= 2.0 * math.pi * round(dx[i] / (2.0 * math.pi))
        return dx

    def control(self, x: np.ndarray) -> np.ndarray:
        """β = β̄ − K (x − x̄), P (4.74)."""
        return self.beta_bar - self.K @ self.deviation(x)

    def summary(self) -> dict[str, Any]:
        def pairs(lam: np.ndarray) -> list[list[float]]:
            return [[float(v.real), float(v.imag)] for v in lam]

        return {
            "section": self.section,
            "coords": list(self.coords),
            "inputs": list(self.inputs),
            "x_bar": self.x_bar.tolist(),
            "beta_bar": self.beta_bar.tolist(),
            "A": self.A.tolist(),
            "B": self.B.tolist(),
            "Q": self.Q.tolist(),
            "R": self.R.tolist(),
            "K": self.K.tolist(),
            "jacobians": self.method,
            "open_loop_multipliers": pairs(self.open_loop_multipliers),
            "open_loop_max_abs": float(np.max(np.abs(self.open_loop_multipliers))),
            "multipliers": pairs(self.multipliers),
            "max_abs": self.max_abs,
        }


def design_event_lqr(
    rmap: ReturnMap,
    x_bar: np.ndarray,
    beta_bar: np.ndarray | None = None,
    Q: np.ndarray | None = None,
    R: np.ndarray | None = None,
    method: str = "auto",
) -> EventLQR:
    """The event-based LQR of ``rmap`` (a return map with event inputs) at
    its fixed point ``x_bar`` for the inputs ``beta_bar`` (default: the map's
    own values); ``Q`` and ``R`` default to identities."""
    if not rmap.inputs:
        raise ParameterError("the return map has no event inputs: pass inputs=(...) to ReturnMap")
    x_bar = np.asarray(x_bar, dtype=float)
    beta_bar = rmap.input_values() if beta_bar is None else np.asarray(beta_bar, dtype=float)
    A, B, used = linearise(rmap, x_bar, beta_bar, method)
    if not (np.all(np.isfinite(A)) and np.all(np.isfinite(B))):
        raise ParameterError("the stride from the fixed point does not return: no linearisation")
    d, m = B.shape
    Q = np.eye(d) if Q is None else np.atleast_2d(np.asarray(Q, dtype=float))
    R = np.eye(m) if R is None else np.atleast_2d(np.asarray(R, dtype=float))
    if Q.shape != (d, d) or R.shape != (m, m):
        raise ParameterError(f"Q must be {d} × {d} and R {m} × {m}, got {Q.shape} and {R.shape}")
    K, S = dlqr(A, B, Q, R)
    sec = rmap.section
    angles = tuple(c for c in sec.coords if c in sec.angles)
    return EventLQR(sec.name, sec.coords, rmap.inputs, angles, x_bar, beta_bar, A, B, Q, R, S, K,
                    used)  # fmt: skip
