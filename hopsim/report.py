"""Run a scenario and write its report folder.

``DIR/summary.json``, ``DIR/trajectory.parquet``, ``DIR/events.csv``,
``DIR/figures/*.png``, ``DIR/animation.gif`` (MP4 too when ffmpeg exists) and
``DIR/report.html`` (:mod:`hopsim.html_report`).

Each stage of a run is announced on the ``hopsim`` logger (INFO), which the
command line prints with the time elapsed, so a long run shows where it is.
"""

from __future__ import annotations

import json
import logging
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from . import metrics
from .analysis import ReturnMap, find_fixed_point, stability
from .claims import count_verdicts
from .html_report import PAGE, write_report
from .hybrid import simulate
from .hybrid.trajectory import Trajectory
from .params import ParameterError
from .report_folder import staged
from .scenarios import Compare, GaitSpec, Scenario

log = logging.getLogger("hopsim")


@dataclass
class Report:
    scenario: Scenario
    trajectory: Trajectory | None  # None for family and basin scenarios
    summary: dict[str, Any]
    folder: Path


def _finite_or_none(x: float | None) -> float | None:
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


def _figures(traj: Trajectory, folder: Path, root: Path) -> list[str]:
    """The standard figures of ``traj`` into ``folder``, named relative to ``root``."""
    from .viz.plots import save_all

    return [str(p.relative_to(root)) for p in save_all(traj, folder)]


def _animation(traj: Trajectory, root: Path) -> list[str]:
    from .viz.animate import animate

    return [str(p.relative_to(root)) for p in animate(traj, root / "animation.gif")]


def run_scenario(
    scenario: Scenario,
    out: Path,
    backend: str = "compiled",
    figures: bool = True,
    animation: bool = True,
) -> Report:
    """Run ``scenario`` (a simulation or a gait search) and write its report
    folder ``out``: checked first, written whole or not at all (:mod:`.report_folder`)."""
    out = Path(out)
    with staged(out) as tmp:
        rep = _run_kind(scenario, tmp, backend, figures, animation)
    rep.folder = out
    return rep


def _run_kind(
    scenario: Scenario, out: Path, backend: str, figures: bool, animation: bool
) -> Report:
    """The report of ``scenario`` written by its kind's writer into ``out``."""
    if scenario.kind == "gaits":
        return run_gait_scenario(scenario, out, figures=figures)
    if scenario.kind == "control":
        return run_control_scenario(scenario, out, backend, figures, animation)
    if scenario.kind == "family":
        return run_family_scenario(scenario, out, figures)
    if scenario.kind == "basin":
        return run_basin_scenario(scenario, out, figures)
    if scenario.kind == "passive-gaits":
        return run_passive_gaits_scenario(scenario, out, figures)
    if scenario.kind == "comparison":
        from .comparison import run_comparison_scenario

        return run_comparison_scenario(scenario, out, backend, figures)
    if scenario.kind == "event-lqr":
        from .event_lqr_scenario import run_event_lqr_scenario

        return run_event_lqr_scenario(scenario, out, backend, figures, animation)
    model = scenario.build_model()
    y0 = scenario.initial_state(model)
    log.info(
        "simulating %g s (%s path; the first run on a machine compiles)",
        scenario.run["t_end"],
        backend,
    )
    traj = simulate(model, y0, phase=scenario.phase, backend=backend, **scenario.run)
    out.mkdir(parents=True, exist_ok=True)
    summary = summarize(scenario, traj)
    return _write_run(scenario, traj, summary, out, figures, animation)


def _write_run(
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
        written += _figures(traj, out / "figures", out)
    if animation:
        log.info("animation")
        written += _animation(traj, out)
    summary["files"] = written
    _write_summary(out, summary)
    return Report(scenario, traj, summary, out)


def rows_of(summary: dict[str, Any]) -> list[dict[str, Any]]:
    """Every thesis-vs-ours row of a summary: its own, its gaits' and its variants'."""
    nested = [*summary.get("gaits", []), *summary.get("variants", [])]
    return [*summary.get("comparison", []), *(r for g in nested for r in g["comparison"])]


def _write_summary(out: Path, summary: dict[str, Any]) -> None:
    """``summary.json``, with the count of rows per verdict, and ``report.html``."""
    summary["verdicts"] = count_verdicts(rows_of(summary))
    summary["files"] = [*summary.get("files", []), PAGE]
    (out / "summary.json").write_text(json.dumps(summary, indent=2, allow_nan=False) + "\n")
    write_report(out)


def _slug(text: str) -> str:
    return "".join(ch if ch.isalnum() else "-" for ch in text.lower()).strip("-")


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
        "residual": _finite_or_none(fp.residual),
        "period": fp.T,
        "energy": float(traj.observables["E_total"][0]),
        "l_f_touchdown": _finite_or_none(metrics.evaluate(traj, "event:touchdown:1:after:l_f")),
        **st.summary(),
        "expected_stable": spec.expect_stable,
        "stability_as_thesis": as_thesis,
        "comparison": comparison_rows(spec.compare, traj, extra),
    }
    return entry, traj


