"""Hyon–Emura closed loop, 60 s of running: compiled path vs scipy reference.

The monopod (S Table 6) under the non-dissipative touchdown control with hip
stiffness adaptation (S §5.3.3.3: p = 1, γ_Ω = 0.5, from the approximate gait
α0 = 0.155 rad, ẋ0 = 1.3 m/s), 60 s (about 250 steps), rtol = 1e-11,
atol = 1e-12 on both paths. The compiled path runs the whole event loop in
numba (compiled once per machine or loaded from the kernel cache; timed
separately); the reference integrates each phase with scipy's solve_ivp
(DOP853) and the same guards, resets and controller updates. Reported: wall
time per run (best of N) with and without dense sampling, the ratio, and how
far the two paths' final states and K_h lie apart. Results go to
bench/results/hyon_emura.json with the date and machine.

    python bench/bench_hyon_emura.py [--repeat 3] [--t-end 60]
"""

from __future__ import annotations

import argparse
import json
import time
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
from bench_return_map import machine

from hopsim import simulate
from hopsim.control import HyonEmuraController, close_loop
from hopsim.models.monopod import Monopod

RTOL, ATOL = 1e-11, 1e-12


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3, help="runs per path (best is kept)")
    ap.add_argument("--t-end", type=float, default=60.0, help="simulated seconds")
    ap.add_argument("--out", type=Path, default=Path(__file__).parent / "results")
    args = ap.parse_args()

    plant = Monopod()
    loop = close_loop(plant, HyonEmuraController(p=1, gamma_Omega=0.5))
    y0 = loop.state(**plant.named(plant.approximate_passive_gait(1.3, 0.155)))

    def run(backend: str, dt_sample: float):
        return simulate(
            loop,
            y0,
            phase="stance",
            t_end=args.t_end,
            dt_sample=dt_sample,
            backend=backend,
            rtol=RTOL,
            atol=ATOL,
        )

    t0 = time.perf_counter()
    run("compiled", 0.0)
    compile_s = time.perf_counter() - t0

    def best(backend: str, dt_sample: float, repeat: int):
        times, traj = [], None
        for _ in range(repeat):
            t = time.perf_counter()
            traj = run(backend, dt_sample)
            times.append(time.perf_counter() - t)
        return min(times), traj

    t_events, tr_c = best("compiled", 0.0, args.repeat)
    t_dense, _ = best("compiled", 1e-3, args.repeat)
    t_ref, tr_r = best("reference", 0.0, 1)
    steps = len(tr_c.events_of("liftoff"))
    last_c, last_r = tr_c.events[-1], tr_r.events[-1]
    y_c = np.concatenate([last_c.y_after, last_c.z_after])
    y_r = np.concatenate([last_r.y_after, last_r.z_after])
    k_c, k_r = (tr.event_value(tr.events[-1], "K_h", after=True) for tr in (tr_c, tr_r))
    same_steps = steps == len(tr_r.events_of("liftoff"))
    rows = [
        ("compiled, event log only", t_events),
        ("compiled, samples every 1 ms + event log", t_dense),
        ("reference: scipy solve_ivp DOP853 + events", t_ref),
    ]
    print(
        f"Hyon–Emura closed loop (p = 1, γ_Ω = 0.5), {args.t_end:g} s simulated, {steps} steps, "
        f"rtol={RTOL}, atol={ATOL}"
    )
    print(f"{'path':<46} {'wall time':>11} {'vs reference':>13}")
    for name, t in rows:
        print(f"{name:<46} {t:>9.3f} s {t_ref / t:>12.1f}×")
    print(f"compilation of the closed loop (once per process): {compile_s:.1f} s")
    diff = float(np.max(np.abs(y_c - y_r))) if same_steps else float("nan")
    print(
        f"same step count on both paths: {same_steps}; max |Δ state| at the last event "
        f"{diff:.2e}; final K_h {k_c:.6f} (compiled), {k_r:.6f} (reference)"
    )
    result = {
        "benchmark": "hyon-emura closed loop, adaptive, 60 s",
        "date": datetime.now(UTC).isoformat(timespec="seconds"),
        "machine": machine(),
        "t_end": args.t_end,
        "steps": steps,
        "rtol": RTOL,
        "atol": ATOL,
        "wall_s": {name: t for name, t in rows},
        "compile_s": compile_s,
        "ratio_reference_over_compiled": t_ref / t_events,
        "same_step_count": same_steps,
        "max_state_difference_last_event": diff if same_steps else None,
        "final_K_h": {"compiled": k_c, "reference": k_r},
    }
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "hyon_emura.json").write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
