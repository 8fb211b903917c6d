"""``kind = "family"``: a gait continued into its family (``[family]``:
start, along, hold, max_points, box), stored in an atlas inside the report."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..analysis.continuation import continue_family
from ..store import Atlas
from .kind import Kind
from .summary import Report, log, rows_lines, summary_head, write_summary

if TYPE_CHECKING:
    from ..scenarios import Scenario


def run(scenario: Scenario, out: Path, backend: str, figures: bool, animation: bool) -> Report:
    """Continue a gait into its family; store it in an atlas inside ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    model = scenario.build_model()
    opt = scenario.options
    bounds = {k: tuple(v) for k, v in opt.get("box", {}).items()}
    log.info("continuing the gait family")
    fam = continue_family(
        model,
        dict(opt["start"]),
        along=str(opt["along"]),
        section=scenario.section,
        hold=tuple(opt.get("hold", ())),
        max_points=int(opt.get("max_points", 200)),
        bounds=bounds or None,
    )
    stored = Atlas(out / "atlas").save(
        fam, name=scenario.name, source_command=f"hopsim run {scenario.name}"
    )
    # the two branches of S Fig. 29 meet at the highest apex: split at turning points of z_c
    branches = fam.branches("z_c") if "z_c" in fam.coords else fam.branch
    extra = {
        "family:max:z_c": float(fam.extremum("z_c").x[fam.coords.index("z_c")])
        if "z_c" in fam.coords
        else float("nan"),
        "family:points": float(len(fam.points)),
        "family:stable": float(np.sum(fam.stable)),
        "family:stable_branches": float(len(set(branches[fam.stable].tolist()))),
    }
    for row in scenario.compare:
        if row.ours.startswith("family:count_at:"):
            _, _, name, value = row.ours.split(":")
            extra[row.ours] = float(len(fam.at(name, float(value))))
    written = ["summary.json", str(stored.relative_to(out))]
    if figures:
        from ..viz.gaits import save_family_figures

        written += [str(p.relative_to(out)) for p in save_family_figures(fam, out / "figures")]
    summary = {
        **summary_head(scenario, model),
        "family": fam.summary(),
        "metrics": extra,
        "comparison": [c.judge(extra[c.ours]) for c in scenario.compare],
        "files": written,
    }
    write_summary(out, summary, scenario.description)
    return Report(scenario, None, summary, out)


def show(summary: dict[str, Any]) -> list[str]:
    f = summary["family"]
    return [f"  {f['n_points']} gaits, {f.get('n_stable', '?')} stable", *rows_lines(summary)]


KIND = Kind("family", run, show, table=True, needs_table=True)
