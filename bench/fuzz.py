"""The long fuzz profile (issue 13 part 5): ``make fuzz``.

Runs tests/test_fuzz.py with ``HOPSIM_FUZZ=long`` (at least 10 000 draws per
registered model through ``simulate`` on both backends, ``ReturnMap``,
``find_fixed_point`` and ``hopsim gaits find``) in a child process, then writes
its counts to bench/results/fuzz.json with the date and the machine: draws per
model, outcomes by status, errors by type, CLI exit codes, and the rule's
breaches (hangs, crashes, untyped exceptions, non-finite numbers returned). A
child killed by a signal is a crash; one stopped by the per-call watchdog
(``HARD_LIMIT`` in tests/fuzz_cases.py) is a hang.

    python bench/fuzz.py [--profile long] [--out bench/results] [--rounds 10]
                         [--jobs 1] [--minutes M]

The draws run in ``--rounds`` pytest runs (10), each a fraction of every
entry of every model with its own random seed, so a run stopped by
``--minutes`` (as Ctrl-C would; the counts so far, written every 500 draws,
stay, marked ``stopped_by_time_limit``) has drawn every entry alike. ``--jobs``
runs that many rounds at once (one per core).
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from concurrent.futures import ThreadPoolExecutor
from datetime import UTC, datetime
from pathlib import Path

from bench_return_map import machine

ROOT = Path(__file__).resolve().parent.parent


def summarise(rows: list[dict]) -> dict:
    """Counts by model: draws, outcomes by status, errors by type, exits, breaches."""
    models: dict[str, dict] = defaultdict(
        lambda: {
            "draws": 0,
            "by_entry": defaultdict(int),
            "outcomes": defaultdict(int),
            "errors": defaultdict(int),
            "cli_exit_codes": defaultdict(int),
            "fixed_points": defaultdict(int),
            "hangs": 0,
            "untyped_exceptions": 0,
            "non_finite": 0,
            "bad_results": 0,
        }
    )
    for r in rows:
        m, kind, n = models[r["model"]], r["ending"], r["n"]
        m["by_entry"][r["entry"]] += n
        if kind == "hang":  # counted on top of how the slow call ended
            m["hangs"] += n
            continue
        m["draws"] += n
        head, _, tail = kind.partition(":")
        if head == "outcome":
            m["outcomes"][tail] += n
        elif head == "error":
            m["errors"][tail] += n
        elif head == "exit":
            m["cli_exit_codes"][tail] += n
        elif head == "untyped":
            m["untyped_exceptions"] += n
        elif kind == "non_finite":
            m["non_finite"] += n
        elif kind == "bad_result":
            m["bad_results"] += n
        else:
            m["fixed_points"][kind] += n
    return json.loads(json.dumps(models))


def _round(env: dict, counts_path: Path, deadline: float | None) -> tuple[int, bool, dict]:
    """One pytest run of tests/test_fuzz.py: (exit code, stopped by the time
    limit, its counts)."""
    cmd = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider"]
    cmd += ["-W", "ignore::UserWarning", str(ROOT / "tests" / "test_fuzz.py")]
    if deadline is not None and time.time() > deadline:  # never started
        return 0, True, {}
    proc = subprocess.Popen(cmd, cwd=ROOT, env={**env, "HOPSIM_FUZZ_COUNTS": str(counts_path)})
    timed_out = False
    try:
        proc.wait(timeout=None if deadline is None else max(deadline - time.time(), 1.0))
    except subprocess.TimeoutExpired:  # stop as Ctrl-C would; the counts so far stay
        timed_out = True
        proc.send_signal(signal.SIGINT)
        proc.wait()
    counts = json.loads(counts_path.read_text()) if counts_path.exists() else {}
    return proc.returncode, timed_out, counts


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--profile", default="long", choices=["short", "long"])
    ap.add_argument("--out", type=Path, default=ROOT / "bench" / "results")
    ap.add_argument("--rounds", type=int, default=10, help="the draws split into rounds (10)")
    ap.add_argument("--jobs", type=int, default=1, help="rounds run at once (1)")
    ap.add_argument(
        "--minutes", type=float, default=None, help="stop after this long, keeping the counts"
    )
    args = ap.parse_args()
    deadline = None if args.minutes is None else time.time() + 60.0 * args.minutes
    env = {**os.environ, "HOPSIM_FUZZ": args.profile, "HOPSIM_FUZZ_ROUNDS": str(args.rounds)}
    rows: list[dict] = []
    failures: list[dict] = []
    codes: list[int] = []
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp, ThreadPoolExecutor(args.jobs) as pool:
        # every round draws each entry of each model
        rounds = [
            pool.submit(_round, env, Path(tmp) / f"counts-{k}.json", deadline)
            for k in range(args.rounds)
        ]
        ended = [r.result() for r in rounds]
    for code, _, counts in ended:
        codes.append(code)
        rows += counts.get("counts", [])
        failures += counts.get("failures", [])
    timed_out = any(t for _, t, _ in ended)
    incomplete = not all(counts.get("complete", False) for _, _, counts in ended)
    elapsed = time.perf_counter() - t0
    models = summarise(rows)
    # a round killed by a signal (not by the time limit) crashed; the watchdog
    # exits with 1 like a failing pytest but leaves its counts incomplete
    crashed = sum(1 for code, stopped, _ in ended if code < 0 and not stopped)
    result = {
        "benchmark": "fuzz suite, tests/test_fuzz.py",
        "profile": args.profile,
        "date": datetime.now(UTC).isoformat(timespec="seconds"),
        "machine": machine(),
        "seconds": round(elapsed, 1),
        "rounds": {
            "planned": args.rounds,
            "run": sum(1 for _, _, counts in ended if counts),
            "jobs": args.jobs,
            "pytest_exit_codes": codes,
        },
        "crashes": crashed,
        "stopped_early": timed_out or incomplete,
        "stopped_by_time_limit": timed_out,
        "total": {
            "draws": sum(m["draws"] for m in models.values()),
            "hangs": sum(m["hangs"] for m in models.values()),
            "untyped_exceptions": sum(m["untyped_exceptions"] for m in models.values()),
            "non_finite": sum(m["non_finite"] for m in models.values()),
            "bad_results": sum(m["bad_results"] for m in models.values()),
        },
        "models": models,
        "failures": failures,
    }
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "fuzz.json").write_text(json.dumps(result, indent=2) + "\n")
    print(json.dumps({k: result[k] for k in ("seconds", "crashes", "stopped_early", "total")}))
    for name, m in sorted(models.items()):
        print(f"{name:14s} {m['draws']:6d} draws  outcomes {dict(m['outcomes'])}")
    sys.exit(0 if not failures and crashed == 0 else 1)


if __name__ == "__main__":
    main()
