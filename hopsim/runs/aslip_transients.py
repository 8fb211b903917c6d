"""Scenarios of ``kind = "aslip-transients"``: the ASLIP under several
controllers, each on its nominal orbit, from the same perturbed lift-off
(Poulakakis (2009) §4.6.3, Figs. 4.6–4.7, Table 4.2, (4.75)–(4.76)); what is
run and measured is :mod:`hopsim.studies.aslip_transients`.

The ``[aslip-transients]`` table: ``controllers`` (names of
:data:`~hopsim.studies.aslip_transients.CONTROLLERS`), ``strides`` after the
perturbation, ``dt_sample``, ``[[aslip-transients.perturbation]]`` tables
(``label`` and ``d_theta_deg`` and/or ``d_xd_cm``), optional ``figures``
(labels of the perturbations drawn, Figs. 4.6–4.7), ``thesis`` (P's table
rows, ``[[aslip-transients.thesis]]`` with ``perturbation``, ``controller``
and ``strides``, ``u1a``, ``u2``, ``W1``, ``W2``, or ``rejected = false``:
printed beside ours) and ``scan`` (``d_theta_deg``: an increasing list of
|δθ| in degrees; the largest rejected δθ of each sign per controller).

Metrics for the ``[[compare]]`` rows: ``LABEL::CONTROLLER::NAME`` with NAME
one of :func:`~hopsim.studies.aslip_transients.measure`'s (``strides``,
``strides_norm``, ``rejected``, ``peak_abs_u1a``, ``peak_abs_u2``,
``W1_net``, ``W1_abs``, …), ``scan::CONTROLLER::+`` / ``::-`` (the largest
rejected δθ in degrees; ``::width`` the two together), and the difference or ratio of two of these
(``A - B``, ``A / B``).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..params import ParameterError
from ..studies import aslip_transients as at
from .kind import Kind
from .summary import Report, finite_or_none, log, rows_lines, write_summary

if TYPE_CHECKING:
    from ..scenarios import Scenario

OPTIONS = ("controllers", "strides", "dt_sample", "perturbation", "figures", "thesis", "scan")
DELTAS = {"d_theta_deg": ("theta", math.radians), "d_xd_cm": ("xd_cm", float)}
COLUMNS = ("strides", "peak_abs_u1a", "peak_abs_u2", "W1_abs", "W2_abs", "W1_net", "W2_net",
           "strides_norm")  # fmt: skip


def check(options: dict[str, Any], where: str, model: type) -> None:
    """Known options, known controllers, perturbations with a label and a size."""
    unknown = sorted(set(options) - set(OPTIONS))
    if unknown or "controllers" not in options:
        raise ParameterError(f"{where}: unknown {unknown} or no controllers; known: {OPTIONS}")
    bad = sorted(set(options["controllers"]) - set(at.CONTROLLERS))
    if bad:
        raise ParameterError(f"{where}: unknown controller(s) {bad}; known: {list(at.CONTROLLERS)}")
    labels = [p.get("label") for p in options.get("perturbation", [])]
    missing = sorted(set(options.get("figures", [])) - set(labels))
    if missing:
        raise ParameterError(f"{where}: figures of unknown perturbation(s) {missing}")
    for p in options.get("perturbation", []):
        if "label" not in p or not set(p) - {"label"} or set(p) - {"label", *DELTAS}:
            raise ParameterError(f"{where}: a perturbation has a label and {sorted(DELTAS)}: {p}")


def perturbation(p: dict[str, Any]) -> dict[str, float]:
    """The section offsets of a ``[[perturbation]]`` table."""
    return {DELTAS[k][0]: DELTAS[k][1](float(v)) for k, v in p.items() if k != "label"}


def resolve(metrics: dict[str, float], expr: str) -> float | None:
    """A metric key, or ``A - B`` / ``A / B`` of two (None if one is missing
    or not finite)."""
    for op in (" - ", " / "):
        if op in expr:
            a, b = (resolve(metrics, e.strip()) for e in expr.split(op, 1))
            if a is None or b is None or (op == " / " and b == 0.0):
                return None
            return a - b if op == " - " else a / b
    if expr not in metrics:
        raise ParameterError(f"unknown metric {expr!r}; known: {sorted(metrics)}")
    v = metrics[expr]
    return v if v is not None and math.isfinite(v) else None


def run(
    scenario: Scenario, out: Path, backend: str = "compiled", figures: bool = True,
    animation: bool = False,
) -> Report:  # fmt: skip
    """Every perturbation under every controller, the scan, the table."""
    out.mkdir(parents=True, exist_ok=True)
    opt = scenario.options
    strides, dt = int(opt.get("strides", 10)), float(opt.get("dt_sample", 5e-4))
    noms = {}
    for name in opt["controllers"]:
        log.info("nominal orbit of %s", name)
        noms[name] = at.nominal(name)
    metrics: dict[str, float] = {}
    table, recs = [], {}
    for p in opt.get("perturbation", []):
        for name, nom in noms.items():
            log.info("%s under %s, %d strides", p["label"], name, strides)
            rec = at.recover(nom, perturbation(p), strides, dt_sample=dt)
            recs[p["label"], name] = rec
            metrics.update({f"{p['label']}::{name}::{k}": v for k, v in rec.metrics.items()})
            table.append({"perturbation": p["label"], "controller": name,
                          "outcome": rec.traj.outcome.reason,
                          **{k: finite_or_none(v) for k, v in rec.metrics.items()}})  # fmt: skip
    scans = {}
    grid = [float(d) for d in opt.get("scan", {}).get("d_theta_deg", [])]
    for name, nom in noms.items() if grid else ():
        for sign, s in (("+", 1.0), ("-", -1.0)):
            log.info("largest rejected δθ %s under %s", sign, name)
            best, rows = at.largest_rejected(nom, [s * d for d in grid], strides)
            metrics[f"scan::{name}::{sign}"] = best  # signed
            scans[f"{name} {sign}"] = [
                {k: finite_or_none(v) if isinstance(v, float) else v for k, v in r.items()}
                for r in rows
            ]
        metrics[f"scan::{name}::width"] = metrics[f"scan::{name}::+"] - metrics[f"scan::{name}::-"]
    written = ["summary.json"]
    if figures:
        from ..viz.transients import save_transient_figures

        stems = {p["label"]: "_".join(f"{k}_{v:g}" for k, v in p.items() if k != "label")
                 for p in opt.get("perturbation", [])}  # fmt: skip
        for label in opt.get("figures", []):
            runs = {n: recs[label, n].traj for n in noms}
            desired = {n: dict(zip(nom.section.coords, nom.x_bar, strict=True))
                       for n, nom in noms.items()}  # fmt: skip
            paths = save_transient_figures(runs, desired, out / "figures", stems[label],
                                           f"{scenario.name}: {label}")  # fmt: skip
            written += [str(p.relative_to(out)) for p in paths]
    summary = {
        "scenario": scenario.name,
        "title": scenario.title,
        "source": scenario.source,
        "kind": "aslip-transients",
        "model": scenario.model,
        "controllers": {n: at.CONTROLLERS[n] for n in noms},
        "choices": {
            "strides": f"lift-offs after the perturbed one until the perturbed coordinate stays "
            f"within {at.TOL:.0%} of the perturbation ('strides'); 'strides_norm': the norm of "
            "the section error within 5 % of the perturbation's",
            "work": "W1 = ∫ u1a l̇ dt, W2 = ∫ u2 φ̇ dt until 'strides', net and absolute",
            "saturation": "rtm: u1 raised where F^N would fall below 1 N (u2 kept); "
            "slip-embedding: none (P's)",
        },
        "table": table,
        "thesis_table": list(opt.get("thesis", [])),
        "scan": scans,
        "metrics": {k: finite_or_none(v) for k, v in metrics.items()},
        "comparison": [c.judge(resolve(metrics, c.ours)) for c in scenario.compare],
        "files": written,
    }
    write_summary(out, summary, scenario.description)
    first = next(iter(recs.values())).traj if recs else None
    return Report(scenario, first, summary, out)


def _num(v: Any, spec: str = ".0f") -> str:
    return "—" if v is None else format(v, spec)


def show(summary: dict[str, Any]) -> list[str]:
    """Our table beside P's (P's row first where it has one)."""
    thesis = {(r["perturbation"], r["controller"]): r for r in summary["thesis_table"]}
    lines = ["  perturbation, controller: strides, (u1a, u2)^max [N, N m], (W1, W2) abs | net "
             "[J], outcome"]  # fmt: skip
    for r in summary["table"]:
        p = thesis.get((r["perturbation"], r["controller"]))
        if p is not None:
            lines.append(
                f"    P  {r['perturbation']}, {r['controller']}: not rejected"
                if not p.get("rejected", True)
                else f"    P  {r['perturbation']}, {r['controller']}: {p['strides']}, "
                f"({p['u1a']}, {p['u2']}), ({p['W1']}, {p['W2']})"
            )
        lines.append(
            f"    us {r['perturbation']}, {r['controller']}: {_num(r['strides'])} "
            f"(norm {_num(r['strides_norm'])}), ({_num(r['peak_abs_u1a'])}, "
            f"{_num(r['peak_abs_u2'])}), ({_num(r['W1_abs'])}, {_num(r['W2_abs'])}) | "
            f"({_num(r['W1_net'])}, {_num(r['W2_net'])}), {r['outcome']}"
        )
    for name, rows in summary["scan"].items():
        last = [f"{r['d_theta_deg']:+g}°: {'ok' if r['rejected'] else r['outcome']}" for r in rows]
        lines.append(f"  scan {name}: " + "; ".join(last[-2:]))
    return [*lines, *rows_lines(summary)]


KIND = Kind("aslip-transients", run, show, table=True, needs_table=True, check=check)
