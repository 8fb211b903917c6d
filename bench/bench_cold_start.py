"""Cold start: ``hopsim run SCENARIO`` and ``hopsim sweep basin`` in new
processes, with an empty and with a filled kernel cache.

Each run is a new process (``python -m hopsim.cli run SCENARIO --out TMP``)
with ``HOPSIM_CACHE_DIR`` set to a fresh folder: the first run finds it empty
and compiles every kernel (writing them to the folder), the second loads them.
Reported per scenario and cache state: the wall time of the whole command and
of its simulation stage (from the stage times ``hopsim run`` prints), and the
ratios. The default basin sweep (3 × 100 × 100 initial apexes, 30 strides)
runs on 1 and on 2 worker processes, first with an empty cache, then
``--repeat`` times each with the filled cache, alternating, so that a change
of the machine's load hits both alike: reported are the medians, the spread
and the ratio 1 worker / 2 workers of each pair, and that ratio estimated from
each process's CPU time (what a machine with a free core per process would
give). Results go to bench/results/cold_start.json with the date, the machine
and its load average before and after.

Every process writes and reads Python bytecode in a folder of the run
(``PYTHONPYCACHEPREFIX``, ``PYTHONDONTWRITEBYTECODE`` unset), as an installed
package has it: the first run of a command compiles hopsim's modules, the
others load them (with bytecode switched off every process would compile
them again, ~45 ms of CPU here).

Why the sweep's 1 → 2 worker ratio stays near 1.6 on two cores: every process
first spends S ≈ 1.1 s of its own (importing numpy, numba and pyarrow, ~0.7 s;
loading its two kernels, ~0.4 s, most of it numba's first-use set-up, which
imports scipy.linalg for its BLAS check), then writes the chunks and the
results (~0.3 s, the sweep's own process only). The workers do their set-up
while the sweep's process does its own, so only the W ≈ 5 s of stepping
halves: (S + W) / (S + W / 2) ≈ 1.65 at best (2026-12-25: medians 1.59–1.63).

    python bench/bench_cold_start.py [--scenario slip-stable ...] [--no-runs] [--no-sweep]
"""

from __future__ import annotations

import argparse
import json
import os
import re
import statistics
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


def child_env(cache: Path) -> dict[str, str]:
    """The environment of a measured process: the kernel cache ``cache`` and
    bytecode in ``pycache`` beside it (one folder for all the runs)."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    return {
        **env,
        "HOPSIM_CACHE_DIR": str(cache),
        "PYTHONPYCACHEPREFIX": str(cache.parent / "pycache"),
    }


def run_once(scenario: str, cache: Path, out: Path) -> dict:
    """Wall time of ``hopsim run scenario``, of its simulation stage and of
    every stage it prints (s)."""
    env = child_env(cache)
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


# ``hopsim ...`` as the console command runs it (:func:`hopsim.cli.run`, which
# exits without the final garbage collection), reporting on exit the CPU seconds
# of its own process and of its worker processes (reaped by then): a shared
# machine's load stretches wall times, but not how the work splits between the
# processes.
CPU_REPORT = """
import atexit, resource, sys
def report():
    own, kids = (resource.getrusage(w) for w in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN))
    print(f"cpu {own.ru_utime + own.ru_stime} {kids.ru_utime + kids.ru_stime}", file=sys.stderr)
