"""Thumper passive stride (flight, touchdown impact, stance, hard stop):
compiled vs scipy, one run.

The passive Thumper (stand-in parameters) from apex states at 1.0–1.5 m/s
(torso upright, leg at 90 % of its reach, toe 5 cm above the ground; at
1.6 m/s the stance after the touchdown impact starts outside the friction
cone, |F^T|/F^N = 1.2, which ends the run as slipped, and from 1.7 m/s
with F^N < 0, the leg pulling, as contact lost) to its
hard-stop impact (5.77), rtol = 1e-11, atol = 1e-12 on all paths: the
compiled stride map (the jitted section map to the hard stop, no event log,
as a ReturnMap calls it), the same through :func:`hopsim.simulate` (its
Python set-up and event log included), and scipy's solve_ivp through the
reference engine. Two timings, both medians or bests over the same starts:
single calls, the three paths called in turn on every start (a slow spell of
a shared machine hits all alike, but every compiled call then starts with the
caches a scipy call left: about 15 µs of a stride's ~55 µs), and the 20
starts back to back, as a fixed-point search or a sweep calls a stride map
(best of 5 rounds, the paths in turn). The table gives the time per stride
and the ratios; the results go to bench/results/thumper_stride.json.

Why the ratio is far below the SLIP's (~170×): the stride takes only ~17
DOP853 steps (3 in the smooth flight) and ~240 evaluations of the vector
field, so scipy's cost is its per-step overhead (~130 µs a step: ~10 µs of
its Python per evaluation), while the compiled cost is those evaluations of
the phase's generated equations (4 or 5 DOF in reduced coordinates, ~50–70
ns each) plus ~190 guard values, two of them per stance step a full
evaluation (the ground reaction). The reference calls the same compiled
vector field, so a cheaper evaluation speeds both paths. What made the
compiled stride cheaper (``perf record`` of 100 000 calls, 2026-12-25):

* the equations (``simplify="product_to_sum"`` in their specs,
  :mod:`hopsim.mechanics.generate`): M as sums of sinusoids, h from it, sin
  and cos of the coordinates only: a flight evaluation ~130 → ~50 ns, a
  stance one ~105 → ~70 ns;
* no reference counting in the vector field and the guards
  (:data:`hopsim.models.thumper.dynamics.NO_REFCOUNT`): numba's atomic
  increments and decrements around their calls took 24 % of a stride, 7 %
  are left (the kernel's own arrays);
* ``dynamics`` inlined into ``vector_field``: 10 %;
* (later) the toe's and the hip's height in the guards from the generated
  tuple kinematics instead of the position arrays: a guard value 147 → 78
  ns (in a loop 66 → 39 µs a stride, 58.7 → 52.1×, in two runs of a
  machine whose speed varies twofold: scipy 3.9 and 2.0 ms).

Now sin and cos take 17 % (three angles an evaluation in stance), Python
around the call ~3 µs. Tried and not kept: the guards' and the stepper's
helpers in the kernel without reference counting (nothing measurable),
inlining the vector field and the equations into the kernel (about 9 CPU
minutes to compile, no faster).

    python bench/bench_thumper_stride.py [--strides 20]
"""

from __future__ import annotations

import argparse
import json
import os
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
from bench_return_map import ATOL, RTOL, bare_call, best_per_point, interleaved_medians, machine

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
    starts[:, model.state_names.index("x_cmd")] = np.linspace(1.0, 1.5, args.strides)

    def stride(backend):
        def run(y):
            tr = simulate(
                model, y, phase="flight", stop_at="stopper", dt_sample=0.0, t_end=5.0,
                backend=backend, rtol=RTOL, atol=ATOL,
            )  # fmt: skip
            return tr.events[-1].y_after

        return run

    section_map = build_section_map(model.system, "stopper")
    bare = bare_call(section_map, model.system.phase_index("flight"), model.pack(), t_max=5.0)

    def stride_map(y):
        status, _, _, y_after = bare(y)
        assert status == 0, status
        return y_after

    paths = {
        "compiled stride map (section map, no log)": stride_map,
        "compiled via simulate() (event log, set-up)": stride("compiled"),
        "reference: scipy solve_ivp DOP853 + events": stride("reference"),
    }
    for fn in paths.values():  # compile outside the timing
        fn(starts[0])
    fns = list(paths.values())
    single = dict(zip(paths, interleaved_medians(fns, starts), strict=True))

    def batch(fn):
        return lambda: [fn(y) for y in starts]

    in_turn = dict(
        zip(paths, best_per_point([batch(fn) for fn in fns], len(starts), 5), strict=True)
    )
    ends = {name: np.array([fn(y) for y in starts]) for name, fn in paths.items()}
    t_map, t_sim, t_ref = single.values()
    b_map, b_sim, b_ref = in_turn.values()
    y_map, y_sim, y_ref = ends.values()
    diff = float(np.max(np.abs(y_sim - y_ref)))
    assert np.array_equal(y_map, y_sim), "the stride map and simulate() must agree bit for bit"
    print(f"thumper passive stride to the hard stop, {args.strides} strides each")
    print(f"{'path':<45} {'single calls':>22} {'the starts in a loop':>26}")
    for name in paths:
        t, b = single[name], in_turn[name]
        print(
            f"{name:<45} {t * 1e6:8.1f} µs {t_ref / t:6.1f}× {b * 1e6:12.1f} µs {b_ref / b:6.1f}×"
        )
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
        "median_us": {name: t * 1e6 for name, t in single.items()},
        "ratio_reference_over_stride_map": t_ref / t_map,
        "ratio_reference_over_simulate": t_ref / t_sim,
        "in_a_loop_best_of_5_us": {name: t * 1e6 for name, t in in_turn.items()},
        "in_a_loop_ratio_reference_over_stride_map": b_ref / b_map,
        "in_a_loop_ratio_reference_over_simulate": b_ref / b_sim,
        "max_state_difference": diff,
    }
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "thumper_stride.json").write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
