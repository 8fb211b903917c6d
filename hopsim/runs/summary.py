"""What every scenario kind writes: the report folder's summary, its rows of
thesis beside ours, the standard files of one run, and the lines the command
line prints of them.

``DIR/summary.json``, ``DIR/trajectory.parquet``, ``DIR/events.csv``,
``DIR/figures/*.png``, ``DIR/animation.gif`` (MP4 too when ffmpeg exists) and
``DIR/report.html`` (:mod:`hopsim.html_report`).
"""

from __future__ import annotations

import json
import logging
import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .. import metrics
from ..claims import Compare, count_verdicts
from ..html_report import PAGE, write_report

if TYPE_CHECKING:
    from ..hybrid.trajectory import Trajectory
    from ..models.base import Model
    from ..scenarios import Scenario

log = logging.getLogger("hopsim")


@dataclass
class Report:
    scenario: Scenario
    trajectory: Trajectory | None  # None for family and basin scenarios
    summary: dict[str, Any]
    folder: Path


def finite_or_none(x: float | None) -> float | None:
    return None if x is None or not math.isfinite(x) else x


def comparison_rows(
    rows: tuple[Compare, ...], traj: Trajectory, extra: dict[str, float] | None = None
) -> list[dict[str, Any]]:
    """Each thesis number beside ours; ``extra`` resolves names a trajectory does
    not know (a gait's reduced coordinates, its multipliers)."""
    return [
        c.judge(extra[c.ours] if extra and c.ours in extra else metrics.evaluate(traj, c.ours))
        for c in rows
    ]


def rows_of(summary: dict[str, Any]) -> list[dict[str, Any]]:
    """Every thesis-vs-ours row of a summary: its own, its gaits' and its variants'."""
    nested = [*summary.get("gaits", []), *summary.get("variants", [])]
    return [*summary.get("comparison", []), *(r for g in nested for r in g["comparison"])]


def write_summary(out: Path, summary: dict[str, Any], description: str = "") -> None:
    """``summary.json``, with the count of rows per verdict, and ``report.html``
    (with the scenario's ``description``)."""
    summary["verdicts"] = count_verdicts(rows_of(summary))
    summary["files"] = [*summary.get("files", []), PAGE]
    (out / "summary.json").write_text(json.dumps(summary, indent=2, allow_nan=False) + "\n")
    write_report(out, description)


def slug(text: str) -> str:
    return "".join(ch if ch.isalnum() else "-" for ch in text.lower()).strip("-")


def summary_head(scenario: Scenario, model: Model) -> dict[str, Any]:
    """The keys every summary opens with."""
    return {
        "scenario": scenario.name,
        "title": scenario.title,
        "source": scenario.source,
        "kind": scenario.kind,
        "model": model.name,
        "model_source": model.source,
        "parameters": model.params.to_dict(),
    }


def figures_of(traj: Trajectory, folder: Path, root: Path) -> list[str]:
    """The standard figures of ``traj`` into ``folder``, named relative to ``root``."""
    from ..viz.figures import save_all

    return [str(p.relative_to(root)) for p in save_all(traj, folder)]


def animation_of(traj: Trajectory, root: Path) -> list[str]:
    from ..viz.animate import animate

    return [str(p.relative_to(root)) for p in animate(traj, root / "animation.gif")]


def write_run(
    scenario: Scenario,
    traj: Trajectory,
    summary: dict[str, Any],
    out: Path,
    figures: bool,
    animation: bool,
) -> Report:
    """The report folder of one run: data, figures, animation, summary."""
    log.info("writing the trajectory and events")
    traj.to_parquet(out / "trajectory.parquet")
    traj.events_to_csv(out / "events.csv")
    written = ["summary.json", "trajectory.parquet", "events.csv"]
    if (figures or animation) and not traj.t.size:
        log.info("no samples (dt_sample = 0, events only): figures and animation skipped")
        figures = animation = False
    if figures:
        log.info("figures")
        written += figures_of(traj, out / "figures", out)
    if animation:
        log.info("animation")
        written += animation_of(traj, out)
    summary["files"] = written
    write_summary(out, summary, scenario.description)
    return Report(scenario, traj, summary, out)


# --------------------------------------------------------------------------- printing


def num_text(value: float | None, spec: str) -> str:
    """``value`` formatted by ``spec``; "—" where the run gave none (no samples)."""
    return "—" if value is None else format(value, spec)


def format_row(row: dict) -> str:
    """One thesis-vs-ours row: the claim, ours, the test applied and the verdict."""
    ours = num_text(row["ours"], ".6g")
    if row["thesis_kind"] == "claim":
        thesis = row["claim"]
    else:
        thesis = f"{row['thesis']:.6g}" + (" (derived)" if row["thesis_kind"] == "derived" else "")
    test = row["tolerance"]
    if row["rel_diff"] is not None and row["claim"] == "value":
        test = f"rel. diff {row['rel_diff']:.2%}, {test}"
    verdict = row["verdict"].upper() if row["verdict"] == "differs" else row["verdict"]
    reason = f" ({row['reason']})" if row["reason"] else ""
    return (
        f"  {row['quantity']:<58} thesis {thesis:>10}  ours {ours:>10}  [{test}] {verdict}{reason}"
    )


def outcome_lines(summary: dict[str, Any]) -> list[str]:
    """The outcome of one run beside the thesis's."""
    verdict = "as in the thesis" if summary["outcome_as_thesis"] else "DIFFERS from the thesis"
    return [
        f"  outcome: {summary['outcome']['reason']}",
        f"  steps: {summary['steps']}   thesis outcome: {summary['expected_status']} ({verdict})",
    ]


def rows_lines(summary: dict[str, Any]) -> list[str]:
    return [format_row(row) for row in summary["comparison"]]
