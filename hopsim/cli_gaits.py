"""``hopsim gaits``: find periodic gaits, continue them into families, query the atlas.

::

    hopsim gaits find MODEL --guess xd_c=13.2,z_c=0.2,alpha=pi,alphad=-44.1 --hold xd_c
    hopsim gaits continue MODEL --from xd_c=13.2,z_c=0.2,alpha=pi,alphad=-44.1 \\
        --along xd_c --box xd_c=0:25 --max-points 200 --out gait_atlas
    hopsim gaits query MODEL --xd_c 15
    hopsim gaits list

Every command prints a JSON summary on stdout; progress goes to stderr. Exit
codes: 0 done, 1 no gait found (the JSON says why and what to try), 2 bad
input (a :class:`~hopsim.params.ParameterError`, printed by the main CLI).
Call :func:`register` with the main parser's subparsers to add the command.
"""

from __future__ import annotations

import argparse
import ast
import contextlib
import json
import math
import operator
import sys
import time
from collections.abc import Callable

from .cli_args import assignment
from .params import ParameterError

_OPS = {
    ast.Add: operator.add,
    ast.Sub: operator.sub,
    ast.Mult: operator.mul,
    ast.Div: operator.truediv,
    ast.Pow: operator.pow,
    ast.USub: operator.neg,
    ast.UAdd: operator.pos,
}


def number(text: str) -> float:
    """A float from ``text``; plain arithmetic with ``pi`` is allowed
    (``alpha=pi``, ``alpha=-pi/2``)."""

    def ev(node):
        if isinstance(node, ast.Expression):
            return ev(node.body)
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)):
            return float(node.value)
        if isinstance(node, ast.Name) and node.id == "pi":
            return math.pi
        if isinstance(node, ast.BinOp) and type(node.op) in _OPS:
            return _OPS[type(node.op)](ev(node.left), ev(node.right))
        if isinstance(node, ast.UnaryOp) and type(node.op) in _OPS:
            return _OPS[type(node.op)](ev(node.operand))
        raise ValueError

    try:
        value = ev(ast.parse(text.strip(), mode="eval"))
    except (SyntaxError, ValueError, ZeroDivisionError, OverflowError):
        raise ParameterError(f"not a number: {text!r}") from None
    if not math.isfinite(value):
        raise ParameterError(f"not a finite number: {text!r}")
    return value


def _pairs(items: list[str] | None, what: str) -> dict[str, float]:
    """``name=value`` items (each may hold several, comma-separated)."""
    out: dict[str, float] = {}
    for item in items or []:
        for pair in item.split(","):
            if not pair.strip():
                continue
            name, value = assignment(pair, what)
            out[name] = number(value)
    return out


def _names(items: list[str] | None) -> tuple[str, ...]:
    return tuple(n.strip() for item in items or [] for n in item.split(",") if n.strip())


def _boxes(items: list[str] | None) -> dict[str, tuple[float, float]]:
    out = {}
    for item in items or []:
        if "=" not in item or ":" not in item.split("=", 1)[1]:
            raise ParameterError(f"--box expects name=lo:hi, got {item!r}")
        name, rng = item.split("=", 1)
        lo, hi = rng.split(":", 1)
        out[name.strip()] = (number(lo), number(hi))
    return out


def _model(name: str, settings: list[str] | None):
    from .models import get_model

    return get_model(name)(**_pairs(settings, "--set"))


def _section(model, section: str):
    secs = model.sections()
    if section not in secs:
        raise ParameterError(
            f"{model.name} has no section {section!r}; known: {', '.join(secs) or 'none'}"
        )
    return secs[section]


def _start(model, section: str, given: dict[str, float]) -> tuple[dict[str, float], list[str]]:
    """The reduced start point: given coordinates, the rest from the model's
    default state (reported as filled)."""
    sec = _section(model, section)
    unknown = sorted(set(given) - set(sec.coords))
    if unknown:
        raise ParameterError(
            f"unknown coordinate(s) {', '.join(unknown)} on section {section!r} of "
            f"{model.name}; the reduced coordinates are {', '.join(sec.coords)}"
        )
    default = model.default_state()
    filled = [c for c in sec.coords if c not in given]
    return {c: float(given.get(c, default[c])) for c in sec.coords}, filled


