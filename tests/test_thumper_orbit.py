"""The nominal-orbit problem of Thumper under the compliant HZD controller
(P (6.77)–(6.78), hopsim.studies.thumper_orbit) and the pieces of the
shooting framework it needs: a stride sampled whole (phase=None), the
controller's discrete states among the samples, a controller's own
subphase guards kept on by return maps and strides, terminal checks
replaced by constraints (``disable``)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from hopsim.analysis.return_map import observing_guards
from hopsim.models.thumper import dynamics as dyn
from hopsim.studies import thumper_orbit as orbit


@pytest.fixture(scope="module")
def problem():
    return orbit.problem(n_samples=61)


@pytest.fixture(scope="module")
def start(problem):
    s = problem.stride(problem.values(np.zeros(len(problem.variables))))
    assert s.ok, s.reason
    return s


def test_subphase_guards_stay_on_in_maps(problem):
    loop = orbit.model(orbit.START)
    sec = loop.sections()["touchdown"]
    off = observing_guards(loop, sec)
    assert "max_compression" not in off and "injection_end" not in off


def test_a_whole_stride_is_sampled_on_fractions_of_its_period(start):
    """phase=None: n_samples instants from the section point (t = 0) to its
    return (t = T), both phases, and the κ of every subphase (6.19)."""
    assert len(start.t) == 61
    assert start.t[0] == 0.0 and start.t[-1] == pytest.approx(start.T, abs=1e-12)
    np.testing.assert_allclose(np.diff(start.t[:-1]), start.T / 60, rtol=1e-9)
    modes = set(start.samples["mode"].tolist())
    assert modes == {float(dyn.FLIGHT), float(dyn.STANCE)}
    assert set(start.samples["kappa"].tolist()) == {0.0, 1.0, 2.0, 3.0}


def test_problem_parts_are_finite_and_sized(problem, start):
    J, eq, ineq = problem.parts(np.zeros(len(problem.variables)))
    assert math.isfinite(J) and np.all(np.isfinite(eq)) and np.all(np.isfinite(ineq))
    assert len(eq) == len(orbit.SECTION) + 2  # periodicity (6.78) and the two ties
    # a fixed number of constraints wherever the stride's phases fall (SLSQP needs it)
    w = np.zeros(len(problem.variables))
    w[[v.name for v in problem.variables].index("set_range")] = 0.5
    assert [len(a) for a in problem.parts(w)[1:]] == [len(eq), len(ineq)]
    # (6.77): the integral of u² normalised by the flight distance
    s = start.samples
    flight = s["x_cm"][-1] - s["x_cm_f"][-1]
    assert 0.0 < flight < s["x_cm"][-1] - s["x_cm"][0]
    manual = np.trapezoid(s["u_LA"] ** 2 + s["u_LS"] ** 2, start.t) / flight
    assert pytest.approx(orbit.COST_SCALE * manual, rel=1e-12) == J


def test_stop_torque_is_the_flight_multiplier(start):
    """The hard stop's torque (5.16) at the flight samples, 0 in stance."""
    lam = orbit.stop_torque(start)
    stance = start.samples["mode"] == dyn.STANCE
    assert np.all(lam[stance] == 0.0) and np.any(lam[~stance] != 0.0)


def _constraint(problem, name):
    return next(c for c in problem.constraints if c.name == name)


def test_lift_off_must_come_in_sd(problem, start):
    """P's phase order sc → si → sd → f (6.19): the gait constraint's last
    entry is 10 (max θ in stance − β_s,set), ≥ 0 on the start stride (all four
    subphases) and < 0 when β_s,set lies beyond the stance (set_range 0.6:
    the leg lifts off during the injection si, which never ends)."""
    gait = _constraint(problem, "gait")
    assert set(start.samples["kappa"].tolist()) == {0.0, 1.0, 2.0, 3.0}
    assert gait.fun(start)[-1] > 0.0
    late = problem.stride({**orbit.START, "set_range": 0.6})
    assert late.ok, late.reason
    assert 2.0 not in set(late.samples["kappa"].tolist())
    stance = late.samples["mode"] == dyn.STANCE
    short = late.samples["beta_set"][stance][-1] - max(
        orbit.theta(late, i) for i in np.flatnonzero(stance)
    )
    assert short > 0.0
    assert gait.fun(late)[-1] == pytest.approx(-10.0 * short, rel=1e-12)


def test_pitch_constraint_is_sample_by_sample(problem, start):
    """|q_Tor − mean| ≤ PITCH_RANGE/2 at every sample (a smooth bound that
    implies peak to peak ≤ PITCH_RANGE), scaled by 10."""
    pitch = _constraint(problem, "pitch range")
    g = pitch.fun(start)
    q = start.samples["q_Tor"]
    assert len(g) == len(start.t)
    np.testing.assert_allclose(g, 10.0 * (0.5 * orbit.PITCH_RANGE - np.abs(q - q.mean())))


