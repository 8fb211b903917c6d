"""Auto-stabilisation of the SLIP (S §4.1.3, Fig. 17–18).

From an initial apex (ẋ0, z0) at touchdown angle α_TD the apex return map is
iterated up to ``strides`` times; a point has *converged* when two successive
apex states agree to ``tol`` (max-norm), has *fallen* when a stride ends in
anything but a return to the apex (status ≠ 0: a fall, no touchdown, ...), and
is *not converged* otherwise. The apex where it stopped is its final gait: for
converged points a stable periodic gait of the SLIP, and the set of them over
all initial conditions is the gait surface of Fig. 18.

The iteration runs in compiled code: :func:`iterate_section_map` is one numba
loop over points and strides that calls the jitted section map of
:mod:`hopsim.hybrid.compiled` (one Python call per chunk of points, not per
stride). It repeats exactly what :class:`~hopsim.analysis.return_map.ReturnMap` does per call
(lift the reduced point, map, reduce), so its apexes equal those of iterating
``ReturnMap`` in Python, bit for bit.

:func:`basin_task` is the sweep task (:mod:`hopsim.analysis.sweep`) with its chunk form;
:func:`run_basin` runs a whole (α_TD × ẋ0 × z0) grid.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..analysis.return_map import ReturnMap
from ..analysis.sweep_task import batched
from ..hybrid import kernel_cache
from ..hybrid.compiled import SectionMap
from ..hybrid.validation import check_tolerances
from ..models.slip import DXC as _XD
from ..models.slip import SLIP
from ..models.slip import ZC as _Z
from ..params import ParameterError
from . import slip_basin_template as basin_template

if TYPE_CHECKING:
    import pyarrow as pa

    from ..analysis.sweep import Grid, SweepResult

INVALID_START = -1  # status of an initial apex the model cannot start from (foot below ground)

# the sweep constants of the basin task and their defaults
DEFAULTS: dict[str, float | int] = {
    "strides": 30,
    "tol": 1e-8,
    "rtol": 1e-12,
    "atol": 1e-13,
    "t_max": 60.0,
}
MODEL_PARAMS = ("m", "K_r", "r0", "g")  # SLIP parameters a sweep may set (or sweep)
AXES = ("alpha_TD", "xd0", "z0")
COLUMNS = ("converged", "fell", "status", "strides", "xd", "z", "T", "delta")


# --------------------------------------------------------------------------- compiled iteration


@dataclass(frozen=True)
class Iteration:
    """Per point: the last apex reached (reduced), the status of the stride
    that stopped the iteration (0 unless it failed), strides completed, whether
    it converged, the last step max|x_k − x_{k−1}| and the last return time."""

    x: np.ndarray
    status: np.ndarray
    strides: np.ndarray
    converged: np.ndarray
    delta: np.ndarray
    T: np.ndarray

    @property
    def fell(self) -> np.ndarray:
        return self.status > 0


def _loop_for(section_map: SectionMap):
    """The jitted point × stride loop around ``section_map``'s compiled map
    (:mod:`.slip_basin_template`, compiled once per machine and system)."""
    return kernel_cache.load(basin_template, {"SECTION_MAP": section_map.compiled}).loop


def _per_point(value: Any, n: int, name: str, dtype) -> np.ndarray:
    arr = np.broadcast_to(np.asarray(value, dtype=dtype), (n,)).copy()
    if arr.shape != (n,):
        raise ParameterError(f"{name}: need one value or one per point ({n})")
    return arr


def iterate_section_map(
    rmap: ReturnMap,
    y0: np.ndarray,
    p: np.ndarray | None = None,
    strides: int | np.ndarray = 30,
    tol: float | np.ndarray = 1e-8,
    *,
    rtol: float | np.ndarray | None = None,
    atol: float | np.ndarray | None = None,
    t_max: float | np.ndarray | None = None,
) -> Iteration:
    """Iterate ``rmap``'s section map from each row of ``y0`` (full states,
    lifts of section points: only the section's reduced coordinates change
    from stride to stride, the others keep their lift values), with parameter
    rows ``p`` (default: the map's), up to ``strides`` strides or until a step
    is at most ``tol``. Scalars or one value per point; tolerances and time
    limit default to the map's."""
    sec = rmap.section
    if sec.complete is not None:
        raise ParameterError(
            f"section {sec.name!r} fills coordinates from the reduced ones; "
            "iterate it with ReturnMap instead"
        )
    y0 = np.ascontiguousarray(np.atleast_2d(np.asarray(y0, dtype=float)))
    n = y0.shape[0]
    if y0.shape[1] != rmap.model.system.n:
        raise ParameterError(f"y0 rows must be full states of {rmap.model.system.n} coordinates")
    p = np.tile(rmap.p, (n, 1)) if p is None else np.atleast_2d(np.asarray(p, dtype=float))
    p = np.ascontiguousarray(p)
    if p.shape != (n, rmap.p.size):
        raise ParameterError(f"p must have one row of {rmap.p.size} parameters per point")
    idx = rmap.coord_index
    strides = _per_point(strides, n, "strides", np.int64)
    tol = _per_point(tol, n, "tol", float)
    rtol = _per_point(rmap.rtol if rtol is None else rtol, n, "rtol", float)
    atol = _per_point(rmap.atol if atol is None else atol, n, "atol", float)
    t_max = _per_point(rmap.t_max if t_max is None else t_max, n, "t_max", float)
    X = np.empty((n, idx.size))
    st, ns = np.empty(n, np.int64), np.empty(n, np.int64)
    conv, delta, T = np.empty(n, np.bool_), np.empty(n), np.empty(n)
    loop = _loop_for(rmap.section_map)
    loop(
        y0,
        np.int64(rmap.mode0),
        np.int64(rmap.section_map.stop),
        rmap.section_map.enabled,
        p,
        idx,
        rmap.coord_is_angle,
        bool(sec.after),
        strides,
        tol,
        t_max,
        rtol,
        atol,
        X,
        st,
        ns,
        conv,
        delta,
        T,
    )
    return Iteration(X, st, ns, conv, delta, T)


def iterate_return_map(
    rmap: ReturnMap, x0: np.ndarray, strides: int | np.ndarray = 30, tol: float = 1e-8
) -> Iteration:
    """:func:`iterate_section_map` from reduced points ``x0`` (rows) of ``rmap``."""
    x0 = np.atleast_2d(np.asarray(x0, dtype=float))
    return iterate_section_map(rmap, np.array([rmap.lift(x) for x in x0]), None, strides, tol)


# --------------------------------------------------------------------------- the sweep task


def _slip(alpha: float, params: tuple[tuple[str, float], ...]):
    """(model, return map, packed parameters, apex lift template)."""
    model = SLIP(alpha_TD=alpha, **dict(params))
    rm = ReturnMap(model, "apex")
    assert rm.coords == ("xd_c", "z_c"), rm.coords  # the columns xd, z below
    return model, rm, model.pack(), rm.lift(np.zeros(len(rm.coords)))


def _check_point(pt: Mapping[str, Any]) -> None:
    known = {*AXES, *DEFAULTS, *MODEL_PARAMS}
    unknown = sorted(set(pt) - known)
    if unknown:
        raise ParameterError(
            f"basin sweep: unknown name(s) {', '.join(unknown)}; known: {', '.join(sorted(known))}"
        )
    missing = [a for a in AXES if a not in pt]
    if missing:
        raise ParameterError(f"basin sweep: every point needs {', '.join(missing)}")


def basin_batch(points: Sequence[Mapping[str, Any]]) -> dict[str, np.ndarray]:
    """Columns of :data:`COLUMNS` for initial apexes ``points`` (dicts with
    alpha_TD, xd0, z0 and optionally the :data:`DEFAULTS` and
    :data:`MODEL_PARAMS`), one compiled call for all of them.

    ``status``: 0 returned every stride; a :class:`~hopsim.Status` code if a
    stride failed (``fell``); −1 if the start is inadmissible (foot below the
    ground), with nothing iterated. ``xd``, ``z``: the last apex reached (the
    final gait if ``converged``), ``T`` its stride time, ``delta`` the last step."""
    n = len(points)
    if n == 0:
        return {c: np.zeros(0) for c in COLUMNS}
    first = None
    y0 = np.empty((n, 8))
    p = np.empty((n, 8))
    opts = {k: np.empty(n, dtype=np.int64 if k == "strides" else float) for k in DEFAULTS}
    invalid = np.zeros(n, dtype=np.bool_)
    slips: dict[tuple, tuple] = {}  # one model per (alpha_TD, parameters) in this batch
    for i, pt in enumerate(points):
        _check_point(pt)
        key = (float(pt["alpha_TD"]), tuple((k, float(pt[k])) for k in MODEL_PARAMS if k in pt))
        if key not in slips:
            slips[key] = _slip(*key)
        model, rm, packed, template = slips[key]
        if first is None:
            first = rm
        y = template.copy()
        y[_XD], y[_Z] = float(pt["xd0"]), float(pt["z0"])
        y0[i], p[i] = y, packed
        for k, default in DEFAULTS.items():
            opts[k][i] = pt.get(k, default)
        try:
            model.validate_state(y, rm.mode0)
        except ParameterError:
            invalid[i] = True
    if np.any(opts["strides"] < 0) or np.any(opts["tol"] < 0):
        raise ParameterError("basin sweep: strides and tol must be >= 0")
    strides = np.where(invalid, 0, opts["strides"])
    it = iterate_section_map(
        first,
        y0,
        p,
        strides,
        opts["tol"],
        rtol=opts["rtol"],
        atol=opts["atol"],
        t_max=opts["t_max"],
    )
    status = np.where(invalid, INVALID_START, it.status)
    return {
        "converged": it.converged,
        "fell": status > 0,
        "status": status.astype(np.int64),
        "strides": it.strides,
        "xd": it.x[:, 0],
        "z": it.x[:, 1],
        "T": it.T,
        "delta": it.delta,
    }


@batched(basin_batch)
def basin_task(point: Mapping[str, Any]) -> dict[str, Any]:
    """One initial apex of the SLIP basin sweep (see :func:`basin_batch`)."""
    cols = basin_batch([point])
    return {k: v[0].item() for k, v in cols.items()}


def warm_up() -> None:
    """Load the kernels a basin chunk runs (the section map and the stride
    loop), with one stride from one apex: a sweep worker does this while its
    sweep starts (:func:`hopsim.processes.start_early`)."""
    basin_batch([{"alpha_TD": 0.35, "xd0": 3.0, "z0": 0.3, "strides": 1}])


def basin_grid(alphas: Sequence[float], xd0: Sequence[float], z0: Sequence[float]) -> Grid:
    """The (α_TD × ẋ0 × z0) product grid, z0 fastest."""
    from ..analysis.sweep import Grid

    return Grid.product(alpha_TD=alphas, xd0=xd0, z0=z0)


def run_basin(
    alphas: Sequence[float],
    xd0: Sequence[float],
    z0: Sequence[float],
    out: str | os.PathLike,
    *,
    strides: int = 30,
    tol: float = 1e-8,
    rtol: float = 1e-12,
    atol: float = 1e-13,
    params: Mapping[str, float] | None = None,
    **sweep_kw: Any,
) -> SweepResult:
    """The SLIP auto-stabilisation sweep over ``alphas × xd0 × z0`` into
    ``out`` (see :func:`~hopsim.analysis.sweep.run_sweep` for ``workers``, ``scheduler``,
    ``chunk_size``, ``restart``, ``progress``). ``params``: SLIP parameters
    other than α_TD (S Table 3 by default)."""
    if int(strides) < 1:
        raise ParameterError(f"strides must be >= 1, got {strides}")
    if not tol > 0:
        raise ParameterError(f"tol must be > 0, got {tol}")
    check_tolerances(float(rtol), float(atol))
    params = dict(params or {})
    bad = sorted(set(params) - set(MODEL_PARAMS))
    if bad:
        raise ParameterError(f"unknown SLIP parameter(s) {', '.join(bad)}; known: {MODEL_PARAMS}")
    SLIP(**params)  # check the values here, not in every worker
    for a in alphas:
        SLIP(alpha_TD=float(a), **params)
    constants = {
        "strides": int(strides),
        "tol": float(tol),
        "rtol": float(rtol),
        "atol": float(atol),
        **{k: float(v) for k, v in params.items()},
    }
    sweep_kw.setdefault("label", "basin")
    from ..analysis.sweep import run_sweep

    return run_sweep(basin_task, basin_grid(alphas, xd0, z0), out, constants=constants, **sweep_kw)


# --------------------------------------------------------------------------- tables


def columns(table: pa.Table, names: Sequence[str] | None = None) -> dict[str, np.ndarray]:
    """Columns of a results table as NumPy arrays."""
    names = table.column_names if names is None else names
    return {c: table.column(c).to_numpy(zero_copy_only=False) for c in names}


def gait_surface(table: pa.Table) -> dict[str, np.ndarray]:
    """The converged gaits (S Fig. 18): α_TD, apex speed ẋ_AP and height z_AP."""
    c = columns(table, ["alpha_TD", "xd", "z", "converged"])
    ok = c["converged"].astype(bool)
    return {"alpha_TD": c["alpha_TD"][ok], "xd_AP": c["xd"][ok], "z_AP": c["z"][ok]}


def summarize(table: pa.Table) -> dict[str, Any]:
    """Counts per α_TD (converged, fell, not converged, invalid start) and the
    range of the converged gaits."""
    c = columns(table, ["alpha_TD", "converged", "fell", "status", "strides", "xd", "z"])
    out: dict[str, Any] = {"points": int(table.num_rows), "per_alpha": []}
    for a in np.unique(c["alpha_TD"]):
        sel = c["alpha_TD"] == a
        conv = sel & c["converged"].astype(bool)
        fell = sel & c["fell"].astype(bool)
        invalid = sel & (c["status"] == INVALID_START)
        row: dict[str, Any] = {
            "alpha_TD": float(a),
            "points": int(sel.sum()),
            "converged": int(conv.sum()),
            "fell": int(fell.sum()),
            "not_converged": int((sel & ~conv & ~fell & ~invalid).sum()),
            "invalid_start": int(invalid.sum()),
        }
        if conv.any():
            row["gait_xd_range"] = [float(c["xd"][conv].min()), float(c["xd"][conv].max())]
            row["gait_z_range"] = [float(c["z"][conv].min()), float(c["z"][conv].max())]
            row["median_strides_to_converge"] = float(np.median(c["strides"][conv]))
        out["per_alpha"].append(row)
    for k in ("converged", "fell", "not_converged", "invalid_start"):
        out[k] = sum(r[k] for r in out["per_alpha"])
    return out


__all__ = [
    "COLUMNS",
    "DEFAULTS",
    "INVALID_START",
    "Iteration",
    "basin_batch",
    "basin_grid",
    "basin_task",
    "columns",
    "gait_surface",
    "iterate_return_map",
    "iterate_section_map",
    "run_basin",
    "summarize",
]
