"""Passive gaits of the planar monopod over running speed, Stivala (2023)
§5.3.1, eq. (69)–(78), Fig. 60–62.

Three sets of touchdown (TD⁺) states, one per speed ẋ0, each judged by the
error after one step ‖ξ1 − ξ0‖, ξ = (ẋ_c, ż_c, α, α̇, φ, φ̇) just after the
touchdowns, plain 2-norm (CONVENTIONS.md, "Hopper section"):

* **approximate** (S Fig. 60, blue): the parametrization (69)–(78) with ż0 from
  eq. (74); for each ẋ0 the α0 of the smallest error;
* **three-parameter** (S Fig. 60, red): the same parametrization for φ0, φ̇0, α̇0
  and ṙ0 (eq. (75)–(78)) with (α0, ż0) optimized for each ẋ0 (S optimizes
  (ẋ0, α0, ż0)); its error is small but not zero, because (76)–(77) force a zero
  flight angular momentum that exact passive gaits do not have (CONVENTIONS.md);
* **exact**: full-state fixed points of the TD⁺ return map (S eq. (3)). The
  touchdown loss (58) is quadratic in μ_TD, so the passive gaits form a family
  with a multiplier 1 (CONVENTIONS.md, "Families, not points"); a gait of the
  family is found with α held (:func:`gait_at_alpha`) and the one of speed ẋ0 by
  solving ẋ0(α) = ẋ0 for α (:func:`gait_at_speed`). The family as a whole is
  followed by pseudo-arclength continuation in α (:func:`exact_family`), which
  gives the root loci of S Fig. 62 and says where the family ends and why.

S Fig. 61 flies two of these starts passively until they fall
(:func:`fly_passive`); step counts depend on the digits kept (CONVENTIONS.md).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from scipy.optimize import least_squares, minimize_scalar, newton

from ..analysis.continuation import Family, continue_family
from ..analysis.fixed_points import FixedPoint, find_fixed_point
from ..analysis.return_map import ReturnMap
from ..analysis.stability import Stability, stability
from ..analysis.sweep import parse_values
from ..hybrid import simulate
from ..params import ParameterError

if TYPE_CHECKING:
    from ..hybrid.trajectory import Trajectory
    from ..models.monopod import Monopod

SECTION = "touchdown"  # TD⁺, after the impact (S Fig. 60)
XI = ("xd_c", "zd_c", "alpha", "alphad", "phi", "phid")  # ξ of S Fig. 60
SETS = ("approximate", "three-parameter", "exact")
N_SCAN = 81  # touchdown angles scanned per speed before the approximate α0 is refined
SPEED_TOL = 1e-11  # m/s: |ẋ0(α) − ẋ0| of an exact gait of given speed
FALL_RESIDUAL = 1e3  # one-step residual of a stride that does not return
PATH_DT = 2e-3  # s: sample spacing of the flights whose paths S Fig. 61 draws


# --------------------------------------------------------------------------- options


@dataclass(frozen=True)
class Options:
    """The ``[passive-gaits]`` table of a scenario.

    ``speeds``: the ẋ0 grid (:func:`~hopsim.analysis.sweep.parse_values` text,
    e.g. ``"0.2:3.0:29"``); ``alpha_max``: the largest touchdown angle scanned
    for the approximate gait and the edge of the family's box; ``max_points``:
    gaits of the continued family; ``t_fly``: the longest passive flight of
    S Fig. 61; ``approximate_gait`` and ``numerical_gait``: the printed starts
    of S Fig. 61 (``xd_c``, ``alpha``, ``zd_c``)."""

    speeds: tuple[float, ...] = tuple(np.round(np.linspace(0.2, 3.0, 29), 12).tolist())
    alpha_max: float = 1.2
    max_points: int = 400
    t_fly: float = 60.0
    approximate_gait: tuple[float, float, float] = (1.520, 0.213, -0.887)
    numerical_gait: tuple[float, float, float] = (1.530, 0.202, -0.946)

    @classmethod
    def parse(
        cls, table: dict[str, Any], where: str = "[passive-gaits]", model: type | None = None
    ) -> Options:
        """Validate a scenario's table (and that ``model`` has the approximate
        passive gait of eq. (69)–(78)); errors name the key to fix."""
        if model is not None and not hasattr(model, "approximate_passive_gait"):
            raise ParameterError(
                f"{where}: passive gaits need the monopod's approximate passive gait "
                f"(S eq. (69)–(78)); model {getattr(model, 'name', model)!r} has none"
            )
        known = [f.name for f in dataclasses.fields(cls)]
        unknown = sorted(set(table) - set(known))
        if unknown:
            raise ParameterError(f"{where}: unknown key(s) {unknown}; known: {known}")
        out: dict[str, Any] = {}
        if "speeds" in table:
            text = table["speeds"]
            text = ",".join(map(str, text)) if isinstance(text, list) else str(text)
            speeds = tuple(parse_values(text, f"{where} speeds"))
            if min(speeds) <= 0.0:
                raise ParameterError(
                    f"{where}: speeds must be > 0 m/s (ẋ0 = 0 is hopping in place, "
                    f"where the family meets its mirror image), got {min(speeds)}"
                )
            out["speeds"] = tuple(sorted(round(v, 12) for v in speeds))  # 1.5, not 1.4999…
        for key in ("alpha_max", "t_fly"):
            if key in table:
                out[key] = _number(table[key], f"{where} {key}", 0.0)
        if "max_points" in table:
            out["max_points"] = int(_number(table["max_points"], f"{where} max_points", 1.0))
        for key in ("approximate_gait", "numerical_gait"):
            if key in table:
                out[key] = _start(table[key], f"{where} {key}")
        opts = cls(**out)
        if opts.alpha_max > math.pi / 2:
            raise ParameterError(f"{where}: alpha_max must be at most π/2 (the leg horizontal)")
        return opts


def _number(value: Any, where: str, lo: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(f"{where} must be a number, got {value!r}")
    if not (math.isfinite(value) and value > lo):
        raise ParameterError(f"{where} must be finite and > {lo:g}, got {value!r}")
    return float(value)


def _start(value: Any, where: str) -> tuple[float, float, float]:
    keys = ("xd_c", "alpha", "zd_c")
    if not isinstance(value, dict) or set(value) != set(keys):
        raise ParameterError(f"{where} must be a table of exactly {', '.join(keys)}")
    xd, alpha, zd = (_number(value[k], f"{where} {k}", -math.inf) for k in keys)
    return xd, alpha, zd


# --------------------------------------------------------------------------- one step


class OneStep:
    """The TD⁺ return map of ``model`` and the error after one step."""

    def __init__(self, model: Monopod) -> None:
        self.model = model
        self.rmap = ReturnMap(model, SECTION)
        names = model.state_names
        self._xi = [names.index(n) for n in XI]
        self._xd = names.index("xd_c")
        self._zd = names.index("zd_c")

    def xi(self, y: np.ndarray) -> np.ndarray:
        """ξ of a full state (or of each row of an array of states)."""
        return np.asarray(y)[..., self._xi]

    def _delta(self, y0: np.ndarray) -> np.ndarray | None:
        """ξ1 − ξ0 after one stride from the TD⁺ state ``y0``; None if it falls."""
        r = self.rmap(self.rmap.section.reduce(self.model.state_names, y0))
        return self.xi(r.y) - self.xi(y0) if r.ok else None

    def residual(self, y0: np.ndarray) -> np.ndarray:
        """ξ1 − ξ0, a large residual for a stride that falls (for least squares)."""
        d = self._delta(y0)
        return np.full(len(XI), FALL_RESIDUAL) if d is None else d

    def error(self, y0: np.ndarray) -> float:
        """‖ξ1 − ξ0‖ (S Fig. 60, lower plot); inf for a stride that falls."""
        d = self._delta(y0)
        return math.inf if d is None else float(np.linalg.norm(d))

    def speed(self, y0: np.ndarray) -> tuple[float, float]:
        """(ẋ0, ż0) of a TD⁺ state."""
        return float(y0[self._xd]), float(y0[self._zd])


# --------------------------------------------------------------------------- the three sets


@dataclass(frozen=True)
class GaitRow:
    """One start of one set at one speed: its TD⁺ state ``y0``, its one-step
    error and, for exact gaits, the fixed point and its multipliers."""

    kind: str
    xd_c: float
    alpha: float
    zd_c: float
    error: float
    y0: np.ndarray = field(repr=False)
    converged: bool = True
    message: str = ""
    stability: Stability | None = field(default=None, repr=False)

    def summary(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "xd_c": self.xd_c,
            "alpha": self.alpha,
            "zd_c": self.zd_c,
            "error_after_one_step": _finite_or_none(self.error),
        }
        if self.kind == "exact":
            out["converged"] = self.converged
            out["message"] = self.message
            if self.stability is not None:
                out.update(self.stability.summary())
        return out


def _finite_or_none(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def approximate_gait(step: OneStep, xd: float, alpha_max: float = 1.2) -> GaitRow:
    """S Fig. 60 (blue): the start of eq. (69)–(78), ż0 from eq. (74), whose α0
    minimizes ‖ξ1 − ξ0‖ at speed ``xd``: a scan of [0, ``alpha_max``] and
    Brent's method between the neighbours of the best angle."""
    model = step.model

    def err(a: float) -> float:
        return step.error(model.approximate_passive_gait(xd, a))

    grid = np.linspace(0.0, alpha_max, N_SCAN)
    k = int(np.argmin([err(a) for a in grid]))
    lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, N_SCAN - 1)]
    best = minimize_scalar(err, bounds=(lo, hi), method="bounded", options={"xatol": 1e-10})
    alpha = float(best.x)
    y0 = model.approximate_passive_gait(xd, alpha)
    return GaitRow("approximate", xd, alpha, step.speed(y0)[1], err(alpha), y0)


