"""The worked example of docs/USER_MODELS.md (examples/rimless_wheel): a model
defined outside hopsim from its Lagrangian, contact points and guards, run
through simulate, ReturnMap, close_loop and the report, each against its
closed form (McGeer 1990; examples/rimless_wheel/walk.py)."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from hopsim.models import MODELS, register
from hopsim.params import ParameterError

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


@pytest.fixture(scope="module")
def example():
    """The example's modules, its model registered only while these tests run."""
    sys.path.insert(0, str(EXAMPLES))
    try:
        from rimless_wheel import equations, model, spec, walk

        MODELS[model.RimlessWheel.name] = model.RimlessWheel
        yield spec, equations, model, walk
    finally:
        MODELS.pop("rimless-wheel", None)
        sys.path.remove(str(EXAMPLES))


@pytest.fixture(scope="module")
def numbers(example, tmp_path_factory):
    *_, walk = example
    out = tmp_path_factory.mktemp("rimless") / "report"
    return walk.main(out, figures=False), out


def test_generated_equations_are_up_to_date(example):
    from hopsim.mechanics.generate import write

    spec, equations, *_ = example
    assert write(spec.spec(), Path(equations.__file__), check=True), (
        "examples/rimless_wheel/equations.py is out of date: run "
        "python examples/rimless_wheel/spec.py"
    )


def test_ground_force_is_the_multiplier(example):
    """λ of the generated stance system is the force on the foot:
    m a_hub = λ + m g (sin γ, −cos γ), for an arbitrary state and torque."""
    _, eqs, model, _ = example
    wheel = model.RimlessWheel()
    p, pr = wheel.pack(), wheel.params
    y = wheel.state(**wheel.strike_state(-1.3))
    y[2] -= 0.2  # θ inside the step; the hub on its circle about the foot
    y[:2] = np.array([-pr.L * math.sin(y[2]), pr.L * math.cos(y[2])])
    y[3:5] = -pr.L * y[5] * np.array([math.cos(y[2]), math.sin(y[2])])
    qdd, force = eqs.stance_constrained(y[:3], y[3:], p, (0.7,))
    gravity = pr.m * pr.g * np.array([math.sin(pr.gamma), -math.cos(pr.gamma)])
    np.testing.assert_allclose(pr.m * qdd[:2], force + gravity, atol=1e-12)
    # the torque about the foot turns the wheel: I θ̈ = u + moment of gravity
    inertia = pr.J + pr.m * pr.L**2
    moment = pr.m * pr.g * pr.L * math.sin(y[2] - pr.gamma)  # hub at L (−sin θ, cos θ)
    assert inertia * qdd[2] == pytest.approx(0.7 + moment, abs=1e-12)


def test_generated_impact_is_the_symbolic_one(example):
    """The generated strike map against hopsim.mechanics.impact.impact_map on
    the spec's own M and next-foot Jacobian (sympy, numpy's solver)."""
    import sympy as sp

    from hopsim.mechanics.impact import contact_jacobian, impact_map

    spec, eqs, model, _ = example
    s = spec.spec()
    M = sp.hessian(s.T, s.qd)
    reference = impact_map(M, contact_jacobian(s.points["next_foot"], s.q), s.q, s.params)
    wheel = model.RimlessWheel(J=0.3, alpha=0.3)
    y = wheel.state(**wheel.strike_state(-1.2))
    y[2] = -0.3  # the next foot is down
    qd, impulse = eqs.strike_impact(y[:3], y[3:], wheel.pack())
    qd_ref, impulse_ref = reference(y[:3], y[3:], wheel.pack())
    np.testing.assert_allclose(qd, qd_ref, atol=1e-13)
    np.testing.assert_allclose(impulse, impulse_ref, atol=1e-13)


def test_simulate_conserves_energy_and_the_strike_is_the_closed_form(example, numbers):
    nums, _ = numbers
    assert nums["energy_drift"] < 1e-8  # J, of about 10 J in a stance phase
    assert nums["strike_ratio"] == pytest.approx(nums["e"], abs=1e-12)


def test_return_map_gait_is_the_closed_form(numbers):
    nums, _ = numbers
    assert nums["thetad_fixed_point"] == pytest.approx(nums["thetad_closed_form"], abs=1e-9)
    assert nums["multiplier"] == pytest.approx(nums["e2"], abs=1e-6)


def test_closed_loop_gaits(numbers):
    """A constant ankle torque on flat ground: the closed form; speed
    feedback on top of it: a faster decay of the error than the push alone."""
    nums, _ = numbers
    assert nums["pushed_fixed_point"] == pytest.approx(nums["pushed_closed_form"], abs=1e-9)
    assert nums["pushed_multiplier"] == pytest.approx(
        nums["pushed_multiplier_closed_form"], abs=1e-6
    )
    assert 0.0 < nums["fed_multiplier"] < nums["pushed_multiplier"] - 0.05


def test_report_reproduces_the_closed_forms(numbers):
    nums, out = numbers
    assert nums["report_verdicts"] == {"reproduces": 2, "differs, explained": 0, "differs": 0}
    assert {"summary.json", "report.html", "trajectory.parquet"} <= {p.name for p in out.iterdir()}


def test_register_refuses_a_taken_name(example):
    _, _, model, _ = example

    class Other(model.RimlessWheel):
        name = "aslip"

    with pytest.raises(ParameterError, match=r"taken by hopsim\.models\.aslip\.ASLIP"):
        register(Other)
    assert register(model.RimlessWheel) is model.RimlessWheel  # itself again: fine
