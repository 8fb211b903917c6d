"""The family and basin scenarios (S Fig. 17–18, 29–30) with the numbers the
thesis quotes beside ours."""

from __future__ import annotations

import dataclasses

import pyarrow.parquet as pq

from hopsim.report import run_scenario
from hopsim.scenarios import load


def test_pitching_slip_family(tmp_path):
    """Fig. 29: the branches merge at the highest apex (1.768 m), two gaits at
    15 m/s, all stable gaits on one branch."""
    s = run_scenario(load("pitching-slip-family"), tmp_path, figures=False).summary
    rows = {r["quantity"]: r for r in s["comparison"]}
    assert rows["highest apex height on the family [m]"]["rel_diff"] < 5e-3
    assert rows["gaits at an apex speed of 15 m/s"]["ours"] == 2
    assert rows["branches that hold stable gaits"]["ours"] == 1
    assert s["metrics"]["family:points"] == 200 and s["metrics"]["family:stable"] > 0
    (stored,) = [f for f in s["files"] if f.endswith(".parquet")]
    table = pq.read_table(tmp_path / stored)
    assert table.num_rows == 200


def test_slip_auto_stabilisation_small_grid(tmp_path):
    """Fig. 17: from (3, 0.26) at α_TD = 0.35 the SLIP settles on its stable gait
    (ẋ, z) ≈ (3.0918, 0.23149), as simulate() shows (tests/test_slip_models.py)."""
    sc = load("slip-auto-stabilisation")
    sc = dataclasses.replace(
        sc, options={"alphas": [0.35], "xd": "3.0", "z": "0.26", "strides": 30, "workers": 1}
    )
    s = run_scenario(sc, tmp_path, figures=False).summary
    (row,) = s["basin"]["per_alpha"]
    assert row["points"] == 1 and row["converged"] == 1
    lo, hi = row["gait_xd_range"]
    assert abs(lo - 3.0918) < 1e-3 and abs(hi - 3.0918) < 1e-3


def test_controlled_run_figures(tmp_path):
    """A controlled run adds the inputs and, for a controller with set-point
    states, the targets figure (S Fig. 8–10)."""
    s = run_scenario(load("hopper-controlled"), tmp_path, animation=False).summary
    assert {"figures/inputs.png", "figures/targets.png"} <= set(s["files"])
    assert (tmp_path / "figures" / "targets.png").stat().st_size > 10_000
