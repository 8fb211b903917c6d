"""Command line: ``hopsim cache info`` and ``hopsim cache prune`` (the kernel
cache, :mod:`hopsim.hybrid.kernel_cache`).

Wired into ``hopsim`` (:mod:`hopsim.cli`) by :func:`register`.
"""

from __future__ import annotations

import argparse
from collections import Counter


def _mb(n: int) -> str:
    return f"{n / 1e6:.1f} MB"


def cmd_info(args: argparse.Namespace) -> int:
    from .hybrid import kernel_cache as kc

    folder = kc.default_folder()
    found = kc.entries(folder)
    count, size = Counter(e.state for e in found), Counter()
    for e in found:
        size[e.state] += e.bytes
    print(f"kernel cache {folder} (set {kc.ENV_VAR} to choose another)")
    for state in (kc.CURRENT, kc.STALE, kc.UNKNOWN):
        print(f"  {state:<8} {count[state]:>5} kernels  {_mb(size[state]):>9}")
    if args.verbose:
        for e in found:
            print(f"  {e.name}  {e.state}: {e.reason}")
    if count[kc.STALE]:
        print("'hopsim cache prune' removes the stale ones")
    return 0


def cmd_prune(args: argparse.Namespace) -> int:
    from .hybrid import kernel_cache as kc

    folder = kc.default_folder()
    removed = kc.prune(folder, everything=args.all)
    for e in removed if args.verbose else ():
        print(f"  removed {e.name} ({e.state}: {e.reason})")
    what = "kernels" if args.all else "stale kernels"
    print(f"removed {len(removed)} {what}, {_mb(sum(e.bytes for e in removed))}, from {folder}")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``cache`` subcommand to ``hopsim``'s subparsers."""
    cache = subparsers.add_parser(
        "cache",
        help="the compiled-kernel cache: what it holds, remove what is no longer used",
        description="Compiled kernels are kept per machine, keyed by every source file they "
        "are built from; an edit or an upgrade leaves the old ones behind.",
    )
    kinds = cache.add_subparsers(dest="cache_command", required=True, metavar="COMMAND")
    info = kinds.add_parser("info", help="the folder, and its kernels: current, stale, unknown")
    info.add_argument("-v", "--verbose", action="store_true", help="one line per kernel")
    info.set_defaults(func=cmd_info)
    prune = kinds.add_parser(
        "prune",
        help="remove the kernels this installation no longer builds (an edited or removed "
        "source file, other versions)",
    )
    prune.add_argument("--all", action="store_true", help="remove every kernel")
    prune.add_argument("-v", "--verbose", action="store_true", help="name each one removed")
    prune.set_defaults(func=cmd_prune)
