"""Thumper under the compliant HZD controller on its stored orbit after the
perturbation (6.81) (hopsim.studies.thumper_recovery, kind thumper-hzd): the
perturbed start is built on the orbit's own pre-impact state, the outer loop
rejects what β fixed does not, and misuse of the kind's table is refused."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hopsim.hybrid.outcomes import Status
from hopsim.models.generated import thumper_eqs as eqs
from hopsim.models.thumper import Thumper
from hopsim.models.thumper import dynamics as dyn
from hopsim.params import ParameterError
from hopsim.runs.thumper_hzd import check
from hopsim.studies import thumper_recovery as rec

HALF = {k: 0.5 * v for k, v in rec.PERTURBATION.items()}


@pytest.fixture(scope="module")
def nom():
    return rec.nominal()


def test_without_a_perturbation_the_start_is_the_orbit(nom):
    """The orbit's state just before touchdown, through the touchdown impact,
    is the stored touchdown point (to the orbit's periodicity, 5e-10)."""
    x = rec.perturbed_point(nom, dict.fromkeys(rec.PERTURBATION, 0.0))
    np.testing.assert_allclose(x, nom.x_bar, rtol=0.0, atol=1e-8)


def test_the_perturbed_pre_impact_state_touches_down_on_its_stop(nom):
    """(6.81) on x_f⁻: the toe on the ground, the spring on its stop
    (q_mLS = μ q_LS, q̇_mLS = μ q̇_LS), the COM rates +0.1 m/s."""
    plant = Thumper()
    names, p = plant.state_names, plant.pack()
    y0 = nom.x_minus
    y = y0.copy()
    for n, d in rec.PERTURBATION.items():
        y[names.index(n)] += d
    x = rec.perturbed_point(nom)
    assert x[0] == pytest.approx(y[names.index("q_LA")], abs=1e-15)  # the impact keeps q
    assert eqs.toe_position(y0[:6], p)[1] == pytest.approx(0.0, abs=1e-9)
    d_theta = np.radians(2.0)
    assert x[1] - y0[names.index("q_LS")] == pytest.approx(d_theta, abs=1e-15)


def test_the_outer_loop_rejects_half_of_6_81_and_beta_fixed_does_not(nom):
    """From half of (6.81): with the outer loop both touchdown errors are
    within 1 % after a finite number of strides, F^N > 0 throughout; with
    β fixed the third touchdown's impulse would pull on the ground."""
    outer = rec.recover(nom, True, 30, delta=HALF)
    assert outer.traj.outcome.ok, outer.traj.outcome.reason
    m = outer.metrics
    assert math.isfinite(m["strides"]) and m["strides"] <= 30
    assert m["min_F_N"] > 0.0 and abs(m["pitch_error_last_deg"]) < 0.01 * 1.0
    fixed = rec.recover(nom, False, 30, delta=HALF)
    assert fixed.traj.outcome.status == Status.CONTACT_LOST
    assert "Remark 5.5" in fixed.traj.outcome.reason


def test_beta_and_the_correction_at_the_touchdowns_fig_6_13(nom):
    """On the orbit itself the touchdown's correction α_corr,0 (the motor's
    error there, (6.61)) vanishes to the orbit's periodicity and β_LQR stays
    at β̄; from a perturbation the outer loop moves β_LQR from stride to
    stride and the correction is visible (the metrics are the spreads over
    the touchdowns' updates); with β fixed, β_LQR never moves."""
    orbit = rec.recover(nom, True, 2, delta=dict.fromkeys(rec.PERTURBATION, 0.0))
    assert orbit.metrics["max_abs_correction"] < 1e-7
    assert orbit.metrics["beta_Tor_spread_deg"] < 1e-6
    quarter = {k: 0.25 * v for k, v in rec.PERTURBATION.items()}
    outer = rec.recover(nom, True, 3, delta=quarter).metrics
    assert outer["beta_Tor_spread_deg"] > 0.1 and outer["beta_mLS_spread"] > 1e-3
    assert outer["max_abs_correction"] > 1e-3
    fixed = rec.recover(nom, False, 3, delta=quarter).metrics
    assert fixed["beta_Tor_spread_deg"] == 0.0 and fixed["beta_mLS_spread"] == 0.0


@pytest.fixture(scope="module")
def fast():
    return rec.nominal("thumper-continuation")


def test_unloaded_liftoffs_start_flights_on_the_stop(fast):
    """P §6.7's lift-off at F^N = 0 with the spring compressed: on the fast
    orbit, 0.66 of (6.81) with saturated motors (R = I) unloads the leg in
    two stances. At each, F^N is zero (to the event's location) with θ_B <
    0 just before, and the flight starts on the stop (θ_B = 0 = θ̇_B) in the
    controller's flight phase with its outputs and their rates zero; the
    run goes on to later strides."""
    from hopsim.control.compliant_hzd import outputs as out

    run = rec.recover(fast, True, 12, delta={k: 0.66 * v for k, v in rec.PERTURBATION.items()},
                      saturate=True)  # fmt: skip
    tr, loop = run.traj, fast.loop(True, True)
    p = Thumper().pack()
    unloaded = [e for e in tr.events if e.guard == "unloaded"]
    assert len(unloaded) == 2
    obs, stance = tr.observables, tr.mode == dyn.STANCE
    for e in unloaded:
        assert dyn.spring_deflection(e.y_before[:6], p) < -1e-5
        assert abs(dyn.spring_deflection(e.y_after[:6], p)) < 1e-14  # μ1 q_LS − μ2 (μ q_LS)
        assert abs(dyn.spring_deflection(e.y_after[6:12], p)) < 1e-12
        last = np.flatnonzero(stance & (tr.t <= e.t))[-1]
        assert tr.t[last] == e.t and abs(obs["F_N"][last]) < rec.F_N_ROUNDING
        z = np.concatenate([loop.pack(), e.z_after])
        o, r, _, _ = out.outputs(dyn.FLIGHT, e.y_after[:6], e.y_after[6:12], z, loop.layout)
        assert np.max(np.abs(o)) <= 1e-8 and np.max(np.abs(r)) <= 1e-8
    assert any(e.guard == "touchdown" and e.t > unloaded[-1].t for e in tr.events)
    assert run.metrics["unloaded_liftoffs"] == 2.0
    assert run.metrics["min_F_N"] >= -rec.F_N_ROUNDING


def test_saturated_motors_reject_half_of_6_81_on_the_fast_orbit_within_the_limits(fast):
    """On the fast orbit, half of (6.81) with the outer loop needs 81 N m of
    u_LA (limit 32.781); with the motors saturated the same run converges
    too (within 1 % after a finite number of strides) with u_LA held at its
    limit on some samples and never beyond, and F^N > 0 throughout."""
    limits = Thumper().params
    plain = rec.recover(fast, True, 30, delta=HALF).metrics
    assert plain["max_abs_u_LA"] > 2.0 * limits.u_LA_max and plain["at_limit_fraction"] > 0.0
    run = rec.recover(fast, True, 30, delta=HALF, saturate=True)
    assert run.traj.outcome.ok, run.traj.outcome.reason
    m = run.metrics
    assert math.isfinite(m["strides"]) and m["strides"] <= 30 and m["min_F_N"] > 0.0
    assert m["max_abs_u_LA"] == limits.u_LA_max and m["max_abs_u_LS"] <= limits.u_LS_max
    assert 0.0 < m["at_limit_fraction"] < 0.05


def test_the_whole_of_6_81_is_rejected_with_the_outer_loop_on_the_energy(fast):
    """thumper-fast-recovery: on the fast orbit, the outer loop designed with
    R = diag(1e5, 20, 1e5) (β_s,Tor and β_f all but fixed) and the motors
    saturated: from the whole of (6.81) both errors are within 1 % after a
    finite number of strides, with F^N > 0 and both torques within their
    limits; with R = I the whole is not rejected."""
    limits = Thumper().params
    energy = rec.nominal("thumper-continuation", R=(1e5, 20.0, 1e5))
    m = rec.recover(energy, True, 30, saturate=True).metrics
    assert m["completed"] == 1.0 and math.isfinite(m["strides"]) and m["strides"] <= 20
    assert m["min_F_N"] > 0.0
    assert m["max_abs_u_LA"] <= limits.u_LA_max and m["max_abs_u_LS"] <= limits.u_LS_max
    assert max(energy.outer.multipliers) < 1.0 and sum(energy.outer.multipliers < rec.ZERO) >= 1
    plain = rec.recover(fast, True, 30, saturate=True)
    assert not rec.rejected(plain, within_limits=True)


def test_weight_sweep_reports_each_design_best_first(monkeypatch, capsys):
    """weight_sweep on a two-weight grid (8 designs; the bisection replaced
    by a stand-in that rejects more the larger the weight on β_s,mLS):
    every R once, sorted by the fraction rejected, and the command's table."""
    monkeypatch.setattr(
        rec, "largest_rejected",
        lambda nom, outer, strides, within_limits, saturate: (
            0.1 * float(np.diag(nom.outer.design.R)[1]), None),
    )  # fmt: skip
    rows = rec.weight_sweep("thumper-continuation", weights=((1.0, 2.0),) * 3)
    assert len(rows) == 8 and len({r["R"] for r in rows}) == 8
    assert [r["scale"] for r in rows] == sorted((r["scale"] for r in rows), reverse=True)
    assert rows[0]["R"][1] == 2.0 and rows[0]["scale"] == pytest.approx(0.2)
    assert all(r["outer_max"] < 1.0 for r in rows)
    asked = []
    monkeypatch.setattr(rec, "weight_sweep", lambda name, w, saturate: asked.append(w) or rows)
    rec.main(["thumper-continuation", "--r1", "1e5", "--r2", "5", "20"])
    assert asked == [((1e5,), (5.0, 20.0), rec.WEIGHTS)]
    assert "fraction of (6.81)" in capsys.readouterr().out


@pytest.mark.parametrize("R", [(1.0, 1.0), (1.0, -1.0, 1.0), (1.0, math.inf, 1.0)])
def test_outer_loop_weights_must_be_three_positive_numbers(R):
    with pytest.raises(ParameterError, match="three positive weights"):
        rec.nominal("thumper-continuation", R=R)


def test_a_run_pulling_on_the_ground_is_not_rejected():
    """A stance that starts with the leg pulling (F^N < 0 on its first sample)
    crosses no guard: rejected() reads the samples."""
    run = rec.Recovery(None, {}, {"completed": 1.0, "strides": 3.0, "min_F_N": -5.0})
    assert not rec.rejected(run)
    assert rec.rejected(rec.Recovery(None, {}, {**run.metrics, "min_F_N": 0.0}))


def test_stance_position_runs_from_0_to_1_in_each_stance():
    """Each stance sample's place in its own stance (the friction cone's
    core, ``max_friction_ratio_core``, leaves out the first and last 5 %)."""
    t = np.array([0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0])
    stance = np.array([1, 1, 1, 0, 0, 1, 1, 1, 1], dtype=bool)
    pos = rec.stance_position(t, stance)
    np.testing.assert_array_equal(pos[stance], [0.0, 0.5, 1.0, 0.0, 1 / 3, 2 / 3, 1.0])
    assert np.isnan(pos[~stance]).all()
    single = rec.stance_position(t[:3], np.array([0, 1, 0], dtype=bool))
    assert np.isnan(single).all()  # a stance of one sample has no inside


def test_the_orbit_meets_the_cone_outside_the_ends_of_stance(nom):
    """P_NOTES H9 (Fig. 6.15: within 0.7 except at the very start and end of
    stance): the stored orbit leaves the cone just after touchdown (inside
    stance: above 0.7), not outside the first and last 5 % of each stance."""
    m = rec.recover(nom, False, 3, delta=dict.fromkeys(rec.PERTURBATION, 0.0)).metrics
    assert m["max_friction_ratio"] > 0.7 > m["max_friction_ratio_core"] > 0.3


def test_multipliers_rank_three_with_and_without_the_outer_loop(nom):
    """P_NOTES H7 on the stored orbit: rank 3 with β fixed (four zeros on our
    seven coordinates) and with the outer loop, which lowers the largest |λ|."""
    m = rec.multiplier_metrics(nom)
    assert m["fixed_rank"] == 3 and m["outer_rank"] == 3
    assert m["outer_max"] < m["fixed_max"] < 1.0


@pytest.mark.parametrize(
    "options, message",
    [
        ({}, "no [[thumper-hzd.run]]"),
        ({"run": [{"label": "a", "outer_loop": True, "scale": -1.0, "strides": 3}]}, "scale >= 0"),
        ({"run": [{"label": "a", "outer_loop": True, "scale": 1.0}]}, "a run has"),
        ({"run": [], "bogus": 1}, "unknown ['bogus']"),
        ({"run": [{"label": "a", "outer_loop": True, "scale": 1.0, "strides": 3}],
          "orbit": "thumper-fast"}, "orbit must be one of"),
        ({"run": [{"label": "a", "outer_loop": True, "scale": 1.0, "strides": 3}],
          "largest": [{"outer_loop": True}]}, "a [[thumper-hzd.largest]] has"),
        ({"run": [{"label": "a", "outer_loop": True, "scale": 1.0, "strides": 3,
                   "saturated": True}]}, "optionally saturate"),
        ({"run": [{"label": "a", "outer_loop": True, "scale": 1.0, "strides": 3}],
          "R": [1.0, 0.0, 1.0]}, "R is three positive weights"),
        ({"run": [{"label": "a", "outer_loop": True, "scale": 1.0, "strides": 3}],
          "R": [1.0, 1.0]}, "R is three positive weights"),
    ],
)  # fmt: skip
def test_kind_refuses_a_malformed_table(options, message):
    with pytest.raises(ParameterError, match=message.replace("[", r"\[").replace("]", r"\]")):
        check(options, "thumper-x", Thumper)


def test_kind_takes_saturate_on_runs_and_searches():
    run = {"label": "a", "outer_loop": True, "scale": 1.0, "strides": 3, "saturate": True}
    big = {"label": "b", "outer_loop": True, "strides": 3, "saturate": True}
    check({"run": [run], "largest": [big]}, "thumper-x", Thumper)


def test_an_orbit_not_stored_is_refused():
    with pytest.raises(ParameterError, match="no orbit 'thumper-fast'; stored"):
        rec.nominal("thumper-fast")


@pytest.mark.parametrize("edge, expected", [(0.3, 0.296875), (1.0, 1.0), (0.01, 0.0)])
def test_largest_rejected_bisects_on_the_fraction(monkeypatch, edge, expected):
    """Six halvings of [0, 1] from the whole of (6.81): with every fraction up
    to ``edge`` rejected (a stand-in for the runs: completed, errors
    converged), the search returns the largest rejected fraction it tried,
    1 when the whole is, and 0 with no run when none it tried is."""
    tried = []

    def fake(nom, outer_loop, strides, delta, dt_sample=1e-3, saturate=False):
        s = delta["q_LA"] / rec.PERTURBATION["q_LA"]
        tried.append(s)
        ok = s <= edge
        return rec.Recovery(None, {}, {"completed": float(ok), "strides": 3.0 if ok else math.nan,
                                       "min_F_N": 1.0})  # fmt: skip

    monkeypatch.setattr(rec, "recover", fake)
    scale, run = rec.largest_rejected(None, True, 30)
    assert scale == pytest.approx(expected, abs=1e-15)
    assert tried[0] == 1.0 and len(tried) == (1 if edge >= 1.0 else 7)
    assert (run is None) == (expected == 0.0)


def test_largest_rejected_within_limits_also_reads_the_torques(monkeypatch):
    """with ``within_limits`` a converged run counts only with both torques
    within 32.781 / 62.130 N m: here the leg-angle torque (80 s N m at the
    fraction s) passes its limit from s = 32.781/80 ≈ 0.41 on, so the search
    ends just below that instead of at the whole."""

    def fake(nom, outer_loop, strides, delta, dt_sample=1e-3, saturate=False):
        s = delta["q_LA"] / rec.PERTURBATION["q_LA"]
        return rec.Recovery(None, {}, {"completed": 1.0, "strides": 3.0, "min_F_N": 1.0,
                                       "max_abs_u_LA": 80.0 * s, "max_abs_u_LS": 10.0})  # fmt: skip

    monkeypatch.setattr(rec, "recover", fake)
    assert rec.largest_rejected(None, True, 30)[0] == 1.0
    scale, run = rec.largest_rejected(None, True, 30, within_limits=True)
    assert 0.39 < scale < 32.781 / 80.0 and run.metrics["max_abs_u_LA"] <= 32.781


def test_the_kind_writes_its_figures_and_the_animation(nom, tmp_path, monkeypatch):
    """A thumper-hzd scenario's report folder: the summary, the three figures
    of every run (run, virtual constraints, errors at touchdown) and the
    animation of the first run, each listed and on disk."""
    import dataclasses

    from hopsim.runs import thumper_hzd
    from hopsim.scenarios import load

    monkeypatch.setattr(rec, "nominal", lambda name, R=None: nom)  # the fixture's design
    run = {"label": "orbit", "outer_loop": False, "scale": 0.0, "strides": 1}
    scenario = dataclasses.replace(load("thumper-nominal"), options={"run": [run]}, compare=())
    report = thumper_hzd.run(scenario, tmp_path, figures=True, animation=True)
    files = report.summary["files"]
    for name in ("summary.json", "figures/run.png", "figures/virtual_constraints.png",
                 "figures/touchdown_errors.png", "animation.gif"):  # fmt: skip
        assert name in files and (tmp_path / name).stat().st_size > 0, name
