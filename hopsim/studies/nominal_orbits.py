"""Stored nominal orbits designed by :mod:`hopsim.analysis.orbit_optimisation`.

``slip-embedding``: the nominal orbit of the ASLIP of Poulakakis (2009)
Table 4.1 under the SLIP-embedding controller (§4.3–4.4, with the enlarged
touchdown rule (4.75)–(4.76) and the gains of §4.6.3, K_P^E = 2, K_ẋ = 0.2),
designed by P's (4.77)–(4.78):

    minimise  (1/T_s) ∫ u2² dt + max_t [u1 − k_A (l_nat − l)]²

over the target parameters α_s = (θ̄, k, r0, Δr), the gait values ψ̄, ẋ̄, Ē
and the lift-off point (ẋ_cm, y_cm, ẏ_cm, θ, θ̇) on P's section S_s→f
(:func:`hopsim.control.slip_embedding.liftoff_section`), subject to
periodicity (4.78), F^N ≥ 5 N along stance (a margin: with F^N ≥ 0 the
optimum has Δr = 0, no leg force at touchdown and lift-off, and the ASLIP's
contact guard F^N < 0 fires at round-off just before lift-off) and the
speed: the orbit's lift-off speed is ẋ̄, so that ψ = ψ̄ on it (on Z the
orbit is the ES-SLIP's gait at Ē with ψ = ψ̄ + K_ẋ (ẋ − ẋ̄), so ψ̄ and ẋ̄
would otherwise enter only through that combination), and ẋ̄ = 2.4 m/s (our
choice: P does not print its speed; P_NOTES B4 infers ẋ̄ > 1.4 m/s), and the
energy Ē = 396.26 J of the scenario es-slip-gait (our choice; it sets the
hop's apex height, about 1.2 m). Without a speed the cost would favour
hopping in place (a vertical leg under an upright torso has u2 = 0 and
u1ᵃ = 0 for a suitable Δr); without the energy the optimum is a shuffle
(measured with F^N ≥ 0: ψ̄ and the lift-off ẏ_cm at their lower bounds,
peak u1 about 510 N, max |u1ᵃ| 0.015 N; P's orbit, with about 900 N, is a
higher hop).

``rtm``: the nominal orbit of the same ASLIP under the rigid target model
(§4.5, App. A, P's gains K_P = 100, K_V = 20, ε = 1, no LQR while designing:
φ^td = φ̄^td) by the same (4.77)–(4.78) over the Bézier coefficients α2 … α5
(α0 = α6 = l0; α1 is re-set by (A.4) at every touchdown), q_u^max, φ̄^td,
θ_d = α7 and the lift-off point on (4.72), with F^N ≥ 5 N and the lift-off
speed (held) and apex height (an equality) of the stored slip-embedding
orbit: our choice, so that the two nominal orbits share their flight, as
P's Fig. 4.5 has them match. Its LQR (4.73)–(4.74) is :func:`rtm_lqr`.

Run ``python -m hopsim.studies.nominal_orbits slip-embedding|rtm [--method M]``
to design it again (a log line per iteration); the result is written to
``hopsim/studies/data/NAME.json`` with the decision variables, the
cost and its parts, and the scenarios ``slip-embedding-nominal`` and
``rtm-nominal`` run from them
with the numbers the command prints for its TOML tables
(tests/test_orbit_optimisation.py checks that the scenario's numbers are the
stored ones and that the stored orbit reproduces its cost).
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from .. import __version__
from ..analysis.event_lqr import design_event_lqr
from ..analysis.fixed_points import find_fixed_point
from ..analysis.orbit_optimisation import (
    Constraint,
    OrbitProblem,
    OrbitResult,
    Variable,
    at_least,
    equal,
    lift_at_event,
    optimise,
)
from ..analysis.return_map import ReturnMap
from ..control import close_loop, rtm
from ..control.slip_embedding import SLIPEmbedding, liftoff_section
from ..hybrid.simulate import simulate
from ..models.aslip import ASLIP
from ..params import ParameterError

DATA = Path(__file__).with_name("data")
SPEED = 2.4  # m/s, the desired nominal speed (our choice)
# N, the margin of F^N >= 0: at F^N = 0 at lift-off (Δr = 0, the optimum
# without it) the ASLIP's contact guard F^N < 0 fires at round-off first
F_N_MIN = 5.0
G = ASLIP().params.g  # m/s², the ASLIP's gravity (the apex height of a lift-off point)
ENERGY = 396.263948739509  # J, Ē of the scenario es-slip-gait (our choice: the hop's height)
GAINS = {"K_E": 2.0, "K_xd": 0.2}  # P §4.6.3
# the start: the ES-SLIP gait of the scenario es-slip-gait on Z
START = {
    "theta_bar": math.pi / 2, "k": 7578.0, "r0": 1.15, "dr": 0.01, "psi_bar": 0.2,
    "xd_bar": 2.402410503915, "E_bar": 396.263948739509,
    "xd_cm": 2.402410503915, "y_cm": 1.1270765645174345, "yd_cm": 1.2,
    "theta": math.pi / 2, "thetad": 0.0,
}  # fmt: skip


def slip_embedding_model(values: dict[str, float], enlarged: bool = True):
    """The closed loop ASLIP (Table 4.1, lift-off at r = r0 only) + SLIP
    embedding with the decision ``values`` (θ̄, k, r0, Δr, ψ̄, ẋ̄, Ē), with
    the touchdown rule (4.75)–(4.76) (``enlarged``) or (4.67)–(4.68)."""

    plant = ASLIP(unloaded_liftoff=0.0, r0=values["r0"])
    ctrl = SLIPEmbedding.for_plant(
        plant, theta_bar=values["theta_bar"], enlarged=enlarged, k=values["k"], dr=values["dr"],
        E_bar=values["E_bar"], psi_bar=values["psi_bar"], xd_bar=values["xd_bar"], **GAINS,
    )  # fmt: skip
    return close_loop(plant, ctrl)


LIFTOFF_COORDS = ("xd_cm", "y_cm", "yd_cm", "theta", "thetad")  # both lift-off sections


def _liftoff_coords(s: dict[str, float], names: tuple[str, ...]) -> list[Variable]:
    """The lift-off point's coordinates ``names`` as decision variables from
    the start ``s``, with the scales and boxes both controllers' problems use."""
    box = {
        "xd_cm": (0.1, 1.0, 4.0),
        "y_cm": (0.01, 0.9, 1.3),
        "yd_cm": (0.1, 0.2, 3.0),
        "theta": (0.05, s["theta"] - 0.5, s["theta"] + 0.5),
        "thetad": (0.1, -2.0, 2.0),
    }
    return [Variable(n, s[n], *box[n]) for n in names]


