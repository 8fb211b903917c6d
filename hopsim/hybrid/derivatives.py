"""First derivatives a model may declare beside its hybrid system, for exact
Jacobians of return maps (:mod:`hopsim.analysis.variational`)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass


@dataclass(frozen=True)
class Derivatives:
    """First derivatives of a hybrid system's functions, with the signatures of
    :mod:`hopsim.hybrid.system` (numba-jitted or plain Python):

    ``dfdy(mode, t, y, p) -> (n, n)``: ∂f/∂y of ``vector_field``;
    ``dgdy(k, t, y, p) -> (n,)``: ∂g/∂y of ``guard`` k (∂g/∂t must be 0);
    ``dRdy(k, t, y, p) -> (n, n)``: ∂R/∂y of ``reset`` k;
    ``dflow(mode, tau, y0, p) -> (n, n)``: optional ∂flow/∂y0 of a closed-form
    phase (otherwise that phase's Φ is integrated like any other).

    Derivatives in the parameters named ``params`` (slots of ``p``, for the
    event inputs of a return map, P (4.73)): ``dfdp(mode, t, y, p) -> (n, m)``,
    ``dgdp(k, t, y, p) -> (m,)``, ``dRdp(k, t, y, p) -> (n, m)`` and, with
    ``dflow``, ``dflowdp(mode, tau, y0, p) -> (n, m)``, one column per name.
    """

    dfdy: Callable
    dgdy: Callable
    dRdy: Callable
    dflow: Callable | None = None
    params: tuple[str, ...] = ()
    dfdp: Callable | None = None
    dgdp: Callable | None = None
    dRdp: Callable | None = None
    dflowdp: Callable | None = None
