"""Scans of a scenario over --set-able names (hopsim.scenario_sweep): one row
per point with the outcome, the control metrics and the thesis rows, equal to
the single runs; resumable; clear errors."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from hopsim import scenarios
from hopsim.analysis.sweep import same_table
from hopsim.cli import main
from hopsim.params import ParameterError
from hopsim.report import run_scenario
from hopsim.scenario_sweep import run_scenario_sweep

NAME = "hyon-emura-p1"
TAU_ROW = "row:τ₁ at the last step [N m]"


@pytest.fixture(scope="module")
def scan(tmp_path_factory):
    out = tmp_path_factory.mktemp("scan")
    res = run_scenario_sweep(NAME, {"p": [0, 1], "t_end": [3.0]}, out, workers=1, progress=False)
    return out, res


def test_rows_are_the_single_runs(scan, tmp_path):
    _, res = scan
    table = res.table.to_pylist()
    assert [r["p"] for r in table] == [0.0, 1.0] and res.n_points == 2
    for r in table:
        sc = scenarios.load(NAME).with_settings({"p": str(r["p"]), "t_end": "3"})
        s = run_scenario(sc, tmp_path / str(r["p"]), figures=False, animation=False).summary
        assert r["status"] == s["outcome"]["status"] == "completed"
        assert r["steps"] == s["steps"]
        rows = {x["quantity"]: x["ours"] for x in s["comparison"]}
        assert r[TAU_ROW] == rows["τ₁ at the last step [N m]"]
        assert r["metric:peak_abs_tau"] == s["metrics"]["peak_abs_tau"]
    # the two touchdown rules give different gaits (S eq. (79))
    assert table[0][TAU_ROW] != table[1][TAU_ROW]


def test_scan_resumes(scan):
    out, first = scan
    again = run_scenario_sweep(NAME, {"p": [0, 1], "t_end": [3.0]}, out, workers=1, progress=False)
    assert again.computed == [] and again.skipped == 2
    assert same_table(again.table, first.table)


def test_cli_scan(tmp_path, capsys):
    code = main(
        ["sweep", "scenario", NAME, "--grid", "gamma_Omega=0,0.5", "--grid", "t_end=2",
         "--workers", "1", "--quiet", "--out", str(tmp_path)]
    )  # fmt: skip
    assert code == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["points"] == 2
    with open(tmp_path / "results.csv") as fh:
        rows = list(csv.DictReader(fh))
    K = [float(r["gamma_Omega"]) for r in rows]
    assert K == [0.0, 0.5] and all(r["status"] == "completed" for r in rows)
    assert np.isfinite([float(r["metric:friction_needed"]) for r in rows]).all()


@pytest.mark.parametrize(
    ("name", "axes", "message"),
    [
        ("monopod-passive-gaits", {"alpha_max": [1.0]}, "kind simulate or control"),
        (NAME, {}, "at least one --grid"),
        (NAME, {"stiffness": [1.0]}, "unknown name 'stiffness'"),
        (NAME, {"K_r": [-5.0]}, "K_r must be > 0"),
    ],
)
def test_bad_scans_raise(name, axes, message, tmp_path):
    with pytest.raises(ParameterError, match=message):
        run_scenario_sweep(name, axes, tmp_path, workers=1, progress=False)