def three_parameter_gait(step: OneStep, xd: float, guess: tuple[float, float]) -> GaitRow:
    """S Fig. 60 (red): (α0, ż0) minimizing ‖ξ1 − ξ0‖ at speed ``xd`` with the
    other TD⁺ coordinates from eq. (75)–(78) (Levenberg–Marquardt on ξ1 − ξ0
    from ``guess`` = (α0, ż0))."""
    model = step.model
    sol = least_squares(
        lambda v: step.residual(model.approximate_passive_gait(xd, v[0], v[1])),
        np.asarray(guess, dtype=float),
        method="lm",
        xtol=1e-15,
        ftol=1e-15,
        gtol=1e-15,
        x_scale="jac",
    )
    y0 = model.approximate_passive_gait(xd, sol.x[0], sol.x[1])
    return GaitRow("three-parameter", xd, float(sol.x[0]), float(sol.x[1]), step.error(y0), y0)


def gait_at_alpha(rmap: ReturnMap, alpha: float, guess: np.ndarray) -> FixedPoint:
    """The exact passive gait with touchdown angle ``alpha``: a fixed point of
    the TD⁺ map with α held (the family's free coordinate), from ``guess``."""
    x0 = np.asarray(guess, dtype=float).copy()
    x0[rmap.section.index("alpha")] = alpha
    return find_fixed_point(rmap, x0, hold=("alpha",))


