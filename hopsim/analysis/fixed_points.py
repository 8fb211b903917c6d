"""Periodic gaits as fixed points of the return map, S eq. (3), found by
Levenberg–Marquardt (as in S §2.2).

Conservative models (SLIP, pitching-SLIP) have families of gaits, so a fixed
point is unique only once a coordinate is held (CONVENTIONS.md): ``hold`` names
reduced coordinates kept at their guess values while the others are solved for.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares

from ..hybrid.validation import check_positive, check_state
from ..params import ParameterError
from .return_map import ReturnMap


@dataclass(frozen=True)
class FixedPoint:
    """Result of a fixed-point search: the gait (if found) and how it went."""

    x: np.ndarray
    coords: tuple[str, ...]
    T: float
    residual: float
    converged: bool
    message: str
    held: tuple[str, ...] = ()
    nfev: int = 0
    y: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)

    def named(self) -> dict[str, float]:
        return {c: float(v) for c, v in zip(self.coords, self.x, strict=True)}


def find_fixed_point(
    rmap: ReturnMap,
    guess: dict[str, float] | np.ndarray,
    hold: tuple[str, ...] = (),
    tol: float = 1e-10,
    max_nfev: int = 400,
) -> FixedPoint:
    """Solve P(x) = x from ``guess`` with the coordinates ``hold`` held fixed.

    Converged means max |P(x) − x| ≤ ``tol``. A guess from which no gait is
    found ends with ``converged=False`` and a message saying what to try.
    """
    coords = rmap.coords
    if isinstance(guess, dict):
        unknown = sorted(set(guess) - set(coords))
        missing = sorted(set(coords) - set(guess))
        if unknown or missing:
            raise ParameterError(
                f"guess must give exactly the reduced coordinates {coords}; "
                f"unknown: {unknown}, missing: {missing}"
            )
        x0 = np.array([guess[c] for c in coords], dtype=float)
    else:
        x0 = np.asarray(guess, dtype=float)
    check_state(x0, coords, "guess")
    check_positive("tol", tol)
    if isinstance(hold, str):
        raise ParameterError(f"hold must be a tuple of coordinate names, e.g. hold=({hold!r},)")
    held = tuple(hold)
    for h in held:
        rmap.section.index(h)  # raises for unknown names
    free = [i for i, c in enumerate(coords) if c not in held]
    if not free:
        raise ParameterError("hold leaves no coordinate to solve for")

    def full(v: np.ndarray) -> np.ndarray:
        x = x0.copy()
        x[free] = v
        return x

    def fun(v: np.ndarray) -> np.ndarray:
        r = rmap.residual(full(v))
        return np.where(np.isfinite(r), r, 1e3)  # a fall is far from periodic

    if not np.all(np.isfinite(rmap.residual(x0))):
        first = rmap(x0)
        return FixedPoint(
            x0,
            coords,
            first.T,
            np.inf,
            False,
            f"the guess does not return to the section: {first.outcome.reason}; "
            "start from a state nearer a gait",
            held,
        )
    sol = least_squares(
        fun,
        x0[free],
        method="lm",
        xtol=1e-15,
        ftol=1e-15,
        gtol=1e-15,
        max_nfev=max_nfev,
        x_scale="jac",
    )
    x = full(sol.x)
    res = rmap(x)
    resid = float(np.max(np.abs(res.x - x))) if res.ok else np.inf
    converged = res.ok and resid <= tol
    if converged:
        msg = f"fixed point found, max |P(x) − x| = {resid:.2e}"
    elif not res.ok:
        msg = f"the search ended on a state that does not return: {res.outcome.reason}"
    else:
        msg = (
            f"no fixed point from this guess: max |P(x) − x| = {resid:.2e} after "
            f"{sol.nfev} maps; try another guess or hold a different coordinate"
        )
    return FixedPoint(x, coords, res.T, resid, converged, msg, held, int(sol.nfev), res.y)