def _clean(obj):
    """JSON-safe copy: NumPy scalars and arrays as Python values, NaN and
    infinities as null."""
    if isinstance(obj, dict):
        return {str(k): _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    if hasattr(obj, "tolist"):  # a NumPy array or scalar (numpy is not imported here)
        return _clean(obj.tolist())
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def _print(obj: dict) -> None:
    print(json.dumps(_clean(obj), indent=2, allow_nan=False))


def _events(model, section: str, x) -> dict:
    import numpy as np

    from .store.atlas import derive_point

    d = derive_point(model, section, np.asarray(x, dtype=float))
    return {k: v for k, v in d.items() if np.isfinite(v)}


class Progress:
    """A one-line progress report on stderr: gaits done, rate, last gait."""

    def __init__(self, stream=None, every: float = 0.5) -> None:
        self.stream = stream if stream is not None else sys.stderr
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.every = every
        self.t0 = time.perf_counter()
        self.last = -math.inf
        self.shown = False

    def __call__(self, done: int, total: int, info: dict) -> None:
        now = time.perf_counter()
        if now - self.last < (self.every if self.tty else 5 * self.every) and done < total:
            return
        self.last = now
        rate = done / max(now - self.t0, 1e-9)
        where = ", ".join(f"{k}={v:.4g}" for k, v in info.items() if k not in ("nmaps", "seconds"))
        width = 24
        bar = "#" * int(width * done / max(total, 1))
        line = f"  gaits [{bar:<{width}}] {done}/{total}  {rate:.0f}/s  {where}"
        end = "\r" if self.tty else "\n"
        print(line, end=end, file=self.stream, flush=True)
        self.shown = True

    def close(self, n: int) -> None:
        dt = time.perf_counter() - self.t0
        prefix = "\n" if self.tty and self.shown else ""
        print(f"{prefix}  {n} gaits in {dt:.2f} s", file=self.stream, flush=True)


# --------------------------------------------------------------------------- commands


def cmd_find(args: argparse.Namespace) -> int:
    from .analysis import ReturnMap, find_fixed_point, stability

    model = _model(args.model, args.set)
    start, filled = _start(model, args.section, _pairs(args.guess, "--guess"))
    hold = _names(args.hold)
    rm = ReturnMap(model, args.section)
    fp = find_fixed_point(rm, start, hold=hold, tol=args.tol)
    out = {
        "command": "find",
        "model": model.name,
        "params": model.params.to_dict(),
        "section": args.section,
        "guess": start,
        "filled_from_defaults": filled,
        "held": list(hold),
        "converged": fp.converged,
        "message": fp.message,
        "gait": fp.named(),
        "period": fp.T,
        "residual": fp.residual,
    }
    if fp.converged:
        st = stability(rm, fp.x, conservative=model.conservative)
        out.update(st.summary())
        if args.events:
            out["events"] = _events(model, args.section, fp.x)
    _print(out)
    return 0 if fp.converged else 1


def cmd_continue(args: argparse.Namespace) -> int:
    from .analysis.continuation import continue_family
    from .store.atlas import Atlas

    model = _model(args.model, args.set)
    start, filled = _start(model, args.section, _pairs(args.start, "--from"))
    atlas = Atlas(args.out)
    if args.name:
        atlas.path(model.name, args.name)  # validates the name before the work
    progress = Progress() if not args.quiet else None
    if progress is not None:
        print(
            f"  {model.name}: the gait near {start}, then along {args.along} (the first "
            "return map of a session is compiled first)",
            file=sys.stderr,
            flush=True,
        )
    fam = continue_family(
        model,
        start,
        args.along,
        args.section,
        hold=_names(args.hold),
        direction=args.direction,
        max_points=args.max_points,
        ds=args.ds,
        ds_min=args.ds_min,
        ds_max=args.ds_max,
        bounds=_boxes(args.box),
        method=args.method,
        progress=progress,
        name=args.name,
    )
    if progress is not None:
        progress.close(len(fam))
    out: dict = {"command": "continue", "start": start, "filled_from_defaults": filled}
    if not len(fam):
        out.update(fam.summary())
        out["message"] = fam.message
        _print(out)
        return 1
    path = atlas.save(fam, source_command=_reconstruct(args))
    out.update(fam.summary())
    out["atlas"] = str(atlas.root)
    out["parquet"] = str(path)
    out["metadata"] = str(path.with_suffix(".json"))
    z = fam.values("z_c") if "z_c" in fam.coords else None
    if z is not None:
        k = int(z.argmax())
        out["max_apex_height"] = {"z_c": float(z[k]), **fam.gait(k).named()}
    if not args.no_figures:
        from .viz.gaits import save_family_figures

        files = save_family_figures(fam, path.parent, prefix=fam.name)
        out["figures"] = [str(p) for p in files]
    _print(out)
    return 0


def _reconstruct(args: argparse.Namespace) -> str:
    parts = ["hopsim", "gaits", "continue", args.model, "--along", args.along]
    for flag, items in (
        ("--from", args.start),
        ("--set", args.set),
        ("--hold", args.hold),
        ("--box", args.box),
    ):
        for item in items or []:
            parts += [flag, item]
    parts += ["--section", args.section, "--max-points", str(args.max_points)]
    parts += ["--direction", args.direction, "--ds", str(args.ds), "--ds-max", str(args.ds_max)]
    parts += ["--method", args.method]
    if args.out:
        parts += ["--out", str(args.out)]
    if args.name:
        parts += ["--name", args.name]
    return " ".join(parts)


def cmd_query(args: argparse.Namespace) -> int:
    from .models import get_model
    from .store.atlas import Atlas

    cls = get_model(args.model)
    where = _pairs(args.where, "--where")
    for name, value in vars(args).items():
        if name.startswith("q_") and value is not None:
            where[name[2:]] = number(value)
    atlas = Atlas(args.atlas)
    params = _pairs(args.set, "--set") or None
    gaits = atlas.query(
        cls.name, refine=not args.no_refine, params=params, family=args.family, **where
    )
    rows = []
    for g in gaits:
        row = g.summary()
        if args.events:
            row["events"] = _events(
                get_model(g.model)(
                    **{**g.params, **({g.parameter: g.parameter_value} if g.parameter else {})}
                ),
                g.section,
                g.x,
            )
        rows.append(row)
    _print(
        {
            "command": "query",
            "model": cls.name,
            "atlas": str(atlas.root),
            "query": where,
            "refined": not args.no_refine,
            "n_gaits": len(rows),
            "gaits": rows,
        }
    )
    return 0


def cmd_list(args: argparse.Namespace) -> int:
    from .store.atlas import Atlas

    atlas = Atlas(args.atlas)
    keys = (
        "name",
        "model",
        "section",
        "along",
        "hold",
        "parameter",
        "n_points",
        "n_branches",
        "n_stable",
        "created",
        "path",
    )
    rows = [{k: e.get(k) for k in keys} for e in atlas.entries(args.model)]
    _print({"command": "list", "atlas": str(atlas.root), "families": rows})
    return 0


# --------------------------------------------------------------------------- parser


def _query_names() -> list[str]:
    from .models import MODELS

    names: list[str] = []
    for cls in MODELS.values():
        for n in (*cls.system.state_names, *cls.ParamsType.names()):
            if n not in names:
                names.append(n)
    return names


class _Parser(argparse.ArgumentParser):
    """A sub-command parser that runs ``before_parse`` (once) when it is used:
    the query's options for every model's names import the models, which
    other commands (``hopsim list``) need not wait for."""

    before_parse: Callable[[], None] | None = None

    def parse_known_args(self, args=None, namespace=None):
        if self.before_parse is not None:
            self.before_parse()
            self.before_parse = None
        return super().parse_known_args(args, namespace)


def _add_query_names(q: argparse.ArgumentParser) -> None:
    for name in _query_names():  # a name that clashes with an option needs --where
        with contextlib.suppress(argparse.ArgumentError):
            q.add_argument(f"--{name}", dest=f"q_{name}", metavar="V", help=argparse.SUPPRESS)


def register(subparsers) -> None:
    """Add ``gaits`` (with ``find``, ``continue``, ``query``, ``list``) to the
    argparse ``subparsers`` of the main CLI; each sets ``func(args) -> int``."""
    gp = subparsers.add_parser(
        "gaits",
        help="periodic gaits: find, continue into families, query the atlas",
        description=__doc__.split("\n\n")[0],
    )
    sub = gp.add_subparsers(dest="gaits_command", required=True, parser_class=_Parser)

    def common(p, model=True):
        if model:
            p.add_argument("model", help="model name (see hopsim.models.MODELS)")
        p.add_argument(
            "--set",
            action="append",
            metavar="NAME=VALUE",
            help="model parameter (repeat or comma-separate)",
        )

    f = sub.add_parser("find", help="find one gait (fixed point of the return map)")
    common(f)
    f.add_argument("--section", default="apex", help="Poincaré section (default apex)")
    f.add_argument(
        "--guess",
        action="append",
        metavar="C=V,...",
        help="start of the search (reduced coordinates; 'pi' allowed); missing "
        "ones come from the model's default state",
    )
    f.add_argument(
        "--hold",
        action="append",
        metavar="C",
        help="coordinates held at their guess (a conservative model needs one)",
    )
    f.add_argument("--tol", type=float, default=1e-10, help="max |P(x) − x| (default 1e-10)")
    f.add_argument(
        "--events",
        action="store_true",
        help="also report the TD±, bottom and LO− states and energies",
    )
    f.set_defaults(func=cmd_find)

    c = sub.add_parser("continue", help="continue a gait into a family and store it")
    common(c)
    c.add_argument(
        "--from",
        dest="start",
        action="append",
        metavar="C=V,...",
        required=True,
        help="a gait (or a guess near one) on the section",
    )
    c.add_argument(
        "--along",
        required=True,
        help="continuation coordinate: a reduced coordinate or a model parameter",
    )
    c.add_argument(
        "--hold",
        action="append",
        metavar="C",
        help="coordinates kept at their start values (e.g. z_c with --along alpha_TD)",
    )
    c.add_argument("--section", default="apex")
    c.add_argument("--max-points", type=int, default=200, help="gaits in all (default 200)")
    c.add_argument("--direction", choices=("both", "up", "down"), default="both")
    c.add_argument("--ds", type=float, default=0.02, help="first arclength step (scaled)")
    c.add_argument("--ds-min", type=float, default=1e-6)
    c.add_argument("--ds-max", type=float, default=0.05, help="largest step (default 0.05)")
    c.add_argument(
        "--method",
        choices=("auto", "exact", "fd"),
        default="auto",
        help="multipliers from exact variational Jacobians (auto/exact) or differences (fd)",
    )
    c.add_argument(
        "--box",
        action="append",
        metavar="C=LO:HI",
        help="stop where a coordinate or the parameter leaves [LO, HI]",
    )
    c.add_argument("--out", help="atlas folder (default $HOPSIM_GAIT_ATLAS or ./gait_atlas)")
    c.add_argument("--name", help="family name in the atlas (default from its set-up)")
    c.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    c.add_argument("--quiet", action="store_true", help="no progress on stderr")
    c.set_defaults(func=cmd_continue)

    q = sub.add_parser("query", help="gaits of the stored families at a coordinate value")
    common(q)
    q.add_argument("--atlas", help="atlas folder (default $HOPSIM_GAIT_ATLAS or ./gait_atlas)")
    q.add_argument(
        "--where", action="append", metavar="C=V", help="any stored column, e.g. td_alpha=0.6"
    )
    q.before_parse = lambda: _add_query_names(q)
    q.add_argument("--family", help="only this stored family")
    q.add_argument(
        "--no-refine",
        action="store_true",
        help="interpolate between stored gaits instead of solving for exact ones",
    )
    q.add_argument(
        "--events",
        action="store_true",
        help="also report the TD±, bottom and LO− states and energies",
    )
    q.set_defaults(func=cmd_query)

    ls = sub.add_parser("list", help="the families stored in the atlas")
    ls.add_argument("model", nargs="?", help="only this model")
    ls.add_argument("--atlas", help="atlas folder (default $HOPSIM_GAIT_ATLAS or ./gait_atlas)")
    ls.set_defaults(func=cmd_list)


__all__ = ["Progress", "number", "register"]