def passive_gait(
    model: Monopod, alpha: float, xd_c: float, zd_c: float | None = None
) -> np.ndarray:
    """The TD⁺ state of an exact passive gait of ``model`` without joint
    damping: the full-state fixed point at the touchdown section with α held
    at ``alpha`` (the gaits form a family), searched from the approximate
    gait at (``xd_c``, ``alpha``, ``zd_c``) (S §5.3.1; CONVENTIONS.md: the
    thesis's own "exact" gaits are near-periodic only). Raises with the
    search's message when no gait is found there. A scenario names it as a
    ``[start]`` method (:data:`hopsim.studies.STARTS`)."""
    passive = type(model)(model.params.replace(C_h=0.0, C_r=0.0))
    rmap = ReturnMap(passive, SECTION)
    start = passive.approximate_passive_gait(xd_c, alpha, zd_c)
    fp = gait_at_alpha(rmap, alpha, rmap.section.reduce(model.state_names, start))
    if not fp.converged:
        raise ParameterError(
            f"no passive gait found at alpha = {alpha}, from xd_c = {xd_c}: {fp.message}"
        )
    return rmap.lift(fp.x)


def gait_at_speed(step: OneStep, xd: float, guess: np.ndarray) -> GaitRow:
    """The exact passive gait of speed ``xd`` at TD⁺: ẋ0(α) = ``xd`` solved for α
    by the secant method, each ẋ0(α) from :func:`gait_at_alpha` warm-started at
    the last gait; ``guess`` is a reduced TD⁺ state near it."""
    rmap = step.rmap
    ia = rmap.section.index("alpha")
    a0 = float(guess[ia])
    last = [gait_at_alpha(rmap, a0, guess)]  # the latest gait, the next warm start

    def speed_error(a: float) -> float:
        fp = gait_at_alpha(rmap, float(a), last[-1].x)
        if not fp.converged:
            return math.nan
        last.append(fp)
        return step.speed(rmap.lift(fp.x))[0] - xd

    message = ""
    try:
        alpha = float(newton(speed_error, a0, x1=a0 * (1.0 + 1e-3) + 1e-6, tol=1e-14, maxiter=50))
    except (RuntimeError, ValueError, OverflowError) as err:
        alpha, message = math.nan, str(err)
    fp = gait_at_alpha(rmap, alpha, last[-1].x) if math.isfinite(alpha) else last[-1]
    miss = abs(step.speed(rmap.lift(fp.x))[0] - xd)
    ok = fp.converged and miss < SPEED_TOL
    if not ok:
        message = (
            f"no exact gait of speed {xd:g} m/s near α = {a0:.4g} (speed missed by "
            f"{miss:.2e} m/s; {message or fp.message})"
        )
    y0 = rmap.lift(fp.x)
    st = stability(rmap, fp.x, conservative=step.model.gait_families) if ok else None
    return GaitRow(
        "exact",
        xd,
        float(fp.x[ia]),
        step.speed(y0)[1],
        step.error(y0),
        y0,
        converged=ok,
        message=message or fp.message,
        stability=st,
    )


