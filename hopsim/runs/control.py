"""``kind = "control"``: a closed loop beside the open loop from the same start.

The nominal passive ``[gait]`` is found first (as a gaits scenario's), its
energy and angular momentum become the set points of the ``[controller]``
(``type`` and gains), and the closed loop runs from the gait's apex plus the
``[disturbance]``. Without a ``[gait]`` the controller's ``for_plant`` sets it
up from its own table (e.g. the hopper's apex-height targets).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..control import CONTROLLERS, close_loop
from ..hybrid import simulate
from ..metrics import apex_targets, step_metrics
from ..params import ParameterError
from .gaits import gait_summary
from .kind import Kind
from .summary import (
    Report,
    comparison_rows,
    finite_or_none,
    log,
    num_text,
    outcome_lines,
    rows_lines,
    summary_head,
    write_run,
)

if TYPE_CHECKING:
    from ..scenarios import Scenario


def prepare(data: dict[str, Any], source: str) -> dict[str, Any]:
    """A control scenario needs ``[controller]``; its ``[gait]`` is one
    nominal gait, found like a gaits scenario's."""
    if "controller" not in data:
        raise ParameterError(f"{source}: a control scenario needs [controller]")
    if "gait" in data:
        return {**data, "gait": [{"label": "nominal gait", **data["gait"]}]}
    return data


def run(
    scenario: Scenario,
    out: Path,
    backend: str = "compiled",
    figures: bool = True,
    animation: bool = True,
) -> Report:
    """Nominal gait → set points → closed loop from the disturbed gait, beside
    the open loop from the same start. Without a ``[gait]`` the controller takes
    its set points from the plant and its own table (``for_plant``, e.g. the
    hopper's apex targets) and starts from the scenario's initial state."""
    out.mkdir(parents=True, exist_ok=True)
    model = scenario.build_model()
    cfg = {k: float(v) if isinstance(v, bool) else v for k, v in scenario.controller.items()}
    kind = cfg.pop("type")
    if kind not in CONTROLLERS:
        raise ParameterError(f"unknown controller {kind!r}; known: {', '.join(CONTROLLERS)}")
    gait, stride = None, None
    if scenario.gaits:
        (spec,) = scenario.gaits
        log.info("searching the nominal gait")
        gait, stride = gait_summary(scenario, spec)
        controller = CONTROLLERS[kind].for_gait(model, stride, **cfg)
    else:
        make = getattr(CONTROLLERS[kind], "for_plant", None)
        if make is None:
            raise ParameterError(f"controller {kind!r} takes its set points from a [gait]")
        controller = make(model, **cfg)
    loop = close_loop(model, controller)
    loop.state_units = getattr(controller, "state_units", {})  # axis labels of its states
    # the thesis's start (its printed digits) if the scenario gives one, else the gait
    if scenario.initial or scenario.start or stride is None:
        y_plant, phase = scenario.initial_state(model), scenario.phase
    else:
        y_plant, phase = stride.y[0].copy(), model.sections()[scenario.section].phase
    for name, delta in scenario.disturbance.items():
        y_plant[model.state_names.index(name)] += delta
    run = dict(scenario.run)
    log.info(
        "closed loop %s, %g s (the first run of a closed loop on a machine compiles it)",
        loop.name,
        run["t_end"],
    )
    traj = simulate(loop, loop.state(**model.named(y_plant)), phase=phase, backend=backend, **run)
    log.info("open loop from the same start")
    open_loop = simulate(
        model,
        y_plant,
        phase=phase,
        backend=backend,
        dt_sample=0.0,
        **{k: v for k, v in run.items() if k != "dt_sample"},
    )
    steps = step_metrics(traj)
    names = controller.input_names
    first = {u: steps[0][f"peak_abs_{u}"] for u in names} if steps else {}
    last = {u: steps[-1][f"peak_abs_{u}"] for u in names} if steps else {}
    apexes = traj.events_of("apex")
    n = len(model.state_names)
    distance = []  # max |x − x_nom| over the reduced coordinates, at every apex
    if gait is not None:
        nominal = np.array(list(gait["reduced_state"].values()))
        sec = model.sections()[scenario.section]
        for e in apexes:
            x = sec.reduce(model.state_names, e.y_before[:n], nominal)
            distance.append(float(np.max(np.abs(x - nominal))))
    targets = apex_targets(traj)
    in_stance = traj.mode == 1  # a run cut short in its first stance (a false landing)
    stance_force = float(np.min(traj.observables["F_z"][in_stance])) if in_stance.any() else np.nan
    extra = {
        "steps": float(len(traj.events_of("liftoff"))),
        "open_loop_steps": float(len(open_loop.events_of("liftoff"))),
        "min_normal_force": min((r["min_normal_force"] for r in steps), default=stance_force),
        "friction_needed": max(
            (r["friction_needed"] for r in steps if math.isfinite(r["friction_needed"])),
            default=float("nan"),
        ),
        "distance_to_gait_at_last_apex": distance[-1] if distance else float("nan"),
        **{f"last_step_peak_{u}": last.get(u, float("nan")) for u in names},
        **{
            f"peak_abs_{u}": max((r[f"peak_abs_{u}"] for r in steps), default=np.nan) for u in names
        },
        **{
            f"effort_ratio_{u}": last[u] / first[u] if first.get(u) else float("nan") for u in names
        },
    }
    extra.update(controller.metrics(model))
    if targets:
        extra["max_rel_apex_error_last_3"] = max(abs(r["rel_error"]) for r in targets[-3:])
    status = traj.outcome.status.name.lower()
    summary = {
        **summary_head(scenario, loop),  # the loop's name and source, the plant's parameters
        "controller": controller.describe(),
        "nominal_gait": gait,
        "disturbance": scenario.disturbance,
        "run": {k: list(v) if isinstance(v, tuple) else v for k, v in run.items()},
        "outcome": traj.outcome.to_dict(),
        "expected_status": scenario.expect_status,
        "outcome_as_thesis": scenario.expect_status in ("any", status),
        "steps": len(traj.events_of("liftoff")),
        "open_loop_outcome": open_loop.outcome.to_dict(),
        "metrics": {k: finite_or_none(v) for k, v in extra.items()},
        "distance_to_gait_per_apex": distance,
        "apex_targets": targets,
        "per_step": steps,
        "comparison": comparison_rows(scenario.compare, traj, extra),
    }
    return write_run(scenario, traj, summary, out, figures, animation)


def show(summary: dict[str, Any]) -> list[str]:
    m = summary["metrics"]
    force, mu = num_text(m["min_normal_force"], ".4g"), num_text(m["friction_needed"], ".3g")
    return [
        *outcome_lines(summary),
        f"  open loop: {summary['open_loop_outcome']['reason']}",
        f"  smallest normal ground force in stance: {force} N; friction needed: μ ≥ {mu}",
        *rows_lines(summary),
    ]


KIND = Kind("control", run, show, gaits=True, prepare=prepare)
