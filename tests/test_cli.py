"""Scenarios, reports and the command line: numbers beside the thesis's."""

from __future__ import annotations

import json
import subprocess
import sys

import pyarrow.parquet as pq
import pytest

from hopsim import scenarios
from hopsim.cli import main
from hopsim.params import ParameterError

EXPECTED = {
    "slip-stable",
    "slip-unstable",
    "pitching-slip-passive",
    "pitching-slip-open-loop",
    "body-slip-passive",
}


@pytest.fixture(scope="module")
def reports(scenario_report):
    return {name: scenario_report(name) for name in sorted(EXPECTED)}


def test_every_scenario_is_listed():
    assert set(scenarios.names()) >= EXPECTED


def test_every_scenario_file_passes_the_load_checks():
    """``hopsim list`` reads only titles; loading checks each file (cheaply:
    no start is computed)."""
    for name in scenarios.names():
        sc = scenarios.load(name)
        assert (sc.title, sc.source) == scenarios.heading(name)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_outcome_as_in_thesis(reports, name):
    s = reports[name].summary
    assert s["outcome_as_thesis"], s["outcome"]


def test_summary_contents(reports):
    s = json.loads((reports["slip-stable"].folder / "summary.json").read_text())
    for key in (
        "scenario",
        "model",
        "parameters",
        "outcome",
        "steps",
        "apex",
        "touchdown",
        "liftoff",
        "step_durations",
        "comparison",
    ):
        assert key in s
    assert s["parameters"]["alpha_TD"] == 0.35
    assert s["initial_state"]["xd_c"] == 3.0
    assert set(s["apex"][0]) == {"t", "x_c", "xd_c", "z_c", "zd_c", "alpha", "alphad", "r", "rd"}
    # S §4.1.2: the SLIP converges; successive apex speeds agree to 1e-9 at the end
    assert abs(s["apex"][-1]["xd_c"] - s["apex"][-2]["xd_c"]) < 1e-9
    assert len(s["step_durations"]) >= 50
    (row,) = s["comparison"]
    assert row["claim"] == "settles" and row["ours"] < 1e-9 and row["verdict"] == "reproduces"
    assert s["verdicts"] == {"reproduces": 1, "differs, explained": 0, "differs": 0}


def test_exports_match_the_trajectory(reports):
    rep = reports["slip-unstable"]
    table = pq.read_table(rep.folder / "trajectory.parquet")
    assert table.num_rows == len(rep.trajectory.t)
    assert {"t", "phase", "x_c", "E_total", "F_z"} <= set(table.column_names)
    lines = (rep.folder / "events.csv").read_text().splitlines()
    assert len(lines) == len(rep.trajectory.events) + 1
    # the last event is the lift-off after which the leg can never be placed
    # (issue 13: the run ends there, not when the COM reaches the ground)
    assert lines[-1].split(",")[1] == "liftoff"
    assert "no foothold" in rep.trajectory.outcome.reason


@pytest.mark.parametrize(
    ("name", "tolerance"),
    # The scenario starts are the thesis's rounded apex states (3–4 digits), so the
    # first stride matches the tables to the rounding: 0.5 %.
    [
        ("pitching-slip-passive", 5e-3),
        ("pitching-slip-open-loop", 5e-3),
        ("body-slip-passive", 5e-3),
    ],
)
def test_first_stride_matches_thesis_tables(reports, name, tolerance):
    for row in reports[name].summary["comparison"]:
        if row["quantity"].startswith("steps"):
            continue  # depends on the start's digits (CONVENTIONS.md)
        if row["claim"] == "zero":
            assert abs(row["ours"]) < 1e-6, row
        else:
            assert row["rel_diff"] < tolerance, row


