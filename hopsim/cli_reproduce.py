"""Command line: ``hopsim reproduce [--out DIR] [--only PATTERN] [--workers N]``.

Runs every scenario (or those matching ``--only``) into one folder with its
``index.html`` and ``reproduction.json`` (:mod:`hopsim.reproduce`). Wired into
``hopsim`` (:mod:`hopsim.cli`) by :func:`register`.
"""

from __future__ import annotations

import argparse
from pathlib import Path

DEFAULT_OUT = Path("reports") / "reproduction"


def cmd_reproduce(args: argparse.Namespace) -> int:
    from .reproduce import INDEX, reproduce, select

    out = Path(args.out)
    record = reproduce(
        select(args.only),
        out,
        workers=args.workers,
        animation=not args.no_animation,
        progress=not args.quiet,
        report=lambda line: print(f"  {line}", flush=True),
    )
    counts = ", ".join(f"{n} {status}" for status, n in record["counts"].items())
    print(f"scenarios: {counts}")
    print(f"index: {(out / INDEX).resolve()}")
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``reproduce`` to the subcommands."""
    p = sub.add_parser(
        "reproduce",
        help="run every scenario and write index.html (resumable)",
        description="Run every scenario into one folder, keeping the finished ones, and "
        "write index.html and reproduction.json: one row per scenario with its status.",
    )
    p.add_argument("--out", default=str(DEFAULT_OUT), help=f"folder (default: {DEFAULT_OUT})")
    p.add_argument("--only", metavar="PATTERN", help="scenarios matching PATTERN, e.g. 'slip-*'")
    p.add_argument("--workers", type=int, default=1, help="scenarios run in parallel processes")
    p.add_argument("--no-animation", action="store_true", help="skip the GIFs")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_reproduce)
