"""``kind = "simulate"`` (the default): one run of the model from the
scenario's start, judged against the thesis's outcome and numbers."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..hybrid import simulate
from .kind import Kind
from .summary import Report, comparison_rows, log, outcome_lines, rows_lines, write_run

if TYPE_CHECKING:
    from ..hybrid.trajectory import Trajectory
    from ..scenarios import Scenario


def summarize(scenario: Scenario, traj: Trajectory) -> dict[str, Any]:
    names = (*traj.state_names, *traj.discrete_names)

    def states(kind: str, after: bool) -> list[dict[str, float]]:
        return [
            {"t": e.t, **{n: traj.event_value(e, n, after) for n in names}}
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
        "initial_state": {"phase": scenario.phase, **traj.model.named(traj.y_start)},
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


def run(scenario: Scenario, out: Path, backend: str, figures: bool, animation: bool) -> Report:
    model = scenario.build_model()
    y0 = scenario.initial_state(model)
    log.info(
        "simulating %g s (%s path; the first run on a machine compiles)",
        scenario.run["t_end"],
        backend,
    )
    traj = simulate(model, y0, phase=scenario.phase, backend=backend, **scenario.run)
    out.mkdir(parents=True, exist_ok=True)
    return write_run(scenario, traj, summarize(scenario, traj), out, figures, animation)


def show(summary: dict[str, Any]) -> list[str]:
    return [*outcome_lines(summary), *rows_lines(summary)]


KIND = Kind("simulate", run, show)