def test_cli_list(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    assert all(name in out for name in EXPECTED)


def test_cli_run_with_settings(tmp_path, capsys):
    code = main(
        [
            "run",
            "slip-stable",
            "--out",
            str(tmp_path),
            "--no-animation",
            "--set",
            "t_end=1.5",
            "--set",
            "xd_c=3.1",
            "--set",
            "K_r=2100",
        ]
    )
    assert code == 0
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["parameters"]["K_r"] == 2100.0 and s["initial_state"]["xd_c"] == 3.1
    assert s["run"]["t_end"] == 1.5
    printed = capsys.readouterr()
    assert "report:" in printed.out
    # the stages, timed, on stderr
    stages = [line for line in printed.err.splitlines() if line.startswith("[")]
    assert "simulating 1.5 s" in stages[0] and any("figures" in line for line in stages)
    assert "done in" in stages[-1]  # the total
    assert (tmp_path / "figures" / "states.png").is_file()
    assert not (tmp_path / "animation.gif").exists() and "animation.gif" not in s["files"]


def test_cli_run_without_figures_and_animation(tmp_path, capsys):
    argv = ["run", "slip-stable", "--out", str(tmp_path), "--set", "t_end=0.5"]
    assert main([*argv, "--no-figures", "--no-animation"]) == 0
    assert not (tmp_path / "figures").exists() and not (tmp_path / "animation.gif").exists()
    stages = capsys.readouterr().err
    assert "figures" not in stages and "animation" not in stages
    assert main([*argv, "--no-figures"]) == 0  # the animation alone
    assert (tmp_path / "animation.gif").is_file() and not (tmp_path / "figures").exists()


def test_cli_help_lists_the_skips(capsys):
    with pytest.raises(SystemExit):
        main(["run", "--help"])
    out = capsys.readouterr().out
    assert "--no-figures" in out and "--no-animation" in out


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["run", "no-such-scenario"], "known: "),
        (["run", "slip-stable", "--set", "stiffness=3"], "unknown name 'stiffness'"),
        (["run", "slip-stable", "--set", "K_r=-5"], "K_r must be > 0"),
        (["run", "slip-stable", "--set", "m=0"], "m must be > 0"),
        (["run", "slip-stable", "--set", "r0=0"], "r0 must be > 0"),
        (["run", "slip-stable", "--set", "z_c=0.1"], "below the ground"),
        (["run", "slip-stable", "--set", "K_r"], "name=value"),
    ],
)
def test_cli_bad_input(argv, message, capsys, tmp_path):
    assert main([*argv, "--out", str(tmp_path)]) == 2
    assert message in capsys.readouterr().err


def test_malformed_scenario_names_the_key():
    with pytest.raises(ParameterError, match="missing key 'model'"):
        scenarios.parse({"name": "x"})
    with pytest.raises(ParameterError, match=r"unknown \[run\] option"):
        scenarios.parse({"name": "x", "model": "slip", "run": {"tend": 3}})
    with pytest.raises(ParameterError, match="unknown state coordinate"):
        scenarios.parse({"name": "x", "model": "slip", "initial": {"speed": 3}})


def test_console_script_exit_code():
    """The console command (cli.run: main, then an exit without the final
    garbage collection) exits with main's code and its output flushed."""
    proc = subprocess.run(
        [sys.executable, "-m", "hopsim.cli", "run", "nope"], capture_output=True, text=True
    )
    assert proc.returncode == 2
    assert "unknown scenario 'nope'" in proc.stderr
    proc = subprocess.run(
        [sys.executable, "-m", "hopsim.cli", "list"], capture_output=True, text=True
    )
    assert proc.returncode == 0 and "slip-stable" in proc.stdout


def test_list_imports_no_model_numpy_numba_or_scipy():
    """``hopsim list`` reads the scenario files only: a fresh process lists
    every scenario without importing the models, numpy, numba, scipy or
    matplotlib (numpy alone would add 0.08 s to the 0.15 s of a listing; a
    sweep's worker processes start once the command line is read, so they
    start sooner too)."""
    code = (
        "import sys; from hopsim.cli import main; main(['list']); "
        "print(sorted(m for m in sys.modules if m.split('.')[0] in "
        "('numpy', 'numba', 'scipy', 'matplotlib') or m.startswith('hopsim.models')))"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    *listed, imported = proc.stdout.splitlines()
    assert imported == "[]"
    assert len(listed) == len(scenarios.names()) and "slip-stable" in proc.stdout


def test_bad_backend_is_an_error(capsys, tmp_path):
    assert main(["run", "slip-stable", "--backend", "fast", "--out", str(tmp_path)]) == 2
    assert "--backend must be one of compiled, reference" in capsys.readouterr().err