atexit.register(report)
from hopsim.cli import run
run()
"""


def sweep_once(workers: int, cache: Path, out: Path) -> dict:
    """Wall time of the default ``hopsim sweep basin`` on ``workers`` processes,
    and the CPU time of the sweep's own process and of its workers (s)."""
    env = child_env(cache)
    cmd = [sys.executable, "-c", CPU_REPORT, "sweep", "basin", "--workers", str(workers)]
    t = time.perf_counter()
    proc = subprocess.run(
        [*cmd, "--no-figures", "--quiet", "--out", str(out)],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    wall = time.perf_counter() - t
    own, kids = map(float, proc.stderr.strip().splitlines()[-1].split()[1:])
    return {"wall_s": wall, "cpu_own_s": own, "cpu_workers_s": kids}


def spread(values: list[float]) -> str:
    """``median (min–max)``."""
    return f"{statistics.median(values):.2f} ({min(values):.2f}–{max(values):.2f})"


def sweeps(tmp: Path, repeat: int) -> dict:
    """The basin sweep on 1 and 2 workers: an empty cache once each, then the
    filled cache ``repeat`` times each, alternating. Beside the wall times, an
    estimate for a machine with a free core per process: the 1-worker CPU
    time over the larger of the 2-worker run's two processes' (the sweep's own
    process computes too, so the two split the chunks)."""
    caches = {w: tmp / f"cache-sweep-{w}" for w in (1, 2)}
    empty = {w: sweep_once(w, caches[w], tmp / f"sweep-{w}-empty") for w in (1, 2)}
    filled: dict[int, list[dict]] = {1: [], 2: []}
    for r in range(repeat):
        for w in (1, 2):
            filled[w].append(sweep_once(w, caches[w], tmp / f"sweep-{w}-filled-{r}"))
    walls = {w: [run["wall_s"] for run in filled[w]] for w in (1, 2)}
    ratios = [a / b for a, b in zip(walls[1], walls[2], strict=True)]
    cpu_1 = [run["cpu_own_s"] for run in filled[1]]
    cpu_2 = [max(run["cpu_own_s"], run["cpu_workers_s"]) for run in filled[2]]
    estimates = [a / b for a, b in zip(cpu_1, cpu_2, strict=True)]
    return {
        "wall_s": {
            f"{w} worker(s)": {
                "empty cache": empty[w]["wall_s"],
                "filled cache": statistics.median(walls[w]),
                "filled cache runs": filled[w],
            }
            for w in (1, 2)
        },
        "speedup_2_workers_filled": {"median": statistics.median(ratios), "runs": ratios},
        "speedup_2_workers_empty": empty[1]["wall_s"] / empty[2]["wall_s"],
        "speedup_2_workers_filled_cpu_estimate": {
            "median": statistics.median(estimates),
            "runs": estimates,
        },
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", action="append", help=f"default: {', '.join(SCENARIOS)}")
    ap.add_argument("--no-runs", action="store_true", help="skip the hopsim run scenarios")
    ap.add_argument("--no-sweep", action="store_true", help="skip the basin sweep")
    ap.add_argument("--repeat", type=int, default=5, help="filled-cache sweeps per worker count")
    ap.add_argument("--out", type=Path, default=Path(__file__).parent / "results")
    args = ap.parse_args()

    load_before = os.getloadavg()
    rows, sweep = {}, {}
    with tempfile.TemporaryDirectory(prefix="hopsim-cold-start-") as tmp:
        for scenario in () if args.no_runs else args.scenario or SCENARIOS:
            cache = Path(tmp) / f"cache-{scenario}"
            rows[scenario] = {
                state: run_once(scenario, cache, Path(tmp) / f"{scenario}-{state}")
                for state in ("empty cache", "filled cache")
            }
        if not args.no_sweep:
            sweep = sweeps(Path(tmp), args.repeat)
    load_after = os.getloadavg()
    print(f"{'scenario':<22} {'cache':<13} {'total':>9} {'simulation':>11}")
    for scenario, by_state in rows.items():
        for state, r in by_state.items():
            print(f"{scenario:<22} {state:<13} {r['total_s']:>7.1f} s {r['simulation_s']:>9.2f} s")
        cold, warm = by_state["empty cache"], by_state["filled cache"]
        print(
            f"{'':<22} {'ratio':<13} {cold['total_s'] / warm['total_s']:>8.1f}× "
            f"{cold['simulation_s'] / warm['simulation_s']:>9.1f}×"
        )
    if sweep:
        print("\nhopsim sweep basin (3 × 100 × 100, 30 strides), wall s; filled: median (min–max)")
        for name, r in sweep["wall_s"].items():
            walls = [run["wall_s"] for run in r["filled cache runs"]]
            print(f"  {name:<12} empty {r['empty cache']:6.2f}   filled {spread(walls)}")
        print(
            f"  1 worker / 2 workers: filled {spread(sweep['speedup_2_workers_filled']['runs'])}×, "
            f"empty {sweep['speedup_2_workers_empty']:.2f}×"
        )
        estimate = sweep["speedup_2_workers_filled_cpu_estimate"]["runs"]
        print(f"  the same from the processes' CPU times (a free core each): {spread(estimate)}×")
    print(f"load average (1, 5, 15 min) before {load_before}, after {load_after}")
    result = {
        "benchmark": "hopsim run and hopsim sweep basin in new processes, "
        "empty vs filled kernel cache",
        "date": datetime.now(UTC).isoformat(timespec="seconds"),
        "machine": machine(),
        "load_average_before": load_before,
        "load_average_after": load_after,
        "runs": rows,
        "sweep_basin": sweep,
    }
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "cold_start.json").write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