def test_stored_orbit_is_periodic_and_valid():
    """The stored orbit (method lsq): one stride from its touchdown point
    returns to it (6.78) to 1e-7, lifts off in sd after β_s,set (6.19), has
    F^N ≥ 0 through stance and the motor torques within 32.781 / 62.130 N m
    (P §6.6), meets the ties, and its return map has rank 3: four of the
    seven stored multipliers vanish (the deadbeat inner loop, P_NOTES H7)."""
    rec = json.loads((orbit.DATA / f"{orbit.NAME}.json").read_text())
    pb = orbit.problem(n_samples=41)
    st = pb.stride(rec["values"])
    assert st.ok, st.reason
    assert np.max(np.abs(st.x_next - st.x)) <= 1e-7
    assert pytest.approx(rec["T"], rel=1e-6) == st.T
    s = st.samples
    stance = s["mode"] == dyn.STANCE
    assert 2.0 in set(s["kappa"].tolist())  # sd reached
    assert orbit.lifts_off_in_sd(st)[0] > 0.0
    assert np.min(s["F_N"][stance]) > 0.0
    assert np.max(np.abs(s["u_LA"])) <= 32.781 and np.max(np.abs(s["u_LS"])) <= 62.130
    ties = _constraint(pb, "ties").fun(st)
    np.testing.assert_allclose(ties, 0.0, atol=1e-12)
    lam = np.hypot(*np.array(rec["multipliers"]).T)
    assert np.sum(lam < 1e-3) == 4 and np.max(lam) < 1.0


def test_stored_orbit_attracts_nearby_strides():
    """All stored multipliers lie inside the unit circle (max |λ| ≈ 0.86), so
    strides from the stored point stay on it: 20 strides of the closed loop,
    each from the last one's return, all within 1e-6 of the point (integration at
    rtol 1e-10; the same 20 strides from an orbit with |λ| = 1.5 would grow
    a 1e-9 error to 3e-6)."""
    rec = json.loads((orbit.DATA / f"{orbit.NAME}.json").read_text())
    # drift is inf if a stride fails
    assert orbit.drift(orbit.problem(n_samples=5), rec["values"], 20) <= 1e-6


def test_continuation_stages_and_staged_constraints(problem, start):
    """A stage is SPEED:FRICTION:FLOOR[:PITCH] ('-': not imposed); the staged
    constraints are those of the problem at P's values and shift with them."""
    assert orbit.stage("1.23:0.7:-") == (1.23, 0.7, None, None)
    assert orbit.stage("1.1:-:-0.5:0.4") == (1.1, None, -0.5, 0.4)
    with pytest.raises(Exception, match="SPEED:FRICTION:FLOOR"):
        orbit.stage("1.2:0.7")
    for name, staged in (
        ("friction cone", orbit.friction_cone()),
        ("stop pushes", orbit.stop_pushes()),
        ("gait", orbit.gait()),
        ("pitch range", orbit.pitch_range()),
    ):
        np.testing.assert_array_equal(staged.fun(start), _constraint(problem, name).fun(start))
    np.testing.assert_allclose(orbit.stop_pushes(-1.0).fun(start), orbit.stop_torque(start) + 1.0)
    assert orbit.gait(1.0).fun(start)[1] == pytest.approx(orbit.gait().fun(start)[1] + 0.25)


def test_continuation_orbit_is_fast_and_inside_the_cone():
    """The continuation's orbit (data/thumper-continuation.json, the module
    docstring): one stride returns to its point to 1e-8 (1.2e-9 where it was
    made), at a mean speed ≥ 1.25 m/s (P: > 1.2), |F^T| ≤ 0.7 F^N inside
    stance, F^N > 0, both torques within 80 % of their limits (the headroom
    0.2, met to the hinge margin), lift-off in sd, both ties met to 1e-7
    (1e-6 in the constraints, which scale by 10): θ̄_mLS^min at the maximum compression (its
    seed3 is 0.17 rad off) and ℓ^max at 0.9 of the flight distance; the stop
    still pulls in flight, and with β fixed a complex pair of multipliers
    lies outside the unit circle while four vanish (the outer loop's:
    scenario thumper-fast-orbit)."""
    rec = json.loads((orbit.DATA / "thumper-continuation.json").read_text())
    assert rec["name"] == "thumper-continuation"
    pb = orbit.problem()
    st = pb.stride(rec["values"])
    assert st.ok, st.reason
    assert np.max(np.abs(st.x_next - st.x)) <= 1e-8
    m = orbit.margins(st)
    assert m["speed - 1.25 m/s"] >= 0.0 and m["friction cone"] >= 0.0
    assert m["F_N >= 0"] >= 0.0 and m["lift-off in sd"] > 0.0
    assert m["u_LA limit"] >= 0.2 and m["u_LS limit"] >= 0.2
    assert m["stop pushes"] < 0.0
    for tie in (orbit.compression_tie(), orbit.flight_tie()):
        assert abs(tie.fun(st)[0]) <= 1e-6, tie.name
    assert rec["values"]["l_max"] == pytest.approx(0.9 * orbit.flight_distance(st), rel=1e-6)
    seed = json.loads((orbit.DATA / "thumper-seed3.json").read_text())
    assert orbit.compression_tie().fun(pb.stride(seed["values"]))[0] < -1.0
    lam = np.hypot(*np.array(rec["multipliers"]).T)
    assert np.max(lam) == pytest.approx(1.103, abs=1e-3)
    assert np.sum(np.abs(lam - np.max(lam)) < 1e-9) == 2  # the complex pair
    assert np.sum(lam < 1e-3) == 4


def test_torque_limits_keep_the_headroom(start):
    """torque_limits(h): 1 − |u|/((1 − h) u_max) per motor; h = 0 is the
    problem's own constraint."""
    for h in (0.0, 0.2):
        la, ls = orbit.torque_limits(h)
        u = start.samples
        np.testing.assert_allclose(la.fun(start), 1.0 - np.abs(u["u_LA"]) / ((1 - h) * 32.781))
        np.testing.assert_allclose(ls.fun(start), 1.0 - np.abs(u["u_LS"]) / ((1 - h) * 62.130))
    with pytest.raises(Exception, match=r"headroom is a fraction in \[0, 1\)"):
        orbit.torque_limits(1.0)
