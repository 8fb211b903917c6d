"""``kind = "basin"``: the SLIP's apex map iterated from a grid of starts
(``[basin]``: alphas, xd, z, strides), S Fig. 17–18, resumable
(:mod:`hopsim.studies.slip_basin`)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..analysis.sweep import parse_values
from ..studies.slip_basin import run_basin
from ..studies.slip_basin import summarize as summarize_basin
from .kind import Kind
from .summary import Report, summary_head, write_summary

if TYPE_CHECKING:
    from ..scenarios import Scenario


def run(scenario: Scenario, out: Path, backend: str, figures: bool, animation: bool) -> Report:
    """Iterate the apex map from a grid of starts (S Fig. 17–18), resumable."""
    opt = scenario.options
    model = scenario.build_model()
    result = run_basin(
        [float(a) for a in opt["alphas"]],
        parse_values(str(opt["xd"]), "xd"),
        parse_values(str(opt["z"]), "z"),
        out / "sweep",
        strides=int(opt.get("strides", 30)),
        params=scenario.params,
        progress=False,
    )
    written = ["summary.json", "sweep/results.parquet"]
    if figures:
        from ..viz.basin import save_basin_figures

        written += [
            str(p.relative_to(out)) for p in save_basin_figures(result.table, out / "figures")
        ]
    summary = {
        **summary_head(scenario, model),
        "basin": summarize_basin(result.table),
        "files": written,
    }
    write_summary(out, summary, scenario.description)
    return Report(scenario, None, summary, out)


def show(summary: dict[str, Any]) -> list[str]:
    return [
        "  " + ", ".join(f"{k} = {v}" for k, v in row.items() if not isinstance(v, dict))
        for row in summary["basin"]["per_alpha"]
    ]


KIND = Kind("basin", run, show, table=True, needs_table=True)
