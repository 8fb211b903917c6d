"""Monopod TD⁺ return map: closed-form passive flight vs integrated flight vs
scipy, one run.

The passive robot of S Table 6 from approximate passive gaits (S §5.3.1,
eq. (69)–(78)) at speeds 1.0–1.5 m/s, one stride each to the next touchdown
(after the impact), rtol = 1e-11, atol = 1e-12 on every path: the compiled
section map with the closed-form flight (ballistic COM, damped hip oscillator,
S eq. (93)), the same map with the flight integrated by DOP853, and scipy's
solve_ivp. The table gives the median time per map and the ratios; the results
go to bench/results/monopod_map.json with the date and the machine.

    python bench/bench_monopod_map.py [--maps 200]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
from bench_return_map import ATOL, RTOL, machine, time_each

from hopsim import simulate
from hopsim.hybrid.compiled import build_section_map
from hopsim.models.monopod import STANCE, SYSTEM, Monopod


def integrated(system):
    """The same system with every phase integrated (no closed-form flight)."""
    phases = tuple(dataclasses.replace(ph, closed_form=False) for ph in system.phases)
    return dataclasses.replace(
        system, name=f"{system.name}-integrated", phases=phases, flow=None, event_time=None
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--maps", type=int, default=200, help="maps per path (>= 200 for the record)")
    ap.add_argument("--out", type=Path, default=Path(__file__).parent / "results")
    args = ap.parse_args()

    model = Monopod()
    p = model.pack()
    speeds = np.linspace(1.0, 1.5, args.maps)
    states = np.array([model.approximate_passive_gait(v, 0.14 + 0.13 * (v - 1.0)) for v in speeds])
    maps = {
        "closed": build_section_map(SYSTEM, "touchdown", ()),
        "integrated": build_section_map(integrated(SYSTEM), "touchdown", ()),
    }
    for f in maps.values():  # compile outside the timing
        f(states[0], STANCE, p, 60.0, RTOL, ATOL)

    def reference(y):
        tr = simulate(
            model, y, phase="stance", stop_at="touchdown", dt_sample=0.0, t_end=60.0,
            backend="reference", rtol=RTOL, atol=ATOL,
        )  # fmt: skip
        return tr.events[-1].y_after

    t_c, y_c = time_each(lambda y: maps["closed"](y, STANCE, p, 60.0, RTOL, ATOL)[3], states)
    t_i, y_i = time_each(lambda y: maps["integrated"](y, STANCE, p, 60.0, RTOL, ATOL)[3], states)
    t_r, y_r = time_each(reference, states)
    rows = [
        ("compiled, closed-form flight (S eq. (93))", t_c),
        ("compiled, flight integrated (DOP853)", t_i),
        ("reference: scipy solve_ivp DOP853 + events", t_r),
    ]
    d_ci = float(np.max(np.abs(np.array(y_c) - np.array(y_i))))
    d_cr = float(np.max(np.abs(np.array(y_c) - np.array(y_r))))
    print(f"monopod TD+ -> TD+ map, {args.maps} maps each, rtol={RTOL}, atol={ATOL}")
    print(f"{'path':<46} {'median per map':>16} {'vs closed form':>15} {'vs scipy':>9}")
    for name, t in rows:
        print(f"{name:<46} {t * 1e6:>13.1f} µs {t / t_c:>14.2f}× {t_r / t:>8.1f}×")
    print(f"max |Δ state| closed form vs integrated {d_ci:.2e}, vs scipy {d_cr:.2e}")
    result = {
        "benchmark": "monopod td+ return map",
        "date": datetime.now(UTC).isoformat(timespec="seconds"),
        "machine": machine(),
        "maps": args.maps,
        "rtol": RTOL,
        "atol": ATOL,
        "median_us": {name: t * 1e6 for name, t in rows},
        "ratio_integrated_over_closed": t_i / t_c,
        "ratio_reference_over_closed": t_r / t_c,
        "max_state_difference": {"integrated": d_ci, "reference": d_cr},
    }
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "monopod_map.json").write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
