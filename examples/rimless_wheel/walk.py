"""The worked example of docs/USER_MODELS.md: the rimless wheel, generated
from its Lagrangian, through simulate, a ReturnMap fixed point, a closed loop
and a report, each beside its closed form.

Run it from the ``examples`` folder: ``python -m rimless_wheel.walk [OUT]``
(OUT: the report folder, default ``rimless-wheel-report``).

Closed forms (McGeer 1990). The strike conserves the angular momentum about
the new foot, so the rate falls by

    e = (J + m L² cos 2α) / (J + m L²).

In stance the wheel turns about its foot with inertia I = J + m L²; from
θ = α to −α the hub moves 2 L sin α along the ground, so a step gains
m g 2 L sin α sin γ from the slope and 2 α τ from a constant ankle torque τ.
The map of the rate just after a strike, ω' = e √(ω² + c) with
c = 2 (m g 2 L sin α sin γ + 2 α τ) / I, has the fixed point
ω*² = e² c / (1 − e²) and the multiplier dω'/dω = e² there.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from hopsim import simulate
from hopsim.analysis.fixed_points import find_fixed_point
from hopsim.analysis.return_map import ReturnMap
from hopsim.analysis.stability import jacobian
from hopsim.control import close_loop
from hopsim.report import run_scenario
from hopsim.scenarios import parse

from .model import AnkleTorque, RimlessWheel


def closed_form(wheel: RimlessWheel, tau: float = 0.0) -> dict[str, float]:
    """e, the step's gain c, the fixed rate ω* (θ̇ = −ω*) and its multiplier e²."""
    pr = wheel.params
    inertia = pr.J + pr.m * pr.L**2
    e = (pr.J + pr.m * pr.L**2 * math.cos(2 * pr.alpha)) / inertia
    work = pr.m * pr.g * 2 * pr.L * math.sin(pr.alpha) * math.sin(pr.gamma) + 2 * pr.alpha * tau
    c = 2 * work / inertia
    return {"e": e, "c": c, "thetad": -e * math.sqrt(c / (1 - e * e)), "multiplier": e * e}


def gait(model, guess: float) -> tuple[float, float]:
    """The fixed point of the strike-to-strike map of ``model`` and its multiplier."""
    rmap = ReturnMap(model, "strike")
    fp = find_fixed_point(rmap, {"thetad": guess})
    if not fp.converged:
        raise RuntimeError(fp.message)
    return float(fp.x[0]), float(jacobian(rmap, fp.x)[0, 0])


def scenario(wheel: RimlessWheel, strides: int) -> dict:
    """A scenario table for the report: the passive wheel from 0.05 rad/s off
    its gait, with rows that put the run beside the closed forms."""
    cf = closed_form(wheel)
    start = cf["thetad"] - 0.05
    pr = wheel.params
    inertia = pr.J + pr.m * pr.L**2
    gain = pr.m * pr.g * 2 * pr.L * math.sin(pr.alpha) * math.sin(pr.gamma)
    before = math.sqrt(start**2 + 2 * gain / inertia)  # the rate at the first strike
    return {
        "name": "rimless-wheel-passive",
        "title": "a rimless wheel rolls down its slope into its gait",
        "source": "examples/rimless_wheel (McGeer 1990)",
        "model": "rimless-wheel",
        "description": "The passive rimless wheel, generated from its Lagrangian.",
        "params": pr.to_dict(),
        "initial": wheel.strike_state(start),
        "run": {"t_end": 60.0, "max_events": strides, "dt_sample": 2e-3},
        "expect": {"status": "completed"},
        "compare": [
            {
                "quantity": "energy lost at the first strike [J]",
                "thesis": 0.5 * inertia * before**2 * (1 - cf["e"] ** 2),
                "rtol": 1e-8,
                "ours": "touchdown_loss:1",
                "note": "closed form ½ I ω⁻² (1 − e²)",
            },
            {
                "quantity": "rate after the last strike [rad/s]",
                "thesis": cf["thetad"],
                "rtol": 1e-4,
                "ours": "event:touchdown:-1:after:thetad",
                "note": "closed form −e √(c / (1 − e²)): the passive gait",
            },
        ],
    }


def main(out: Path, figures: bool = True) -> dict[str, float]:
    """Every step of the example; the numbers beside their closed forms."""
    wheel = RimlessWheel()
    cf = closed_form(wheel)
    numbers = {"e": cf["e"], "thetad_closed_form": cf["thetad"], "e2": cf["multiplier"]}

    # simulate: one stride conserves energy, the strike loses the closed form's share
    run = simulate(wheel, wheel.state(**wheel.strike_state(-1.5)), phase="stance", t_end=3.0)
    energy = run.observables["E_total"]
    first = run.events_of("touchdown")[0]
    stride = run.t < first.t
    numbers["energy_drift"] = float(np.ptp(energy[stride]))
    numbers["strike_ratio"] = first.y_after[5] / first.y_before[5]

    # the passive gait by the return map
    numbers["thetad_fixed_point"], numbers["multiplier"] = gait(wheel, -1.0)

    # the closed loop on flat ground: a constant push τ, then speed feedback
    flat = RimlessWheel(gamma=0.0)
    tau = -2.0  # pushes the wheel forward (θ̇ < 0)
    numbers["pushed_closed_form"] = closed_form(flat, tau=-tau)["thetad"]
    numbers["pushed_multiplier_closed_form"] = closed_form(flat, tau=-tau)["multiplier"]
    pushed = close_loop(flat, AnkleTorque(tau=tau, K=0.0, thetad_bar=0.0))
    numbers["pushed_fixed_point"], numbers["pushed_multiplier"] = gait(pushed, -1.5)
    fed = close_loop(flat, AnkleTorque(tau=tau, K=0.5, thetad_bar=numbers["pushed_fixed_point"]))
    numbers["fed_fixed_point"], numbers["fed_multiplier"] = gait(fed, -1.5)

    # the report, through a scenario table of the registered model
    table = scenario(wheel, strides=16)
    report = run_scenario(parse(table), out, figures=figures, animation=figures)
    numbers["report_verdicts"] = report.summary["verdicts"]
    return numbers


if __name__ == "__main__":
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "rimless-wheel-report")
    for key, value in main(out).items():
        print(f"{key:>30}: {value}")
