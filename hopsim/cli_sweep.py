"""Command line: ``hopsim sweep basin ...`` and ``hopsim sweep scenario NAME
--grid ...`` (parallel sweeps with resume).

Wired into ``hopsim`` (:mod:`hopsim.cli`) by :func:`register`.
"""

from __future__ import annotations

import argparse
import json
import logging
import os
from pathlib import Path

from .cli_args import assignments
from .params import ParameterError


def _settings(pairs: list[str] | None) -> dict[str, float]:
    out = {}
    for name, value in assignments(pairs, "--set").items():
        try:
            out[name] = float(value)
        except ValueError:
            raise ParameterError(f"--set {name}: {value!r} is not a number") from None
    return out


def cmd_basin(args: argparse.Namespace) -> int:
    if args.workers is not None and args.workers < 1:
        raise ParameterError(f"--workers must be >= 1, got {args.workers}")
    if args.chunk < 1:
        raise ParameterError(f"--chunk must be >= 1, got {args.chunk}")
    if not args.scheduler:
        from .processes import start_early

        # the workers (all but this process, which computes too) start importing now
        start_early((args.workers or os.cpu_count() or 1) - 1, "hopsim.studies.slip_basin")
    from .analysis.sweep import parse_values
    from .studies.slip_basin import run_basin, summarize

    alphas = parse_values(args.alpha, "--alpha")
    xd0 = parse_values(args.xd, "--xd")
    z0 = parse_values(args.z, "--z")
    out = Path(args.out)
    res = run_basin(
        alphas,
        xd0,
        z0,
        out,
        strides=args.strides,
        tol=args.tol,
        rtol=args.rtol,
        atol=args.atol,
        params=_settings(args.set),
        chunk_size=args.chunk,
        workers=args.workers,
        scheduler=args.scheduler,
        restart=args.restart,
        progress=not args.quiet,
    )
    summary = {"sweep": "slip-basin", **res.summary(), **summarize(res.table)}
    summary["results"] = str(out / "results.parquet")
    if not args.no_figures:
        from .viz.basin import save_basin_figures

        summary["figures"] = [str(p) for p in save_basin_figures(res.table, out / "figures")]
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(json.dumps(summary, indent=2))
    return 0


def _grid(pairs: list[str] | None) -> dict[str, list[float]]:
    from .analysis.sweep import parse_values

    return {
        name: parse_values(values, f"--grid {name}")
        for name, values in assignments(pairs, "--grid").items()
    }


def cmd_scenario(args: argparse.Namespace) -> int:
    from .scenario_sweep import run_scenario_sweep

    if args.workers is not None and args.workers < 1:
        raise ParameterError(f"--workers must be >= 1, got {args.workers}")
    out = Path(args.out or f"sweeps/{args.name}")
    logging.getLogger("hopsim").setLevel(logging.WARNING)  # the bar, not every run's stages
    res = run_scenario_sweep(
        args.name,
        _grid(args.grid),
        out,
        workers=args.workers,
        scheduler=args.scheduler,
        restart=args.restart,
        progress=not args.quiet,
    )
    csv = out / "results.csv"
    import pyarrow.csv as pacsv  # only here: it slows every command's start

    pacsv.write_csv(res.table, csv)
    summary = {"sweep": f"scenario {args.name}", **res.summary(), "results": str(csv)}
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(json.dumps(summary, indent=2))
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``sweep`` subcommand (with its kinds) to ``hopsim``'s subparsers."""
    sweep = subparsers.add_parser(
        "sweep",
        help="parameter sweeps on local processes or a Dask cluster, resumable",
        description="Parameter sweeps in chunks, in parallel, resumable: run the same "
        "command again to finish an interrupted sweep.",
    )
    kinds = sweep.add_subparsers(dest="sweep_kind", required=True, metavar="KIND")
    b = kinds.add_parser(
        "basin",
        help="SLIP auto-stabilisation map (Stivala 2023 §4.1.3, Fig. 17-18)",
        description="Iterate the SLIP apex return map from every initial apex (xd0, z0) "
        "and touchdown angle alpha_TD; record whether it converges to a stable gait, "
        "falls or neither, and the final apex. Values: a,b,c or START:STOP:COUNT.",
    )
    b.add_argument("--alpha", default="0.3,0.35,0.4", help="alpha_TD [rad] (default %(default)s)")
    b.add_argument("--xd", default="2:4:100", help="initial apex speed [m/s] (%(default)s)")
    b.add_argument("--z", default="0.22:0.4:100", help="initial apex height [m] (%(default)s)")
    b.add_argument("--strides", type=int, default=30, help="strides at most (%(default)s)")
    b.add_argument(
        "--tol", type=float, default=1e-8, help="converged: successive apexes within (%(default)s)"
    )
    b.add_argument("--rtol", type=float, default=1e-12, help="integrator rtol (%(default)s)")
    b.add_argument("--atol", type=float, default=1e-13, help="integrator atol (%(default)s)")
    b.add_argument(
        "--set", action="append", metavar="NAME=VALUE", help="SLIP parameter m, K_r, r0 or g"
    )
    b.add_argument("--chunk", type=int, default=250, help="points per chunk (%(default)s)")
    b.add_argument("--workers", type=int, help="local worker processes (default: all cores)")
    b.add_argument("--scheduler", help="Dask scheduler address, e.g. tcp://host:8786")
    b.add_argument("--out", default="sweeps/basin", help="results folder (%(default)s)")
    b.add_argument("--restart", action="store_true", help="discard the results already in --out")
    b.add_argument("--no-figures", action="store_true", help="write no figures")
    b.add_argument("--quiet", action="store_true", help="no progress bar")
    b.set_defaults(func=cmd_basin)
    s = kinds.add_parser(
        "scenario",
        help="scan a scenario over parameters, starts or gains (one run per point)",
        description="Run a scenario (kind simulate or control) at every point of a grid of "
        "--set-able names and tabulate the outcome, the steps, the control metrics and each "
        "number the thesis quotes beside ours. Values: a,b,c or START:STOP:COUNT.",
    )
    s.add_argument("name", help="scenario name (see 'hopsim list')")
    s.add_argument(
        "--grid",
        action="append",
        metavar="NAME=VALUES",
        help="an axis, e.g. gamma_Omega=0.1:1:10 (repeat for a product grid)",
    )
    s.add_argument("--workers", type=int, help="local worker processes (default: all cores)")
    s.add_argument("--scheduler", help="Dask scheduler address, e.g. tcp://host:8786")
    s.add_argument("--out", help="results folder (default: sweeps/NAME)")
    s.add_argument("--restart", action="store_true", help="discard the results already in --out")
    s.add_argument("--quiet", action="store_true", help="no progress bar")
    s.set_defaults(func=cmd_scenario)
