"""``kind = "gaits"``: periodic gaits on a Poincaré section, each searched
from a guess with some coordinates held, judged for stability against the
thesis and flown for one stride (``[[gait]]`` tables)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from .. import metrics
from ..analysis import ReturnMap, find_fixed_point, stability
from ..hybrid import simulate
from .kind import Kind
from .summary import (
    Report,
    comparison_rows,
    figures_of,
    finite_or_none,
    format_row,
    slug,
    summary_head,
    write_summary,
)

if TYPE_CHECKING:
    from ..hybrid.trajectory import Trajectory
    from ..scenarios import GaitSpec, Scenario


def gait_summary(scenario: Scenario, spec: GaitSpec) -> tuple[dict[str, Any], Trajectory]:
    """Find one gait, judge its stability and fly one stride of it."""
    model = scenario.build_model()
    rmap = ReturnMap(model, scenario.section)
    fp = find_fixed_point(rmap, spec.guess, hold=spec.hold)
    st = stability(rmap, fp.x, conservative=model.gait_families)
    section = rmap.section
    traj = simulate(
        model,
        rmap.lift(fp.x),
        phase=section.phase,
        stop_at=section.guard,
        t_end=60.0,
        dt_sample=1e-3,
    )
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
        "residual": finite_or_none(fp.residual),
        "period": fp.T,
        "energy": float(traj.observables["E_total"][0]),
        "l_f_touchdown": finite_or_none(metrics.evaluate(traj, "event:touchdown:1:after:l_f")),
        **st.summary(),
        "expected_stable": spec.expect_stable,
        "stability_as_thesis": as_thesis,
        "comparison": comparison_rows(spec.compare, traj, extra),
    }
    return entry, traj


def run(scenario: Scenario, out: Path, backend: str, figures: bool, animation: bool) -> Report:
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
        name = slug(spec.label)
        traj.events_to_csv(out / f"{name}-events.csv")
        written.append(f"{name}-events.csv")
        if figures:
            written += figures_of(traj, out / name / "figures", out)
    summary = {
        **summary_head(scenario, model),
        "section": scenario.section,
        "gaits": gaits,
        "all_converged": all(g["converged"] for g in gaits),
        "stability_as_thesis": all(g["stability_as_thesis"] is not False for g in gaits),
        "files": written,
    }
    write_summary(out, summary, scenario.description)
    return Report(scenario, first, summary, out)


def show(summary: dict[str, Any]) -> list[str]:
    lines = []
    verdict = {None: "", True: " (as in the thesis)", False: " (DIFFERS from the thesis)"}
    for g in summary["gaits"]:
        state = ", ".join(f"{k} = {v:.6g}" for k, v in g["reduced_state"].items())
        kind = "stable" if g["stable"] else "unstable"
        lines += [
            f"  {g['label']}: {g['message']}",
            f"    {state}; held {', '.join(g['held']) or 'nothing'}",
            f"    max |λ| without the trivial one = {g['max_abs_without_trivial']:.5g}: "
            f"{kind}{verdict[g['stability_as_thesis']]}",
        ]
        lines += ["  " + format_row(row) for row in g["comparison"]]
    return lines


KIND = Kind("gaits", run, show, gaits=True, needs_gaits=True)
