"""Command line: ``hopsim list``, ``hopsim run NAME``, ``hopsim gaits ...``,
``hopsim sweep ...``."""

from __future__ import annotations

import argparse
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


def _num(value: float | None, spec: str) -> str:
    """``value`` formatted by ``spec``; "—" where the run gave none (no samples)."""
    return "—" if value is None else format(value, spec)


def _format_row(row: dict) -> str:
    """One thesis-vs-ours row: the claim, ours, the test applied and the verdict."""
    ours = _num(row["ours"], ".6g")
    if row["thesis_kind"] == "claim":
        thesis = row["claim"]
    else:
        thesis = f"{row['thesis']:.6g}" + (" (derived)" if row["thesis_kind"] == "derived" else "")
    test = row["tolerance"]
    if row["rel_diff"] is not None and row["claim"] == "value":
        test = f"rel. diff {row['rel_diff']:.2%}, {test}"
    verdict = row["verdict"].upper() if row["verdict"] == "differs" else row["verdict"]
    reason = f" ({row['reason']})" if row["reason"] else ""
    return (
        f"  {row['quantity']:<58} thesis {thesis:>10}  ours {ours:>10}  [{test}] {verdict}{reason}"
    )


def _print_gaits(summary: dict) -> None:
    for g in summary["gaits"]:
        state = ", ".join(f"{k} = {v:.6g}" for k, v in g["reduced_state"].items())
        verdict = {None: "", True: " (as in the thesis)", False: " (DIFFERS from the thesis)"}
        kind = "stable" if g["stable"] else "unstable"
        print(f"  {g['label']}: {g['message']}")
        print(f"    {state}; held {', '.join(g['held']) or 'nothing'}")
        print(
            f"    max |λ| without the trivial one = {g['max_abs_without_trivial']:.5g}: "
            f"{kind}{verdict[g['stability_as_thesis']]}"
        )
        for row in g["comparison"]:
            print("  " + _format_row(row))


def cmd_run(args: argparse.Namespace) -> int:
    from .hybrid.simulate import BACKENDS
    from .report import run_scenario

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
    if s.get("kind") == "gaits":
        _print_gaits(s)
    elif s.get("kind") == "family":
        f = s["family"]
        print(f"  {f['n_points']} gaits, {f.get('n_stable', '?')} stable")
        for row in s["comparison"]:
            print(_format_row(row))
    elif s.get("kind") == "passive-gaits":
        f = s["family"]
        lo, hi = f.get("speed_range", [float("nan")] * 2)
        print(f"  exact family: {f['n_gaits']} gaits, xd_c0 {lo:.3g} to {hi:.4g} m/s")
        for row in s["comparison"]:
            print(_format_row(row))
    elif s.get("kind") == "comparison":
        for v in s["variants"]:
            print(f"  {v['label']}: {v['outcome']['reason']}, {v['steps']} steps")
            for row in v["comparison"]:
                print("  " + _format_row(row))
        for row in s["comparison"]:
            print(_format_row(row))
    elif s.get("kind") == "basin":
        for row in s["basin"]["per_alpha"]:
            print("  " + ", ".join(f"{k} = {v}" for k, v in row.items() if not isinstance(v, dict)))
    else:
        print(f"  outcome: {s['outcome']['reason']}")
        verdict = "as in the thesis" if s["outcome_as_thesis"] else "DIFFERS from the thesis"
        print(f"  steps: {s['steps']}   thesis outcome: {s['expected_status']} ({verdict})")
        if s.get("kind") == "control":
            m = s["metrics"]
            print(f"  open loop: {s['open_loop_outcome']['reason']}")
            force, mu = _num(m["min_normal_force"], ".4g"), _num(m["friction_needed"], ".3g")
            print(f"  smallest normal ground force in stance: {force} N; friction needed: μ ≥ {mu}")
        for row in s["comparison"]:
            print(_format_row(row))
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


def _drop_stdout() -> None:
    """The reader of our output closed it (``hopsim list | head``): point stdout
    at /dev/null so that Python's final flush raises nothing, and exit quietly."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())


if __name__ == "__main__":
    sys.exit(main())
