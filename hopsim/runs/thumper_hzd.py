"""Scenarios of ``kind = "thumper-hzd"``: Thumper under the compliant HZD
controller on its stored nominal orbit (Poulakakis (2009) §6.6–6.7, Figs.
6.7–6.16, (6.80)–(6.81)); what is run and measured is
:mod:`hopsim.studies.thumper_recovery`.

The ``[thumper-hzd]`` table: ``[[thumper-hzd.run]]`` tables, each a
``label``, ``outer_loop`` (true: the LQR of (6.73); false: β fixed),
``scale`` (the fraction of the perturbation (6.81); 0: the orbit itself),
``strides`` and optionally ``saturate`` (true: the motors saturated at their
limits, :func:`hopsim.control.compliant_hzd.outputs.saturated`); optional
``figures`` (false: none), ``R`` (the outer loop's dlqr weights on
(β_s,Tor, β_s,mLS, β_f), default [1, 1, 1]), ``orbit`` (one of
:data:`~hopsim.studies.thumper_recovery.ORBITS`, default the stored orbit
``thumper-nominal``) and ``[[thumper-hzd.largest]]`` tables (``label``,
``outer_loop``, ``strides``, optional ``within_limits`` and ``saturate``):
the largest fraction of (6.81) such runs reject
(:func:`~hopsim.studies.thumper_recovery.largest_rejected`; with
``within_limits`` true a run counts only with both torques within the motor
limits), metrics ``LABEL::scale`` and ``LABEL::NAME`` of that run.

Metrics for the ``[[compare]]`` rows: ``LABEL::NAME`` with NAME one of
:func:`~hopsim.studies.thumper_recovery.measure`'s (``strides``,
``completed``, ``min_F_N``, ``max_friction_ratio``, ``max_abs_u_LA``,
``max_abs_u_LS``, ``pitch_peak_to_peak_deg``, …); ``multipliers::NAME``
(:func:`~hopsim.studies.thumper_recovery.multiplier_metrics`: ``fixed_max``,
``outer_max``, ``fixed_rank``, ``outer_rank``, …) and ``orbit::NAME`` (the
stored orbit's record: ``speed``, ``T``, ``clearance``, ``max_abs_u_LA``,
``max_abs_u_LS``, ``min_F_N``, ``pitch_range``, ``periodicity``).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..params import ParameterError
from ..studies import thumper_orbit as orbit
from ..studies import thumper_recovery as rec
from .aslip_transients import resolve
from .kind import Kind
from .summary import Report, animation_of, finite_or_none, log, rows_lines, write_summary

if TYPE_CHECKING:
    from ..scenarios import Scenario

OPTIONS = ("run", "figures", "orbit", "largest", "R")
RUN_KEYS = ("label", "outer_loop", "scale", "strides")  # and optionally saturate
LARGEST_KEYS = ("label", "outer_loop", "strides")  # and optionally within_limits, saturate
DEFAULT_R = [1.0, 1.0, 1.0]  # the outer loop's dlqr weights without an R option: R = I


def check(options: dict[str, Any], where: str, model: type) -> None:
    """Known options; every run with a label, outer_loop, scale ≥ 0, strides ≥
    1 (saturate optional); a stored orbit; R three positive weights; every
    largest search with a label, outer_loop and strides ≥ 1 (within_limits
    and saturate optional)."""
    unknown = sorted(set(options) - set(OPTIONS))
    if unknown or not options.get("run"):
        raise ParameterError(f"{where}: unknown {unknown} or no [[thumper-hzd.run]]; "
                             f"known: {OPTIONS}")  # fmt: skip
    for r in options["run"]:
        if (
            not set(RUN_KEYS) <= set(r) <= {*RUN_KEYS, "saturate"}
            or not float(r["scale"]) >= 0.0
            or int(r["strides"]) < 1
        ):
            raise ParameterError(f"{where}: a run has {RUN_KEYS} (scale >= 0, strides >= 1), "
                                 f"optionally saturate; got {r}")  # fmt: skip
    try:
        rec.outer_weights(options.get("R", DEFAULT_R))
    except ParameterError as err:
        raise ParameterError(f"{where}: {err}") from None
    if options.get("orbit", orbit.NAME) not in rec.ORBITS:
        raise ParameterError(f"{where}: orbit must be one of {rec.ORBITS}, "
                             f"got {options['orbit']!r}")  # fmt: skip
    for big in options.get("largest", []):
        if (
            not set(LARGEST_KEYS) <= set(big) <= {*LARGEST_KEYS, "within_limits", "saturate"}
            or int(big["strides"]) < 1
        ):
            raise ParameterError(
                f"{where}: a [[thumper-hzd.largest]] has {LARGEST_KEYS} (strides >= 1), "
                f"optionally within_limits and saturate; got {big}"
            )


def orbit_metrics(r: dict[str, Any]) -> dict[str, float]:
    """The stored orbit's record ``r`` (:mod:`hopsim.studies.thumper_orbit`)."""
    margins = r["margins"]
    return {
        "orbit::speed": r["speed"],
        "orbit::T": r["T"],
        "orbit::clearance": orbit.CLEARANCE + margins["clearance (10 m)"] / 10.0,
        "orbit::max_abs_u_LA": r["max_abs_u_LA"],
        "orbit::max_abs_u_LS": r["max_abs_u_LS"],
        "orbit::min_F_N": r["min_F_N"],
        "orbit::pitch_range": r["pitch_range"],
        "orbit::periodicity": r["periodicity"],
    }


