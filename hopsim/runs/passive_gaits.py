"""``kind = "passive-gaits"``: the monopod's passive gaits over speed,
S §5.3.1, Fig. 60–62 (``[passive-gaits]``, see
:class:`hopsim.studies.monopod_passive_gaits.Options`)."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..studies.monopod_passive_gaits import Options, passive_gaits
from .kind import Kind
from .summary import Report, finite_or_none, log, rows_lines, summary_head, write_summary

if TYPE_CHECKING:
    from ..scenarios import Scenario


def check(options: dict[str, Any], where: str, model: type) -> None:
    """Bad ``[passive-gaits]`` options fail when the scenario loads."""
    Options.parse(options, where, model=model)


def run(scenario: Scenario, out: Path, backend: str, figures: bool, animation: bool) -> Report:
    """The monopod's passive gaits over speed (S §5.3.1, Fig. 60–62): the
    three sets per speed (``gait_sets.csv``), the exact family with its
    multipliers and ends, and the passive flights of Fig. 61 (event logs)."""
    out.mkdir(parents=True, exist_ok=True)
    model = scenario.build_model()
    log.info("passive gaits over the speed grid, the exact family and Fig. 61's flights")
    res = passive_gaits(model, Options.parse(scenario.options, model=type(model)))
    table = res.table()
    with (out / "gait_sets.csv").open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(table[0]))
        w.writeheader()
        w.writerows(table)
    written = ["summary.json", "gait_sets.csv"]
    for label, flight in res.flights.items():
        flight.traj.events_to_csv(out / f"flight-{label}-events.csv")
        written.append(f"flight-{label}-events.csv")
    if figures:
        from ..viz.passive_gaits import save_passive_gait_figures

        paths = save_passive_gait_figures(res, out / "figures")
        written += [str(p.relative_to(out)) for p in paths]
    extra = {c.ours: res.metric(c.ours) for c in scenario.compare}
    summary = {
        **summary_head(scenario, model),
        **res.summary(),
        "metrics": {k: finite_or_none(v) for k, v in extra.items()},
        "comparison": [c.judge(extra[c.ours]) for c in scenario.compare],
        "files": written,
    }
    write_summary(out, summary, scenario.description)
    return Report(scenario, None, summary, out)


def show(summary: dict[str, Any]) -> list[str]:
    f = summary["family"]
    lo, hi = f.get("speed_range", [float("nan")] * 2)
    return [
        f"  exact family: {f['n_gaits']} gaits, xd_c0 {lo:.3g} to {hi:.4g} m/s",
        *rows_lines(summary),
    ]


KIND = Kind("passive-gaits", run, show, table=True, check=check)