def gaits_at(step: OneStep, xd: float, alpha_max: float) -> dict[str, GaitRow]:
    """The three gaits of S Fig. 60 at speed ``xd``, by set: the approximate
    gait seeds the three-parameter search, which seeds the exact gait."""
    approx = approximate_gait(step, xd, alpha_max)
    three = three_parameter_gait(step, xd, (approx.alpha, approx.zd_c))
    guess = step.rmap.section.reduce(step.model.state_names, three.y0)
    return {
        "approximate": approx,
        "three-parameter": three,
        "exact": gait_at_speed(step, xd, guess),
    }


def gait_sets(step: OneStep, speeds: tuple[float, ...], alpha_max: float) -> dict[str, list]:
    """The three sets of S Fig. 60, one gait per speed each (:func:`gaits_at`)."""
    rows = [gaits_at(step, xd, alpha_max) for xd in speeds]
    return {k: [r[k] for r in rows] for k in SETS}


# --------------------------------------------------------------------------- the family


def exact_family(
    step: OneStep, start: GaitRow, alpha_max: float, max_points: int
) -> tuple[Family, np.ndarray]:
    """The family of exact passive gaits through ``start`` by pseudo-arclength
    continuation in α on α ∈ [0, ``alpha_max``] (α = 0: hopping in place; the
    family goes on to negative speeds as its mirror image), with the multipliers
    of every gait (S Fig. 62) and the speed ẋ0 of each."""
    x0 = step.rmap.section.reduce(step.model.state_names, start.y0)
    fam = continue_family(
        step.model,
        x0,
        along="alpha",
        section=SECTION,
        bounds={"alpha": (0.0, alpha_max)},
        max_points=max_points,
        method="fd",
    )
    speeds = np.array([step.speed(step.rmap.lift(x))[0] for x in fam.points])
    return fam, speeds