def run_gait_scenario(scenario: Scenario, out: Path, figures: bool = True) -> Report:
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
        slug = _slug(spec.label)
        traj.events_to_csv(out / f"{slug}-events.csv")
        written.append(f"{slug}-events.csv")
        if figures:
            written += _figures(traj, out / slug / "figures", out)
    summary = {
        "scenario": scenario.name,
        "title": scenario.title,
        "source": scenario.source,
        "kind": "gaits",
        "model": model.name,
        "model_source": model.source,
        "parameters": model.params.to_dict(),
        "section": scenario.section,
        "gaits": gaits,
        "all_converged": all(g["converged"] for g in gaits),
        "stability_as_thesis": all(g["stability_as_thesis"] is not False for g in gaits),
        "files": written,
    }
    _write_summary(out, summary)
    return Report(scenario, first, summary, out)


def friction_needed(F_x: np.ndarray, F_z: np.ndarray) -> float:
    """The smallest friction coefficient μ that keeps the foot from slipping,
    max |F_x|/F_z over samples that press on the ground (F_z > 0); the friction
    cone |F_T| ≤ μ F_N of P (3.10)–(3.11). NaN when the foot never presses."""
    pressing = F_z > 0.0
    return float(np.max(np.abs(F_x[pressing]) / F_z[pressing])) if pressing.any() else np.nan


def step_metrics(traj: Trajectory) -> list[dict[str, float]]:
    """Per step of a controlled run — a stance phase with the flight before it
    (controllers act in both: Raibert's foot placement, Hyon–Emura's flight
    torques): peak |input|, in the whole step and in its flight; control work
    ∫ (f ṙ + τ (φ̇ − α̇) ...) dt over the step (S eq. (38); f q̇ for the hopper,
    eq. (14)); the smallest normal ground force in the stance and the friction it
    needs (:func:`friction_needed`); and μ_TD (eq. (52),
    (57)) at the touchdown where the plant defines it."""
    obs, names = traj.observables, traj.model.controller.input_names

    def rate(name: str):  # a state coordinate or an observable (e.g. a joint rate)
        return traj.x(name) if name in traj.state_names else obs[name]

    # inputs that do work on a rate (a stiffness change ΔK_h does not enter the power)
    rates = {u: rate(r) for u, r in traj.model.plant.input_rates.items() if u in names}
    power = sum(obs[u] * rates[u] for u in rates)
    mu = (
        {
            e.t: metrics.event_value(traj, e, "mu_TD", after=False)
            for e in traj.events_of("touchdown")
        }
        if "mu_TD" in obs
        else {}
    )
    rows = []
    previous_end = traj.t_start
    for i, (a, b) in enumerate(traj.phase_intervals("stance")):
        stance = (traj.t >= a) & (traj.t <= b) & (traj.mode == 1)
        step = (traj.t >= previous_end) & (traj.t <= b)
        flight = step & (traj.mode == 0)
        previous_end = b
        if stance.sum() < 2:
            continue
        row = {"step": i + 1, "t_touchdown": float(a)}
        for u in names:
            row[f"peak_abs_{u}"] = float(np.max(np.abs(obs[u][step])))
            row[f"peak_abs_{u}_flight"] = (
                float(np.max(np.abs(obs[u][flight]))) if flight.any() else 0.0
            )
        row["work"] = float(np.trapezoid(power[step], traj.t[step]))
        row["min_normal_force"] = float(np.min(obs["F_z"][stance]))
        F_x = obs.get("F_x", np.zeros_like(obs["F_z"]))  # a 1D hopper has no tangential force
        row["friction_needed"] = friction_needed(F_x[stance], obs["F_z"][stance])
        if a in mu:
            row["mu_TD"] = float(mu[a])
        rows.append(row)
    return rows


