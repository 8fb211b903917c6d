"""The monopod's passive gaits over speed, S §5.3.1, Fig. 60–62: approximate,
three-parameter and exact gaits at a few speeds, and the scenario
monopod-passive-gaits on a small grid. (The exact gait with α0 = 0.202 held is
pinned in tests/test_monopod_gaits.py; here the gaits are found at given
speeds.)"""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from hopsim.models import Hopper1D
from hopsim.models.monopod import Monopod
from hopsim.params import ParameterError
from hopsim.report import run_scenario
from hopsim.scenarios import load, parse
from hopsim.studies.monopod_passive_gaits import SETS, OneStep, Options, PassiveGaits, gait_sets

SPEEDS = (0.5, 1.53, 2.5)


@pytest.fixture(scope="module")
def sets():
    return gait_sets(OneStep(Monopod()), SPEEDS, alpha_max=1.2)


def test_the_sets_are_at_their_speeds(sets):
    for rows in sets.values():
        assert [r.xd_c for r in rows] == list(SPEEDS)
    step = OneStep(Monopod())
    for r in sets["exact"]:
        assert abs(step.speed(r.y0)[0] - r.xd_c) < 1e-10  # the TD⁺ state runs at ẋ0


def test_three_parameter_error_is_far_below_the_approximate_one(sets):
    """S Fig. 60, lower plot: optimizing ż0 too leaves an "almost zero" error."""
    for approx, three in zip(sets["approximate"], sets["three-parameter"], strict=True):
        assert 0.01 < approx.error < 1.0
        assert three.error < 0.02 * approx.error
        # ż0 of the approximate gait is eq. (74), which does not depend on the
        # speed: the −0.887 m/s S prints (§5.3.1, three decimals) at every speed
        assert approx.zd_c == pytest.approx(-0.887, abs=5e-4)
        assert approx.zd_c == pytest.approx(sets["approximate"][0].zd_c, abs=1e-12)


def test_exact_gaits_are_fixed_points_and_unstable(sets):
    """S Fig. 62: every passive gait has a multiplier outside the unit circle;
    the family's multiplier 1 is set apart."""
    for r in sets["exact"]:
        assert r.converged, r.message
        assert r.error < 1e-9
        st = r.stability
        assert abs(st.multipliers[st.trivial] - 1.0) < 1e-5
        assert st.max_abs > 1.0 and not st.stable


def test_gaits_of_fig_61(sets):
    """S §5.3.1: the approximate gait at 1.520 m/s has α0 = 0.213 (ż0 = −0.887 by
    eq. (74)); the numerical gait is (1.530, 0.202, −0.946). Our three-parameter
    search and our exact gait at 1.530 m/s lie within 0.5 % of it (the exact one
    is the periodic gait the thesis's near-periodic one approximates,
    CONVENTIONS.md)."""
    step = OneStep(Monopod())
    (approx,) = gait_sets(step, (1.520,), alpha_max=1.2)["approximate"]
    assert abs(approx.alpha / 0.213 - 1.0) < 5e-3
    assert abs(approx.zd_c / -0.887 - 1.0) < 5e-3
    i = SPEEDS.index(1.53)
    for kind in ("three-parameter", "exact"):
        row = sets[kind][i]
        assert abs(row.alpha / 0.202 - 1.0) < 5e-3, kind
        assert abs(row.zd_c / -0.946 - 1.0) < 5e-3, kind


@pytest.mark.parametrize(
    "table, match",
    [
        ({"speed": "1.0"}, "unknown key"),
        ({"speeds": "0.0,1.0"}, "speeds must be > 0"),
        ({"speeds": "a:b"}, "cannot read"),
        ({"alpha_max": 2.0}, "at most"),
        ({"alpha_max": -0.1}, "alpha_max must be finite and > 0"),
        ({"t_fly": "long"}, "t_fly must be a number"),
        ({"max_points": 0}, "max_points must be finite and > 1"),
        ({"numerical_gait": {"xd_c": 1.53, "alpha": 0.202}}, "exactly xd_c, alpha, zd_c"),
        ({"approximate_gait": [1.52, 0.213, -0.887]}, "exactly xd_c, alpha, zd_c"),
    ],
)
def test_bad_options_raise(table, match):
    with pytest.raises(ParameterError, match=match):
        Options.parse(table)


