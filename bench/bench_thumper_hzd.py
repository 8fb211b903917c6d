"""Thumper under the compliant HZD controller, strides of its stored orbit:
compiled path vs scipy reference, one run.

The closed loop of ``thumper-nominal`` (P §6.6, the stored orbit of
:mod:`hopsim.studies.thumper_orbit`, β fixed) from its touchdown point,
``--strides`` strides to the next touchdowns at the studies' rtol = 1e-10,
atol = 1e-11, on both paths: the compiled event loop (its kernels compiled
once per machine or loaded from the kernel cache by the set-up), and scipy's
solve_ivp (DOP853) with the same guards, resets and controller updates.
Reported: the time per stride (best of ``--repeat``), the ratio, and how far
the two paths' states at the last touchdown lie apart. Results go to
bench/results/thumper_hzd.json with the date and machine.

A closed-loop stride takes about eight times the evaluations of the
passive one (~2000: ~90 accepted steps, and in compression and injection
about one rejected step to each accepted one; the law's constraints are
piecewise), and every evaluation of the vector field runs the law: the
outputs, their Jacobian W and q̈'s affine part f0 + G u from one factor of
the phase's mass matrix (``phase_response``), and the plant's rates from
them.
What made it cheaper (2026-12-25; this bench at the session's first commit:
4.77 ms a stride, 4.0× faster than scipy; one stride through ``simulate``,
its Python included, in brackets): the law evaluated only for the guards
that read the inputs (``Guard.uses_input``; 5.3 → 3.8 ms), the law without
arrays and compiled without reference counting (→ 2.1 ms), f0 and G from
one factor instead of three evaluations of the phase's motion (→ 1.45 ms),
and (2026-12-25, later) the plant's rates q̈ = f0 + G u from that same
response instead of the plant's dynamics solving the mass matrix again
(``outputs.law_and_dynamics``; 0.76 ms and 19.6× → 0.54 ms and 29.1×; the
vector field in stance 397 → 254 ns, in flight 691 → 598 ns, where the
law alone takes 527 ns: the generated toe kinematics allocate arrays);
(2026-12-25, third) the toe's kinematics as nested tuples from one generated
function (``toe_kinematics``; the flight field 598 → 215 ns) and the stance
polynomials run on past s = 1 in si (injection ends there; the C² join to
their end values had DOP853 shrink its steps to ~1 ns before the event:
injection 731 → 515 evaluations on scipy's path, 1976 → 1760 a stride):
0.54 → 0.45 ms. The ratio moves less than the time: scipy gains from the
fewer evaluations as much. What is left, about 1500 evaluations at 300 ns
against scipy's 1760 (dense output: 15 a step) at 6.6 µs: the field
(~190 ns: the law's outputs and one factor of the phase's mass matrix for
f0 and G), the guards at each step's end (~1.1 µs a stance step; the
ground force and friction cone each solve the law and then the plant's
motion again) and the stepper. The field alone bounds the ratio at ~40×.
The generated equations with ``simplify="product_to_sum"`` and the plant's
vector field and guards without reference counting, which made the passive
stride 1.4 times cheaper, changed nothing measurable here before those.
The end of the correction polynomial (6.63) in compression is the one
place where the law is only C² and no event restarts the stepper; DOP853
shrinks its steps there to ~1 µs and back (about 15 % of a stride's
evaluations). A controller event at that angle (a subphase guard θ −
θ_corr_end in sc, no update) was tried: best of 30 runs 0.89–0.94 ms a
stride against 0.88–0.97 ms without it (two runs each), the root finding
and restart costing what the small steps did; not kept.

    python bench/bench_thumper_hzd.py [--strides 3] [--repeat 3]
"""

from __future__ import annotations

import argparse
import json
import time
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
from bench_return_map import machine

from hopsim.analysis.orbit_optimisation import lift_at_event
from hopsim.studies import thumper_recovery as rec


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--strides", type=int, default=3, help="strides per run")
    ap.add_argument("--repeat", type=int, default=3, help="runs per path (best is kept)")
    ap.add_argument("--out", type=Path, default=Path(__file__).parent / "results")
    args = ap.parse_args()

    nom = rec.nominal()
    loop = nom.fixed
    y0, z0 = lift_at_event(loop, loop.sections()["touchdown"], nom.x_bar)

    def run(backend: str):
        return rec.run_from(loop, y0, z0, args.strides, 0.0, backend)

    best, ends = {}, {}
    for backend in ("compiled", "reference"):
        times = []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            tr = run(backend)
            times.append(time.perf_counter() - t0)
        assert tr.outcome.status.name == "COMPLETED", tr.outcome.reason
        best[backend] = min(times) / args.strides
        ends[backend] = np.asarray(tr.events[-1].y_after)
    ratio = best["reference"] / best["compiled"]
    diff = float(np.max(np.abs(ends["compiled"] - ends["reference"])))
    print(f"thumper-nominal under the compliant HZD controller, {args.strides} strides a run")
    print(f"compiled   {best['compiled'] * 1e3:9.2f} ms a stride   {ratio:6.1f}× faster than scipy")
    print(f"reference  {best['reference'] * 1e3:9.2f} ms a stride")
    print(f"max |Δ state at the last touchdown| compiled vs scipy {diff:.2e}")
    result = {
        "benchmark": "thumper-nominal, compliant HZD closed loop",
        "date": datetime.now(UTC).isoformat(timespec="seconds"),
        "machine": machine(),
        "strides": args.strides,
        "rtol": rec.RTOL,
        "atol": rec.ATOL,
        "ms_per_stride": {k: v * 1e3 for k, v in best.items()},
        "ratio_reference_over_compiled": ratio,
        "max_state_difference": diff,
    }
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "thumper_hzd.json").write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
