"""Nominal orbits by optimisation, Poulakakis (2009) (4.77)–(4.78)
(hopsim.analysis.orbit_optimisation, hopsim.studies.nominal_orbits).

The optimiser on a problem with a known optimum (a minimax on the ES-SLIP's
gaits, solved by SLSQP in well under a second), periodicity of its result on
the return map, the constraint helpers and the epigraph of the max; and the
stored SLIP-embedding orbit: it reloads, reproduces its cost, is a fixed point
of the closed-loop return map to 1e-9 with multipliers inside the unit
circle, and is the orbit the scenario slip-embedding-nominal runs.
"""

from __future__ import annotations

import math
import tomllib
from importlib import resources

import numpy as np
import pytest

from hopsim.analysis import orbit_optimisation as oo
from hopsim.analysis.return_map import ReturnMap
from hopsim.analysis.stability import jacobian
from hopsim.control.slip_embedding import liftoff_section
from hopsim.models.es_slip import ESSLIP
from hopsim.params import ParameterError
from hopsim.studies import nominal_orbits as no

GAIT = {"xd_c": 2.402410503915, "z_c": 1.1270765645174345, "zd_c": 1.2}  # es-slip-gait
KAPPA = 10.0  # m/rad, larger than |d r_min / d ψ̄| along the gaits


def es_slip(values):
    return ESSLIP(K_xd=0.0, psi_bar=values["psi_bar"])  # ψ = ψ̄ at every touchdown


def liftoff(model):
    return model.sections()["liftoff"]


@pytest.fixture(scope="module")
def known():
    """A minimax with a known optimum: on the ES-SLIP's gaits at Ē (ψ = ψ̄),
    minimise max_t |r(t) − ρ − κ (ψ̄ − 0.2)| over stance with ρ midway between
    r0 and the bottom r_min* of the gait at ψ̄ = 0.2. At ψ̄ = 0.2 the two ends
    of the max (r0 at touchdown and lift-off, r_min* at the bottom) are equal;
    away from it one of them grows (κ exceeds the slope of r_min), so the
    optimum is the es-slip-gait's gait, with cost ((r0 − r_min*)/2)²: a
    non-smooth optimum that the epigraph makes smooth."""
    model = es_slip({"psi_bar": 0.2})
    s = oo.run_stride(model, liftoff(model), np.array(list(GAIT.values())), {}, "stance", 41,
                      1e-12, 1e-13, 20.0)  # fmt: skip
    r_min = float(s.samples["r"].min())
    rho = 0.5 * (model.params.r0 + r_min)
    problem = oo.OrbitProblem(
        build=es_slip,
        section=liftoff,
        params=[oo.Variable("psi_bar", 0.21, 0.05, 0.15, 0.25)],
        coords=[oo.Variable(k, v + 0.01, 0.1, v - 0.2, v + 0.2) for k, v in GAIT.items()],
        cost=lambda s: 0.0,
        peak=lambda s: s.samples["r"] - rho - KAPPA * (s.values["psi_bar"] - 0.2),
    )
    return problem, oo.optimise(problem, "SLSQP", log=None), r_min


def test_known_optimum(known):
    _, result, r_min = known
    r0 = ESSLIP().params.r0
    assert result.success
    assert result.values["psi_bar"] == pytest.approx(0.2, abs=1e-8)
    for k, v in GAIT.items():
        assert result.values[k] == pytest.approx(v, abs=1e-7)
    assert result.cost == pytest.approx(((r0 - r_min) / 2) ** 2, rel=1e-8)
    assert result.iterations < 30


def test_result_is_periodic_on_the_return_map(known):
    _, result, _ = known
    assert result.violation < 1e-9
    model = es_slip(result.values)
    x = np.array([result.values[k] for k in GAIT])
    assert np.max(np.abs(ReturnMap(model, "liftoff").residual(x))) < 1e-9


