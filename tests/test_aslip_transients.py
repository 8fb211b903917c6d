"""Transients of SLIP embedding and the rigid target model from one perturbed
lift-off (hopsim.studies.aslip_transients, kind aslip-transients), the RTM's
F^N saturation, and P's Table 4.2 as the scenario table-4-2 prints it.
The scenarios themselves run in tests/test_scenario_verdicts.py."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from hopsim import ParameterError
from hopsim.control import close_loop
from hopsim.hybrid.outcomes import Status
from hopsim.scenarios import load
from hopsim.studies import aslip_transients as at

SEED = Path(__file__).resolve().parents[2] / "shared" / "seeds" / "001_a5a3fdf8ec1f0a65.txt"


def test_strides_to_counts_from_the_first_lift_off_after_the_start():
    e = np.array([1.0, 0.5, 0.04, 0.06, 0.01, 0.0])
    assert at.strides_to(e, 0.05) == 4.0  # 0.06 at k = 3 is outside
    assert at.strides_to(e, 0.1) == 2.0
    assert math.isnan(at.strides_to(np.array([1.0, 0.5]), 0.05))


@pytest.fixture(scope="module")
def rtm_nominal():
    return at.nominal("rtm-unsaturated")


def test_a_tiny_perturbation_stays_on_the_orbit(rtm_nominal):
    """The run starts on the stored orbit's lift-off point: with δẋ = 1e-9
    every lift-off is x̄ to 1e-7 and the actuator's force is the orbit's own
    (u1ᵃ ≈ 2 N)."""
    rec = at.recover(rtm_nominal, {"xd_cm": 1e-9}, 2)
    assert rec.traj.outcome.ok and rec.x.shape == (3, 5)
    assert np.max(np.abs(rec.x - rtm_nominal.x_bar)) < 1e-7
    assert rec.metrics["peak_abs_u1a"] < 6.0


def test_saturation_keeps_the_normal_force_and_is_off_where_not_needed(rtm_nominal):
    """From δθ = −6° the RTM's law pulls on the ground from the second
    touchdown on (F^N ≈ −410 N); saturated, F^N stays at its 1 N floor and
    u1 is raised only there: where the unsaturated F^N is above the floor
    the two laws agree sample by sample in the first stance."""
    sat = at.nominal("rtm")
    assert sat.loop.controller.params["saturate"] == 1.0
    d = {"theta": math.radians(-6.0)}
    free, held = at.recover(rtm_nominal, d, 2), at.recover(sat, d, 2)
    assert free.metrics["min_F_N"] < -100.0
    assert held.metrics["min_F_N"] >= 1.0 - 1e-6
    t1 = free.traj.events_of("extended")[0].t
    first = (free.traj.t < t1) & (free.traj.mode == 1)
    k = np.searchsorted(held.traj.t, free.traj.t[first], side="right") - 1
    assert np.all(free.traj.observables["F_N"][first] > 1.0)
    np.testing.assert_allclose(held.traj.observables["u1"][k], free.traj.observables["u1"][first],
                               rtol=1e-6, atol=1e-6)  # fmt: skip


def test_saturation_misuse_raises(rtm_nominal):
    ctrl = rtm_nominal.loop.controller
    with pytest.raises(ParameterError, match="saturate"):
        close_loop(rtm_nominal.loop.plant, type(ctrl)(**{**ctrl.params, "saturate": 2.0}))
    with pytest.raises(ParameterError, match="unknown controller"):
        at.nominal("raibert")


def test_table_4_2_prints_p_numbers_from_the_seed():
    """Every number of the thesis table in table-4-2.toml is on P's Table
    4.2 rows in the seed (and all eight rows are there)."""
    text = SEED.read_text()
    table = text[text.index("Table 4.2: Control Effort") : text.index("4.6.4 Qualitative")]
    rows = load("table-4-2").options["thesis"]
    assert len(rows) == 8
    printed = {float(x) for x in re.findall(r"\d+(?:\.\d+)?", table)}
    for r in rows:
        for key in ("strides", "u1a", "u2", "W1", "W2"):
            if r.get("rejected", True):
                assert float(r[key]) in printed, (r, key)


def test_kind_refuses_unknown_options():
    from hopsim.runs.aslip_transients import check, resolve

    with pytest.raises(ParameterError, match="unknown controller"):
        check({"controllers": ["nope"]}, "here", object)
    with pytest.raises(ParameterError, match="a perturbation has a label"):
        check({"controllers": ["rtm"], "perturbation": [{"label": "x", "d_y": 1.0}]}, "here",
              object)  # fmt: skip
    with pytest.raises(ParameterError, match="figures of unknown"):
        check({"controllers": ["rtm"], "figures": ["x"]}, "here", object)
    m = {"a": 3.0, "b": 1.5, "c": math.nan}
    assert resolve(m, "a - b") == 1.5 and resolve(m, "a / b") == 2.0
    assert resolve(m, "a / c") is None
    with pytest.raises(ParameterError, match="unknown metric"):
        resolve(m, "d")


def test_a_first_touchdown_that_pulls_ends_the_run_and_leaves_no_work():
    """From δθ = −3° SLIP embedding's first touchdown starts its stance with
    F^N < 0 (−4.3 N): the contact guard ends the run there, at the stance's
    start, as contact lost; a run that does not reject its perturbation has
    no work to reject it (NaN). From −1.5° the touchdown pushes and the
    perturbation is rejected."""
    se = at.nominal("slip-embedding")
    rec = at.recover(se, {"theta": math.radians(-3.0)}, 4)
    tr = rec.traj
    assert tr.outcome.status == Status.CONTACT_LOST and "start of stance" in tr.outcome.reason
    (td,) = tr.events_of("touchdown")
    assert tr.t_final == td.t and tr.mode[-1] == 1
    assert tr.observables["F_N"][-1] == pytest.approx(-4.34, abs=0.01)
    m = rec.metrics
    assert m["rejected"] == 0.0 and all(math.isnan(m[w]) for w in ("W1_abs", "W2_net"))
    ok = at.recover(se, {"theta": math.radians(-1.5)}, 4).metrics
    assert ok["rejected"] == 1.0 and ok["min_F_N"] > 0.0 and math.isfinite(ok["W1_abs"])
    assert abs(ok["W1_net"]) <= ok["W1_abs"] and abs(ok["W2_net"]) <= ok["W2_abs"]


def test_figures_of_two_short_runs(rtm_nominal, tmp_path):
    from hopsim.viz.transients import save_transient_figures

    se = at.nominal("slip-embedding")
    d = {"theta": math.radians(-1.5)}
    runs = {"slip-embedding": at.recover(se, d, 2).traj, "rtm": at.recover(rtm_nominal, d, 2).traj}
    desired = {n: {"theta": math.pi / 2, "xd_cm": 2.4} for n in runs}
    paths = save_transient_figures(runs, desired, tmp_path, "x", "test", steps=2)
    assert [p.name for p in paths] == ["x_pitch_speed.png", "x_leg_forces.png"]
    assert all(p.stat().st_size > 10_000 for p in paths)


def test_largest_rejected_stops_at_the_first_failure():
    """The scan of enlarged-basin: δθ = 1° is rejected, 30° is not (the torso
    cannot be caught), so the largest rejected is 1° and the scan ends there."""
    se = at.nominal("slip-embedding-touchdown")
    assert se.loop.controller.params["enlarged"] == 0.0
    best, rows = at.largest_rejected(se, [1.0, 30.0, 31.0], 4)
    assert best == 1.0
    assert [r["rejected"] for r in rows] == [1.0, 0.0]
    assert rows[1]["outcome"]
