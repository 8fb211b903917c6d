"""SLIP apex-to-apex return map: compiled path vs scipy reference, one run.

Both paths integrate the same S §4.1.2 SLIP (Table 3, α_TD = 0.35 rad) at
rtol = 1e-11, atol = 1e-12 from the same apex states; the table reports the
median time per map over N maps each and the ratio.

The cost of calling from Python (issue 9 part 4): ``ReturnMap.__call__``
(lift, map, reduce, outcome) against the raw compiled section map called on
the lifted state, both timed call by call, interleaved, on the same N points
(median per call, ratio ReturnMap / raw); and ``ReturnMap.batch`` on
``--batch`` points (10 000) against the raw section map called in a Python
loop over the same points (wall time per point of each, best of 3 rounds;
speed = raw loop time / batch time, ≥ 1 means the batch is faster). Results
are written to bench/results/return_map.json with the date and the machine.

    python bench/bench_return_map.py [--maps 200] [--batch 10000]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import time
from datetime import UTC, datetime
from pathlib import Path

import numpy as np

from hopsim import SLIP, simulate
from hopsim.analysis import ReturnMap
from hopsim.hybrid.compiled import build_section_map

RTOL, ATOL = 1e-11, 1e-12


def machine() -> dict[str, str | int]:
    cpu = platform.processor() or "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {
        "cpu": cpu,
        "cores": os.cpu_count() or 0,
        "python": platform.python_version(),
        "platform": platform.platform(),
    }


def time_each(fn, states: np.ndarray) -> tuple[float, list[np.ndarray]]:
    """Median seconds per call of fn over the states, and the results."""
    times, out = [], []
    for y in states:
        t0 = time.perf_counter()
        out.append(fn(y))
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def interleaved_medians(fns, inputs) -> list[float]:
    """Median seconds per call of each of ``fns``, called in turn on every
    input (so that a slow spell of a shared machine hits all of them)."""
    times: list[list[float]] = [[] for _ in fns]
    for a in inputs:
        for fn, ts in zip(fns, times, strict=True):
            t0 = time.perf_counter()
            fn(a)
            ts.append(time.perf_counter() - t0)
    return [statistics.median(ts) for ts in times]


def best_per_point(fns, n: int, rounds: int = 3) -> list[float]:
    """Seconds per point of each of ``fns`` (each maps ``n`` points), best of
    ``rounds`` rounds that call them in turn."""
    best = [np.inf] * len(fns)
    for _ in range(rounds):
        for k, fn in enumerate(fns):
            t0 = time.perf_counter()
            fn()
            best[k] = min(best[k], time.perf_counter() - t0)
    return [b / n for b in best]


def bare_call(section_map, mode: int, p: np.ndarray, t_max: float = 60.0):
    """The section map's compiled call on a state y, (status, t, y⁻, y⁺) at
    RTOL, ATOL: what a ReturnMap runs, without its Python around it (no copy
    of ``p``)."""
    compiled, stop, enabled = section_map.compiled, section_map.stop, section_map.enabled

    def call(y: np.ndarray):
        return compiled(y, mode, p, t_max, RTOL, ATOL, stop, enabled)

    return call


def python_cost(model: SLIP, section_map, p: np.ndarray, maps: int, n_batch: int) -> dict:
    """ReturnMap single call vs raw section map, and batch vs raw loop."""
    rmap = ReturnMap(model, "apex", rtol=RTOL, atol=ATOL)
    rng = np.random.default_rng(1)
    X = np.column_stack(
        [3.0 + 0.05 * rng.standard_normal(n_batch), 0.26 + 0.005 * rng.standard_normal(n_batch)]
    )
    Y = np.array([rmap.lift(x) for x in X])
    rmap.batch(X[:2])  # compile outside the timing

    raw = bare_call(section_map, 0, p)
    t_raw, t_call = interleaved_medians((lambda i: raw(Y[i]), lambda i: rmap(X[i])), range(maps))
    t_loop, t_batch = best_per_point((lambda: [raw(y) for y in Y], lambda: rmap.batch(X)), n_batch)
    loop_x = np.array([rmap.section.reduce(model.state_names, raw(y)[3]) for y in Y])
    return {
        "points_single": maps,
        "points_batch": n_batch,
        "raw_section_map_median_us": t_raw * 1e6,
        "returnmap_call_median_us": t_call * 1e6,
        "returnmap_call_over_raw": t_call / t_raw,
        "returnmap_call_overhead_us": (t_call - t_raw) * 1e6,
        "raw_section_map_python_loop_per_point_us": t_loop * 1e6,
        "returnmap_batch_per_point_us": t_batch * 1e6,
        "batch_speed_over_raw_loop": t_loop / t_batch,
        "batch_equals_raw_loop": bool(np.array_equal(rmap.batch(X).x, loop_x)),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--maps", type=int, default=200, help="maps per path (>= 200 for the record)")
    ap.add_argument("--batch", type=int, default=10_000, help="points of the batch call")
    ap.add_argument("--out", type=Path, default=Path(__file__).parent / "results")
    args = ap.parse_args()

    model = SLIP()
    p = model.pack()
    rng = np.random.default_rng(0)
    states = np.array(
        [
            model.state(
                xd_c=3.0 + 0.05 * rng.standard_normal(), z_c=0.26 + 0.005 * rng.standard_normal()
            )
            for _ in range(args.maps)
        ]
    )
    section_map = build_section_map(model.system, "apex", disable=("bottom",))
    section_map(states[0], 0, p, 60.0, RTOL, ATOL)  # compile outside the timing

    bare = bare_call(section_map, 0, p)

    def compiled(y):
        return bare(y)[3]

    def via_simulate(y, backend):
        tr = simulate(
            model,
            y,
            stop_at="apex",
            dt_sample=0.0,
            disable=("bottom",),
            t_end=60.0,
            backend=backend,
            rtol=RTOL,
            atol=ATOL,
        )
        return tr.events[-1].y_before

    via_simulate(states[0], "compiled")
    rows = []
    t_c, y_c = time_each(compiled, states)
    t_s, _ = time_each(lambda y: via_simulate(y, "compiled"), states)
    t_r, y_r = time_each(lambda y: via_simulate(y, "reference"), states)
    diff = float(np.max(np.abs(np.array(y_c) - np.array(y_r))))
    rows = [
        ("compiled section map (jitted, no log)", t_c),
        ("compiled via simulate() (Trajectory, event log)", t_s),
        ("reference: scipy solve_ivp DOP853 + events", t_r),
    ]
    print(f"SLIP apex-to-apex return map, {args.maps} maps each, rtol={RTOL}, atol={ATOL}")
    print(f"{'path':<50} {'median per map':>16} {'vs reference':>13}")
    for name, t in rows:
        print(f"{name:<50} {t * 1e6:>13.2f} µs {t_r / t:>12.1f}×")
    print(f"max |compiled − reference| over all next-apex states: {diff:.2e}")
    cost = python_cost(model, section_map, p, args.maps, args.batch)
    print(
        f"ReturnMap.__call__ {cost['returnmap_call_median_us']:.2f} µs vs raw section map "
        f"{cost['raw_section_map_median_us']:.2f} µs (median, interleaved): "
        f"{cost['returnmap_call_over_raw']:.2f}× ({cost['returnmap_call_overhead_us']:+.2f} µs)"
    )
    print(
        f"ReturnMap.batch of {args.batch} points {cost['returnmap_batch_per_point_us']:.2f} µs "
        f"per point vs raw section map in a Python loop "
        f"{cost['raw_section_map_python_loop_per_point_us']:.2f} µs: speed "
        f"{cost['batch_speed_over_raw_loop']:.2f}× (same results: {cost['batch_equals_raw_loop']})"
    )
    result = {
        "benchmark": "slip apex-to-apex return map",
        "date": datetime.now(UTC).isoformat(timespec="seconds"),
        "machine": machine(),
        "maps": args.maps,
        "rtol": RTOL,
        "atol": ATOL,
        "median_us": {name: t * 1e6 for name, t in rows},
        "ratio_reference_over_compiled": t_r / t_c,
        "max_state_difference": diff,
        "python_call_cost": cost,
    }
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "return_map.json").write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