def slip_embedding_problem(n_samples: int = 41) -> OrbitProblem:
    """P (4.77)–(4.78) for the SLIP-embedding controller (module docstring)."""

    s = START
    params = [
        Variable("theta_bar", s["theta_bar"], 0.05, s["theta_bar"] - 0.3, s["theta_bar"] + 0.3),
        Variable("k", s["k"], 500.0, 3000.0, 30000.0),
        Variable("r0", s["r0"], 0.02, 1.0, 1.25),
        Variable("dr", s["dr"], 0.01, -0.2, 0.2),
        Variable("psi_bar", s["psi_bar"], 0.02, 0.05, 0.4),
        Variable("xd_bar", s["xd_bar"], 0.1, 1.0, 4.0),
        Variable("E_bar", s["E_bar"], 5.0, 300.0, 600.0),
    ]
    coords = _liftoff_coords(s, LIFTOFF_COORDS)
    return OrbitProblem(
        build=slip_embedding_model,
        section=lambda loop: liftoff_section(loop.plant),
        params=params,
        coords=coords,
        cost=lambda stride: stride.mean_square("u2"),
        peak="u1a",
        constraints=(
            equal("xd_cm", "xd_bar"),
            equal("xd_bar", SPEED),
            equal("E_bar", ENERGY),
            at_least("F_N", F_N_MIN),
        ),
        n_samples=n_samples,
    )