def test_epigraph_and_constraints(known):
    """σ is max |q| at the solution (both signs of the epigraph active where
    the max is reached), and the helpers give what they say."""
    problem, result, _ = known
    w = np.append((np.array([result.values[v.name] for v in problem.variables]) - problem.start)
                  / problem.scale, result.peak)  # fmt: skip
    _, eq, ineq = problem.parts(w)
    assert np.min(ineq) == pytest.approx(0.0, abs=1e-9)
    assert np.max(np.abs(eq)) < 1e-9
    s = result.stride
    assert oo.at_least("r", 1.0).fun(s) == pytest.approx(s.samples["r"] - 1.0)
    assert oo.equal("psi_bar", 0.2).fun(s) == pytest.approx(result.values["psi_bar"] - 0.2)
    assert oo.equal("xd_c", "xd_c").fun(s) == 0.0
    with pytest.raises(ParameterError, match="scale"):
        oo.Variable("k", 1.0, 0.0)
    with pytest.raises(ParameterError, match="outside"):
        oo.Variable("k", 5.0, 1.0, 0.0, 1.0)
    with pytest.raises(ParameterError, match="kind"):
        oo.Constraint("c", "le", lambda s: 0.0)
    with pytest.raises(ParameterError, match="method"):
        oo.optimise(problem, "nelder-mead")


def test_coords_must_cover_the_section():
    with pytest.raises(ParameterError, match="exactly the section"):
        oo.OrbitProblem(es_slip, liftoff, [oo.Variable("psi_bar", 0.2, 0.1)],
                        [oo.Variable("xd_c", 2.4, 0.1)], cost=lambda s: 0.0)  # fmt: skip


@pytest.fixture(scope="module")
def stored():
    rec = no.load("slip-embedding")
    problem = no.slip_embedding_problem(rec["n_samples"])
    return rec, problem, problem.stride(rec["values"])


def test_stored_orbit_reproduces_its_cost(stored):
    """The record reloads; one stride from its values gives its cost, its
    parts and P's Fig. 4.5 numbers (|u1ᵃ| < 6 N, u1 ≈ 900 N)."""
    rec, _, s = stored
    assert s.ok
    assert s.mean_square("u2") + s.peak_abs("u1a") ** 2 == pytest.approx(rec["cost"], rel=1e-8)
    assert s.peak_abs("u1a") == pytest.approx(rec["peak_abs_u1a"], rel=1e-6, abs=1e-9)
    assert float(s.samples["u1"].max()) == pytest.approx(rec["peak_u1"], rel=1e-9)
    # F^N >= 0 is active at lift-off (Δr = 0: no leg force at r = r0), met
    # to the optimiser's tolerance
    assert min(s.samples["F_N"]) >= -1e-6
    assert rec["values"]["xd_cm"] == pytest.approx(no.SPEED, abs=1e-9)
    assert rec["values"]["E_bar"] == pytest.approx(no.ENERGY, abs=1e-9)


def test_stored_orbit_is_a_stable_fixed_point(stored):
    """Fixed point of the closed-loop return map on P's lift-off section to
    1e-9, on Z (θ = θ̄, θ̇ = 0), all five multipliers inside the unit circle."""
    rec, _, _ = stored
    v = rec["values"]
    loop = no.slip_embedding_model(v)
    rmap = ReturnMap(loop, liftoff_section(loop.plant))
    x = np.array([v[c] for c in rmap.coords])
    assert np.max(np.abs(rmap.residual(x))) < 1e-9
    assert v["theta"] == pytest.approx(v["theta_bar"], abs=1e-9)
    assert abs(v["thetad"]) < 1e-9
    lam = np.abs(np.linalg.eigvals(jacobian(rmap, x)))
    assert np.max(lam) < 1.0


def test_scenario_runs_the_stored_orbit(stored):
    """slip-embedding-nominal's parameters, controller and start are the
    stored orbit's (its start is the lift-off point's apex on Z)."""
    rec, _, _ = stored
    v = rec["values"]
    text = (resources.files("hopsim.scenarios") / "slip-embedding-nominal.toml").read_text()
    sc = tomllib.loads(text)
    assert sc["params"]["r0"] == v["r0"]
    for name in ("theta_bar", "k", "dr", "E_bar", "psi_bar", "xd_bar"):
        assert sc["controller"][name] == v[name], name
    assert (
        sc["controller"]["K_E"] == no.GAINS["K_E"] and sc["controller"]["K_xd"] == no.GAINS["K_xd"]
    )
    apex = no.apex_state(v)
    for name, value in sc["initial"].items():
        if name != "x_cm":  # the run starts at x_cm = 0
            assert value == pytest.approx(apex[name], abs=1e-12), name
    assert math.isfinite(rec["seconds"])