def test_bad_scenarios_raise():
    data = {"name": "x", "model": "monopod", "kind": "passive-gaits"}
    parse({**data, "passive-gaits": {"speeds": [1.0, 1.5]}})  # a list of speeds is fine
    with pytest.raises(ParameterError, match=r"\[passive-gaits\]: unknown key"):
        parse({**data, "passive-gaits": {"speeds": "1.0", "steps": 3}})
    with pytest.raises(ParameterError, match="has none"):
        parse({**data, "model": "slip", "passive-gaits": {}})
    with pytest.raises(ParameterError, match="has none"):
        Options.parse({}, model=Hopper1D)


def test_scenario_on_a_small_grid(tmp_path):
    """The scenario with two speeds, a short family and short flights: the
    summary compares with the thesis, the files are written."""
    sc = load("monopod-passive-gaits")
    sc = dataclasses.replace(sc, options={"speeds": "1.0,1.53", "max_points": 12, "t_fly": 8.0})
    rep = run_scenario(sc, tmp_path)
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s == json.loads(json.dumps(rep.summary))
    rows = {c.ours: r for c, r in zip(sc.compare, s["comparison"], strict=True)}
    assert rows["approximate:alpha@1.52"]["rel_diff"] < 5e-3
    assert rows["three-parameter:alpha@1.53"]["rel_diff"] < 5e-3
    assert rows["exact:zd_c@1.53"]["rel_diff"] < 5e-3
    assert rows["exact:all_unstable"]["ours"] == 1.0
    assert rows["exact:min_max_abs"]["verdict"] == "reproduces"  # S Fig. 62: max |λ| ≥ 1
    # S Fig. 61: the approximate gait falls within a few steps, the numerical one
    # runs longer (the counts depend on the digits kept, CONVENTIONS.md)
    flights = s["flights"]
    assert flights["approximate"]["fell"] and flights["numerical"]["fell"]
    assert 3 <= flights["approximate"]["steps"] < flights["numerical"]["steps"] <= 40
    assert flights["exact"]["steps"] > flights["numerical"]["steps"]
    assert rows["steps:approximate"]["ours"] == flights["approximate"]["steps"]
    fam = s["family"]
    assert fam["n_gaits"] == 12 and fam["all_unstable"]
    assert fam["speed_range"][0] < 1.53 < fam["speed_range"][1]
    assert [e["status"] for e in fam["ends"]] == ["max_points", "max_points"]
    assert [r["xd_c"] for r in s["sets"]["exact"]] == [1.0, 1.53]
    for name in s["files"]:
        assert (tmp_path / name).stat().st_size > 500, name
    figures = {n for n in s["files"] if n.startswith("figures/")}
    assert {
        "figures/gait_sets.png",
        "figures/root_loci.png",
        "figures/departure.png",
        "figures/path_approximate.png",
        "figures/path_numerical.png",
    } == figures
    header = (tmp_path / "gait_sets.csv").read_text().splitlines()[0].split(",")
    assert header[:2] == ["xd_c", "approximate:alpha"] and "exact:max_abs" in header


def test_scenario_options_and_metric_names():
    sc = load("monopod-passive-gaits")
    opts = Options.parse(sc.options)
    assert opts.speeds[13] == 1.5 and np.allclose(opts.speeds, np.linspace(0.2, 3.0, 29))
    res = PassiveGaits(Monopod(), opts, {k: [] for k in SETS}, None, np.zeros(0), {}, None)
    with pytest.raises(ParameterError, match="unknown passive-gaits quantity"):
        res.metric("exact:speed@1.5")
    with pytest.raises(ParameterError, match="unknown passive-gaits quantity"):
        res.metric("steps:approximate")  # no such flight
