"""Cold start: ``hopsim run SCENARIO`` in a new process, with an empty and with
a filled kernel cache.

Each run is a new process (``python -m hopsim.cli run SCENARIO --out TMP``)
with ``HOPSIM_CACHE_DIR`` set to a fresh folder: the first run finds it empty
and compiles every kernel (writing them to the folder), the second loads them.
Reported per scenario and cache state: the wall time of the whole command and
of its simulation stage (from the stage times ``hopsim run`` prints), and the
ratios. Results go to bench/results/cold_start.json with the date and machine.

    python bench/bench_cold_start.py [--scenario slip-stable --scenario ...]
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from datetime import UTC, datetime
from pathlib import Path

from bench_return_map import machine

SCENARIOS = ("slip-stable", "hyon-emura-adaptive")
SIMULATING = ("simulating", "closed loop")  # how the simulation stage starts
STAGE = re.compile(r"^\[\s*([0-9.]+) s\] (.*)$")


def run_once(scenario: str, cache: Path, out: Path) -> dict:
    """Wall time of ``hopsim run scenario``, of its simulation stage and of
    every stage it prints (s)."""
    env = {**os.environ, "HOPSIM_CACHE_DIR": str(cache)}
    cmd = [sys.executable, "-m", "hopsim.cli", "run", scenario, "--out", str(out)]
    t = time.perf_counter()
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True)
    wall = time.perf_counter() - t
    stages = [m.groups() for m in map(STAGE.match, proc.stderr.splitlines()) if m]
    times = [float(s) for s, _ in stages]
    i = next(i for i, (_, msg) in enumerate(stages) if msg.startswith(SIMULATING))
    ends = [*times[1:], wall]
    return {
        "total_s": wall,
        "simulation_s": ends[i] - times[i],
        "stages_s": {msg: end - t for (_, msg), t, end in zip(stages, times, ends, strict=True)},
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", action="append", help=f"default: {', '.join(SCENARIOS)}")
    ap.add_argument("--out", type=Path, default=Path(__file__).parent / "results")
    args = ap.parse_args()

    rows = {}
    with tempfile.TemporaryDirectory(prefix="hopsim-cold-start-") as tmp:
        for scenario in args.scenario or SCENARIOS:
            cache = Path(tmp) / f"cache-{scenario}"
            rows[scenario] = {
                state: run_once(scenario, cache, Path(tmp) / f"{scenario}-{state}")
                for state in ("empty cache", "filled cache")
            }
    print(f"{'scenario':<22} {'cache':<13} {'total':>9} {'simulation':>11}")
    for scenario, by_state in rows.items():
        for state, r in by_state.items():
            print(f"{scenario:<22} {state:<13} {r['total_s']:>7.1f} s {r['simulation_s']:>9.2f} s")
        cold, warm = by_state["empty cache"], by_state["filled cache"]
        print(
            f"{'':<22} {'ratio':<13} {cold['total_s'] / warm['total_s']:>8.1f}× "
            f"{cold['simulation_s'] / warm['simulation_s']:>9.1f}×"
        )
    result = {
        "benchmark": "hopsim run in a new process, empty vs filled kernel cache",
        "date": datetime.now(UTC).isoformat(timespec="seconds"),
        "machine": machine(),
        "runs": rows,
    }
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "cold_start.json").write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
