"""Families of gaits by pseudo-arclength continuation of fixed points.

A conservative model (SLIP, pitching-SLIP) has no isolated gaits: its fixed
points form families (CONVENTIONS.md, "Families, not points"), and so do those
of the body-SLIP (S Fig. 39), whose touchdown loss is quadratic in μ_TD. A
family is followed here as the zero set of

    F(u) = P(x) − x,    u = (free reduced coordinates [, one model parameter]),

which has one more unknown than independent equations. The redundant equation
(energy) makes the Jacobian of F rank deficient; everything is solved by least
squares (SVD), so that is harmless:

* the tangent is the right singular vector of the smallest singular value of
  DF (scaled), oriented to keep going the same way;
* a predictor step ``ds`` along it is corrected by Gauss–Newton on F plus the
  pseudo-arclength constraint t·(u − u_k) = ds (the last gait's Jacobian with
  Broyden updates, a fresh difference Jacobian when the residual falls slowly);
* the next step aims at a turn of the tangent of about 8° and a move of the
  multipliers near the unit circle of 0.05 (so that root loci, S Fig. 30, are
  resolved), at most ``ds_max``; a step is halved and retried after a failure
  (no convergence, a stride that does not return, a tangent that turns too far);
* turning points of every unknown are detected by a sign change of its tangent
  component, located to ~1e-9 by regula falsi and inserted as gaits: the folds
  of the continuation coordinate (where natural-parameter continuation breaks
  down), which split the family into branches, and the extrema of the others
  (e.g. the highest apex of the pitching-SLIP, S §4.2.3).

Continuation ends at ``max_points``, at the edge of a ``bounds`` box (the last
gait is put exactly on the edge), on closing a loop, or when the corrector fails
with ``ds`` at ``ds_min``; each end says why and what to try. The multipliers
of every gait come from :func:`~hopsim.analysis.stability.stability`; the
multiplier 1 along the family is set apart (a family of fixed points in the
section always has one: its tangent is an eigenvector of DP).
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..hybrid.simulate import simulate
from ..hybrid.validation import check_positive, check_state, check_tolerances
from ..params import ParameterError
from .fixed_points import find_fixed_point
from .return_map import ReturnMap
from .stability import Stability, jacobian, multiplier_summary, stability

if TYPE_CHECKING:
    from ..hybrid.trajectory import Event
    from ..models.base import Model

TANGENT_COS_MIN = 0.95  # successive tangents may turn by at most ~18°
TURN_TARGET = math.radians(8.0)  # aimed-at turn of the tangent per step
SLOW = 0.1  # a corrector step that reduces the residual less than this refreshes DF
MAX_REFRESH = 4  # fresh Jacobians per correction
LAMBDA_TARGET = 0.05  # aimed-at move of a multiplier near the unit circle per step
LAMBDA_NEAR = 2.0  # multipliers within this modulus are followed closely (S Fig. 30)
FOLD_TOL = 1e-9  # |tangent component| at a located turning point (scaled units)
TURN_NOISE = 1e-6  # tangent components below this on both sides are noise (α ≡ π)
RANK_TOL = 1e-7  # relative singular value below which DF is taken as singular
SCALE_FLOOR = 1.0  # default scale of an unknown: max(|start value|, SCALE_FLOOR)


# --------------------------------------------------------------------------- results


@dataclass(frozen=True)
class End:
    """How one end of a continuation finished."""

    status: str  # max_points | box | closed | corrector_failed | start_failed | at_fold
    message: str

    def summary(self) -> dict:
        return {"status": self.status, "message": self.message}


@dataclass(frozen=True, eq=False)
class Gait:
    """One periodic gait (a fixed point of the return map) and its stability."""

    model: str
    params: dict[str, float]
    section: str
    coords: tuple[str, ...]
    x: np.ndarray
    multipliers: np.ndarray
    trivial: int | None
    max_abs: float
    stable: bool
    residual: float
    T: float = math.nan
    parameter: str | None = None
    parameter_value: float | None = None
    branch: int | None = None
    refined: bool = True
    family: str | None = None

    def named(self) -> dict[str, float]:
        return {c: float(v) for c, v in zip(self.coords, self.x, strict=True)}

    def summary(self) -> dict:
        out = {
            "model": self.model,
            "section": self.section,
            "gait": self.named(),
            "period": self.T,
            "residual": self.residual,
            **multiplier_summary(self.multipliers, self.trivial, self.max_abs, self.stable),
            "refined": self.refined,
        }
        if self.parameter is not None:
            out["parameter"] = {self.parameter: self.parameter_value}
        if self.branch is not None:
            out["branch"] = self.branch
        if self.family is not None:
            out["family"] = self.family
        return out


@dataclass(eq=False)
class Family:
    """Gaits along a one-parameter family, in continuation order.

    ``points`` (N × n) are reduced states on ``section``; ``parameter`` names
    the model parameter that varies along the family (``None`` when the family
    lives at fixed ``params``) and ``parameter_values`` its value per gait.
    ``multipliers`` (N × n, sorted by decreasing modulus), ``trivial`` (index
    of the multiplier 1 along the family, −1 if none), ``max_abs`` (largest
    modulus without it), ``stable``, ``branch`` (0, 1, ... split at folds of
    ``along``), ``fold`` (the gait is a located fold of ``along``), ``turning``
    (comma-separated unknowns that have a located turning point, i.e. an
    extremum along the family, at the gait), ``s`` (scaled arclength),
    ``T`` (period), ``residual`` (max |P(x) − x|). ``extra`` holds derived
    columns (energies, touchdown states; see :mod:`hopsim.store.atlas`).
    """

    model: str
    params: dict[str, float]
    section: str
    coords: tuple[str, ...]
    along: str
    hold: tuple[str, ...]
    parameter: str | None
    points: np.ndarray
    parameter_values: np.ndarray | None
    multipliers: np.ndarray
    trivial: np.ndarray
    max_abs: np.ndarray
    stable: np.ndarray
    branch: np.ndarray
    fold: np.ndarray
    turning: np.ndarray
    s: np.ndarray
    T: np.ndarray
    residual: np.ndarray
    ends: tuple[End, ...] = ()
    scales: dict[str, float] = field(default_factory=dict)
    bounds: dict[str, tuple[float, float]] = field(default_factory=dict)
    rtol: float = 1e-12
    atol: float = 1e-13
    method: str = "auto"
    seconds: float = 0.0
    extra: dict[str, np.ndarray] = field(default_factory=dict)
    name: str | None = None
    # the model class the gaits belong to (set by continue_family and by the store)
    model_type: type[Model] | None = field(default=None, repr=False)

    def __len__(self) -> int:
        return int(self.points.shape[0])

    @property
    def ok(self) -> bool:
        return len(self) >= 2

    @property
    def message(self) -> str:
        return "; ".join(f"{e.status}: {e.message}" for e in self.ends)

    @property
    def n_branches(self) -> int:
        return int(self.branch.max()) + 1 if len(self) else 0

    def names(self) -> list[str]:
        """Every column :meth:`values` knows."""
        out = list(self.coords)
        if self.parameter is not None:
            out.append(self.parameter)
        return [*out, "T", "max_abs", "s", *self.extra]

    def values(self, name: str) -> np.ndarray:
        """A column by name: a reduced coordinate, the parameter, ``T``,
        ``max_abs``, ``s`` or a derived column."""
        if name in self.coords:
            return self.points[:, self.coords.index(name)]
        if name == self.parameter and self.parameter_values is not None:
            return self.parameter_values
        if name in ("T", "max_abs", "s"):
            return getattr(self, name)
        if name in self.extra:
            return self.extra[name]
        if name in self.params:
            return np.full(len(self), float(self.params[name]))
        raise ParameterError(f"the family has no column {name!r}; known: {', '.join(self.names())}")

    def model_instance(self, parameter_value: float | None = None) -> Model:
        """The model of the gaits (at ``parameter_value`` of :attr:`parameter`):
        an instance of :attr:`model_type`, the class the family was continued
        with or read back with (:func:`hopsim.store.family_from_table`)."""
        if self.model_type is None:
            raise ParameterError(
                f"family {self.name or self.model!r} has no model class; build it with "
                "continue_family or read it with hopsim.store (or set model_type)"
            )
        params = dict(self.params)
        if self.parameter is not None and parameter_value is not None:
            params[self.parameter] = float(parameter_value)
        return self.model_type(**params)

    def gait(self, k: int) -> Gait:
        """Gait ``k`` of the family."""
        trivial = int(self.trivial[k])
        return Gait(
            model=self.model,
            params=dict(self.params),
            section=self.section,
            coords=self.coords,
            x=self.points[k].copy(),
            multipliers=self.multipliers[k].copy(),
            trivial=None if trivial < 0 else trivial,
            max_abs=float(self.max_abs[k]),
            stable=bool(self.stable[k]),
            residual=float(self.residual[k]),
            T=float(self.T[k]),
            parameter=self.parameter,
            parameter_value=None
            if self.parameter_values is None
            else float(self.parameter_values[k]),
            branch=int(self.branch[k]),
            family=self.name,
        )

    def extremum(self, name: str, kind: str = "max") -> Gait:
        """The gait of largest (``kind="max"``) or smallest ``name`` among the
        points. Interior extrema of the unknowns are located turning points,
        hence exact; for derived columns the resolution is the point spacing."""
        v = self.values(name)
        k = int(np.nanargmax(v) if kind == "max" else np.nanargmin(v))
        return self.gait(k)

    def branches(self, by: str | None = None) -> np.ndarray:
        """Branch labels split at the turning points of column ``by`` (default
        :attr:`along`, which gives :attr:`branch`)."""
        if by is None or by == self.along:
            return self.branch.copy()
        marks = np.array([by in str(t).split(",") for t in self.turning], dtype=bool)
        return _branches(self.values(by), marks)

    def at(self, name: str, value: float, refine: bool = True) -> list[Gait]:
        """All gaits of the family with ``name`` = ``value`` (one per crossing,
        in family order). ``refine``: solve for the exact gait with ``name``
        held (a reduced coordinate or the parameter); otherwise, or for derived
        columns, interpolate linearly between neighbouring points."""
        return gaits_at(self, name, value, refine=refine)

    def summary(self) -> dict:
        """JSON-ready overview."""
        out: dict = {
            "model": self.model,
            "name": self.name,
            "section": self.section,
            "coords": list(self.coords),
            "along": self.along,
            "hold": list(self.hold),
            "parameter": self.parameter,
            "n_points": len(self),
            "n_branches": self.n_branches,
            "n_stable": int(np.sum(self.stable)),
            "stable_branches": sorted({int(b) for b in self.branch[self.stable]}),
            "folds": [self.gait(int(k)).named() for k in np.flatnonzero(self.fold)],
            "turning_points": [
                {
                    "index": int(k),
                    "of": str(self.turning[k]).split(","),
                    **self.gait(int(k)).named(),
                }
                for k in range(len(self))
                if self.turning[k]
            ],
            "ends": [e.summary() for e in self.ends],
            "multipliers_method": self.method,
            "seconds": self.seconds,
        }
        for name in (*self.coords, *([self.parameter] if self.parameter else [])):
            v = self.values(name)
            if len(v):
                out[f"range_{name}"] = [float(np.min(v)), float(np.max(v))]
        if len(self):
            out["max_abs_range"] = [float(np.nanmin(self.max_abs)), float(np.nanmax(self.max_abs))]
        return out


# --------------------------------------------------------------------------- problem


def _with_param(model: Model, name: str, value: float) -> Model:
    return type(model)(model.params.replace(**{name: value}))


class _Problem:
    """F(u) = P(x) − x in the unknowns u (free reduced coordinates, then the
    parameter), all in scaled units ũ = u / w, with rows scaled by the
    coordinates' scales too."""

    def __init__(
        self,
        model: Model,
        section: str,
        x0: np.ndarray,
        along: str,
        hold: tuple[str, ...],
        scales: dict[str, float] | None,
        rtol: float,
        atol: float,
        method: str = "auto",
    ) -> None:
        if method not in ("auto", "exact", "fd"):
            raise ParameterError(f"method must be 'auto', 'exact' or 'fd', got {method!r}")
        self.method = method
        self.model = model
        self.section = section
        self.rtol, self.atol = rtol, atol
        rm = ReturnMap(model, section, rtol=rtol, atol=atol)
        self.coords = rm.coords
        self.n = len(self.coords)
        for h in hold:
            rm.section.index(h)
        params = model.params.to_dict()
        if along in self.coords:
            if along in hold:
                raise ParameterError(f"cannot continue along {along!r} and hold it too")
            self.parameter: str | None = None
        elif along in params:
            self.parameter = along
        else:
            raise ParameterError(
                f"cannot continue along {along!r}: it is neither a reduced coordinate of "
                f"section {section!r} ({', '.join(self.coords)}) nor a parameter of "
                f"{model.name} ({', '.join(params)})"
            )
        self.along = along
        self.hold = tuple(hold)
        self.free = [i for i, c in enumerate(self.coords) if c not in self.hold]
        self.names = [self.coords[i] for i in self.free] + (
            [self.parameter] if self.parameter else []
        )
        self.m = len(self.names)
        self.x0 = np.asarray(x0, dtype=float).copy()
        self.p0 = float(params[self.parameter]) if self.parameter else math.nan
        scales = dict(scales or {})
        unknown = sorted(set(scales) - set(self.coords) - set(params))
        if unknown:
            raise ParameterError(
                f"scales for unknown name(s) {', '.join(unknown)}; known: "
                f"{', '.join([*self.coords, *params])}"
            )
        self.wc = np.array(
            [
                float(scales.get(c, max(abs(v), SCALE_FLOOR)))
                for c, v in zip(self.coords, self.x0, strict=True)
            ]
        )
        wu = [self.wc[i] for i in self.free]
        if self.parameter:
            wu.append(float(scales.get(self.parameter, max(abs(self.p0), SCALE_FLOOR))))
        self.w = np.array(wu)
        if np.any(self.w <= 0.0) or np.any(self.wc <= 0.0):
            raise ParameterError("scales must be positive")
        self.index = self.names.index(along)
        self._maps: dict[float | None, ReturnMap] = {}
        if self.parameter is None:
            self._maps[None] = rm
        self.conservative = bool(model.conservative) or self.parameter is None
        self.nmaps = 0
        self.failure = ""

    # --- conversions -------------------------------------------------------
    def u_of(self, x: np.ndarray, p: float | None = None) -> np.ndarray:
        u = [x[i] for i in self.free]
        if self.parameter:
            u.append(self.p0 if p is None else p)
        return np.array(u) / self.w

    def split(self, v: np.ndarray) -> tuple[np.ndarray, float]:
        u = v * self.w
        x = self.x0.copy()
        x[self.free] = u[: len(self.free)]
        return x, (float(u[-1]) if self.parameter else math.nan)

    def rmap(self, p: float) -> ReturnMap | None:
        key = p if self.parameter else None
        rm = self._maps.get(key)
        if rm is None:
            try:
                model = _with_param(self.model, self.parameter, p)
            except ParameterError:
                return None
            if len(self._maps) > 16:
                self._maps.clear()
            rm = self._maps[key] = ReturnMap(model, self.section, self.rtol, self.atol)
        return rm

    def model_at(self, p: float) -> Model:
        return self.model if not self.parameter else _with_param(self.model, self.parameter, p)

    # --- residual and Jacobian ----------------------------------------------
    def residual(self, v: np.ndarray) -> np.ndarray:
        """F(x) / wc; NaN where the stride does not return."""
        x, p = self.split(v)
        rm = self.rmap(p)
        if rm is None:
            self.failure = f"{self.parameter} = {p:g} is out of the parameter's range"
            return np.full(self.n, np.nan)
        self.nmaps += 1
        res = rm(x)
        if not res.ok:
            self.failure = res.outcome.reason
            return np.full(self.n, np.nan)
        return (res.x - x) / self.wc

    def why_jacobian_fails(self, v: np.ndarray) -> str:
        """The outcome of the first perturbed stride that does not return."""
        x, p = self.split(v)
        rm = self.rmap(p)
        if rm is None:
            return f"{self.parameter} = {p:g} is out of the parameter's range"
        h_rel = max(self.rtol, 1e-15) ** (1.0 / 3.0)
        for j in range(self.n):
            for sgn in (1.0, -1.0):
                e = np.zeros(self.n)
                e[j] = sgn * h_rel * max(1.0, abs(x[j]))
                res = rm(x + e)
                if not res.ok:
                    return f"a stride perturbed in {self.coords[j]} ends: {res.outcome.reason}"
        return "the parameter derivative needs strides that fail"

    def converged(self, v: np.ndarray, r: np.ndarray, tol: float) -> bool:
        x, _ = self.split(v)
        return bool(np.all(np.abs(r * self.wc) <= tol * np.maximum(1.0, np.abs(x))))

    def jac_from(self, J: np.ndarray, v: np.ndarray) -> np.ndarray | None:
        """Scaled DF from the map Jacobian J = ∂P/∂x at v (plus the
        parameter column by central differences)."""
        if not np.all(np.isfinite(J)):
            return None
        A = J[:, self.free] - np.eye(self.n)[:, self.free]
        if self.parameter:
            x, p = self.split(v)
            h = max(self.rtol, 1e-15) ** (1.0 / 3.0) * max(1.0, abs(p))
            rp, rm_ = self.rmap(p + h), self.rmap(p - h)
            if rp is None or rm_ is None:
                return None
            a, b = rp(x), rm_(x)
            self.nmaps += 2
            if not (a.ok and b.ok):
                return None
            A = np.column_stack([A, (a.x - b.x) / (2.0 * h)])
        return A / self.wc[:, None] * self.w[None, :]

    def jac(self, v: np.ndarray) -> np.ndarray | None:
        x, p = self.split(v)
        rm = self.rmap(p)
        if rm is None:
            return None
        self.nmaps += 2 * self.n
        return self.jac_from(jacobian(rm, x), v)

    def stability(self, v: np.ndarray) -> tuple[Stability, np.ndarray | None]:
        x, p = self.split(v)
        rm = self.rmap(p)
        self.nmaps += 2 * self.n
        st = stability(rm, x, conservative=self.conservative, method=self.method)
        return st, self.jac_from(st.jacobian, v)