# the RTM's orbit: the lift-off speed and the apex height of the stored
# slip-embedding orbit (so that the two nominal orbits have the same flight),
# α0 = α6 = l0 and the start: the fitted orbit of rtm-nominal before (4.77)
L0 = 0.9  # m, l^td = l0 (P §4.5.2) and the lift-off length (4.72)
RTM_START = {
    "alpha2": 0.7696916121304083, "alpha3": 0.7684673613061064, "alpha4": 0.7696916121211251,
    "alpha5": 0.8327740257099961, "qu_max": 1.8256233638713115,
    "phi_td_bar": -1.3159692897169024, "theta_bar": math.pi / 2,
    "y_cm": 1.1209362192855554, "yd_cm": 1.2052901285819964, "theta": math.pi / 2,
    "thetad": 0.0,
}  # fmt: skip
RTM_PARAMS = ("alpha2", "alpha3", "alpha4", "alpha5", "qu_max", "phi_td_bar", "theta_bar")


def rtm_model(values: dict[str, float], saturate: bool = False):
    """The closed loop ASLIP (Table 4.1, lift-off on l = l0, l̇ > 0, leg held
    at l^td = l0) + the rigid target model with P's gains (§4.6.3) and no
    LQR (φ^td = φ̄^td) for the decision ``values``: α2 … α5 (α0 = α6 = l0;
    α1 is re-set at every touchdown by (A.4), so its nominal value is the
    orbit's touchdown value, :func:`rtm_alpha1`, or α2 while designing),
    q_u^max, φ̄^td and θ_d = α7 (q_u^min = π/2 − φ̄^td − θ_d, the touchdown's);
    ``saturate``: the controller's F^N saturation (:mod:`hopsim.control.rtm`)."""

    phi, th = values["phi_td_bar"], values["theta_bar"]
    plant = ASLIP(unloaded_liftoff=0.0, extended_liftoff=1.0, l_td=L0, phi_td=phi)
    a1 = values.get("alpha1", values["alpha2"])
    alpha = (L0, a1, *(values[f"alpha{j}"] for j in range(2, 6)), L0)
    ctrl = rtm.RigidTargetModel.for_plant(
        plant, qu_min=0.5 * math.pi - phi - th, qu_max=values["qu_max"], alpha=alpha,
        theta_bar=th, phi_td_bar=phi, saturate=saturate,
    )  # fmt: skip
    return close_loop(plant, ctrl)


def apex_height(s) -> float:
    """The COM's apex height of the flight that starts at the lift-off point."""
    return s.values["y_cm"] + s.values["yd_cm"] ** 2 / (2.0 * G)


def rtm_problem(n_samples: int = 41) -> OrbitProblem:
    """P (4.77)–(4.78) for the rigid target model (module docstring): the
    lift-off speed held at the slip-embedding orbit's, its apex height an
    equality, F^N ≥ 5 N along stance."""

    se = load("slip-embedding")["values"]
    target = se["y_cm"] + se["yd_cm"] ** 2 / (2.0 * G)
    s = RTM_START
    params = [Variable(f"alpha{j}", s[f"alpha{j}"], 0.02, 0.5, 1.1) for j in range(2, 6)]
    params += [
        Variable("qu_max", s["qu_max"], 0.02, 1.6, 2.2),
        Variable("phi_td_bar", s["phi_td_bar"], 0.02, -1.55, -1.0),
        Variable("theta_bar", s["theta_bar"], 0.05, s["theta_bar"] - 0.3, s["theta_bar"] + 0.3),
    ]
    coords = _liftoff_coords(s, LIFTOFF_COORDS[1:])  # ẋ_cm held
    return OrbitProblem(
        build=rtm_model,
        section=lambda loop: rtm.liftoff_section(loop.plant),
        params=params,
        coords=coords,
        held={"xd_cm": se["xd_cm"]},
        cost=lambda stride: stride.mean_square("u2"),
        peak="u1a",
        constraints=(
            Constraint("apex height", "eq", lambda st: apex_height(st) - target),
            at_least("F_N", F_N_MIN),
        ),
        n_samples=n_samples,
    )


