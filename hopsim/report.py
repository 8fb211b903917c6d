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
from .analysis import ReturnMap, find_fixed_point, stability
from .hybrid import simulate
from .hybrid.trajectory import Trajectory
from .scenarios import Compare, GaitSpec, Scenario


@dataclass
class Report:
    scenario: Scenario
    trajectory: Trajectory
    summary: dict[str, Any]
    folder: Path


def _finite_or_none(x: float | None) -> float | None:
    return None if x is None or not math.isfinite(x) else x


def comparison_rows(
    rows: tuple[Compare, ...], traj: Trajectory, extra: dict[str, float] | None = None
) -> list[dict[str, Any]]:
    """Each thesis number beside ours; ``extra`` resolves names a trajectory does
    not know (a gait's reduced coordinates, its multipliers)."""
    out = []
    for c in rows:
        value = extra[c.ours] if extra and c.ours in extra else metrics.evaluate(traj, c.ours)
        ours = _finite_or_none(value)
        diff = None if ours is None else abs(ours - c.thesis)
        rel = None if diff is None or c.thesis == 0 else diff / abs(c.thesis)
        out.append({"quantity": c.quantity, "thesis": c.thesis, "ours": ours,
                    "abs_diff": diff, "rel_diff": rel, "note": c.note})  # fmt: skip
    return out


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
        "comparison": comparison_rows(scenario.compare, traj),
    }


def _figures(traj: Trajectory, folder: Path, root: Path) -> list[str]:
    """The standard figures of ``traj`` into ``folder``, named relative to ``root``."""
    from .viz.plots import save_all

    return [str(p.relative_to(root)) for p in save_all(traj, folder)]


def _animation(traj: Trajectory, root: Path) -> list[str]:
    from .viz.animate import animate

    return [str(p.relative_to(root)) for p in animate(traj, root / "animation.gif")]


def run_scenario(scenario: Scenario, out: Path, backend: str = "compiled",
                 figures: bool = True, animation: bool = True) -> Report:  # fmt: skip
    """Run ``scenario`` (a simulation or a gait search) and write its report
    folder ``out``."""
    if scenario.kind == "gaits":
        return run_gait_scenario(scenario, out, figures=figures)
    model = scenario.build_model()
    y0 = model.state(**scenario.initial)
    traj = simulate(model, y0, phase=scenario.phase, backend=backend, **scenario.run)
    out.mkdir(parents=True, exist_ok=True)
    summary = summarize(scenario, traj)
    traj.to_parquet(out / "trajectory.parquet")
    traj.events_to_csv(out / "events.csv")
    written = ["summary.json", "trajectory.parquet", "events.csv"]
    if figures:
        written += _figures(traj, out / "figures", out)
    if animation:
        written += _animation(traj, out)
    summary["files"] = written
    _write_summary(out, summary)
    return Report(scenario, traj, summary, out)


def _write_summary(out: Path, summary: dict[str, Any]) -> None:
    (out / "summary.json").write_text(json.dumps(summary, indent=2, allow_nan=False) + "\n")


def _slug(text: str) -> str:
    return "".join(ch if ch.isalnum() else "-" for ch in text.lower()).strip("-")


def gait_summary(scenario: Scenario, spec: GaitSpec) -> tuple[dict[str, Any], Trajectory]:
    """Find one gait, judge its stability and fly one stride of it."""
    model = scenario.build_model()
    rmap = ReturnMap(model, scenario.section)
    fp = find_fixed_point(rmap, spec.guess, hold=spec.hold)
    st = stability(rmap, fp.x, conservative=model.gait_families)
    section = rmap.section
    traj = simulate(model, rmap.lift(fp.x), phase=section.phase, stop_at=section.guard,
                    t_end=60.0, dt_sample=1e-3)  # fmt: skip
    extra = {f"gait:{c}": float(v) for c, v in fp.named().items()}
    extra["max_multiplier"] = st.max_abs
    extra["period"] = fp.T
    if st.trivial is not None:
        extra["trivial_multiplier"] = float(st.multipliers[st.trivial].real)
    as_thesis = None if spec.expect_stable is None else st.stable == spec.expect_stable
    entry = {
        "label": spec.label,
        "converged": fp.converged,
        "message": fp.message,
        "section": section.name,
        "reduced_state": fp.named(),
        "held": list(fp.held),
        "residual": _finite_or_none(fp.residual),
        "period": fp.T,
        "energy": float(traj.observables["E_total"][0]),
        "l_f_touchdown": _finite_or_none(metrics.evaluate(traj, "event:touchdown:1:after:l_f")),
        **st.summary(),
        "expected_stable": spec.expect_stable,
        "stability_as_thesis": as_thesis,
        "comparison": comparison_rows(spec.compare, traj, extra),
    }
    return entry, traj


def run_gait_scenario(scenario: Scenario, out: Path, figures: bool = True) -> Report:
    """Find every gait of a ``kind = "gaits"`` scenario; write one stride of each."""
    out.mkdir(parents=True, exist_ok=True)
    model = scenario.build_model()
    gaits: list[dict[str, Any]] = []
    written = ["summary.json"]
    first: Trajectory | None = None
    for spec in scenario.gaits:
        entry, traj = gait_summary(scenario, spec)
        gaits.append(entry)
        if first is None:
            first = traj
        slug = _slug(spec.label)
        traj.events_to_csv(out / f"{slug}-events.csv")
        written.append(f"{slug}-events.csv")
        if figures:
            written += _figures(traj, out / slug / "figures", out)
    summary = {
        "scenario": scenario.name,
        "title": scenario.title,
        "source": scenario.source,
        "kind": "gaits",
        "model": model.name,
        "model_source": model.source,
        "parameters": model.params.to_dict(),
        "section": scenario.section,
        "gaits": gaits,
        "all_converged": all(g["converged"] for g in gaits),
        "stability_as_thesis": all(g["stability_as_thesis"] is not False for g in gaits),
        "files": written,
    }
    _write_summary(out, summary)
    return Report(scenario, first, summary, out)
