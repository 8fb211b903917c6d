"""Scenarios of ``kind = "comparison"``: several control runs side by side.

Each ``[[variant]]`` is a control scenario (:func:`hopsim.scenarios.parse`)
run into its own sub-folder with its own summary and figures; the comparison's
summary lists each variant's outcome and comparison rows under its label, and
``[comparison] overlay`` names quantities (states or observables) drawn against
time for all variants in one figure each (S Fig. 89–90: K_h and the torque of
three flight profiles; S Fig. 107: two controllers at 1.3 m/s). Top-level
``[[compare]]`` rows read a variant's metric as ``LABEL::EXPR`` (EXPR as in
:mod:`hopsim.metrics`, or one of the control summary's metrics), or the
difference of two variants' as ``LABEL::EXPR - LABEL::EXPR``.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from .. import metrics
from ..params import ParameterError
from . import control
from .kind import Kind
from .summary import Report, format_row, log, rows_lines, slug, write_summary

if TYPE_CHECKING:
    from ..scenarios import Scenario


def _variant_value(reports: dict[str, Report], expr: str) -> float | None:
    """``LABEL::EXPR``, or the difference ``LABEL::EXPR - LABEL::EXPR`` of two."""
    if " - " in expr:
        left, right = (_variant_value(reports, e.strip()) for e in expr.split(" - ", 1))
        return None if left is None or right is None else left - right
    label, _, inner = expr.partition("::")
    if label not in reports or not inner:
        raise ParameterError(
            f"comparison row {expr!r}: write LABEL::EXPR with LABEL one of {sorted(reports)}"
        )
    rep = reports[label]
    known = rep.summary["metrics"]
    return known[inner] if inner in known else metrics.evaluate(rep.trajectory, inner)


def run(
    scenario: Scenario,
    out: Path,
    backend: str = "compiled",
    figures: bool = True,
    animation: bool = False,
) -> Report:
    """Run every variant into ``out/<label>/`` and write the side-by-side summary."""
    out.mkdir(parents=True, exist_ok=True)
    reports: dict[str, Report] = {}
    for label, variant in scenario.variants:
        log.info("variant %s", label)
        reports[label] = control.run(
            variant, out / slug(label), backend, figures=figures, animation=False
        )
    written = ["summary.json", *(f"{slug(label)}/summary.json" for label in reports)]
    overlay = [str(q) for q in scenario.options.get("overlay", [])]
    if figures and overlay:
        from ..viz.compare import save_overlays

        trajectories = {label: rep.trajectory for label, rep in reports.items()}
        written += [
            str(p.relative_to(out))
            for p in save_overlays(trajectories, overlay, out / "figures", scenario.title)
        ]
    variants: list[dict[str, Any]] = [
        {
            "label": label,
            "folder": slug(label),
            "controller": rep.summary["controller"],
            "outcome": rep.summary["outcome"],
            "steps": rep.summary["steps"],
            "metrics": rep.summary["metrics"],
            "comparison": rep.summary["comparison"],
        }
        for label, rep in reports.items()
    ]
    summary = {
        "scenario": scenario.name,
        "title": scenario.title,
        "source": scenario.source,
        "kind": "comparison",
        "model": scenario.model,
        "variants": variants,
        "comparison": [c.judge(_variant_value(reports, c.ours)) for c in scenario.compare],
        "files": written,
    }
    write_summary(out, summary, scenario.description)
    first = next(iter(reports.values()))
    return Report(scenario, first.trajectory, summary, out)


def show(summary: dict[str, Any]) -> list[str]:
    lines = []
    for v in summary["variants"]:
        lines.append(f"  {v['label']}: {v['outcome']['reason']}, {v['steps']} steps")
        lines += ["  " + format_row(row) for row in v["comparison"]]
    return [*lines, *rows_lines(summary)]


KIND = Kind("comparison", run, show, table=True, variants=True)
