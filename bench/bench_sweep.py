"""SLIP basin sweep (S §4.1.3): a 100 × 100 grid of initial apexes, 1 vs 2 workers.

The grid is α_TD = 0.35 rad, ẋ0 ∈ [2, 4] m/s × z0 ∈ [0.22, 0.4] m (100 × 100),
up to 30 apex-to-apex strides per point (converged at 1e-8), rtol = 1e-12,
atol = 1e-13, chunks of 250 points. Each configuration runs twice:

* cold: as a user starts it, JIT compilation in every process included
  (1 worker: serial in this process; 2 workers: a fresh spawn process pool);
* warm: the compiled code already loaded (this process again; a pool whose
  workers have compiled).

The table reports wall time, points/s and the 1 → 2 speed-up; all runs must
give the same table. Results go to bench/results/sweep.json with the date and
the machine (and the load average: other jobs on the machine slow it down).

    python bench/bench_sweep.py [--n 100] [--strides 30]
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
from bench_return_map import machine

from hopsim.analysis.sweep import local_executor, same_table
from hopsim.studies.slip_basin import basin_batch, run_basin, summarize

ALPHA = 0.35
TARGET_S = 30.0  # 2 workers, cold


def _warm() -> int:
    """Compile the basin loop in a pool worker; returns its pid."""
    basin_batch([{"alpha_TD": ALPHA, "xd0": 3.0, "z0": 0.26}])
    time.sleep(0.5)  # stay busy so that the next warm-up goes to another worker
    return os.getpid()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=100, help="grid points per axis (100 for the record)")
    ap.add_argument("--strides", type=int, default=30)
    ap.add_argument("--chunk", type=int, default=250)
    ap.add_argument("--out", type=Path, default=Path(__file__).parent / "results")
    args = ap.parse_args()

    xd0 = np.linspace(2.0, 4.0, args.n)
    z0 = np.linspace(0.22, 0.4, args.n)
    n_points = args.n * args.n
    load = os.getloadavg()
    runs: dict[str, dict] = {}
    tables = []
    with tempfile.TemporaryDirectory(prefix="bench-sweep-") as tmp:

        def timed(name: str, **kw) -> None:
            t0 = time.perf_counter()
            res = run_basin(
                [ALPHA],
                xd0,
                z0,
                Path(tmp) / name,
                strides=args.strides,
                chunk_size=args.chunk,
                progress=False,
                restart=True,
                **kw,
            )
            wall = time.perf_counter() - t0
            runs[name] = {
                "workers": kw.get("workers") or 2,
                "wall_s": wall,
                "points_per_s": n_points / wall,
                "backend": res.backend,
                # chunk seconds summed over the workers: about twice the serial
                # figure when two workers had to share one core
                "compute_s": res.compute_seconds,
            }
            tables.append(res.table)

        timed("1 worker, cold", workers=1)
        timed("2 workers, cold", workers=2)
        timed("1 worker, warm", workers=1)
        with local_executor(2) as pool:
            pids = {f.result() for f in [pool.submit(_warm) for _ in range(2)]}
            while len(pids) < 2:  # make sure both workers have compiled
                pids |= {f.result() for f in [pool.submit(_warm) for _ in range(2)]}
            timed("2 workers, warm", executor=pool)
    identical = all(same_table(t, tables[0]) for t in tables[1:])
    s = summarize(tables[0])
    speedup = {
        "cold": runs["1 worker, cold"]["wall_s"] / runs["2 workers, cold"]["wall_s"],
        "warm": runs["1 worker, warm"]["wall_s"] / runs["2 workers, warm"]["wall_s"],
    }
    print(
        f"SLIP basin sweep: alpha_TD = {ALPHA}, {args.n} x {args.n} initial apexes, "
        f"<= {args.strides} strides, chunks of {args.chunk}; load average at start "
        f"{load[0]:.2f} on {os.cpu_count()} cores"
    )
    print(f"{'run':<18} {'wall':>9} {'points/s':>10} {'speed-up 1->2':>14} {'sum of chunks':>14}")
    for name, r in runs.items():
        up = ""
        if name.startswith("2"):
            up = f"{speedup['cold' if 'cold' in name else 'warm']:.2f}x"
        print(
            f"{name:<18} {r['wall_s']:>7.2f} s {r['points_per_s']:>10.0f} {up:>14} "
            f"{r['compute_s']:>12.2f} s"
        )
    print(
        f"converged {s['converged']}, fell {s['fell']}, not converged {s['not_converged']}; "
        f"all tables identical: {identical}; 2 workers cold < {TARGET_S:.0f} s: "
        f"{runs['2 workers, cold']['wall_s'] < TARGET_S}"
    )
    result = {
        "benchmark": "slip basin sweep",
        "date": datetime.now(UTC).isoformat(timespec="seconds"),
        "machine": machine(),
        "load_average_at_start": [round(x, 2) for x in load],
        "grid": {"alpha_TD": ALPHA, "xd0": [2.0, 4.0, args.n], "z0": [0.22, 0.4, args.n]},
        "points": n_points,
        "strides_max": args.strides,
        "chunk_size": args.chunk,
        "runs": runs,
        "speedup_1_to_2": speedup,
        "target_2_workers_cold_s": TARGET_S,
        "target_met": runs["2 workers, cold"]["wall_s"] < TARGET_S,
        "tables_identical": identical,
        "outcomes": {k: s[k] for k in ("converged", "fell", "not_converged", "invalid_start")},
    }
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "sweep.json").write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