def family_summary(fam: Family, speeds: np.ndarray) -> dict[str, Any]:
    """Where the family exists (speed and α ranges) and how each end came
    about, with the gait there."""
    if not len(fam):
        return {"n_gaits": 0, "ends": [e.summary() for e in fam.ends]}
    ends = []
    for e, k in zip(fam.ends, (0, len(fam) - 1), strict=False):
        ends.append({**e.summary(), "alpha": float(fam.points[k, 0]), "xd_c": float(speeds[k])})
    return {
        "n_gaits": len(fam),
        "speed_range": [float(speeds.min()), float(speeds.max())],
        "alpha_range": [float(fam.points[:, 0].min()), float(fam.points[:, 0].max())],
        "max_abs_range": [float(np.nanmin(fam.max_abs)), float(np.nanmax(fam.max_abs))],
        "all_unstable": bool(np.all(fam.max_abs > 1.0)),
        "ends": ends,
        "seconds": fam.seconds,
    }


# --------------------------------------------------------------------------- S Fig. 61


@dataclass(frozen=True)
class Flight:
    """A passive run from a TD⁺ start until it falls or ``t_fly`` passes."""

    label: str
    start: dict[str, float]
    traj: Trajectory = field(repr=False)
    distances: np.ndarray = field(repr=False)

    @property
    def fell(self) -> bool:
        return not self.traj.outcome.ok

    @property
    def steps(self) -> int:
        """Completed steps (lift-offs) before the run ended."""
        return len(self.traj.events_of("liftoff"))

    def summary(self) -> dict[str, Any]:
        return {
            "label": self.label,
            "start": self.start,
            "steps": self.steps,
            "fell": self.fell,
            "outcome": self.traj.outcome.to_dict(),
            "duration": self.traj.t_final - self.traj.t_start,
        }


def fly_passive(
    step: OneStep, label: str, y0: np.ndarray, t_fly: float, dt_sample: float = 0.0
) -> Flight:
    """S Fig. 61: the passive robot from the TD⁺ state ``y0``, and the distance
    ‖ξ_k − ξ_0‖ of every later touchdown from the start (how the unstable gait
    is left)."""
    traj = simulate(step.model, y0, phase="stance", t_end=t_fly, dt_sample=dt_sample)
    td = traj.event_states("touchdown", after=True)
    dist = np.linalg.norm(step.xi(td) - step.xi(y0), axis=1) if td.size else np.zeros(0)
    xd, zd = step.speed(y0)
    start = {"xd_c": xd, "alpha": float(y0[step.model.state_names.index("alpha")]), "zd_c": zd}
    return Flight(label, start, traj, dist)


# --------------------------------------------------------------------------- all


