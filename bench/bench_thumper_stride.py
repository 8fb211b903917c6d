"""Thumper passive stride (flight, touchdown impact, stance, hard stop):
compiled vs scipy, one run.

The passive Thumper (stand-in parameters) from apex states at 1.2–1.8 m/s
(torso upright, leg at 90 % of its reach, toe 5 cm above the ground) to its
hard-stop impact (5.77), rtol = 1e-11, atol = 1e-12 on both paths: the
compiled event loop (generated 6-DOF equations, constraints by multipliers)
and scipy's solve_ivp through the reference engine, both through
:func:`hopsim.simulate` with no samples. The table gives the median time per
stride and the ratio; the results go to bench/results/thumper_stride.json.
The compiled time includes simulate()'s per-call set-up; the passive Thumper
has no periodic stride, so the compiled ReturnMap of issue 12's "50×" target
waits for the controlled stride (the controller's part).

    python bench/bench_thumper_stride.py [--strides 20]
"""

from __future__ import annotations

import argparse
import json
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
from bench_return_map import ATOL, RTOL, machine, time_each

from hopsim import simulate
from hopsim.models.thumper import Thumper


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--strides", type=int, default=20, help="strides per path")
    ap.add_argument("--out", type=Path, default=Path(__file__).parent / "results")
    args = ap.parse_args()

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

    stride("compiled")(starts[0])  # compile outside the timing
    t_c, y_c = time_each(stride("compiled"), starts)
    t_r, y_r = time_each(stride("reference"), starts)
    diff = float(np.max(np.abs(np.array(y_c) - np.array(y_r))))
    print(f"thumper passive stride to the hard stop, {args.strides} strides each")
    print(f"compiled                {t_c * 1e6:10.1f} µs")
    print(f"reference (scipy)       {t_r * 1e6:10.1f} µs   {t_r / t_c:.0f}× slower")
    print(f"max |Δ state at the hard stop| compiled vs scipy {diff:.2e}")
    result = {
        "benchmark": "thumper passive stride to the hard stop",
        "date": datetime.now(UTC).isoformat(timespec="seconds"),
        "machine": machine(),
        "strides": args.strides,
        "rtol": RTOL,
        "atol": ATOL,
        "median_us": {"compiled": t_c * 1e6, "reference": t_r * 1e6},
        "ratio_reference_over_compiled": t_r / t_c,
        "max_state_difference": diff,
    }
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "thumper_stride.json").write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
