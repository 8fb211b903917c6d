"""Run a scenario and write its report folder.

``DIR/summary.json``, ``DIR/trajectory.parquet``, ``DIR/events.csv``,
``DIR/figures/*.png`` and ``DIR/animation.gif`` (MP4 too when ffmpeg exists).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from . import metrics
from .hybrid import simulate
from .hybrid.trajectory import Trajectory
from .scenarios import Scenario


@dataclass
class Report:
    scenario: Scenario
    trajectory: Trajectory
    summary: dict[str, Any]
    folder: Path


def _finite_or_none(x: float | None) -> float | None:
    return None if x is None or not math.isfinite(x) else x


def comparison_rows(scenario: Scenario, traj: Trajectory) -> list[dict[str, Any]]:
    rows = []
    for c in scenario.compare:
        ours = _finite_or_none(metrics.evaluate(traj, c.ours))
        diff = None if ours is None else abs(ours - c.thesis)
        rel = None if diff is None or c.thesis == 0 else diff / abs(c.thesis)
        rows.append(
            {
                "quantity": c.quantity,
                "thesis": c.thesis,
                "ours": ours,
                "abs_diff": diff,
                "rel_diff": rel,
                "note": c.note,
            }
        )
    return rows


def summarize(scenario: Scenario, traj: Trajectory) -> dict[str, Any]:
    names = traj.state_names

    def states(kind: str, after: bool) -> list[dict[str, float]]:
        return [
            {
                "t": e.t,
                **{
                    n: float(v)
                    for n, v in zip(names, e.y_after if after else e.y_before, strict=True)
                },
            }
            for e in traj.events_of(kind)
        ]

    status = traj.outcome.status.name.lower()
    expected = scenario.expect_status in ("any", status)
    return {
        "scenario": scenario.name,
        "title": scenario.title,
        "source": scenario.source,
        "model": traj.model.name,
        "model_source": traj.model.source,
        "backend": traj.backend,
        "parameters": traj.model.params.to_dict(),
        "initial_state": {"phase": scenario.phase, **traj.model.named(traj.y[0])},
        "run": scenario.run,
        "outcome": traj.outcome.to_dict(),
        "expected_status": scenario.expect_status,
        "outcome_as_thesis": expected,
        "steps": len(traj.events_of("liftoff")),
        "apex": states("apex", after=False),
        "touchdown": states("touchdown", after=True),
        "liftoff": states("liftoff", after=False),
        "bottom": states("bottom", after=False),
        "step_durations": traj.step_durations(),
        "comparison": comparison_rows(scenario, traj),
    }


def run_scenario(
    scenario: Scenario,
    out: Path,
    backend: str = "compiled",
    figures: bool = True,
    animation: bool = True,
) -> Report:
    """Simulate ``scenario`` and write its report folder ``out``."""
    model = scenario.build_model()
    y0 = model.state(**scenario.initial)
    traj = simulate(model, y0, phase=scenario.phase, backend=backend, **scenario.run)
    out.mkdir(parents=True, exist_ok=True)
    summary = summarize(scenario, traj)
    traj.to_parquet(out / "trajectory.parquet")
    traj.events_to_csv(out / "events.csv")
    written = ["summary.json", "trajectory.parquet", "events.csv"]
    if figures:
        from .viz.plots import save_all

        written += [str(p.relative_to(out)) for p in save_all(traj, out / "figures")]
    if animation:
        from .viz.animate import animate

        written += [str(p.relative_to(out)) for p in animate(traj, out / "animation.gif")]
    summary["files"] = written
    (out / "summary.json").write_text(json.dumps(summary, indent=2, allow_nan=False) + "\n")
    return Report(scenario, traj, summary, out)