@dataclass
class PassiveGaits:
    """Everything of S Fig. 60–62 for one monopod."""

    model: Monopod
    options: Options
    sets: dict[str, list[GaitRow]]
    family: Family
    family_speeds: np.ndarray
    flights: dict[str, Flight]
    step: OneStep = field(repr=False)

    def at(self, kind: str, xd: float) -> GaitRow:
        """The gait of set ``kind`` at speed ``xd``: a grid row, or computed."""
        for row in self.sets[kind]:
            if abs(row.xd_c - xd) < 1e-9:
                return row
        return gaits_at(self.step, xd, self.options.alpha_max)[kind]

    def metric(self, key: str) -> float:
        """A number by name, for ``[[compare]]`` rows:

        ``SET:NAME@SPEED`` (SET one of :data:`SETS`; NAME ``alpha``, ``zd_c``,
        ``error`` or, for exact gaits, ``max_abs``), ``steps:LABEL`` (steps of
        the flight LABEL before it ended), ``exact:all_unstable`` (1 if every
        exact gait of the grid has max |λ| > 1), ``exact:min_max_abs``."""
        head, _, rest = key.partition(":")
        if head == "steps" and rest in self.flights:
            return float(self.flights[rest].steps)
        exact = [r for r in self.sets["exact"] if r.stability is not None]
        if key == "exact:all_unstable":
            return float(bool(exact) and all(r.stability.max_abs > 1.0 for r in exact))
        if key == "exact:min_max_abs":
            return min((r.stability.max_abs for r in exact), default=math.nan)
        name, _, speed = rest.partition("@")
        if head in SETS and speed and name in ("alpha", "zd_c", "error", "max_abs"):
            row = self.at(head, float(speed))
            if name == "max_abs":
                return row.stability.max_abs if row.stability is not None else math.nan
            return float(getattr(row, name))
        raise ParameterError(
            f"unknown passive-gaits quantity {key!r}; use SET:NAME@SPEED (SET in "
            f"{', '.join(SETS)}; NAME alpha, zd_c, error, max_abs), steps:LABEL (LABEL in "
            f"{', '.join(self.flights)}), exact:all_unstable or exact:min_max_abs"
        )

    def table(self) -> list[dict[str, float]]:
        """One row per grid speed: α0, ż0 and the one-step error of each set and
        max |λ| (without the trivial multiplier) of the exact gait."""
        rows = []
        for i, xd in enumerate(self.options.speeds):
            row = {"xd_c": float(xd)}
            for kind in SETS:
                r = self.sets[kind][i]
                row.update({f"{kind}:alpha": r.alpha, f"{kind}:zd_c": r.zd_c})
                row[f"{kind}:error"] = r.error
            st = self.sets["exact"][i].stability
            row["exact:max_abs"] = st.max_abs if st is not None else math.nan
            rows.append(row)
        return rows

    def summary(self) -> dict[str, Any]:
        return {
            "speeds": list(self.options.speeds),
            "sets": {k: [r.summary() for r in rows] for k, rows in self.sets.items()},
            "family": family_summary(self.family, self.family_speeds),
            "flights": {k: f.summary() for k, f in self.flights.items()},
        }


def passive_gaits(model: Monopod, options: Options | None = None) -> PassiveGaits:
    """S §5.3.1: the three sets of Fig. 60 on the speed grid, the exact family
    with its multipliers (Fig. 62) and the passive flights of Fig. 61 (the
    printed approximate and numerical gaits and our exact gait at the numerical
    gait's speed)."""
    opts = options or Options()
    step = OneStep(model)
    sets = gait_sets(step, opts.speeds, opts.alpha_max)
    exact_num = gaits_at(step, opts.numerical_gait[0], opts.alpha_max)["exact"]
    family, speeds = exact_family(step, exact_num, opts.alpha_max, opts.max_points)
    starts = {
        "approximate": model.approximate_passive_gait(*opts.approximate_gait),
        "numerical": model.approximate_passive_gait(*opts.numerical_gait),
    }
    flights = {k: fly_passive(step, k, y0, opts.t_fly, PATH_DT) for k, y0 in starts.items()}
    flights["exact"] = fly_passive(step, "exact", exact_num.y0, opts.t_fly)
    return PassiveGaits(model, opts, sets, family, speeds, flights, step)