def _multiplier_change(a: np.ndarray, b: np.ndarray) -> float:
    """Largest move of a multiplier near the unit circle (|λ| < LAMBDA_NEAR)
    between two gaits, multipliers paired by nearest assignment."""
    from scipy.optimize import linear_sum_assignment

    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        return 0.0
    cost = np.abs(a[:, None] - b[None, :])
    rows, cols = linear_sum_assignment(cost)
    near = (np.abs(a[rows]) < LAMBDA_NEAR) | (np.abs(b[cols]) < LAMBDA_NEAR)
    return float(np.max(cost[rows, cols][near])) if np.any(near) else 0.0


def _tangent(A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit null vector of the scaled DF (smallest right singular vector) and
    the singular values (padded with zeros to the number of unknowns)."""
    _, sv, vt = np.linalg.svd(A)
    full = np.zeros(A.shape[1])
    full[: len(sv)] = sv
    return vt[-1].copy(), full


@dataclass
class _Point:
    v: np.ndarray
    t: np.ndarray
    A: np.ndarray
    st: Stability
    residual: float
    T: float
    turning: tuple[str, ...] = ()  # unknowns with a turning point (extremum) here


class _Corrector:
    def __init__(self, prob: _Problem, tol: float, max_iter: int = 12) -> None:
        self.prob, self.tol, self.max_iter = prob, tol, max_iter

    def solve(
        self,
        v0: np.ndarray,
        A0: np.ndarray,
        constraint: Callable[[np.ndarray], float],
        row: np.ndarray,
    ) -> tuple[np.ndarray | None, int, str]:
        """Gauss–Newton on [F(v); c(v)] = 0 with dc/dv = ``row`` (constant),
        starting from the chord Jacobian ``A0`` with Broyden updates; the
        Jacobian is evaluated afresh whenever the residual falls too slowly."""
        prob = self.prob
        v = v0.copy()
        A = A0
        refreshes = 0
        prev = math.inf
        r_old: np.ndarray | None = None
        dv = np.zeros(prob.m)
        for it in range(1, self.max_iter + 1):
            r = prob.residual(v)
            if not np.all(np.isfinite(r)):
                return None, it, f"a stride on the way does not return: {prob.failure}"
            c = constraint(v)
            norm = float(np.max(np.abs(r)))
            if prob.converged(v, r, self.tol) and abs(c) < 1e-9:
                return v, it, "converged"
            if norm > 4.0 * prev and it > 2:
                return None, it, "the corrector diverges"
            if norm > SLOW * prev and refreshes < MAX_REFRESH:
                A_new = prob.jac(v)
                if A_new is None:
                    return (
                        None,
                        it,
                        (f"the Jacobian cannot be evaluated: {prob.why_jacobian_fails(v)}"),
                    )
                A, r_old = A_new, None
                refreshes += 1
            if r_old is not None:  # Broyden's update of the chord Jacobian
                A = A + np.outer(r - r_old - A @ dv, dv) / float(dv @ dv)
            prev, r_old = norm, r
            M = np.vstack([A, row[None, :]])
            rhs = -np.concatenate([r, [c]])
            dv = np.linalg.lstsq(M, rhs, rcond=1e-12)[0]
            v = v + dv
        return None, self.max_iter, "the corrector did not converge"


# --------------------------------------------------------------------------- walker


class _Walker:
    """Continuation in one direction from a gait."""

    def __init__(
        self,
        prob: _Problem,
        corr: _Corrector,
        start: _Point,
        sign: float,
        ds: float,
        ds_min: float,
        ds_max: float,
        bounds: dict[str, tuple[float, float]],
    ) -> None:
        self.prob, self.corr = prob, corr
        self.last = dataclasses.replace(start, t=sign * start.t)
        self.start_v = start.v.copy()
        self.ds, self.ds_min, self.ds_max = ds, ds_min, ds_max
        self.bounds = bounds
        self.points: list[_Point] = []
        self.end: End | None = None
        self.length = 0.0

    # --- helpers ----------------------------------------------------------
    def _make_point(self, v: np.ndarray, t_ref: np.ndarray) -> _Point | None:
        prob = self.prob
        st, A = prob.stability(v)
        if A is None:
            return None
        t, _ = _tangent(A)
        if float(t @ t_ref) < 0.0:
            t = -t
        x, p = prob.split(v)
        res = prob.rmap(p)(x)
        prob.nmaps += 1
        resid = float(np.max(np.abs(res.x - x))) if res.ok else math.inf
        return _Point(v, t, A, st, resid, res.T)

    def _correct_at(self, base: _Point, sigma: float) -> tuple[np.ndarray | None, int, str]:
        t = base.t
        v_pred = base.v + sigma * t
        return self.corr.solve(v_pred, base.A, lambda v: float(t @ (v - base.v)) - sigma, t)

    def _outside(self, v: np.ndarray) -> tuple[str, float] | None:
        x, p = self.prob.split(v)
        for name, (lo, hi) in self.bounds.items():
            val = p if name == self.prob.parameter else x[self.prob.coords.index(name)]
            if val < lo:
                return name, lo
            if val > hi:
                return name, hi
        return None

    def _value(self, v: np.ndarray, name: str) -> float:
        x, p = self.prob.split(v)
        return p if name == self.prob.parameter else float(x[self.prob.coords.index(name)])

    def _locate_turn(self, base: _Point, new: _Point, sigma: float, i: int) -> _Point | None:
        """Regula falsi (Illinois) for t_i = 0 between base (σ = 0) and new
        (σ = sigma): the gait where unknown i has a turning point."""
        a, fa = 0.0, base.t[i]
        b, fb = sigma, new.t[i]
        best: _Point | None = None
        side = 0
        for _ in range(30):
            c = b - fb * (b - a) / (fb - fa)
            if not (min(a, b) < c < max(a, b)):
                c = 0.5 * (a + b)
            v, _, _ = self._correct_at(base, c)
            if v is None:
                break
            pt = self._make_point(v, base.t)
            if pt is None:
                break
            fc = pt.t[i]
            best = pt
            if abs(fc) < FOLD_TOL or abs(b - a) < 1e-12 * sigma:
                break
            if np.sign(fc) == np.sign(fb):
                b, fb = c, fc
                if side == -1:
                    fa *= 0.5
                side = -1
            else:
                a, fa = c, fc
                if side == +1:
                    fb *= 0.5
                side = +1
        if best is None or abs(best.t[i]) > 1e3 * FOLD_TOL:
            return None
        best.turning = (self.prob.names[i],)
        return best

    def _turning_points(self, base: _Point, new: _Point, sigma: float) -> list[_Point]:
        """Located turning points of every unknown between base and new, in
        order along the family (the same gait for several unknowns is kept once)."""
        found: list[tuple[float, _Point]] = []
        for i in range(self.prob.m):
            ta, tb = base.t[i], new.t[i]
            if ta * tb >= 0.0 or max(abs(ta), abs(tb)) < TURN_NOISE:
                continue
            if self.prob.names[i] in base.turning:
                continue
            pt = self._locate_turn(base, new, sigma, i)
            if pt is None:
                continue
            at = float(base.t @ (pt.v - base.v))
            if not 0.0 < at < sigma:
                continue
            for k, (at_k, other) in enumerate(found):
                if abs(at_k - at) < 1e-9 * sigma:
                    found[k] = (
                        at_k,
                        dataclasses.replace(other, turning=other.turning + pt.turning),
                    )
                    break
            else:
                found.append((at, pt))
        return [pt for _, pt in sorted(found, key=lambda f: f[0])]

    def _land(self, base: _Point, new: _Point, name: str, value: float) -> _Point | None:
        """The gait on the box edge ``name`` = ``value`` between base and new."""
        va, vb = self._value(base.v, name), self._value(new.v, name)
        f = (value - va) / (vb - va) if vb != va else 1.0
        guess = base.v + f * (new.v - base.v)
        v = solve_on(self.prob, self.corr, guess, base.A, name, value)
        if v is None:
            return None
        return self._make_point(v, base.t)

    # --- one step ---------------------------------------------------------
    def step(self) -> list[_Point]:
        """Advance by one gait (more when turning points are found on the way); sets
        :attr:`end` when this direction is done."""
        base = self.last
        why = ""
        while True:
            if self.ds < self.ds_min:
                x, p = self.prob.split(base.v)
                where = ", ".join(f"{c}={v:.6g}" for c, v in zip(self.prob.coords, x, strict=True))
                if self.prob.parameter:
                    where += f", {self.prob.parameter}={p:.6g}"
                self.end = End(
                    "corrector_failed",
                    f"no gait found beyond {where} with ds down to "
                    f"{self.ds_min:g}: {why}. The family may end here (gaits "
                    "cease to exist or their strides fail); otherwise try a "
                    "smaller ds_min or ds_max, other scales, or a box that "
                    "stops before this gait",
                )
                return []
            sigma = self.ds
            v, nit, why = self._correct_at(base, sigma)
            if v is None:
                self.ds *= 0.5
                continue
            new = self._make_point(v, base.t)
            if new is None:
                why = f"the multipliers cannot be evaluated: {self.prob.why_jacobian_fails(v)}"
                self.ds *= 0.5
                continue
            if float(new.t @ base.t) < TANGENT_COS_MIN and sigma > 4 * self.ds_min:
                why = "the tangent turns too fast"
                self.ds *= 0.5
                continue
            dlam = _multiplier_change(base.st.multipliers, new.st.multipliers)
            if dlam > 4.0 * LAMBDA_TARGET and sigma > 64 * self.ds_min:
                why = "the multipliers change too fast"
                self.ds *= 0.5
                continue
            break
        # next step: aim at a turn of TURN_TARGET and a change of the
        # multipliers near the unit circle of LAMBDA_TARGET per step, fewer
        # when the corrector had to work hard
        turn = math.acos(min(1.0, float(new.t @ base.t)))
        factor = min(TURN_TARGET / max(turn, 1e-9), LAMBDA_TARGET / max(dlam, 1e-9), 2.0)
        if nit >= 7:
            factor = min(factor, 0.7)
        factor = max(factor, 0.5)
        self.ds = min(max(sigma * factor, self.ds_min), self.ds_max)
        out = self._turning_points(base, new, sigma)
        edge = self._outside(new.v)
        if edge is not None:
            landed = self._land(base, new, *edge)
            if landed is not None:
                out = [p for p in out if self._outside(p.v) is None]
                out.append(landed)
            self.end = End("box", f"left the box at {edge[0]} = {edge[1]:g}")
        elif len(self.points) > 3 and np.linalg.norm(new.v - self.start_v) < 0.5 * sigma:
            self.end = End("closed", "the family closed on itself (a loop of gaits)")
        else:
            out.append(new)
        for p in out:
            self.length += float(np.linalg.norm(p.v - self.last.v))
            self.last = p
        self.points.extend(out)
        return out


def solve_on(
    prob: _Problem,
    corr: _Corrector,
    guess: np.ndarray,
    A: np.ndarray | None,
    name: str,
    value: float,
) -> np.ndarray | None:
    """Gait of the family with unknown ``name`` at ``value`` (natural-parameter
    corrector from ``guess``), ``None`` if it does not converge."""
    if name not in prob.names:
        raise ParameterError(f"{name!r} is not an unknown of this family; known: {prob.names}")
    j = prob.names.index(name)
    target = value / prob.w[j]
    v = guess.copy()
    v[j] = target
    if A is None:
        A = prob.jac(v)
        if A is None:
            return None
    row = np.zeros(prob.m)
    row[j] = 1.0
    sol, _, _ = corr.solve(v, A, lambda u: float(u[j] - target), row)
    return sol


# --------------------------------------------------------------------------- driver


def _start_vector(model: Model, section: str, start) -> np.ndarray:
    coords = model.sections()[section].coords if section in model.sections() else None
    if coords is None:
        raise ParameterError(
            f"{model.name} has no section {section!r}; known: {', '.join(model.sections())}"
        )
    if isinstance(start, dict):
        unknown = sorted(set(start) - set(coords))
        if unknown:
            raise ParameterError(
                f"start gives unknown coordinate(s) {', '.join(unknown)}; the reduced "
                f"coordinates of {section!r} are {', '.join(coords)}"
            )
        missing = sorted(set(coords) - set(start))
        if missing:
            raise ParameterError(
                f"start misses {', '.join(missing)}; give all of {', '.join(coords)}"
            )
        start = [start[c] for c in coords]
    x = np.asarray(start, dtype=float)
    if x.shape != (len(coords),):
        raise ParameterError(f"start must have {len(coords)} entries ({', '.join(coords)})")
    check_state(x, coords, "start")
    return x


def _empty_family(prob: _Problem, model: Model, ends: tuple[End, ...], **kw) -> Family:
    n = prob.n
    return Family(
        model=model.name,
        model_type=type(model),
        params=model.params.to_dict(),
        section=prob.section,
        coords=prob.coords,
        along=prob.along,
        hold=prob.hold,
        parameter=prob.parameter,
        points=np.zeros((0, n)),
        parameter_values=None if not prob.parameter else np.zeros(0),
        multipliers=np.zeros((0, n), complex),
        trivial=np.zeros(0, int),
        max_abs=np.zeros(0),
        stable=np.zeros(0, bool),
        branch=np.zeros(0, int),
        fold=np.zeros(0, bool),
        turning=np.zeros(0, dtype=object),
        s=np.zeros(0),
        T=np.zeros(0),
        residual=np.zeros(0),
        ends=ends,
        **kw,
    )


def _branches(values: np.ndarray, fold: np.ndarray) -> np.ndarray:
    """Branch label per point: a new branch after every turning point of
    ``values`` (a located fold, or a sign change of the increments)."""
    n = len(values)
    out = np.zeros(n, dtype=int)
    if n < 2:
        return out
    d = np.sign(np.diff(values))
    b, direction = 0, 0.0
    for k in range(1, n):
        step = d[k - 1]
        if step != 0.0 and direction != 0.0 and step != direction:
            b += 1
        if step != 0.0:
            direction = step
        out[k] = b
    # a located fold belongs to the branch it ends
    for k in np.flatnonzero(fold):
        if 0 < k < n - 1 and out[k] != out[k - 1]:
            out[k] = out[k - 1]
    return out


def continue_family(
    model: Model,
    start: dict[str, float] | np.ndarray,
    along: str,
    section: str = "apex",
    hold: Sequence[str] = (),
    *,
    direction: str = "both",
    max_points: int = 200,
    ds: float = 0.02,
    ds_min: float = 1e-6,
    ds_max: float = 0.05,
    bounds: dict[str, tuple[float, float]] | None = None,
    scales: dict[str, float] | None = None,
    tol: float = 1e-10,
    refine_start: bool = True,
    rtol: float = 1e-12,
    atol: float = 1e-13,
    method: str = "auto",
    progress: Callable[[int, int, dict], None] | None = None,
    name: str | None = None,
) -> Family:
    """Follow the family of gaits of ``model`` through ``start`` along ``along``.

    ``along``: a reduced coordinate of ``section`` (the family at fixed
    parameters) or a model parameter (the family of gaits as it varies; the
    other coordinates in ``hold`` stay at their start values, e.g. the apex
    height of the SLIP when continuing in ``alpha_TD``). ``direction``:
    ``"both"``, ``"up"`` or ``"down"`` (``along`` increasing or decreasing at
    the start). ``ds``, ``ds_min``, ``ds_max``: arclength steps in scaled units
    (each unknown divided by ``scales[name]``, by default its size at the start,
    at least 1). ``bounds``: a box {name: (lo, hi)} over coordinates and the
    parameter. ``max_points``: gaits in all (both directions together).
    ``method``: how the multipliers (and the tangents) are computed, as in
    :func:`~hopsim.analysis.stability.stability` ("auto": exact variational
    Jacobians where the model has them, "fd": central differences, ~10× faster).
    ``progress(done, max_points, info)`` is called after every gait.

    The start is first made an exact gait (a fixed-point search with ``along``
    held) unless ``refine_start`` is false. A start from which no gait is found
    returns an empty family whose ``ends`` say what to try.
    """
    t_start = time.perf_counter()
    if direction not in ("both", "up", "down"):
        raise ParameterError(f"direction must be 'both', 'up' or 'down', got {direction!r}")
    if max_points < 1:
        raise ParameterError("max_points must be at least 1")
    if not 0.0 < ds_min <= ds <= ds_max < math.inf:
        raise ParameterError(f"need 0 < ds_min <= ds <= ds_max, got {ds_min}, {ds}, {ds_max}")
    check_positive("tol", tol)
    check_tolerances(float(rtol), float(atol))
    x0 = _start_vector(model, section, start)
    hold = tuple(hold)
    prob = _Problem(model, section, x0, along, hold, scales, rtol, atol, method)
    bounds = {k: (float(v[0]), float(v[1])) for k, v in (bounds or {}).items()}
    for k, (lo, hi) in bounds.items():
        if k not in prob.names:
            raise ParameterError(
                f"bounds on {k!r}, which does not vary along this family; known: "
                f"{', '.join(prob.names)}"
            )
        if not lo < hi:
            raise ParameterError(f"bounds on {k!r} need lo < hi, got ({lo}, {hi})")
        here = prob.p0 if k == prob.parameter else float(x0[prob.coords.index(k)])
        if not lo <= here <= hi:
            raise ParameterError(f"the start has {k} = {here:g}, outside its box [{lo:g}, {hi:g}]")
    corr = _Corrector(prob, tol)
    common = {
        "method": method,
        "scales": dict(zip(prob.names, prob.w.tolist(), strict=True)),
        "bounds": bounds,
        "rtol": rtol,
        "atol": atol,
        "name": name,
    }

    # the start gait
    if refine_start:
        if prob.parameter is None:
            fp = find_fixed_point(prob.rmap(math.nan), x0, hold=(*hold, along), tol=tol)
        else:
            fp = find_fixed_point(prob.rmap(prob.p0), x0, hold=hold, tol=tol)
        if not fp.converged:
            return _empty_family(prob, model, (End("start_failed", fp.message),), **common)
        x0 = fp.x
        prob.x0 = x0.copy()
    v0 = prob.u_of(x0)
    st, A = prob.stability(v0)
    if A is None:
        return _empty_family(
            prob,
            model,
            (
                End(
                    "start_failed",
                    "the multipliers of the start "
                    f"gait cannot be evaluated: {prob.why_jacobian_fails(v0)}; start "
                    "from another gait of the family",
                ),
            ),
            **common,
        )
    t0, sv = _tangent(A)
    smax = float(sv[0]) if sv[0] > 0 else 1.0
    null = int(np.sum(sv < RANK_TOL * smax))
    if null == 0:
        raise ParameterError(
            f"the start gait is isolated in the unknowns {', '.join(prob.names)} (smallest "
            f"singular value {sv[-1]:.2e} of {smax:.2e}): there is no family along "
            f"{along!r} here; continue along a model parameter instead"
        )
    if null > 1:
        free = [c for c in prob.names if c != along]
        raise ParameterError(
            f"the gaits form a {null}-dimensional set at the start: hold {null - 1} more "
            f"coordinate(s) (one of {', '.join(free)}) to follow a curve"
        )
    x_s, _ = prob.split(v0)
    res0 = prob.rmap(prob.p0)(x_s)
    start_pt = _Point(v0, t0, A, st, float(np.max(np.abs(res0.x - x_s))), res0.T)
    tj = t0[prob.index]
    if abs(tj) < FOLD_TOL:
        sign0 = 1.0
        start_pt.turning = (along,)
    else:
        sign0 = 1.0 if tj > 0 else -1.0
    signs = {"both": (+1.0, -1.0), "up": (+1.0,), "down": (-1.0,)}[direction]
    walkers = [_Walker(prob, corr, start_pt, sign0 * s, ds, ds_min, ds_max, bounds) for s in signs]
    done = 1
    if progress:
        progress(done, max_points, {"nmaps": prob.nmaps, "seconds": 0.0})
    while done < max_points:
        active = [w for w in walkers if w.end is None]
        if not active:
            break
        # advance the walker that has come the shortest way (even coverage)
        w = min(active, key=lambda w: w.length)
        new = w.step()
        done += len(new)
        if len(walkers) == 2 and new and all(x.points for x in walkers):
            a, b = walkers[0].last.v, walkers[1].last.v
            if np.linalg.norm(a - b) < 0.5 * max(w.ds, ds_min) and done > 8:
                for x in walkers:
                    x.end = End("closed", "the family closed on itself (a loop of gaits)")
        if progress and new:
            x, p = prob.split(new[-1].v)
            info = dict(zip(prob.coords, x.tolist(), strict=True))
            if prob.parameter:
                info[prob.parameter] = p
            info.update(nmaps=prob.nmaps, seconds=time.perf_counter() - t_start)
            progress(min(done, max_points), max_points, info)
    for w in walkers:
        if w.end is None:
            w.end = End(
                "max_points",
                f"stopped after {max_points} gaits in all; raise "
                "max_points or ds_max to go further",
            )

    # join: the second direction reversed, the start, the first direction
    if len(walkers) == 2:
        seq = [*reversed(walkers[1].points), start_pt, *walkers[0].points]
        ends = (walkers[1].end, walkers[0].end)
    else:
        seq = [start_pt, *walkers[0].points]
        ends = (walkers[0].end,)
    seq = seq[: max(max_points, 1)] if len(walkers) == 1 else seq
    # order the family so that it starts at its end of smaller ``along``
    vals = np.array(
        [
            prob.split(p.v)[1] if prob.parameter else prob.split(p.v)[0][prob.coords.index(along)]
            for p in seq
        ]
    )
    if len(vals) >= 2 and vals[-1] < vals[0]:
        seq, vals, ends = seq[::-1], vals[::-1], ends[::-1]
    n = prob.n
    pts = np.array([prob.split(p.v)[0] for p in seq]).reshape(-1, n)
    pvals = np.array([prob.split(p.v)[1] for p in seq]) if prob.parameter else None
    lam = np.array([p.st.multipliers for p in seq]).reshape(-1, n)
    triv = np.array([-1 if p.st.trivial is None else p.st.trivial for p in seq], dtype=int)
    vs = np.array([p.v for p in seq])
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(vs, axis=0), axis=1))])
    turning = np.array([",".join(p.turning) for p in seq], dtype=object)
    fold = np.array([along in p.turning for p in seq], dtype=bool)
    fam = Family(
        model=model.name,
        model_type=type(model),
        params=model.params.to_dict(),
        section=section,
        coords=prob.coords,
        along=along,
        hold=hold,
        parameter=prob.parameter,
        points=pts,
        parameter_values=pvals,
        multipliers=lam,
        trivial=triv,
        max_abs=np.array([p.st.max_abs for p in seq]),
        stable=np.array([p.st.stable for p in seq], dtype=bool),
        branch=_branches(vals, fold),
        fold=fold,
        turning=turning,
        s=s,
        T=np.array([p.T for p in seq]),
        residual=np.array([p.residual for p in seq]),
        ends=ends,
        seconds=time.perf_counter() - t_start,
        **common,
    )
    return fam


# --------------------------------------------------------------------------- queries


def _problem_of(family: Family, x0: np.ndarray, p0: float | None) -> _Problem:
    model = family.model_instance(p0)
    scales = dict(family.scales)
    for c in family.hold:  # held coordinates keep their stored values
        scales.setdefault(c, max(abs(float(x0[family.coords.index(c)])), SCALE_FLOOR))
    return _Problem(
        model,
        family.section,
        x0,
        family.along,
        family.hold,
        scales,
        family.rtol,
        family.atol,
        family.method,
    )


def gaits_at(family: Family, name: str, value: float, refine: bool = True) -> list[Gait]:
    """Gaits of ``family`` with column ``name`` equal to ``value``: one per
    crossing of the family through the value, in family order (see
    :meth:`Family.at`)."""
    value = float(value)
    if not math.isfinite(value):
        raise ParameterError(f"{name} must be finite, got {value}")
    col = family.values(name)
    if name in family.hold:
        raise ParameterError(f"{name!r} is held at {col[0]:g} on this family")
    hits: list[tuple[int, float]] = []
    for k in range(len(col) - 1):
        a, b = col[k] - value, col[k + 1] - value
        if a == 0.0:
            if not hits or hits[-1][0] != k - 1 or hits[-1][1] != 1.0:
                hits.append((k, 0.0))
        elif a * b < 0.0:
            hits.append((k, a / (a - b)))
    if len(col) and col[-1] == value and (not hits or hits[-1][0] != len(col) - 2):
        hits.append((len(col) - 1, 0.0))
    out: list[Gait] = []
    solvable = name in family.coords or name == family.parameter
    for k, f in hits:
        k1 = min(k + 1, len(col) - 1)
        x = family.points[k] + f * (family.points[k1] - family.points[k])
        p = None
        if family.parameter_values is not None:
            pv = family.parameter_values
            p = float(pv[k] + f * (pv[k1] - pv[k]))
        if name == family.parameter:
            p = value
        if name in family.coords:
            x[family.coords.index(name)] = value
        branch = int(family.branch[k] if f < 0.5 else family.branch[k1])
        gait = None
        if refine and solvable:
            gait = _refined_gait(family, x, p, name, value, branch)
        if gait is None:
            gait = _interpolated_gait(family, k, k1, f, x, p, branch)
        out.append(gait)
    return out


def _refined_gait(
    family: Family, x: np.ndarray, p: float | None, name: str, value: float, branch: int
) -> Gait | None:
    prob = _problem_of(family, x, p)
    corr = _Corrector(prob, 1e-10)
    v = solve_on(prob, corr, prob.u_of(x, p), None, name, value)
    if v is None:
        return None
    st, _ = prob.stability(v)
    xs, ps = prob.split(v)
    res = prob.rmap(ps)(xs)
    return Gait(
        model=family.model,
        params=dict(family.params),
        section=family.section,
        coords=family.coords,
        x=xs,
        multipliers=st.multipliers,
        trivial=st.trivial,
        max_abs=st.max_abs,
        stable=st.stable,
        residual=float(np.max(np.abs(res.x - xs))),
        T=res.T,
        parameter=family.parameter,
        parameter_value=None if family.parameter is None else ps,
        branch=branch,
        refined=True,
        family=family.name,
    )


def _interpolated_gait(
    family: Family, k: int, k1: int, f: float, x: np.ndarray, p: float | None, branch: int
) -> Gait:
    near = k if f < 0.5 else k1
    g = family.gait(near)
    return dataclasses.replace(
        g,
        x=x,
        parameter_value=p,
        branch=branch,
        refined=False,
        T=float(family.T[k] + f * (family.T[k1] - family.T[k])),
        residual=math.nan,
    )


def families_at(
    model: Model,
    parameter: str,
    seeds: Sequence[tuple[float, dict[str, float] | np.ndarray]],
    along: str,
    section: str = "apex",
    **options,
) -> list[Family]:
    """One family along ``along`` per (parameter value, start) in ``seeds``,
    e.g. SLIP families in ẋ at several touchdown angles: together they sample
    the SLIP's surface of gaits (S Fig. 18). Seeds from which no gait is found
    give empty families (see their ``ends``)."""
    out = []
    for value, start in seeds:
        m = _with_param(model, parameter, value)
        out.append(continue_family(m, start, along, section, **options))
    return out


def stride_events(
    model: Model, section: str, x: np.ndarray, rtol: float = 1e-12, atol: float = 1e-13
) -> dict[str, Event]:
    """The first event of each guard in one stride from the section point
    ``x`` until the section's guard fires again (e.g. touchdown, bottom,
    lift-off and the next apex of an apex gait): S Tables 12–16 columns."""
    sec = model.sections()[section]
    y0 = sec.lift(model.state_names, np.asarray(x, dtype=float))
    tr = simulate(model, y0, phase=sec.phase, t_end=60.0, stop_at=sec.guard, dt_sample=0.0,
                  rtol=rtol, atol=atol)  # fmt: skip
    out: dict[str, Event] = {}
    for e in tr.events:
        out.setdefault(e.guard, e)
    return out
