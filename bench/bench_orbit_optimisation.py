"""Nominal-orbit optimisation (Poulakakis (2009) (4.77)–(4.78)): SLSQP against
trust-constr on the same problem, one run.

The SLIP-embedding problem of :mod:`hopsim.studies.nominal_orbits` (12
decision variables and the epigraph variable, periodicity on the 5-dim
lift-off section, speed and energy equalities, F^N ≥ 0 and the epigraph's
inequalities at 41 stance samples), from the same start, with scipy's SLSQP
and trust-constr (BFGS Hessians, gradients by central differences on the
simulated stride), both at the default tolerance of ``optimise`` (1e-10).
Per method: wall time, iterations, strides simulated (finite differences
included),
final cost, max |u1ᵃ| and the largest constraint violation; the results go
to bench/results/orbit_optimisation.json with the date and the machine.

    python bench/bench_orbit_optimisation.py [--max-iter 300]
"""

from __future__ import annotations

import argparse
import json
from datetime import UTC, datetime
from pathlib import Path

from bench_return_map import machine

from hopsim.analysis.orbit_optimisation import METHODS, optimise
from hopsim.studies.nominal_orbits import slip_embedding_problem


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max-iter", type=int, default=300)
    ap.add_argument("--out", type=Path, default=Path(__file__).parent / "results")
    args = ap.parse_args()
    rows = {}
    for method in METHODS:
        r = optimise(slip_embedding_problem(), method, max_iter=args.max_iter, log=None)
        rows[method] = {
            "seconds": r.seconds,
            "iterations": r.iterations,
            "strides_simulated": r.evaluations,
            "cost": r.cost,
            "peak_abs_u1a": r.peak,
            "violation": r.violation,
            "success": r.success,
            "message": r.message,
        }
        print(f"{method:12s} {r.seconds:8.1f} s {r.iterations:4d} it cost {r.cost:.8g} "
              f"|u1a| {r.peak:.4g} N violation {r.violation:.2e} ({r.message})")  # fmt: skip
    out = {
        "benchmark": "nominal orbit optimisation, SLIP embedding on the ASLIP",
        "date": datetime.now(UTC).isoformat(timespec="seconds"),
        "machine": machine(),
        "methods": rows,
        "ratio_time_trust_constr_over_slsqp": rows["trust-constr"]["seconds"]
        / rows["SLSQP"]["seconds"],
    }
    args.out.mkdir(exist_ok=True)
    (args.out / "orbit_optimisation.json").write_text(json.dumps(out, indent=2) + "\n")


if __name__ == "__main__":
    main()
