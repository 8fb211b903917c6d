"""A pitching-SLIP family of 200 gaits with multipliers, in one run.

Pseudo-arclength continuation from the Table 12 gait along the apex speed
(S §4.2.3, Fig. 29), with exact multipliers (variational equations) and with
central differences, after one untimed warm-up that compiles the maps. Writes
bench/results/family.json with the date and the machine.

    python bench/bench_family.py [--points 200]
"""

from __future__ import annotations

import argparse
import json
import math
import time
from datetime import UTC, datetime
from pathlib import Path

from bench_return_map import machine

from hopsim import PitchingSLIP
from hopsim.analysis.continuation import continue_family

START = {"xd_c": 13.1966, "z_c": 0.2003, "alpha": math.pi, "alphad": -44.1199}


def run(points: int, method: str) -> tuple[float, object]:
    t0 = time.perf_counter()
    fam = continue_family(
        PitchingSLIP(),
        START,
        along="xd_c",
        max_points=points,
        bounds={"xd_c": (0.0, 25.0)},
        method=method,
    )
    return time.perf_counter() - t0, fam


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=200)
    ap.add_argument("--out", type=Path, default=Path(__file__).parent / "results")
    args = ap.parse_args()
    run(5, "exact")  # compile the maps and the variational path outside the timing
    run(5, "fd")
    rows = []
    for method in ("exact", "fd"):
        seconds, fam = run(args.points, method)
        rows.append(
            {
                "method": method,
                "gaits": len(fam.points),
                "seconds": seconds,
                "max_apex_height": float(fam.extremum("z_c").x[1]),
            }
        )
    print(f"pitching-SLIP family from Table 12 along xd_c, {args.points} gaits")
    print(f"{'multipliers':<14} {'gaits':>6} {'time':>9} {'gaits/s':>9} {'max z_AP':>9}")
    for r in rows:
        print(
            f"{r['method']:<14} {r['gaits']:>6} {r['seconds']:>8.2f}s "
            f"{r['gaits'] / r['seconds']:>9.0f} {r['max_apex_height']:>9.4f}"
        )
    args.out.mkdir(parents=True, exist_ok=True)
    result = {
        "benchmark": "pitching-slip family continuation",
        "date": datetime.now(UTC).isoformat(timespec="seconds"),
        "machine": machine(),
        "rows": rows,
    }
    (args.out / "family.json").write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
