"""Cold start: ``hopsim run SCENARIO`` and ``hopsim sweep basin`` in new
processes, with an empty and with a filled kernel cache.

Each run is a new process (``python -m hopsim.cli run SCENARIO --out TMP``)
with ``HOPSIM_CACHE_DIR`` set to a fresh folder: the first run finds it empty
and compiles every kernel (writing them to the folder), the second loads them.
Reported per scenario and cache state: the wall time of the whole command and
of its simulation stage (from the stage times ``hopsim run`` prints), and the
ratios. The default basin sweep (3 × 100 × 100 initial apexes, 30 strides)
runs on 1 and on 2 worker processes, each with an empty and a filled cache.
Results go to bench/results/cold_start.json with the date and machine.

    python bench/bench_cold_start.py [--scenario slip-stable --scenario ...] [--no-sweep]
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


def sweep_once(workers: int, cache: Path, out: Path) -> float:
    """Wall time (s) of the default ``hopsim sweep basin`` on ``workers`` processes."""
    env = {**os.environ, "HOPSIM_CACHE_DIR": str(cache)}
    cmd = [sys.executable, "-m", "hopsim.cli", "sweep", "basin", "--workers", str(workers)]
    t = time.perf_counter()
    subprocess.run(
        [*cmd, "--no-figures", "--quiet", "--out", str(out)],
        env=env,
        capture_output=True,
        check=True,
    )
    return time.perf_counter() - t


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", action="append", help=f"default: {', '.join(SCENARIOS)}")
    ap.add_argument("--no-sweep", action="store_true", help="skip the basin sweep")
    ap.add_argument("--out", type=Path, default=Path(__file__).parent / "results")
    args = ap.parse_args()

    rows, sweeps = {}, {}
    with tempfile.TemporaryDirectory(prefix="hopsim-cold-start-") as tmp:
        for scenario in args.scenario or SCENARIOS:
            cache = Path(tmp) / f"cache-{scenario}"
            rows[scenario] = {
                state: run_once(scenario, cache, Path(tmp) / f"{scenario}-{state}")
                for state in ("empty cache", "filled cache")
            }
        for workers in () if args.no_sweep else (1, 2):
            cache = Path(tmp) / f"cache-sweep-{workers}"
            sweeps[f"{workers} worker(s)"] = {
                state: sweep_once(workers, cache, Path(tmp) / f"sweep-{workers}-{state}")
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
    if sweeps:
        print(f"\nhopsim sweep basin (3 × 100 × 100, 30 strides) {'empty cache':>13} {'filled':>9}")
        for name, by_state in sweeps.items():
            cold, warm = by_state["empty cache"], by_state["filled cache"]
            print(f"{name:<46} {cold:>7.1f} s {warm:>7.1f} s")
    result = {
        "benchmark": "hopsim run in a new process, empty vs filled kernel cache",
        "date": datetime.now(UTC).isoformat(timespec="seconds"),
        "machine": machine(),
        "runs": rows,
        "sweep_basin_wall_s": sweeps,
    }
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "cold_start.json").write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
