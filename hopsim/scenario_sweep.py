"""Gain and parameter scans of a scenario: ``hopsim sweep scenario NAME``.

Every point of a grid over ``--set``-able names (model parameters, start or
initial coordinates, run options, controller gains) runs the scenario as
``hopsim run NAME --set ...`` would, without figures, and records one row: the
outcome, the steps, the time the run ended, every metric of a control summary
(``metric:NAME``) and every comparison row (``row:QUANTITY``, our number beside
the thesis's). The sweep machinery (:mod:`hopsim.analysis.sweep`) runs the
points on local processes or a Dask cluster and resumes an interrupted scan.
For example, how the hip-stiffness adaptation gain shapes S §5.3.3.3::

    hopsim sweep scenario hyon-emura-adaptive --grid gamma_Omega=0.1:1.0:10
"""

from __future__ import annotations

import math
import os
import tempfile
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from . import scenarios
from .analysis.sweep import Grid, SweepResult, run_sweep
from .params import ParameterError
from .report import run_scenario

SWEEPABLE = ("simulate", "control")  # kinds whose summary is one run
SCENARIO = "scenario"  # the constant naming the scenario in every point


def _number(v: Any) -> float:
    return math.nan if v is None else float(v)


def scenario_task(point: Mapping[str, Any]) -> dict[str, Any]:
    """One run of ``point["scenario"]`` with the other entries as ``--set``."""
    settings = {k: repr(float(v)) for k, v in point.items() if k != SCENARIO}
    sc = scenarios.load(str(point[SCENARIO])).with_settings(settings)
    with tempfile.TemporaryDirectory() as tmp:
        rep = run_scenario(sc, Path(tmp), figures=False, animation=False)
    s = rep.summary
    row: dict[str, Any] = {
        "status": s["outcome"]["status"],
        "steps": int(s["steps"]),
        "t_final": float(rep.trajectory.t_final),
    }
    for name, value in s.get("metrics", {}).items():
        row[f"metric:{name}"] = _number(value)
    for r in s["comparison"]:
        row[f"row:{r['quantity']}"] = _number(r["ours"])
    return row


def run_scenario_sweep(
    name: str, axes: Mapping[str, Sequence[float]], out: str | os.PathLike, **sweep_kw: Any
) -> SweepResult:
    """Run scenario ``name`` at every point of the product of ``axes`` into
    ``out`` (``workers``, ``scheduler``, ``chunk_size``, ``restart``,
    ``progress`` as :func:`~hopsim.analysis.sweep.run_sweep`; one point per
    chunk by default, as every point is a whole run)."""
    sc = scenarios.load(name)
    if sc.kind not in SWEEPABLE:
        raise ParameterError(
            f"{name} is a {sc.kind!r} scenario; scans run scenarios of kind "
            f"{' or '.join(SWEEPABLE)} (one run per point)"
        )
    if not axes:
        raise ParameterError("a scan needs at least one --grid NAME=VALUES")
    for axis, values in axes.items():  # bad names and values fail here, not in a worker
        for v in values:
            changed = sc.with_settings({axis: repr(float(v))})
            changed.check_initial(changed.build_model())
    sweep_kw.setdefault("chunk_size", 1)
    sweep_kw.setdefault("label", name)
    return run_sweep(
        scenario_task, Grid.product(dict(axes)), out, constants={SCENARIO: name}, **sweep_kw
    )