PROBLEMS = {"slip-embedding": slip_embedding_problem, "rtm": rtm_problem}
MODELS = {"slip-embedding": slip_embedding_model, "rtm": rtm_model}


SECTIONS = {"slip-embedding": liftoff_section, "rtm": rtm.liftoff_section}


def polish(problem: OrbitProblem, result: OrbitResult, name: str = "slip-embedding") -> dict:
    """The optimised values with the lift-off point solved again as a fixed
    point of the closed-loop return map for the optimised parameters
    (Levenberg–Marquardt, :func:`.fixed_points.find_fixed_point`, to 5e-10,
    with the problem's held coordinates held): the optimiser's periodicity is
    met only to its own tolerance (≈1e-8). The RTM's nominal α1 is then the
    one (A.4) sets at the orbit's touchdown (:func:`rtm_alpha1`)."""

    values = {**problem.held, **result.values}
    loop = MODELS[name](values)
    rmap = ReturnMap(loop, SECTIONS[name](loop.plant))
    fp = find_fixed_point(rmap, {c: values[c] for c in rmap.coords}, hold=tuple(problem.held),
                          tol=5e-10)  # fmt: skip
    if not fp.converged:
        raise ParameterError(f"polishing the optimised orbit: {fp.message}")
    values.update(fp.named())
    if name == "rtm":
        values["alpha1"] = rtm_alpha1(values)
    return values


def _first_flight(values: dict[str, float], name: str, stop_at: str):
    """The closed loop of the orbit ``values`` run from its lift-off point
    (the controller's lift-off update applied) to its first ``stop_at``."""
    loop = MODELS[name](values)
    sec = SECTIONS[name](loop.plant)
    y0, z0 = lift_at_event(loop, sec, np.array([values[c] for c in sec.coords]))
    run = simulate(loop, y0, z0=z0, phase="flight", stop_at=stop_at, dt_sample=0.0, rtol=1e-12,
                   atol=1e-13, check_start=False)  # fmt: skip
    return loop, run.events[-1]


def rtm_alpha1(values: dict[str, float]) -> float:
    """α1 of the RTM orbit ``values`` as (A.4) sets it at its touchdown."""
    loop, td = _first_flight(values, "rtm", "touchdown")
    return float(td.z_after[loop.discrete_names.index("alpha1")])


def rtm_lqr(values: dict[str, float], saturate: bool = False):
    """The event-based LQR (4.73)–(4.74) on the RTM orbit ``values``: dlqr
    (Q = I, R = 1) on the central-difference linearisation of the closed
    loop's return map in the input φ̄^td, in P's coordinates
    (:func:`hopsim.control.rtm.thesis_lqr`). Returns (the design in P's
    coordinates, the same on the lift-off section: the gain the controller
    applies) and the closed loop with it (``saturate``: its F^N saturation,
    inactive on the orbit, whose F^N ≥ 5 N)."""
    loop = rtm_model(values, saturate)
    sec = rtm.liftoff_section(loop.plant)
    rmap = ReturnMap(loop, sec, inputs=("phi_td_bar",))
    design = design_event_lqr(rmap, np.array([values[c] for c in sec.coords]), method="fd")
    in_p, on_section = rtm.thesis_lqr(loop.plant, design)
    return in_p, on_section, close_loop(loop.plant, loop.controller.with_lqr(on_section))


def record(name: str, result: OrbitResult, values: dict[str, float], command: str) -> dict:
    """The JSON record of an optimised orbit with its (polished) ``values``."""

    s = PROBLEMS[name](result.stride.t.size).stride(values)
    return {
        "name": name,
        "source": "Poulakakis (2009) §4.6.1, eq. (4.77)-(4.79)",
        "method": result.method,
        "values": values,
        "cost": s.mean_square("u2") + s.peak_abs("u1a") ** 2,
        "cost_u2": s.mean_square("u2"),
        "peak_abs_u1a": s.peak_abs("u1a"),
        "optimiser_cost": result.cost,
        "peak_u1": float(s.samples["u1"].max()),
        "min_F_N": float(s.samples["F_N"].min()),
        "T": s.T,
        "T_s": s.T_s,
        "n_samples": len(s.t),
        **provenance(result, command),
    }