def test_simulate_without_start_checks():
    """A lift-off point a hair below the ground (a shooting perturbation) is
    refused by simulate's start checks and runs with ``check_start=False``,
    touching down after it rises (the return map never checks its points)."""
    from hopsim import simulate

    model = es_slip({"psi_bar": 0.2})
    sec = liftoff(model)
    x = np.array(list(GAIT.values())) - np.array([0.0, 1e-7, 0.0])
    y0 = sec.lift(model.state_names, x)
    with pytest.raises(ParameterError, match="below the ground"):
        simulate(model, y0, phase="flight", stop_at="liftoff")
    run = simulate(model, y0, phase="flight", stop_at="liftoff", check_start=False)
    assert [e.guard for e in run.events if e.guard != "apex"][:1] == ["touchdown"]


@pytest.fixture(scope="module")
def rtm_stored():
    rec = no.load("rtm")
    problem = no.rtm_problem(rec["n_samples"])
    return rec, problem, problem.stride(rec["values"])


def test_rtm_orbit_reproduces_its_cost_and_fig_4_5(rtm_stored):
    """The RTM's orbit by (4.77): one stride from the record gives its cost
    and P's Fig. 4.5 numbers (|u1ᵃ| < 6 N, u1 ≈ 900 N), with the lift-off
    speed and apex height of the slip-embedding orbit (the same flight)."""
    rec, _, s = rtm_stored
    assert s.ok
    assert s.mean_square("u2") + s.peak_abs("u1a") ** 2 == pytest.approx(rec["cost"], rel=1e-8)
    assert s.peak_abs("u1a") < 6.0
    assert float(s.samples["u1"].max()) == pytest.approx(900.0, rel=0.1)
    assert min(s.samples["F_N"]) >= no.F_N_MIN - 1e-6
    se = no.load("slip-embedding")["values"]
    assert no.apex_height(s) == pytest.approx(no.apex_height(no.slip_embedding_problem(3)
                                                            .stride(se)), abs=1e-9)  # fmt: skip
    assert rec["values"]["xd_cm"] == se["xd_cm"]


def test_rtm_orbit_is_periodic_and_its_alpha1_is_a4s(rtm_stored):
    """A fixed point of the closed loop's map to 1e-9; the stored α1 is the
    one (A.4) sets at its touchdown, so the first stride of the scenario is
    the orbit's from its first touchdown on."""
    from hopsim.control.rtm import liftoff_section as rtm_liftoff

    rec, _, _ = rtm_stored
    v = rec["values"]
    loop = no.rtm_model(v)
    rmap = ReturnMap(loop, rtm_liftoff(loop.plant))
    assert np.max(np.abs(rmap.residual(np.array([v[c] for c in rmap.coords])))) < 1e-9
    assert no.rtm_alpha1(v) == pytest.approx(v["alpha1"], abs=1e-12)


def test_rtm_scenario_runs_the_stored_orbit_and_its_lqr(rtm_stored):
    """rtm-nominal's plant, Bézier, start and LQR gain are the stored orbit's
    and the design :func:`no.rtm_lqr` gives on it (no drift between the
    two); the gain read back in P's coordinates is the design's, all
    closed-loop multipliers inside the unit circle."""
    from hopsim.control.rtm import GAINS, X_BAR
    from hopsim.scenarios import load

    rec, _, _ = rtm_stored
    v = rec["values"]
    in_p, on_section, loop = no.rtm_lqr(v)
    assert in_p.max_abs < 1.0
    sc = load("rtm-nominal")
    table = sc.controller
    np.testing.assert_allclose([table[n] for n in GAINS], on_section.K[0], atol=1e-6)
    np.testing.assert_allclose([table[n] for n in X_BAR], on_section.x_bar, atol=1e-12)
    for j in range(1, 6):
        assert table[f"alpha{j}"] == v[f"alpha{j}"]
    for n in ("qu_max", "phi_td_bar", "theta_bar"):
        assert table[n] == v[n], n
    assert sc.params["phi_td"] == v["phi_td_bar"]
    apex = no.apex_state(v, "rtm")
    for name, value in sc.initial.items():
        if name != "x_cm":
            assert value == pytest.approx(apex[name], abs=1e-12), name
    np.testing.assert_allclose(loop.controller.thesis_gain(loop.plant), in_p.K[0], atol=1e-9)
