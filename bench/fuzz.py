"""The long fuzz profile (issue 13 part 5): ``make fuzz``.

Runs tests/test_fuzz.py with ``HOPSIM_FUZZ=long`` (at least 10 000 draws per
registered model through ``simulate`` on both backends, ``ReturnMap``,
``find_fixed_point`` and ``hopsim gaits find``) in a child process, then writes
its counts to bench/results/fuzz.json with the date and the machine: draws per
model, outcomes by status, errors by type, CLI exit codes, and the rule's
breaches (hangs, crashes, untyped exceptions, non-finite numbers returned). A
child killed by a signal is a crash; one stopped by the per-call watchdog
(``HARD_LIMIT`` in tests/fuzz_cases.py) is a hang.

    python bench/fuzz.py [--profile long] [--out bench/results]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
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


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--profile", default="long", choices=["short", "long"])
    ap.add_argument("--out", type=Path, default=ROOT / "bench" / "results")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        counts_path = Path(tmp) / "counts.json"
        env = {**os.environ, "HOPSIM_FUZZ": args.profile, "HOPSIM_FUZZ_COUNTS": str(counts_path)}
        cmd = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider"]
        cmd += ["-W", "ignore::UserWarning", str(ROOT / "tests" / "test_fuzz.py")]
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, cwd=ROOT, env=env, check=False)
        elapsed = time.perf_counter() - t0
        counts = json.loads(counts_path.read_text()) if counts_path.exists() else {}
    models = summarise(counts.get("counts", []))
    # the watchdog exits with 1 after dumping the stack; pytest's failures also
    # exit with 1, so a missing final count file tells the two apart
    stopped = proc.returncode < 0 or not counts.get("complete", False)
    result = {
        "benchmark": "fuzz suite, tests/test_fuzz.py",
        "profile": args.profile,
        "date": datetime.now(UTC).isoformat(timespec="seconds"),
        "machine": machine(),
        "seconds": round(elapsed, 1),
        "pytest_exit_code": proc.returncode,
        "crashes": 1 if proc.returncode < 0 else 0,
        "stopped_early": stopped,
        "total": {
            "draws": sum(m["draws"] for m in models.values()),
            "hangs": sum(m["hangs"] for m in models.values()),
            "untyped_exceptions": sum(m["untyped_exceptions"] for m in models.values()),
            "non_finite": sum(m["non_finite"] for m in models.values()),
            "bad_results": sum(m["bad_results"] for m in models.values()),
        },
        "models": models,
        "failures": counts.get("failures", []),
    }
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "fuzz.json").write_text(json.dumps(result, indent=2) + "\n")
    print(json.dumps({k: result[k] for k in ("seconds", "crashes", "stopped_early", "total")}))
    for name, m in sorted(models.items()):
        print(f"{name:14s} {m['draws']:6d} draws  outcomes {dict(m['outcomes'])}")
    sys.exit(0 if proc.returncode == 0 else 1)


if __name__ == "__main__":
    main()