def run(
    scenario: Scenario, out: Path, backend: str = "compiled", figures: bool = True,
    animation: bool = False,
) -> Report:  # fmt: skip
    """The multipliers, then every run from its perturbed touchdown; the
    figures of all runs, the animation of the first."""
    out.mkdir(parents=True, exist_ok=True)
    opt = scenario.options
    name = opt.get("orbit", orbit.NAME)
    log.info("the orbit %s and its outer loop (dlqr on the linearised map)", name)
    R = rec.outer_weights(opt.get("R", DEFAULT_R))
    nom = rec.nominal(name, R=R)
    mult = rec.multiplier_metrics(nom)
    metrics: dict[str, float] = {**orbit_metrics(nom.record), **{f"multipliers::{k}": v
                                                        for k, v in mult.items()}}  # fmt: skip
    table, runs, errors = [], {}, {}
    for r in opt["run"]:
        scale, strides = float(r["scale"]), int(r["strides"])
        delta = {k: scale * v for k, v in rec.PERTURBATION.items()}
        log.info("%s: %d strides", r["label"], strides)
        recovery = rec.recover(nom, bool(r["outer_loop"]), strides, delta=delta,
                               saturate=bool(r.get("saturate", False)))  # fmt: skip
        runs[r["label"]] = recovery.traj
        errors[r["label"]] = recovery.errors
        metrics.update({f"{r['label']}::{k}": v for k, v in recovery.metrics.items()})
        table.append({**r, "outcome": recovery.traj.outcome.reason,
                      **{k: finite_or_none(v) for k, v in recovery.metrics.items()}})  # fmt: skip
    largest = []
    for big in opt.get("largest", []):
        label, limits = big["label"], bool(big.get("within_limits", False))
        log.info("%s: the largest fraction of (6.81) rejected (bisection, %d strides a run)",
                 label, int(big["strides"]))  # fmt: skip
        scale, found = rec.largest_rejected(nom, bool(big["outer_loop"]), int(big["strides"]),
                                            within_limits=limits,
                                            saturate=bool(big.get("saturate", False)))  # fmt: skip
        found_metrics = {} if found is None else found.metrics
        largest.append({**big, "within_limits": limits, "scale": scale,
                        **{k: finite_or_none(v) for k, v in found_metrics.items()}})  # fmt: skip
        metrics[f"{label}::scale"] = scale
        metrics.update({f"{label}::{k}": v for k, v in found_metrics.items()})
    written = ["summary.json"]
    if figures and opt.get("figures", True):
        from ..viz import thumper as fig

        folder = out / "figures"
        paths = [fig.save(fig.plot_run(runs, scenario.title), folder, "run"),
                 fig.save(fig.plot_constraints(runs, scenario.title), folder,
                          "virtual_constraints"),
                 fig.save(fig.plot_touchdown_errors(errors, scenario.title), folder,
                          "touchdown_errors")]  # fmt: skip
        written += [str(p.relative_to(out)) for p in paths]
    if animation:  # the first run: Thumper running (on a long run, sped up to 10 s of playing)
        first = next(iter(runs.values()))
        if first.t.size:
            log.info("animation of %s", next(iter(runs)))
            written += animation_of(first, out)
    summary = {
        "scenario": scenario.name,
        "title": scenario.title,
        "source": scenario.source,
        "kind": "thumper-hzd",
        "model": scenario.model,
        "choices": {
            "perturbation": "(6.81) on x_f⁻ scaled by each run's scale; the motor on its stop "
            "and y_cm moved so that the toe is on the ground, then the touchdown impact",
            "strides": f"touchdowns after the perturbed one until the pitch and the speed errors "
            f"before touchdown stay within {rec.CONVERGED:.0%} of the perturbation's",
            "outer loop": f"dlqr with Q = I, R = diag{R} on the touchdown section (TD⁺, 7 "
            "coordinates; P: x_f⁻, 8)",
            "largest": "bisection on the fraction s of (6.81) in [0, 1], six halvings: the "
            "largest s whose run completes its strides with both errors converged (and, "
            "within_limits, both torques within the motor limits)",
            "saturate": "our extension, P's law does not saturate: u_LA held at its limit and "
            "u_LS solved again from the motor output's row (q_mLS keeps its linearisation), "
            "then u_LS clipped to its limit",
        },
        "multipliers": {
            "ours_fixed_beta": [float(v) for v in nom.outer.fixed_beta_multipliers],
            "ours_outer_loop": [float(v) for v in nom.outer.multipliers],
            "P_6_80": list(rec.P_MULTIPLIERS),
        },
        "orbit": name,
        "table": table,
        "largest": largest,
        "metrics": {k: finite_or_none(v) for k, v in metrics.items()},
        "comparison": [c.judge(resolve(metrics, c.ours)) for c in scenario.compare],
        "files": written,
    }
    write_summary(out, summary, scenario.description)
    return Report(scenario, next(iter(runs.values())), summary, out)


