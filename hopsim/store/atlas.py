"""The gait atlas: families of periodic gaits stored on disk and queried.

Layout under the root folder (default ``gait_atlas/`` in the working
directory, or ``$HOPSIM_GAIT_ATLAS``)::

    <root>/<model>/<family>.parquet   one row per gait
    <root>/<model>/<family>.json      metadata sidecar

A row holds the reduced coordinates on the family's section, the varying model
parameter (if any), the arclength ``s``, the period ``T``, the residual, the
branch, fold and turning-point marks, the multipliers (``lambda<i>_re``,
``lambda<i>_im``, sorted by decreasing modulus), the index of the trivial one,
``max_abs`` without it and ``stable``, and derived quantities (see
:func:`derive_point`): the observables at the section (``apex_E_total``,
``apex_l_f``, ...), the full states and observables just after touchdown
(``td_*``, S Tables 12–16 "TD+"), just before it (``td_minus_*``) and just
before lift-off (``lo_*``), and the energy lost at touchdown ``td_loss``.

The sidecar names the model and its parameters, the section and its
coordinates, the continuation set-up, how each end of the family finished, the
command that made it, the hopsim version and the date. The same JSON is also in
the Parquet schema metadata (key ``hopsim``), so a Parquet file alone is
self-describing.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import json
import math
import os
import re
import sys
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from ..analysis.continuation import End, Family, Gait, stride_events
from ..models import MODELS, get_model
from ..params import ParameterError

FORMAT = "hopsim-gait-atlas/1"
DEFAULT_ROOT = "gait_atlas"
ENV_ROOT = "HOPSIM_GAIT_ATLAS"
_NAME_OK = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.\-]*$")
# guard -> (column prefix, state after the reset?)
EVENTS = (
    ("touchdown", "td", True),
    ("touchdown", "td_minus", False),
    ("bottom", "bot", True),
    ("liftoff", "lo", False),
)
_BASE = ("s", "T", "residual", "branch", "fold", "turning", "trivial", "max_abs", "stable")


# --------------------------------------------------------------------------- derived quantities


def derive_point(model, section: str, x: np.ndarray, rtol: float = 1e-12) -> dict[str, float]:
    """Quantities of the gait through the section point ``x`` of ``model``:
    the observables at the section (prefix ``<section>_``) and the states and
    observables at the events of one stride, as in S Tables 12–16: just after
    touchdown (``td_``, TD⁺), just before it (``td_minus_``), at the bottom
    (``bot_``) and just before lift-off (``lo_``, LO⁻), where the model has
    those events, plus ``td_loss`` = E_total(TD⁻) − E_total(TD⁺). NaN where
    the stride ends before an event."""
    sec = model.sections()[section]
    names = model.state_names
    system = model.system
    y = sec.lift(names, np.asarray(x, dtype=float))
    obs = model.observables(y[None, :], np.array([system.phase_index(sec.phase)]))
    out = {f"{section}_{k}": float(v[0]) for k, v in obs.items()}
    guards = {g.name for g in system.guards}
    wanted = [e for e in EVENTS if e[0] in guards]
    events = stride_events(model, section, x, rtol=rtol, atol=rtol * 0.1) if wanted else {}
    for guard, prefix, after in wanted:
        e = events.get(guard)
        if e is None:
            vals = dict.fromkeys([*names, *obs], math.nan)
        else:
            ye = e.y_after if after else e.y_before
            me = system.phase_index(e.phase_after if after else e.phase_before)
            o = model.observables(ye[None, :], np.array([me]))
            vals = {**model.named(ye), **{k: float(v[0]) for k, v in o.items()}}
        for k, v in vals.items():
            out[f"{prefix}_{k}"] = float(v)
    if "td_E_total" in out and "td_minus_E_total" in out:
        out["td_loss"] = out["td_minus_E_total"] - out["td_E_total"]
    return out


def derive(family: Family) -> dict[str, np.ndarray]:
    """:func:`derive_point` for every gait of ``family`` (stored in
    ``family.extra`` and returned)."""
    cols: dict[str, list[float]] = {}
    model = family.model_instance()
    for k in range(len(family)):
        if family.parameter_values is not None:
            model = family.model_instance(float(family.parameter_values[k]))
        d = derive_point(model, family.section, family.points[k], rtol=family.rtol)
        for name, v in d.items():
            cols.setdefault(name, [math.nan] * k).append(v)
        for name in cols:
            if len(cols[name]) < k + 1:
                cols[name].append(math.nan)
    out = {k: np.array(v, dtype=float) for k, v in cols.items()}
    family.extra.update(out)
    return out


# --------------------------------------------------------------------------- table <-> family


def _metadata(family: Family, source_command: str | None) -> dict:
    from .. import __version__

    cls = MODELS.get(family.model)
    return {
        "format": FORMAT,
        "name": family.name,
        "model": family.model,
        "model_title": getattr(cls, "title", None),
        "model_source": getattr(cls, "source", None),
        "params": family.params,
        "section": family.section,
        "coords": list(family.coords),
        "along": family.along,
        "hold": list(family.hold),
        "parameter": family.parameter,
        "n_points": len(family),
        "n_branches": family.n_branches,
        "n_stable": int(np.sum(family.stable)),
        "ends": [e.summary() for e in family.ends],
        "scales": family.scales,
        "bounds": {k: list(v) for k, v in family.bounds.items()},
        "rtol": family.rtol,
        "atol": family.atol,
        "multipliers_method": family.method,
        "seconds": family.seconds,
        "columns": None,  # filled in by family_table
        "source_command": source_command
        if source_command is not None
        else " ".join([Path(sys.argv[0]).name, *sys.argv[1:]]),
        "hopsim_version": __version__,
        "created": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"),
    }


def family_table(family: Family, source_command: str | None = None) -> tuple[pa.Table, dict]:
    """The family as an Arrow table (one row per gait) and its metadata."""
    cols: dict[str, np.ndarray | list] = {}
    for i, c in enumerate(family.coords):
        cols[c] = family.points[:, i]
    if family.parameter is not None:
        cols[family.parameter] = family.parameter_values
    cols["s"] = family.s
    cols["T"] = family.T
    cols["residual"] = family.residual
    cols["branch"] = family.branch.astype(np.int64)
    cols["fold"] = family.fold.astype(bool)
    cols["turning"] = [str(t) for t in family.turning]
    cols["trivial"] = family.trivial.astype(np.int64)
    cols["max_abs"] = family.max_abs
    cols["stable"] = family.stable.astype(bool)
    for i in range(len(family.coords)):
        cols[f"lambda{i}_re"] = family.multipliers[:, i].real.copy()
        cols[f"lambda{i}_im"] = family.multipliers[:, i].imag.copy()
    for k, v in family.extra.items():
        if k in cols:
            raise ParameterError(f"derived column {k!r} clashes with a stored column")
        cols[k] = np.asarray(v, dtype=float)
    table = pa.table(cols)
    meta = _metadata(family, source_command)
    meta["columns"] = table.column_names
    table = table.replace_schema_metadata({"hopsim": json.dumps(meta)})
    return table, meta


def family_from_table(table: pa.Table, meta: dict) -> Family:
    """Inverse of :func:`family_table`."""
    if meta.get("format") != FORMAT:
        raise ParameterError(f"not a {FORMAT} file (format {meta.get('format')!r})")
    data = {name: table.column(name).to_numpy(zero_copy_only=False) for name in table.column_names}
    coords = tuple(meta["coords"])
    n = len(coords)
    parameter = meta.get("parameter")
    points = np.column_stack([data[c] for c in coords]).astype(float).reshape(-1, n)
    lam = np.column_stack(
        [data[f"lambda{i}_re"] + 1j * data[f"lambda{i}_im"] for i in range(n)]
    ).reshape(-1, n)
    known = {*coords, *_BASE, *(f"lambda{i}_{p}" for i in range(n) for p in ("re", "im"))}
    if parameter:
        known.add(parameter)
    extra = {k: np.asarray(v, dtype=float) for k, v in data.items() if k not in known}
    return Family(
        model=meta["model"],
        model_type=MODELS.get(meta["model"]),
        params={k: float(v) for k, v in meta["params"].items()},
        section=meta["section"],
        coords=coords,
        along=meta["along"],
        hold=tuple(meta["hold"]),
        parameter=parameter,
        points=points,
        parameter_values=None if not parameter else np.asarray(data[parameter], dtype=float),
        multipliers=lam,
        trivial=np.asarray(data["trivial"], dtype=int),
        max_abs=np.asarray(data["max_abs"], dtype=float),
        stable=np.asarray(data["stable"], dtype=bool),
        branch=np.asarray(data["branch"], dtype=int),
        fold=np.asarray(data["fold"], dtype=bool),
        turning=np.array([str(t) for t in data["turning"]], dtype=object),
        s=np.asarray(data["s"], dtype=float),
        T=np.asarray(data["T"], dtype=float),
        residual=np.asarray(data["residual"], dtype=float),
        ends=tuple(End(e["status"], e["message"]) for e in meta.get("ends", [])),
        scales={k: float(v) for k, v in meta.get("scales", {}).items()},
        bounds={k: (float(v[0]), float(v[1])) for k, v in meta.get("bounds", {}).items()},
        rtol=float(meta.get("rtol", 1e-12)),
        atol=float(meta.get("atol", 1e-13)),
        method=str(meta.get("multipliers_method", "auto")),
        seconds=float(meta.get("seconds", 0.0)),
        extra=extra,
        name=meta.get("name"),
    )


# --------------------------------------------------------------------------- the atlas


def _default_name(family: Family) -> str:
    key = json.dumps(
        {
            "params": family.params,
            "section": family.section,
            "along": family.along,
            "hold": list(family.hold),
            "start": np.round(family.points[len(family) // 2], 6).tolist() if len(family) else [],
        },
        sort_keys=True,
    )
    digest = hashlib.sha1(key.encode()).hexdigest()[:8]
    return f"{family.section}-{family.along}-{digest}"


class Atlas:
    """Families of gaits under ``root`` (default ``$HOPSIM_GAIT_ATLAS`` or
    ``gait_atlas/`` in the working directory)."""

    def __init__(self, root: str | Path | None = None) -> None:
        if root is None:
            root = os.environ.get(ENV_ROOT) or Path.cwd() / DEFAULT_ROOT
        self.root = Path(root)
        self._cache: dict[Path, tuple[float, Family]] = {}

    def __repr__(self) -> str:
        return f"Atlas({str(self.root)!r})"

    # --- paths --------------------------------------------------------------
    def path(self, model: str, name: str) -> Path:
        """Parquet path of family ``name`` of ``model``."""
        get_model(model)
        if not _NAME_OK.match(name):
            raise ParameterError(
                f"family name {name!r} may only hold letters, digits, '_', '.' and '-'"
            )
        return self.root / model / f"{name}.parquet"

    # --- writing ------------------------------------------------------------
    def save(
        self,
        family: Family,
        name: str | None = None,
        source_command: str | None = None,
        with_derived: bool = True,
    ) -> Path:
        """Store ``family`` (its derived columns computed first unless
        ``with_derived`` is false or they are there). Returns the Parquet path;
        the JSON sidecar sits beside it. A family of the same name is replaced."""
        if not len(family):
            raise ParameterError(
                f"the family has no gaits to store ({family.message}); start from a gait"
            )
        if with_derived and not family.extra:
            derive(family)
        name = name or family.name or _default_name(family)
        family.name = name
        path = self.path(family.model, name)
        path.parent.mkdir(parents=True, exist_ok=True)
        table, meta = family_table(family, source_command)
        tmp = path.with_suffix(".parquet.tmp")
        pq.write_table(table, tmp)
        os.replace(tmp, path)
        path.with_suffix(".json").write_text(json.dumps(meta, indent=2) + "\n")
        self._cache.pop(path, None)
        return path

    # --- reading ------------------------------------------------------------
    def entries(self, model: str | None = None) -> list[dict]:
        """Metadata of every stored family (of ``model``)."""
        if model is not None:
            get_model(model)
        if not self.root.is_dir():
            return []
        out = []
        folders = [self.root / model] if model else sorted(p for p in self.root.iterdir())
        for folder in folders:
            if not folder.is_dir():
                continue
            for js in sorted(folder.glob("*.json")):
                try:
                    meta = json.loads(js.read_text())
                except (OSError, json.JSONDecodeError):
                    continue
                if meta.get("format") == FORMAT and js.with_suffix(".parquet").exists():
                    out.append({**meta, "path": str(js.with_suffix(".parquet"))})
        return out

    def names(self, model: str | None = None) -> list[str]:
        return [e["name"] for e in self.entries(model)]

    def load(self, name: str, model: str | None = None) -> Family:
        """Family ``name`` (of ``model``; any model if not given)."""
        entries = [e for e in self.entries(model) if e["name"] == name]
        if not entries:
            known = ", ".join(self.names(model)) or "none"
            raise ParameterError(f"no family {name!r} in {self.root}; stored: {known}")
        if len(entries) > 1:
            models = ", ".join(e["model"] for e in entries)
            raise ParameterError(f"family {name!r} exists for several models ({models}); name one")
        return self._load_path(Path(entries[0]["path"]))

    def _load_path(self, path: Path) -> Family:
        mtime = path.stat().st_mtime
        hit = self._cache.get(path)
        if hit is not None and hit[0] == mtime:
            return hit[1]
        table = pq.read_table(path)
        meta = json.loads(path.with_suffix(".json").read_text())
        fam = family_from_table(table, meta)
        self._cache[path] = (mtime, fam)
        return fam

    def families(self, model: str | None = None) -> list[Family]:
        return [self._load_path(Path(e["path"])) for e in self.entries(model)]

    # --- queries ------------------------------------------------------------
    def query(
        self,
        model: str,
        refine: bool = True,
        params: dict[str, float] | None = None,
        family: str | None = None,
        **where: float,
    ) -> list[Gait]:
        """Gaits of ``model`` with one column at a value, e.g.
        ``query(model="pitching-slip", xd_c=15.0)``: every crossing of every
        stored family (of parameters ``params``, or the family named
        ``family``). With ``refine`` the gaits are exact fixed points with
        that column held (for reduced coordinates and the varying parameter);
        otherwise, and for derived columns, they are interpolated."""
        get_model(model)
        if len(where) != 1:
            raise ParameterError(
                "query one column at a time, e.g. xd_c=15.0; got "
                + (", ".join(f"{k}={v}" for k, v in where.items()) or "none")
            )
        ((name, value),) = where.items()
        try:
            value = float(value)
        except (TypeError, ValueError):
            raise ParameterError(f"{name} must be a number, got {value!r}") from None
        if not math.isfinite(value):
            raise ParameterError(f"{name} must be finite, got {value}")
        fams = self.families(model)
        if family is not None:
            fams = [f for f in fams if f.name == family]
        if not fams:
            stored = ", ".join(self.names(model)) or "none"
            what = f"family {family!r} of {model}" if family else f"families of {model}"
            raise ParameterError(
                f"no {what} in the atlas at {self.root} (stored: {stored}); store one with "
                f"'hopsim gaits continue {model} ... --out {self.root}'"
            )
        if params:
            pm = get_model(model).ParamsType.names()
            bad = sorted(set(params) - set(pm))
            if bad:
                raise ParameterError(
                    f"unknown parameter(s) {', '.join(bad)} for {model}; known: {', '.join(pm)}"
                )
            fams = [
                f
                for f in fams
                if all(
                    k == f.parameter or math.isclose(f.params[k], float(v), rel_tol=1e-12)
                    for k, v in params.items()
                )
            ]
        known = sorted({c for f in fams for c in f.names()} | {c for f in fams for c in f.coords})
        if name not in known:
            raise ParameterError(
                f"unknown query column {name!r} for {model}; known: {', '.join(known)}"
            )
        out: list[Gait] = []
        for fam in fams:
            if name not in fam.names() or name in fam.hold:
                continue
            for g in fam.at(name, value, refine=refine):
                if not any(_same_gait(g, h) for h in out):
                    out.append(g)
        return out


def _same_gait(a: Gait, b: Gait) -> bool:
    """The same gait found on two stored families (overlapping continuations)."""
    pa_, pb = dict(a.params), dict(b.params)
    if a.parameter is not None:
        pa_[a.parameter] = a.parameter_value
    if b.parameter is not None:
        pb[b.parameter] = b.parameter_value
    if a.section != b.section or set(pa_) != set(pb):
        return False
    if not all(math.isclose(pa_[k], pb[k], rel_tol=1e-8, abs_tol=1e-12) for k in pa_):
        return False
    return bool(np.all(np.abs(a.x - b.x) <= 1e-7 * np.maximum(1.0, np.abs(a.x))))
