"""Thumper passive stride (flight, touchdown impact, stance, hard stop):
compiled vs scipy, one run.

The passive Thumper (stand-in parameters) from apex states at 1.2–1.8 m/s
(torso upright, leg at 90 % of its reach, toe 5 cm above the ground) to its
hard-stop impact (5.77), rtol = 1e-11, atol = 1e-12 on all paths: the
compiled stride map (the jitted section map to the hard stop, no event log,
as a ReturnMap calls it), the same through :func:`hopsim.simulate` (its
Python set-up and event log included), and scipy's solve_ivp through the
reference engine. The three are called in turn on every start (a slow spell
of a shared machine hits all alike); the table gives the median time per
stride and the ratios; the results go to bench/results/thumper_stride.json.

Why the ratio is far below the SLIP's (~170×): the stride takes only ~17
DOP853 steps (3 in the smooth flight), so scipy's cost is its per-step
overhead (~130 µs a step: ~10 µs of its Python per evaluation), while the
compiled cost is 12 evaluations a step of the phase's generated equations
(4 or 5 DOF in reduced coordinates, ~0.3 µs each) plus the guards that need
the phase's multipliers (stop torque, ground reaction: one evaluation each).
The reference calls the same compiled vector field, so a cheaper evaluation
speeds both paths; their ratio is bounded by about (12 × 10 µs) / (12 × 0.3
µs + the guards) ≈ 30. Where the compiled stride's time goes (``perf record``
of 300 000 calls of the stride map, 2026-12-25): 27 % in numba's
reference-count atomics, 12 % in sin/cos, a few per cent in Python around
the call. The compiled kernel's IR shows the atomics at its call sites: the
stage state's work array and p are counted around every call of the vector
field and the guards, which the pruning pass cannot remove across a call. So
numba's private ``_nrt=False`` on the callees gave nothing measurable;
inlining ``dynamics`` into ``vector_field`` took one level off (10 %
faster); inlining the vector field and the generated equations into the
kernel too took about 9 CPU minutes to compile and ran no faster.

    python bench/bench_thumper_stride.py [--strides 20]
"""

from __future__ import annotations

import argparse
import json
import os
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
from bench_return_map import ATOL, RTOL, interleaved_medians, machine

from hopsim import simulate
from hopsim.hybrid.compiled import build_section_map
from hopsim.models.thumper import Thumper


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--strides", type=int, default=20, help="strides per path")
    ap.add_argument("--out", type=Path, default=Path(__file__).parent / "results")
    args = ap.parse_args()

    load_before = os.getloadavg()
    model = Thumper()
    starts = np.tile(model.state(), (args.strides, 1))
    starts[:, model.state_names.index("x_cmd")] = np.linspace(1.2, 1.8, args.strides)

    def stride(backend):
        def run(y):
            tr = simulate(
                model, y, phase="flight", stop_at="stopper", dt_sample=0.0, t_end=5.0,
                backend=backend, rtol=RTOL, atol=ATOL,
            )  # fmt: skip
            return tr.events[-1].y_after

        return run

    section_map = build_section_map(model.system, "stopper")
    flight, p = model.system.phase_index("flight"), model.pack()

    def stride_map(y):
        status, _, _, y_after = section_map(y, flight, p, 5.0, RTOL, ATOL)
        assert status == 0, status
        return y_after

    paths = {
        "compiled stride map (section map, no log)": stride_map,
        "compiled via simulate() (event log, set-up)": stride("compiled"),
        "reference: scipy solve_ivp DOP853 + events": stride("reference"),
    }
    for fn in paths.values():  # compile outside the timing
        fn(starts[0])
    medians = dict(zip(paths, interleaved_medians(list(paths.values()), starts), strict=True))
    ends = {name: np.array([fn(y) for y in starts]) for name, fn in paths.items()}
    t_map, t_sim, t_ref = medians.values()
    y_map, y_sim, y_ref = ends.values()
    diff = float(np.max(np.abs(y_sim - y_ref)))
    assert np.array_equal(y_map, y_sim), "the stride map and simulate() must agree bit for bit"
    print(f"thumper passive stride to the hard stop, {args.strides} strides each")
    for name, t in medians.items():
        print(f"{name:<45} {t * 1e6:10.1f} µs   {t_ref / t:5.1f}× faster than scipy")
    print(f"max |Δ state at the hard stop| compiled vs scipy {diff:.2e}")
    result = {
        "benchmark": "thumper passive stride to the hard stop",
        "date": datetime.now(UTC).isoformat(timespec="seconds"),
        "machine": machine(),
        "load_average_before": load_before,
        "load_average_after": os.getloadavg(),
        "strides": args.strides,
        "rtol": RTOL,
        "atol": ATOL,
        "median_us": {name: t * 1e6 for name, t in medians.items()},
        "ratio_reference_over_stride_map": t_ref / t_map,
        "ratio_reference_over_simulate": t_ref / t_sim,
        "max_state_difference": diff,
    }
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "thumper_stride.json").write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
