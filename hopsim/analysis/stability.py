"""Linearised return map and Floquet multipliers, S §2.3, eq. (4).

The Jacobian is taken by central differences with a step chosen from the
integrator tolerance: the map is accurate to about ε = rtol, so the error of a
central difference, ε/h + h², is smallest at h ≈ ε^(1/3) (relative to each
coordinate's size). The multipliers are its eigenvalues. A conservative model
has one multiplier exactly 1 (its family of gaits); it is identified, reported
apart, and left out of max |λ| (CONVENTIONS.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .return_map import ReturnMap


def jacobian(rmap: ReturnMap, x: np.ndarray, step: float | None = None) -> np.ndarray:
    """∂P/∂x at ``x`` by central differences (NaN columns where a stride
    fails); the 2n perturbed strides run in one :meth:`ReturnMap.batch` call."""
    x = np.asarray(x, dtype=float)
    h_rel = step if step is not None else max(rmap.rtol, 1e-15) ** (1.0 / 3.0)
    n = len(x)
    h = h_rel * np.maximum(1.0, np.abs(x))
    E = np.diag(h)
    mapped = rmap.batch(np.concatenate([x + E, x - E]))
    plus, minus = mapped.x[:n], mapped.x[n:]
    J = ((plus - minus) / (2.0 * h[:, None])).T
    J[:, ~(mapped.ok[:n] & mapped.ok[n:])] = np.nan
    return J


def input_jacobians(
    rmap: ReturnMap, x: np.ndarray, beta: np.ndarray | None = None, step: float | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """(∂P/∂x, ∂P/∂β) at ``(x, beta)`` (``beta``: the map's event inputs,
    default their own values) by central differences, the step chosen as in
    :func:`jacobian`; the 2 (d + m) strides run in one :meth:`ReturnMap.batch`
    call. NaN columns where a stride fails."""
    x = np.asarray(x, dtype=float)
    beta = rmap.input_values() if beta is None else np.asarray(beta, dtype=float)
    h_rel = step if step is not None else max(rmap.rtol, 1e-15) ** (1.0 / 3.0)
    d, m = len(x), len(beta)
    v = np.concatenate([x, beta])
    h = h_rel * np.maximum(1.0, np.abs(v))
    E = np.diag(h)
    V = np.concatenate([v + E, v - E])
    mapped = rmap.batch(V[:, :d], V[:, d:])
    n = d + m
    plus, minus = mapped.x[:n], mapped.x[n:]
    J = ((plus - minus) / (2.0 * h[:, None])).T
    J[:, ~(mapped.ok[:n] & mapped.ok[n:])] = np.nan
    return J[:, :d], J[:, d:]


@dataclass(frozen=True)
class Stability:
    """Multipliers of a periodic gait and the verdict."""

    multipliers: np.ndarray
    trivial: int | None
    max_abs: float
    stable: bool
    jacobian: np.ndarray

    def summary(self) -> dict:
        return multiplier_summary(self.multipliers, self.trivial, self.max_abs, self.stable)


def multiplier_summary(lam: np.ndarray, trivial: int | None, max_abs: float, stable: bool) -> dict:
    """JSON-ready multipliers (as [re, im]), their moduli, the trivial one."""
    return {
        "multipliers": [[float(v.real), float(v.imag)] for v in lam],
        "abs": [float(abs(v)) for v in lam],
        "trivial_multiplier": None
        if trivial is None
        else [float(lam[trivial].real), float(lam[trivial].imag)],
        "max_abs_without_trivial": max_abs,
        "stable": stable,
    }


def multipliers(J: np.ndarray, conservative: bool) -> Stability:
    """Eigenvalues of the linearised map ``J`` (S eq. (4)), largest first; with
    ``conservative`` the one nearest 1 is set apart as trivial."""
    if not np.all(np.isfinite(J)):
        return Stability(np.full(len(J), np.nan + 0j), None, np.nan, False, J)
    lam = np.linalg.eigvals(J)
    lam = lam[np.argsort(-np.abs(lam))]
    trivial = int(np.argmin(np.abs(lam - 1.0))) if conservative else None
    rest = [abs(v) for i, v in enumerate(lam) if i != trivial]
    max_abs = float(max(rest)) if rest else 0.0
    return Stability(lam, trivial, max_abs, max_abs < 1.0, J)


def stability(
    rmap: ReturnMap,
    x: np.ndarray,
    conservative: bool,
    method: str = "auto",
    step: float | None = None,
) -> Stability:
    """Multipliers at the fixed point ``x``.

    ``conservative``: the gaits form a family, so one multiplier is exactly 1
    and is set apart (energy conservation; for the body-SLIP the touchdown loss,
    quadratic in μ_TD, which vanishes on passive gaits). ``method``: "exact"
    (variational equations, :mod:`.variational`), "fd" (central differences) or
    "auto" (exact where the model declares its derivatives)."""
    if method == "auto":
        method = "exact" if getattr(rmap.model, "derivatives", None) is not None else "fd"
    if method == "exact":
        from .variational import exact_jacobian

        J = exact_jacobian(rmap, x)
    elif method == "fd":
        J = jacobian(rmap, x, step)
    else:
        raise ValueError(f"method must be 'auto', 'exact' or 'fd', got {method!r}")
    return multipliers(J, conservative)