def _num(v: Any, spec: str = ".3g") -> str:
    return "—" if v is None else format(v, spec)


def show(summary: dict[str, Any]) -> list[str]:
    """The multipliers beside P's (6.80), then one line per run."""
    m = summary["multipliers"]
    lines = [
        "  |λ| β fixed:    " + ", ".join(f"{v:.3g}" for v in m["ours_fixed_beta"]),
        "  |λ| outer loop: " + ", ".join(f"{v:.3g}" for v in m["ours_outer_loop"]),
        "  P (6.80):       " + ", ".join(f"{v:g}" for v in m["P_6_80"]),
        "  run: strides, min F^N [N], max |F^T|/F^N, max |u_LA|, |u_LS| [N m], "
        "pitch p-p [deg], samples at a limit, lift-offs at F^N = 0, "
        "min stop torque in flight [N m], outcome",
    ]
    for r in summary["table"]:
        lines.append(
            f"    {r['label']}: {_num(r['strides'])}, {_num(r['min_F_N'])}, "
            f"{_num(r['max_friction_ratio'])}, {_num(r['max_abs_u_LA'])}, "
            f"{_num(r['max_abs_u_LS'])}, {_num(r['pitch_peak_to_peak_deg'])}, "
            f"{_num(r.get('at_limit_fraction'), '.1%')}, {_num(r.get('unloaded_liftoffs'))}, "
            f"{_num(r.get('min_stop_torque'))}, {r['outcome']}"
        )
    for big in summary.get("largest", []):
        lines.append(
            f"  {big['label']}: largest fraction of (6.81) rejected "
            f"{big['scale']:.3g}; max |u_LA| {_num(big.get('max_abs_u_LA'))}, "
            f"|u_LS| {_num(big.get('max_abs_u_LS'))} N m, "
            f"max |F^T|/F^N {_num(big.get('max_friction_ratio'))}"
        )
    return [*lines, *rows_lines(summary)]


KIND = Kind("thumper-hzd", run, show, table=True, needs_table=True, check=check)