def apex_targets(traj: Trajectory) -> list[dict[str, float]]:
    """Each apex height z_c beside the target z_des the controller held for that
    jump (its state just before the apex update); empty without a ``z_des``."""
    if not traj.has("z_des"):
        return []
    rows = []
    for k, e in enumerate(traj.events_of("apex")):
        z = metrics.event_value(traj, e, "z_c", after=False)
        target = traj.event_value(e, "z_des", after=False)
        rows.append(
            {"jump": k + 1, "t": e.t, "z_c": z, "z_des": target, "rel_error": z / target - 1.0}
        )
    return rows


def run_control_scenario(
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
    from .control import CONTROLLERS, close_loop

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
    if targets:
        extra["max_rel_apex_error_last_3"] = max(abs(r["rel_error"]) for r in targets[-3:])
    status = traj.outcome.status.name.lower()
    summary = {
        "scenario": scenario.name,
        "title": scenario.title,
        "source": scenario.source,
        "kind": "control",
        "model": loop.name,
        "model_source": loop.source,
        "parameters": model.params.to_dict(),
        "controller": controller.describe(),
        "nominal_gait": gait,
        "disturbance": scenario.disturbance,
        "run": {k: list(v) if isinstance(v, tuple) else v for k, v in run.items()},
        "outcome": traj.outcome.to_dict(),
        "expected_status": scenario.expect_status,
        "outcome_as_thesis": scenario.expect_status in ("any", status),
        "steps": len(traj.events_of("liftoff")),
        "open_loop_outcome": open_loop.outcome.to_dict(),
        "metrics": {k: _finite_or_none(v) for k, v in extra.items()},
        "distance_to_gait_per_apex": distance,
        "apex_targets": targets,
        "per_step": steps,
        "comparison": comparison_rows(scenario.compare, traj, extra),
    }
    return _write_run(scenario, traj, summary, out, figures, animation)


def _summary_head(scenario: Scenario, model) -> dict[str, Any]:
    return {
        "scenario": scenario.name,
        "title": scenario.title,
        "source": scenario.source,
        "kind": scenario.kind,
        "model": model.name,
        "model_source": model.source,
        "parameters": model.params.to_dict(),
    }


def run_family_scenario(scenario: Scenario, out: Path, figures: bool = True) -> Report:
    """Continue a gait into its family; store it in an atlas inside ``out``."""
    from .analysis.continuation import continue_family
    from .store import Atlas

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
        from .viz.gaits import save_family_figures

        written += [str(p.relative_to(out)) for p in save_family_figures(fam, out / "figures")]
    summary = {
        **_summary_head(scenario, model),
        "family": fam.summary(),
        "metrics": extra,
        "comparison": [c.judge(extra[c.ours]) for c in scenario.compare],
        "files": written,
    }
    _write_summary(out, summary)
    return Report(scenario, None, summary, out)


def run_basin_scenario(scenario: Scenario, out: Path, figures: bool = True) -> Report:
    """Iterate the apex map from a grid of starts (S Fig. 17–18), resumable."""
    from .analysis.basin import run_basin
    from .analysis.basin import summarize as summarize_basin
    from .analysis.sweep import parse_values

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
        from .viz.basin import save_basin_figures

        written += [
            str(p.relative_to(out)) for p in save_basin_figures(result.table, out / "figures")
        ]
    summary = {
        **_summary_head(scenario, model),
        "basin": summarize_basin(result.table),
        "files": written,
    }
    _write_summary(out, summary)
    return Report(scenario, None, summary, out)


def run_passive_gaits_scenario(scenario: Scenario, out: Path, figures: bool = True) -> Report:
    """The monopod's passive gaits over speed (S §5.3.1, Fig. 60–62): the
    three sets per speed (``gait_sets.csv``), the exact family with its
    multipliers and ends, and the passive flights of Fig. 61 (event logs)."""
    import csv

    from .analysis.passive_gaits import Options, passive_gaits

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
        from .viz.passive_gaits import save_passive_gait_figures

        paths = save_passive_gait_figures(res, out / "figures")
        written += [str(p.relative_to(out)) for p in paths]
    extra = {c.ours: res.metric(c.ours) for c in scenario.compare}
    summary = {
        **_summary_head(scenario, model),
        **res.summary(),
        "metrics": {k: _finite_or_none(v) for k, v in extra.items()},
        "comparison": [c.judge(extra[c.ours]) for c in scenario.compare],
        "files": written,
    }
    _write_summary(out, summary)
    return Report(scenario, None, summary, out)
