"""Scenarios of ``kind = "event-lqr"``: a gait of S stabilised by an
event-based LQR (Poulakakis (2009) (4.73)–(4.74)), beyond the theses.

The ``[event-lqr]`` table names the gait (``guess`` and ``hold`` on the
model's apex section, as a gaits scenario), the event ``inputs`` (a plant
parameter such as the SLIP's ``alpha_TD``, or apex coordinates the update
sets, listed again in ``set``: the pitching-SLIP's leg rate ``alphad``),
the LQR weights ``Q`` and ``R`` (diagonals), the ``disturbance`` added to
the gait's reduced point, the number of ``strides`` and the ``tol`` of
convergence. The design works on the apex section on the gait's energy level
(:meth:`hopsim.models.slip._SLIPFamily.energy_section`): the inputs cannot
change the energy of a conservative model, so its direction (the trivial
multiplier 1) is left out. ``[event-lqr.continuous]`` gives the gains of the
energy and angular-momentum regulator of S §4.2.4 (eq. (41)–(44)), run from
the same disturbed start for the effort beside it. ``[run] disable`` applies
to every run and return map.

Metrics for the ``[[compare]]`` rows: ``open_loop_multiplier`` (max |λ| of
A), ``closed_loop_max_abs`` (of A − B K), ``closed_loop_jacobian_error``
(central differences of the closed loop's own return map against A − B K
from the exact A, B, relative to max(1, max |A|)), ``strides_to_tol``,
``open_loop_fell`` (1 if the open loop from the same start falls),
``open_loop_strides``, ``event_input_effort`` (Σ over strides of |β − β̄|),
``continuous_work`` (∫ |f ṙ| + |τ α̇| dt of the regulator, S eq. (38)),
``continuous_strides_to_tol``, ``continuous_distance_at_last_apex``.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..analysis.event_lqr import EventLQR, design_event_lqr
from ..analysis.fixed_points import find_fixed_point
from ..analysis.return_map import ReturnMap
from ..analysis.stability import jacobian
from ..control import EnergyMomentumController, close_loop
from ..control.event_lqr import EventLQRController
from ..hybrid.simulate import simulate
from ..hybrid.trajectory import Trajectory
from ..models.slip import energy
from ..params import ParameterError
from .kind import Kind
from .summary import (
    Report,
    finite_or_none,
    log,
    outcome_lines,
    rows_lines,
    summary_head,
    write_run,
)

if TYPE_CHECKING:
    from ..scenarios import Scenario

OPTIONS = ("guess", "hold", "inputs", "set", "Q", "R", "disturbance", "strides", "tol",
           "continuous")  # fmt: skip


def closed_loop_jacobian(rmap: ReturnMap, design: EventLQR) -> np.ndarray:
    """∂P/∂x of the closed loop's return map ``rmap`` at x̄ by central
    differences. The update multiplies a step h by K, so the relative step
    is rtol^(1/3) / max(1, max |K|): the inputs move as far as the state would
    under the step of :func:`hopsim.analysis.stability.jacobian`."""
    step = max(rmap.rtol, 1e-15) ** (1.0 / 3.0) / max(1.0, float(np.max(np.abs(design.K))))
    return jacobian(rmap, design.x_bar, step=step)


def _distance(traj: Trajectory, coords: tuple[str, ...], nominal: np.ndarray, angles) -> list:
    """max |x − x̄| over ``coords`` at every apex (the state before the update)."""
    names = traj.model.state_names
    idx = [names.index(c) for c in coords]
    out = []
    for ev in traj.events_of("apex"):
        dx = ev.y_before[idx] - nominal
        for i, c in enumerate(coords):
            if c in angles:
                dx[i] -= 2.0 * math.pi * round(dx[i] / (2.0 * math.pi))
        out.append(float(np.max(np.abs(dx))))
    return out


def _strides_to(distance: list[float], tol: float) -> float:
    """The first stride after which the distance is below ``tol`` and stays."""
    for k in range(len(distance)):
        if all(d < tol for d in distance[k:]):
            return float(k + 1)
    return float("nan")


def _work(traj: Trajectory) -> float:
    """∫ |f ṙ| + |τ α̇| dt over the samples (S eq. (38): the rates the inputs
    act on)."""
    obs, y = traj.observables, traj.y
    names = traj.model.state_names
    power = np.abs(obs["f"] * y[:, names.index("rd")]) + np.abs(
        obs["tau"] * y[:, names.index("alphad")]
    )
    return float(np.sum(0.5 * (power[1:] + power[:-1]) * np.diff(traj.t)))


def check(options: dict[str, Any], where: str, model: type) -> None:
    """The ``[event-lqr]`` table names known options and the gait and inputs."""
    unknown = sorted(set(options) - set(OPTIONS))
    missing = [k for k in ("guess", "inputs") if k not in options]
    if unknown or missing:
        raise ParameterError(
            f"{where}: unknown {unknown}, missing {missing}; known: {', '.join(OPTIONS)}"
        )


def run(
    scenario: Scenario, out: Path, backend: str = "compiled", figures: bool = True,
    animation: bool = True,
) -> Report:  # fmt: skip
    """Gait → energy-level section → LQR → closed loop from the disturbed gait,
    beside the open loop and the regulator of S §4.2.4 from the same start."""
    out.mkdir(parents=True, exist_ok=True)
    opt = dict(scenario.options)
    model = scenario.build_model()
    disable = tuple(scenario.run.get("disable", ()))
    log.info("searching the gait")
    apex = ReturnMap(model, "apex")
    fp = find_fixed_point(apex, {k: float(v) for k, v in opt["guess"].items()},
                          hold=tuple(opt.get("hold", ())))  # fmt: skip
    if not fp.converged:
        raise ParameterError(f"{scenario.name}: no gait from the guess: {fp.message}")
    gait = fp.named()
    y_gait = apex.lift(fp.x)
    E = float(energy(0, y_gait, model.pack()))
    held = {c: gait[c] for c in opt.get("set", ())}
    section = model.energy_section(E, held)
    inputs = tuple(opt["inputs"])
    rmap = ReturnMap(model, section, inputs=inputs, disable=disable)
    x_bar = np.array([gait[c] for c in section.coords])
    d, m = len(x_bar), len(inputs)
    Q = np.diag(np.broadcast_to(np.asarray(opt.get("Q", 1.0), dtype=float), (d,)))
    R = np.diag(np.broadcast_to(np.asarray(opt.get("R", 1.0), dtype=float), (m,)))
    log.info("linearising the return map and solving the Riccati equation")
    design = design_event_lqr(rmap, x_bar, Q=Q, R=R)
    controller = EventLQRController.for_design(model, design, section)
    loop = close_loop(model, controller)
    loop_map = ReturnMap(loop, section, disable=disable)
    J_fd = closed_loop_jacobian(loop_map, design)
    J_exact = design.A - design.B @ design.K
    jac_error = float(np.max(np.abs(J_fd - J_exact)) / max(1.0, float(np.max(np.abs(design.A)))))

    x0 = x_bar.copy()
    for name, delta in dict(opt.get("disturbance", {})).items():
        x0[section.index(name)] += float(delta)
    y0 = rmap.lift(x0)
    strides, tol = int(opt.get("strides", 40)), float(opt.get("tol", 1e-6))
    run = {"t_end": 60.0, **{k: v for k, v in scenario.run.items() if k != "t_end"}}
    run["t_end"] = float(scenario.run.get("t_end", run["t_end"]))
    watched = tuple(c for c in apex.coords if c not in inputs)  # the update sets the others
    nominal = np.array([gait[c] for c in watched])
    log.info("closed loop from the disturbed gait, %d strides", strides)
    traj = simulate(loop, y0, phase="flight", stop_at="apex", stop_count=strides,
                    backend=backend, **run)  # fmt: skip
    distance = _distance(traj, watched, nominal, section.angles)
    beta = np.array([ev.z_after for ev in traj.events_of("apex")]).reshape(-1, m)
    log.info("open loop from the same start")
    open_loop = simulate(model, y0, phase="flight", stop_at="apex", stop_count=strides,
                         backend=backend, **{**run, "dt_sample": 0.0})  # fmt: skip
    open_distance = _distance(open_loop, watched, nominal, section.angles)
    open_fell = not open_loop.outcome.ok or (bool(open_distance) and open_distance[-1] > 0.1)

    cont = dict(opt.get("continuous", {}))
    regulator: dict[str, Any] = {}
    extra_cont: dict[str, float] = {}
    if cont:
        log.info("the regulator of S §4.2.4 from the same start")
        stride = simulate(model, y_gait, stop_at="apex", dt_sample=1e-3)
        reg = EnergyMomentumController.for_gait(
            model, stride, **{k: float(v) for k, v in cont.items()}
        )
        reg_traj = simulate(close_loop(model, reg), np.concatenate([y0, [0.0]]), phase="flight",
                            stop_at="apex", stop_count=strides, backend=backend, **run)  # fmt: skip
        reg_distance = _distance(reg_traj, watched, nominal, section.angles)
        extra_cont = {
            "continuous_work": _work(reg_traj),
            "continuous_peak_abs_f": float(np.max(np.abs(reg_traj.observables["f"]))),
            "continuous_peak_abs_tau": float(np.max(np.abs(reg_traj.observables["tau"]))),
            "continuous_strides_to_tol": _strides_to(reg_distance, tol),
            "continuous_distance_at_last_apex": reg_distance[-1] if reg_distance else math.nan,
        }
        regulator = {
            "controller": reg.describe(),
            "outcome": reg_traj.outcome.to_dict(),
            "distance_to_gait_per_apex": reg_distance,
        }
    extra = {
        "open_loop_multiplier": float(np.max(np.abs(design.open_loop_multipliers))),
        "closed_loop_max_abs": design.max_abs,
        "closed_loop_max_abs_fd": float(np.max(np.abs(np.linalg.eigvals(J_fd)))),
        "closed_loop_jacobian_error": jac_error,
        "strides_to_tol": _strides_to(distance, tol),
        "distance_at_last_apex": distance[-1] if distance else math.nan,
        "open_loop_fell": float(open_fell),
        "open_loop_strides": float(len(open_loop.events_of("apex"))),
        "event_input_effort": float(np.sum(np.abs(beta - design.beta_bar))),
        "event_work": _work(traj),
        **extra_cont,
    }
    unknown = sorted({c.ours for c in scenario.compare} - set(extra))
    if unknown:
        raise ParameterError(
            f"{scenario.name}: unknown metric(s) {unknown}; known: {sorted(extra)}"
        )
    status = traj.outcome.status.name.lower()
    summary = {
        **summary_head(scenario, loop),  # the loop's name and source, the plant's parameters
        "gait": gait,
        "energy": E,
        "design": design.summary(),
        "closed_loop_jacobian_fd": J_fd.tolist(),
        "disturbance": dict(opt.get("disturbance", {})),
        "outcome": traj.outcome.to_dict(),
        "expected_status": scenario.expect_status,
        "outcome_as_thesis": scenario.expect_status in ("any", status),
        "steps": len(traj.events_of("liftoff")),
        "open_loop_outcome": open_loop.outcome.to_dict(),
        "distance_to_gait_per_apex": distance,
        "open_loop_distance_per_apex": open_distance,
        "inputs_per_apex": beta.tolist(),
        "continuous": regulator,
        "metrics": {k: finite_or_none(v) for k, v in extra.items()},
        "comparison": [c.judge(finite_or_none(extra[c.ours])) for c in scenario.compare],
    }
    return write_run(scenario, traj, summary, out, figures, animation)


def show(summary: dict[str, Any]) -> list[str]:
    return [
        *outcome_lines(summary),
        f"  open loop: {summary['open_loop_outcome']['reason']}",
        *rows_lines(summary),
    ]


KIND = Kind("event-lqr", run, show, table=True, needs_table=True, check=check)
