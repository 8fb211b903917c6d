"""ASLIP apex return map: compiled vs scipy, one run.

The passive ASLIP of Poulakakis (2009) Table 4.1 from apex states at 1.8–2.4
m/s (torso upright, toe 5 cm above the ground), one stride each to the next
apex, rtol = 1e-11, atol = 1e-12 on both paths: :class:`ReturnMap` (compiled
event loop, closed-form flight, generated stance equations) and scipy's
solve_ivp through the reference engine. Each path maps all points in turn
(warm, as a fixed-point search or a basin calls it), in three rounds; the
table gives each path's best median time per map and the ratio; the results
go to bench/results/aslip_map.json with the date and the machine.

    python bench/bench_aslip_map.py [--maps 50] [--rounds 3]
"""

from __future__ import annotations

import argparse
import json
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
from bench_return_map import ATOL, RTOL, machine, time_each

from hopsim import simulate
from hopsim.analysis.return_map import ReturnMap
from hopsim.models.aslip import ASLIP


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--maps", type=int, default=50, help="maps per path")
    ap.add_argument("--rounds", type=int, default=3, help="rounds of both paths")
    ap.add_argument("--out", type=Path, default=Path(__file__).parent / "results")
    args = ap.parse_args()

    model = ASLIP()
    rm = ReturnMap(model, "apex", rtol=RTOL, atol=ATOL)
    sec = rm.section
    y_apex = model.state()
    points = np.tile(sec.reduce(model.state_names, y_apex), (args.maps, 1))
    points[:, sec.index("xd_cm")] = np.linspace(1.8, 2.4, args.maps)
    rm(points[0])  # compile outside the timing

    def reference(x):
        tr = simulate(
            model, rm.lift(x), stop_at="apex", dt_sample=0.0, t_end=60.0,
            backend="reference", rtol=RTOL, atol=ATOL,
        )  # fmt: skip
        return sec.reduce(model.state_names, tr.events[-1].y_after, reference=x)

    rounds = [
        (time_each(lambda x: rm(x).x, points), time_each(reference, points))
        for _ in range(args.rounds)
    ]
    (t_c, x_c), (t_r, x_r) = (min((r[k] for r in rounds), key=lambda m: m[0]) for k in (0, 1))
    diff = float(np.max(np.abs(np.array(x_c) - np.array(x_r))))
    print(f"aslip apex -> apex map, {args.maps} maps each, rtol={RTOL}, atol={ATOL}")
    print(f"compiled ReturnMap      {t_c * 1e6:10.1f} µs")
    print(f"reference (scipy)       {t_r * 1e6:10.1f} µs   {t_r / t_c:.0f}× slower")
    print(f"max |Δ reduced point| compiled vs scipy {diff:.2e}")
    result = {
        "benchmark": "aslip apex return map",
        "date": datetime.now(UTC).isoformat(timespec="seconds"),
        "machine": machine(),
        "maps": args.maps,
        "rounds": args.rounds,
        "rtol": RTOL,
        "atol": ATOL,
        "median_us": {"compiled": t_c * 1e6, "reference": t_r * 1e6},
        "ratio_reference_over_compiled": t_r / t_c,
        "max_point_difference": diff,
    }
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "aslip_map.json").write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
