"""The monopod scenarios of S §5 (issue 5): every one loads and lists, the
[start] table, the comparison kind and its --set, and the numbers the thesis
quotes in the summaries."""

from __future__ import annotations

import json

import numpy as np
import pytest

from hopsim import scenarios
from hopsim.cli import main
from hopsim.params import ParameterError
from hopsim.report import run_scenario

MONOPOD = {
    "raibert-constant-speed",
    "raibert-a-to-b",
    "monopod-passive-gaits",
    "hyon-emura-p1",
    "hyon-emura-p2",
    "hyon-emura-adaptive",
    "torque-profiles",
    "velocity-control",
    "damping-uncompensated",
    "damping-compensated",
    "controller-comparison",
}


def test_every_monopod_scenario_loads():
    assert set(scenarios.names()) >= MONOPOD
    for name in MONOPOD:
        sc = scenarios.load(name)
        assert sc.model == "monopod" and sc.description


def test_start_table_builds_the_state():
    sc = scenarios.load("hyon-emura-p1")
    model = sc.build_model()
    y = sc.initial_state(model)
    assert sc.phase == "stance"
    assert (y == model.approximate_passive_gait(1.3, 0.155)).all()
    # --set reaches the start's arguments
    y2 = sc.with_settings({"alpha": "0.16"}).initial_state(model)
    assert y2[model.state_names.index("alpha")] == 0.16


@pytest.mark.parametrize(
    ("table", "message"),
    [
        ({"start": {"method": "teleport"}}, r"\[start\] method must be one of"),
        (
            {"start": {"method": "stance_state", "alpha": 0.1}, "initial": {"x_c": 0.0}},
            "either",
        ),
        ({"start": {"method": "approximate_passive_gait", "speed": 1.0}}, "speed"),
    ],
)
def test_bad_start_raises(table, message):
    with pytest.raises(ParameterError, match=message):
        scenarios.parse({"name": "x", "model": "monopod", **table})


def test_comparison_needs_two_labelled_variants():
    base = {
        "name": "x",
        "model": "monopod",
        "kind": "comparison",
        "controller": {"type": "hyon-emura"},
    }
    with pytest.raises(ParameterError, match="at least two"):
        scenarios.parse({**base, "variant": [{"label": "a"}]})
    with pytest.raises(ParameterError, match="label of its own"):
        scenarios.parse({**base, "variant": [{"label": "a"}, {"label": "a"}]})


def test_variants_merge_the_base_tables():
    sc = scenarios.load("torque-profiles")
    (_, const), (_, tri), (_, fourier) = sc.variants
    assert const.controller == {"type": "hyon-emura", "p": 1, "gamma_Omega": 0.5,
                                "profile": "constant"}  # fmt: skip
    assert fourier.controller["order"] == 4 and tri.start == sc.start
    other = dict(scenarios.load("controller-comparison").variants)
    assert other["Raibert"].controller["type"] == "raibert"
    assert "gamma_Omega" not in other["Raibert"].controller  # another type: its own table
    assert other["Raibert"].params == {"K_h": 0.0} and other["Hyon-Emura"].params == {}
    # a gain goes to the variants that know it, a run option to all
    short = scenarios.load("controller-comparison").with_settings(
        {"gamma_Omega": "0.4", "t_end": "2"}
    )
    sv = dict(short.variants)
    assert sv["Hyon-Emura"].controller["gamma_Omega"] == 0.4
    assert sv["Raibert"].run["t_end"] == sv["Hyon-Emura"].run["t_end"] == 2.0
    with pytest.raises(ParameterError, match="unknown name"):
        scenarios.load("controller-comparison").with_settings({"nonsense": "1"})


def test_controller_comparison_report(tmp_path, capsys):
    """S §5.4: peak torques of up to 30 N m (Raibert) against below 0.3 N m
    (Hyon–Emura); Raibert lands with μ_TD ≠ 0, Hyon–Emura with μ_TD = 0."""
    code = main(["run", "controller-comparison", "--out", str(tmp_path), "--set", "t_end=6"])
    assert code == 0
    s = json.loads((tmp_path / "summary.json").read_text())
    rows = {r["quantity"]: r for r in s["comparison"]}
    assert rows["peak |τ|, Raibert [N m]"]["verdict"] == "reproduces"  # 30 N m at 5 %
    assert rows["peak |τ|, Hyon–Emura [N m]"]["verdict"] == "reproduces"  # below 0.3 N m
    assert rows["|μ_TD| at the last touchdown, Raibert [m/s]"]["ours"] > 0.5
    assert rows["|μ_TD| at the last touchdown, Hyon–Emura [m/s]"]["ours"] < 1e-8
    assert {"figures/overlay_tau.png", "raibert/summary.json"} <= set(s["files"])
    assert (tmp_path / "hyon-emura" / "figures" / "path.png").exists()
    printed = capsys.readouterr().out
    assert "[≤ 0.3] reproduces" in printed and "thesis rows: " in printed


def test_adaptive_scenario_summary(scenario_report):
    """S §5.3.3.3 through the scenario runner: K_h ≈ 1.11 N m/rad, τ → 0."""
    s = scenario_report("hyon-emura-adaptive").summary
    rows = {r["quantity"]: r for r in s["comparison"]}
    # S prints "about 1.11": two decimals, so ±0.01 (not a relative 3 %)
    assert rows["hip stiffness K_h at the end [N m/rad]"]["abs_diff"] <= 0.01
    assert abs(rows["τ₁ at the last step [N m]"]["ours"]) < 1e-4
    assert abs(rows["τ₂ at the last step [N m]"]["ours"]) < 1e-4
    assert s["outcome"]["status"] == "completed"
    assert s["metrics"]["min_normal_force"] > 0.0  # never pulls on the ground


def test_friction_needed_is_the_largest_force_ratio(tmp_path):
    """The control summaries report the friction coefficient a stance needs,
    max |F_x|/F_z where the foot presses (the friction cone of P (3.10)–(3.11))."""
    from hopsim.metrics import friction_needed

    assert friction_needed(np.array([1.0, -3.0, 5.0]), np.array([2.0, 4.0, -1.0])) == 0.75
    assert np.isnan(friction_needed(np.array([1.0]), np.array([0.0])))
    sc = scenarios.load("raibert-constant-speed").with_settings({"t_end": "2"})
    rep = run_scenario(sc, tmp_path, figures=False, animation=False)
    obs, stance = rep.trajectory.observables, rep.trajectory.mode == 1
    ratio = np.abs(obs["F_x"][stance]) / obs["F_z"][stance]
    assert rep.summary["metrics"]["friction_needed"] == pytest.approx(ratio.max(), rel=1e-12)
    assert 0.1 < ratio.max() < 2.0


def test_loading_computes_no_start(monkeypatch, capsys):
    """Loading (and ``hopsim list``) checks a [start] table's names but leaves
    the start, here a passive-gait search, to the run."""
    from hopsim.cli import main
    from hopsim.models import Monopod
    from hopsim.studies.starts import STARTS

    def refuse(*args, **kwargs):
        raise AssertionError("a start was computed at load")

    monkeypatch.setitem(STARTS, ("monopod", "passive_gait"), (refuse, "stance"))
    monkeypatch.setattr(Monopod, "approximate_passive_gait", refuse)
    sc = scenarios.load("damping-compensated")
    assert sc.start["method"] == "passive_gait"
    assert main(["list"]) == 0
    assert "damping-compensated" in capsys.readouterr().out
    with pytest.raises(AssertionError, match="computed at load"):
        sc.initial_state(sc.build_model())
