"""Run a scenario and write its report folder.

The scenario's kind (:data:`hopsim.runs.KINDS`) runs it and writes the folder:
``summary.json`` and ``report.html`` always, and per kind the trajectory,
events, figures, animation, atlas or sweep tables (:mod:`hopsim.runs.summary`).
The folder is written whole or not at all (:mod:`hopsim.report_folder`).

Each stage of a run is announced on the ``hopsim`` logger (INFO), which the
command line prints with the time elapsed, so a long run shows where it is.
"""

from __future__ import annotations

from pathlib import Path

from .report_folder import staged
from .runs import KINDS, Report
from .scenarios import Scenario

__all__ = ["Report", "run_scenario"]


def run_scenario(
    scenario: Scenario,
    out: Path,
    backend: str = "compiled",
    figures: bool = True,
    animation: bool = True,
) -> Report:
    """Run ``scenario`` by its kind and write its report folder ``out``:
    checked first, written whole or not at all (:mod:`.report_folder`)."""
    out = Path(out)
    with staged(out) as tmp:
        rep = KINDS[scenario.kind].run(scenario, tmp, backend, figures, animation)
    rep.folder = out
    return rep