def apex_state(values: dict[str, float], name: str = "slip-embedding") -> dict[str, float]:
    """The ASLIP's state at the first apex after the lift-off point of the
    orbit ``values`` (the leg placed by the controller's lift-off update):
    the start of the scenarios slip-embedding-nominal and rtm-nominal."""

    loop, apex = _first_flight(values, name, "apex")
    return {n: float(v) for n, v in zip(loop.plant.state_names, apex.y_after, strict=False)}


def scenario_tables(values: dict[str, float], name: str = "slip-embedding") -> str:
    """The TOML entries of the scenario slip-embedding-nominal (or rtm-nominal)
    for the orbit ``values``: the plant's parameters, the start at the apex
    and the controller's targets (the RTM's LQR gain is designed on it by
    :func:`hopsim.control.rtm.thesis_lqr`, separately)."""
    apex = {**apex_state(values, name), "x_cm": 0.0}
    if name == "rtm":
        params = {"l_td": L0, "phi_td": values["phi_td_bar"]}
        qu_min = 0.5 * math.pi - values["phi_td_bar"] - values["theta_bar"]
        ctrl = {"alpha0": L0, **{f"alpha{j}": values[f"alpha{j}"] for j in range(1, 6)},
                "alpha6": L0, "theta_bar": values["theta_bar"], "qu_min": qu_min,
                "qu_max": values["qu_max"], "phi_td_bar": values["phi_td_bar"]}  # fmt: skip
    else:
        params = {"r0": values["r0"]}
        ctrl = {**GAINS, **{k: values[k] for k in ("theta_bar", "k", "dr", "E_bar", "psi_bar",
                                                      "xd_bar")}}  # fmt: skip
    lines = ["[params]", *(f"{k} = {v!r}" for k, v in params.items()), "[initial]"]
    lines += [f"{k} = {v!r}" for k, v in apex.items()]
    lines.append("[controller]")
    lines += [f"{k} = {v!r}" for k, v in ctrl.items()]
    return "\n".join(lines)


def load(name: str) -> dict[str, Any]:
    """The stored record of the nominal orbit ``name``."""
    path = DATA / f"{name}.json"
    if not path.exists():
        known = sorted(p.stem for p in DATA.glob("*.json"))
        raise ParameterError(f"no stored nominal orbit {name!r}; known: {', '.join(known)}")
    return json.loads(path.read_text())


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m hopsim.studies.nominal_orbits")
    ap.add_argument("name", choices=sorted(PROBLEMS))
    ap.add_argument("--method", default="SLSQP", choices=("SLSQP", "trust-constr"))
    ap.add_argument("--max-iter", type=int, default=300)
    ap.add_argument("--tol", type=float, default=1e-10, help="the solver's tolerance (about the "
                    "periodicity the finite-difference gradients allow)")  # fmt: skip
    args = ap.parse_args(argv)
    problem = PROBLEMS[args.name]()
    result = optimise(problem, args.method, max_iter=args.max_iter, tol=args.tol)
    command = f"python -m hopsim.studies.nominal_orbits {args.name} --method {args.method}"
    rec = record(args.name, result, polish(problem, result, args.name), command)
    DATA.mkdir(exist_ok=True)
    (DATA / f"{args.name}.json").write_text(json.dumps(rec, indent=2) + "\n")
    print(json.dumps({k: rec[k] for k in ("values", "cost", "peak_abs_u1a", "peak_u1")}, indent=2))
    print(scenario_tables(rec["values"], args.name))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())


def provenance(result: OrbitResult, command: str) -> dict[str, Any]:
    """How a stored orbit was found: the solver's violation, iterations, time
    and message, the command that reruns it, hopsim's version and the date."""
    return {
        "violation": result.violation,
        "iterations": result.iterations,
        "seconds": result.seconds,
        "message": result.message,
        "command": command,
        "hopsim_version": __version__,
        "date": _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d"),
    }
