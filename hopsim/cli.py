"""Command line: ``hopsim list``, ``hopsim run NAME``, ``hopsim gaits ...``,
``hopsim sweep ...``."""

from __future__ import annotations

import argparse
import gc
import logging
import os
import sys
import time
from pathlib import Path

from . import cli_cache, cli_gaits, cli_reproduce, cli_sweep, scenarios
from .cli_args import assignments
from .params import ParameterError

log = logging.getLogger("hopsim")


def cmd_list(args: argparse.Namespace) -> int:
    for name in scenarios.names():
        title, source = scenarios.heading(name)
        print(f"{name:<28} {title}  [{source}]")
    return 0


def cmd_run(args: argparse.Namespace) -> int:
    from .hybrid.simulate import BACKENDS
    from .report import run_scenario
    from .runs import KINDS

    if args.backend not in BACKENDS:
        raise ParameterError(
            f"--backend must be one of {', '.join(BACKENDS)}, got {args.backend!r}"
        )
    sc = scenarios.load(args.name).with_settings(assignments(args.set, "--set"))
    out = Path(args.out) if args.out else Path("reports") / sc.name
    print(f"{sc.name}: {sc.title} ({sc.source})", flush=True)
    rep = run_scenario(
        sc, out, backend=args.backend, figures=not args.no_figures, animation=not args.no_animation
    )
    s = rep.summary
    for line in KINDS[sc.kind].show(s):
        print(line)
    counts = ", ".join(f"{n} {v}" for v, n in s["verdicts"].items())
    print(f"  thesis rows: {counts}")
    print(f"report: {out.resolve()}")
    log.info("done in %.1f s", time.perf_counter() - args.started)
    return 0


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="hopsim", description="Simulate running models.")
    sub = ap.add_subparsers(dest="command", required=True)
    sub.add_parser("list", help="list the scenarios").set_defaults(func=cmd_list)
    run = sub.add_parser("run", help="run a scenario and write its report")
    run.add_argument("name", help="scenario name (see 'hopsim list')")
    run.add_argument("--out", help="report folder (default: reports/NAME)")
    run.add_argument(  # checked in cmd_run: importing the backends would slow every command
        "--backend", default="compiled", help="compiled (default) or reference (scipy's solve_ivp)"
    )
    run.add_argument(
        "--set",
        action="append",
        metavar="NAME=VALUE",
        help="override a parameter, an initial coordinate or a run option",
    )
    run.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    run.add_argument("--no-animation", action="store_true", help="skip the GIF/MP4")
    run.set_defaults(func=cmd_run)
    cli_gaits.register(sub)
    cli_sweep.register(sub)
    cli_reproduce.register(sub)
    cli_cache.register(sub)
    return ap


class _Elapsed(logging.Formatter):
    """``[  12.3 s] message``: the time since the command started."""

    def __init__(self) -> None:
        super().__init__()
        self.start = time.perf_counter()

    def format(self, record: logging.LogRecord) -> str:
        return f"[{time.perf_counter() - self.start:6.1f} s] {record.getMessage()}"


class _Stderr(logging.Handler):
    """Writes to whatever ``sys.stderr`` is at the time (tests capture it)."""

    def emit(self, record: logging.LogRecord) -> None:
        print(self.format(record), file=sys.stderr, flush=True)


def _announce_stages() -> None:
    """Print the report's stages (the ``hopsim`` logger) to stderr, timed from
    now; one handler however often ``main`` runs in a process."""
    handler = next((h for h in log.handlers if isinstance(h, _Stderr)), None)
    if handler is None:
        handler = _Stderr()
        log.addHandler(handler)
    handler.setFormatter(_Elapsed())
    log.setLevel(logging.INFO)


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    args.started = time.perf_counter()
    _announce_stages()
    try:
        code = args.func(args)
        sys.stdout.flush()  # a reader gone away shows here, not at interpreter exit
        return code
    except BrokenPipeError:
        _drop_stdout()
        return 1
    except (ParameterError, ValueError) as exc:
        print(f"hopsim: error: {exc}", file=sys.stderr)
        return 2


def run() -> None:
    """The ``hopsim`` console command: :func:`main`, then exit with its code
    without the interpreter's final garbage collection, which with numba's
    and pyarrow's objects loaded takes a few tenths of a second after the work
    is done (every file is closed by then: the objects are left to the OS)."""
    code = main()
    gc.freeze()
    sys.exit(code)


def _drop_stdout() -> None:
    """The reader of our output closed it (``hopsim list | head``): point stdout
    at /dev/null so that Python's final flush raises nothing, and exit quietly."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())


if __name__ == "__main__":
    run()
