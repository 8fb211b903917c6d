"""Issue 13's reproducers: every misuse ends in a clear error or a typed outcome,
never a hang, a traceback or a half-written report."""

from __future__ import annotations

import dataclasses
import importlib
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from hopsim import scenarios
from hopsim.analysis.fixed_points import find_fixed_point
from hopsim.analysis.return_map import ReturnMap
from hopsim.cli import main
from hopsim.hybrid.outcomes import Status
from hopsim.hybrid.raw import RunOptions
from hopsim.hybrid.reference import run_reference
from hopsim.hybrid.simulate import _run_compiled, simulate
from hopsim.models import MODELS, SLIP, BodySLIP, Hopper1D, Monopod, PitchingSLIP
from hopsim.params import ParameterError

NAN_START = np.array([0, np.nan, 0.26, 0, 0.35, 0, 0.23124, 0])


# --------------------------------------------------------------- 1. the boundary


@pytest.mark.parametrize(
    ("y0", "names"),
    [
        (NAN_START, "xd_c = nan"),
        (np.array([0, 1e300, 0.26, 0, 0.35, 0, 0.23124, 0]), r"xd_c = 1e\+300"),
    ],
)
def test_simulate_refuses_non_finite_or_huge_start(y0, names):
    with pytest.raises(ParameterError, match=names):
        simulate(SLIP(), y0, t_end=1)


def test_named_state_refuses_huge_coordinates():
    with pytest.raises(ParameterError, match=r"xd_c = 1e\+300.*finite and within"):
        SLIP().state(xd_c=1e300, z_c=0.26)


def test_raw_non_finite_start_is_no_step_failure():
    y0 = np.array([0, 13.2, 0.2003, 0, 3.14159, np.inf, 0.23124, 0])
    with pytest.raises(ParameterError, match="alphad = inf") as err:
        simulate(PitchingSLIP(), y0, t_end=1)
    assert "leg length" not in str(err.value)


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"t_end": float("inf")}, "t_end = inf"),
        ({"t_end": float("nan")}, "t_end = nan"),
        ({"t0": float("nan")}, "t0 = nan"),
        ({"t_end": 1e12}, "beyond"),
        ({"t_end": -1.0}, "greater than t0"),
        ({"dt_sample": -1.0}, "dt_sample = -1.0"),
        ({"dt_sample": float("nan")}, "dt_sample = nan"),
        ({"rtol": float("nan")}, "rtol = nan"),
        ({"rtol": 0.0}, "rtol = 0.0"),
        ({"rtol": 10.0}, "rtol = 10.0"),
        ({"atol": -1.0}, "atol = -1.0"),
        ({"atol": float("inf")}, "atol = inf"),
    ],
)
def test_simulate_refuses_absurd_times_and_tolerances(options, message):
    with pytest.raises(ParameterError, match=message):
        simulate(Hopper1D(), Hopper1D().state(), **options)


@pytest.mark.parametrize(
    ("model", "name", "value"),
    [
        (SLIP, "m", 1e300),
        (SLIP, "g", 1e300),
        (SLIP, "g", 1001.0),
        (SLIP, "K_r", 1e300),
        (Monopod, "K_r", 1e300),
        (Monopod, "J_b", 1e300),
        (Hopper1D, "m0", 1e300),
        (Hopper1D, "l", 1e300),
    ],
)
def test_absurd_parameters_are_refused(model, name, value):
    with pytest.raises(ParameterError, match=rf"{name} = .* must be <="):
        model(**{name: value})


@pytest.mark.parametrize(
    ("model", "name"),
    [(BodySLIP, "K_r"), (SLIP, "m"), (Monopod, "J_b"), (Hopper1D, "g")],
)
def test_tiny_positive_parameters_are_refused(model, name):
    """Found by the fuzz suite: the body-SLIP with K_r = 1e-300 has an infinite
    spring preload m g / K_r and returned an infinite E_spring."""
    with pytest.raises(ParameterError, match=rf"{name} = 1e-300 .* must be >= 1e-06"):
        model(**{name: 1e-300})


def test_return_map_refuses_non_finite_points():
    rmap = ReturnMap(SLIP(), "apex")
    with pytest.raises(ParameterError, match="xd_c = nan"):
        rmap(np.array([np.nan, 0.26]))
    with pytest.raises(ParameterError, match="got shape"):
        rmap(np.array([3.0]))


@pytest.mark.parametrize("model", [PitchingSLIP, Monopod])
def test_return_map_refuses_an_infinite_angle(model):
    """Before: a bare ValueError from sections.reduce, a math domain error."""
    rmap = ReturnMap(model(), "apex")
    x = np.zeros(len(rmap.coords))
    x[rmap.coords.index("alpha")] = np.inf
    with pytest.raises(ParameterError, match="alpha = inf"):
        rmap(x)


def test_fixed_point_search_refuses_bad_input():
    rmap = ReturnMap(SLIP(), "apex")
    with pytest.raises(ParameterError, match="z_c = inf"):
        find_fixed_point(rmap, np.array([3.0, np.inf]))
    with pytest.raises(ParameterError, match="tol = -1"):
        find_fixed_point(rmap, np.array([3.0, 0.26]), tol=-1)
    with pytest.raises(ParameterError, match=r"hold=\('xd_c',\)"):
        find_fixed_point(rmap, np.array([3.0, 0.26]), hold="xd_c")


# --------------------------------------------------------------- 2. the engine ends


def _options(system, **changes) -> RunOptions:
    base = {
        "t0": 0.0,
        "t_end": 1.0,
        "max_events": 1000,
        "stop_guard": -1,
        "stop_count": 1,
        "enabled": np.ones(len(system.guards), dtype=np.bool_),
        "rtol": 1e-11,
        "atol": 1e-12,
        "max_steps": 100_000,
        "dt_sample": 1e-3,
        "chatter_n": 10,
        "chatter_window": 1e-4,
    }
    return RunOptions(**{**base, **changes})


@pytest.mark.parametrize("engine", [_run_compiled, run_reference])
def test_engines_end_on_a_non_finite_state_past_validation(engine):
    """The kernel itself ends such runs (before, it looped forever on a NaN step)."""
    m = SLIP()
    run = engine(m.system, NAN_START, 0, m.pack(), _options(m.system))
    assert run.status == Status.NON_FINITE


@pytest.mark.parametrize("backend", ["compiled", "reference"])
def test_dense_output_gone_non_finite_ends_the_run_finite(backend):
    """The long fuzz run's reproducer: with rtol = atol = 0.5 a step lands the
    dense output where the body-SLIP's field is NaN although the step's end is
    finite; the kernel logged an event at a NaN state and scipy's event search
    raised a bare ValueError. Both now end as non-finite with every returned
    number finite. (The drawn start pulls on the ground, F^N < 0, so the
    contact guard is off: it would end the run at its start.)"""
    m = BodySLIP(m=0.8679573313313609, J_c=0.001)
    y0 = np.array([0.0, 0.0, -0.18500703359904147, 0.0, 3.7849853996055565, 0.0, 0.23124, 0.0])
    run = simulate(m, y0, phase="stance", t_end=1.0, rtol=0.5, atol=0.5, backend=backend,
                   disable=("contact_lost",))  # fmt: skip
    assert run.outcome.status in (Status.NON_FINITE, Status.STEP_FAILED)
    assert np.all(np.isfinite(run.y)) and np.all(np.isfinite(run.t))
    for e in run.events:
        assert np.all(np.isfinite(e.y_before)) and np.all(np.isfinite(e.y_after))


def test_kernel_ends_on_a_huge_state_past_validation():
    m = SLIP()
    y0 = m.state(z_c=0.26)
    y0[1] = 1e300
    run = _run_compiled(m.system, y0, 0, m.pack(), _options(m.system))
    assert run.status in (Status.NON_FINITE, Status.STEP_FAILED)


def test_section_map_ends_on_a_non_finite_point_past_validation():
    m = SLIP()
    rmap = ReturnMap(m, "apex")
    status, *_ = rmap.section_map(NAN_START, rmap.mode0, m.pack(), 60.0, 1e-12, 1e-13)
    assert status == Status.NON_FINITE


# --------------------------------------------------------------- 3. bounded memory


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"t_end": 1e7}, r"t_end − t0 = 1e\+07 s at dt_sample = 0.001 s"),
        ({"t_end": 1.0, "dt_sample": 1e-12}, "dt_sample = 1e-12 s"),
        ({"t_end": 2.0, "max_samples": 1000}, "max_samples = 1000"),
    ],
)
def test_sample_budget_refuses_up_front(options, message):
    with pytest.raises(ParameterError, match=message):
        simulate(SLIP(), **options)


def test_events_only_run_has_the_same_events():
    sampled = simulate(SLIP(), t_end=3.0)
    events_only = simulate(SLIP(), t_end=3.0, dt_sample=0.0)
    assert events_only.t.size == 0
    assert np.array_equal(events_only.y_start, sampled.y[0])
    assert [e.t for e in events_only.events] == [e.t for e in sampled.events]


def test_sample_buffer_grows_to_the_same_run(monkeypatch):
    """A run longer than the first buffer is run again in a larger one; the
    samples are those of a run that fitted at once."""
    sim = importlib.import_module("hopsim.hybrid.simulate")  # the module, not the function
    whole = simulate(SLIP(), t_end=3.0)
    monkeypatch.setattr(sim, "INITIAL_SAMPLES", 64)
    grown = simulate(SLIP(), t_end=3.0)
    assert np.array_equal(grown.t, whole.t) and np.array_equal(grown.y, whole.y)


def test_cli_run_events_only(tmp_path, capsys):
    out = tmp_path / "rep"
    assert main(["run", "slip-stable", "--set", "dt_sample=0", "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["steps"] > 0 and summary["initial_state"]["z_c"] > 0
    assert not (out / "figures").exists() and (out / "report.html").is_file()
    assert "figures and animation skipped" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("setting", "message"),
    [
        ("dt_sample=-1", "dt_sample = -1.0"),
        ("t_end=inf", "t_end = inf"),
        ("t_end=1e7", "max_samples"),
        ("m=1e300", "m = 1e+300 kg is out of range"),
    ],
)
def test_cli_run_refuses_absurd_settings(setting, message, tmp_path, capsys):
    out = tmp_path / "rep"
    assert main(["run", "slip-stable", "--set", setting, "--out", str(out)]) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


# --------------------------------------------------------------- CLI misuse


def test_cli_gaits_find_refuses_a_negative_tolerance(capsys):
    argv = ["gaits", "find", "slip", "--tol", "-1"]
    assert main(argv) == 2
    assert "tol = -1" in capsys.readouterr().err


def test_cli_sweep_refuses_a_reversed_range(tmp_path, capsys):
    argv = ["sweep", "basin", "--xd", "4:2:5", "--out", str(tmp_path / "s"), "--quiet"]
    assert main(argv) == 2
    assert "START must be below STOP" in capsys.readouterr().err


def test_list_into_a_closed_pipe_exits_quietly():
    script = "import sys; from hopsim.cli import main; sys.exit(main(['list']))"
    proc = subprocess.run(
        f'{sys.executable} -c "{script}" | head -1',
        shell=True,
        capture_output=True,
        text=True,
        check=True,
    )
    assert proc.stdout.count("\n") == 1
    assert "Traceback" not in proc.stderr and "BrokenPipe" not in proc.stderr


# --------------------------------------------------------------- 4. report folders


def _run(out, capsys) -> tuple[int, str]:
    code = main(["run", "slip-stable", "--no-figures", "--no-animation", "--out", str(out)])
    return code, capsys.readouterr().err


def test_out_that_is_a_file_is_refused_before_running(tmp_path, capsys):
    f = tmp_path / "some-existing-file"
    f.write_text("keep me")
    code, err = _run(f, capsys)
    assert code == 2 and "is a file" in err and "simulating" not in err
    assert f.read_text() == "keep me"
    code, err = _run(f / "sub", capsys)
    assert code == 2 and "lies under the file" in err


def test_out_that_holds_other_files_is_refused(tmp_path, capsys):
    (tmp_path / "notes.txt").write_text("mine")
    code, err = _run(tmp_path, capsys)
    assert code == 2 and "holds files but no report" in err
    assert [p.name for p in tmp_path.iterdir()] == ["notes.txt"]


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes anywhere")
def test_unwritable_out_is_refused(tmp_path, capsys):
    locked = tmp_path / "locked"
    locked.mkdir(mode=0o500)
    code, err = _run(locked / "rep", capsys)
    assert code == 2 and "cannot write into" in err


def test_failed_run_leaves_no_partial_folder(tmp_path, monkeypatch):
    import hopsim.report as report
    import hopsim.runs.summary

    def broken(*args, **kwargs):
        raise RuntimeError("disk full")

    monkeypatch.setattr(hopsim.runs.summary, "write_report", broken)
    out = tmp_path / "rep"
    with pytest.raises(RuntimeError, match="disk full"):
        report.run_scenario(scenarios.load("slip-stable"), out, figures=False, animation=False)
    assert list(tmp_path.iterdir()) == []


def test_earlier_report_is_replaced_whole(tmp_path, capsys):
    out = tmp_path / "rep"
    assert _run(out, capsys)[0] == 0
    (out / "stale.txt").write_text("from an older run")
    assert _run(out, capsys)[0] == 0
    assert (out / "summary.json").is_file() and not (out / "stale.txt").exists()
    assert [p.name for p in tmp_path.iterdir()] == ["rep"]


# --------------------------------------------------------------- 5. sweeps detect corruption


def _basin(out) -> int:
    argv = ["sweep", "basin", "--alpha", "0.35", "--xd", "2:4:4", "--z", "0.22:0.4:4"]
    argv += ["--strides", "5", "--chunk", "4", "--workers", "1", "--quiet", "--no-figures"]
    return main([*argv, "--out", str(out)])


def test_corrupted_sweep_chunk_is_recomputed(tmp_path, capsys):
    import pyarrow.parquet as pq

    from hopsim.analysis.sweep import CHUNK_DIR, RESULTS, same_table

    clean, hit = tmp_path / "clean", tmp_path / "hit"
    assert _basin(clean) == 0 and _basin(hit) == 0
    chunk = hit / CHUNK_DIR / "chunk-000002.parquet"
    data = bytearray(chunk.read_bytes())
    assert len(data) > 400
    data[8:401] = bytes(b ^ 0xFF for b in data[8:401])  # data pages; the footer intact
    chunk.write_bytes(bytes(data))
    capsys.readouterr()
    assert _basin(hit) == 0
    captured = capsys.readouterr()
    summary = json.loads(captured.out)
    assert summary["chunks_damaged"] == 1 and summary["chunks_computed"] == 1
    assert "chunk 2" in captured.err and "recomputing" in captured.err
    assert same_table(pq.read_table(hit / RESULTS), pq.read_table(clean / RESULTS))


# --------------------------------------------------------------- degenerate strides


NO_FOOTHOLD_START = {"xd_c": 5.454432991976573, "z_c": 0.3738174546547127}


@pytest.mark.parametrize("backend", ["compiled", "reference"])
def test_apex_below_touchdown_height_ends_the_stride_at_lift_off(backend):
    """The issue's run: after the lift-off the apex z_c + ż_c²/2g lies below
    r0 cos α_TD, so the leg can never be placed. Before, the run fell only when
    the COM reached the ground (t = 0.3378 s); now it ends at the lift-off."""
    m = SLIP(alpha_TD=0.2311809548196954)
    tr = simulate(m, m.state(**NO_FOOTHOLD_START), t_end=3, backend=backend)
    assert tr.outcome.status == Status.FELL and "no foothold" in tr.outcome.reason
    lo = tr.events[-1]
    assert lo.guard == "liftoff" and tr.t_final == lo.t
    y = lo.y_after
    apex = y[2] + y[3] ** 2 / (2 * m.params.g)
    assert apex < m.params.r0 * np.cos(m.params.alpha_TD)


def test_foot_below_ground_start_follows_the_lift_off_rule():
    """One rule for a start and a lift-off: the SLIP's foot may begin a flight
    below the ground if it rises above it in this flight; if it cannot, the start
    is refused and names the rule."""
    m = SLIP()
    td_height = m.params.r0 * np.cos(m.params.alpha_TD)
    rising = m.state(xd_c=3.0, z_c=td_height - 0.01, zd_c=1.0)  # apex 0.04 m above
    tr = simulate(m, rising, t_end=1.0)
    assert [e.guard for e in tr.events[:2]] == ["apex", "touchdown"]
    assert tr.events[1].y_before[3] < 0  # a touchdown on the way down
    with pytest.raises(ParameterError, match="does not rise above it"):
        simulate(m, m.state(xd_c=3.0, z_c=td_height - 0.01, zd_c=0.1), t_end=1.0)


@pytest.mark.parametrize(
    ("model", "x"),
    [
        (SLIP(), [3.0, 0.0]),  # the point: before, 60 s of free fall to NO_RETURN
        (SLIP(), [3.0, 0.1]),  # COM above ground, foot below
        (PitchingSLIP(), [3.0, 0.0, np.pi, 0.0]),  # the COM on the ground, leg up
    ],
)
def test_return_map_from_an_apex_without_foothold_falls_at_once(model, x):
    r = ReturnMap(model, "apex")(np.array(x))
    assert r.outcome.status == Status.FELL and r.T == 0.0


def test_section_lift_refuses_a_non_finite_point():
    """Found by the fuzz suite: the ASLIP touchdown lift raised a math domain error."""
    from hopsim.models import ASLIP

    m = ASLIP()
    sec = m.sections()["touchdown"]
    x = np.zeros(len(sec.coords))
    x[sec.index("theta")] = np.inf
    with pytest.raises(ParameterError, match="theta = inf"):
        sec.lift(m.state_names, x)


# --------------------------------------------------------------- more boundaries


def test_cli_run_refuses_a_tiny_dt_sample(tmp_path, capsys):
    out = tmp_path / "rep"
    assert main(["run", "slip-stable", "--set", "dt_sample=1e-12", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "dt_sample = 1e-12 s" in err and "max_samples" in err and not out.exists()


@pytest.mark.parametrize(
    ("option", "message"),
    [(["--rtol", "-1"], "rtol = -1.0"), (["--atol", "nan"], "atol = nan")],
)
def test_cli_sweep_refuses_bad_tolerances(option, message, tmp_path, capsys):
    """Before: --rtol -1 ran the whole sweep; --atol nan blamed the grid."""
    out = tmp_path / "s"
    argv = ["sweep", "basin", "--xd", "2:3:2", "--z", "0.25:0.3:2", "--quiet", "--no-figures"]
    assert main([*argv, *option, "--out", str(out)]) == 2
    assert message in capsys.readouterr().err and not out.exists()


def test_return_map_refuses_bad_tolerances_and_time_limit():
    with pytest.raises(ParameterError, match=r"rtol = -1\.0"):
        ReturnMap(SLIP(), "apex", rtol=-1.0)
    with pytest.raises(ParameterError, match="t_max = inf"):
        ReturnMap(SLIP(), "apex", t_max=np.inf)


def test_continuation_refuses_bad_input():
    from hopsim.analysis.continuation import continue_family

    with pytest.raises(ParameterError, match="z_c = nan"):
        continue_family(SLIP(), np.array([3.0, np.nan]), "xd_c")
    with pytest.raises(ParameterError, match=r"rtol = 0\.0"):
        continue_family(SLIP(), {"xd_c": 3.0, "z_c": 0.26}, "xd_c", rtol=0.0)
    with pytest.raises(ParameterError, match="tol = -1"):
        continue_family(SLIP(), {"xd_c": 3.0, "z_c": 0.26}, "xd_c", tol=-1)
    with pytest.raises(ParameterError, match="ds_min <= ds <= ds_max"):
        continue_family(SLIP(), {"xd_c": 3.0, "z_c": 0.26}, "xd_c", ds_max=np.inf)


def test_closed_loop_states_are_checked():
    from hopsim.control import HyonEmuraController, close_loop

    loop = close_loop(Monopod(), HyonEmuraController())
    with pytest.raises(ParameterError, match="xd_err_int = inf"):
        loop.state(xd_err_int=np.inf)
    y = loop.state()
    with pytest.raises(ParameterError, match="jump = nan"):
        loop.discrete_state(y, jump=np.nan)
    z0 = loop.discrete_state(y)
    z0[0] = np.nan
    with pytest.raises(ParameterError, match="discrete state z0 has jump = nan"):
        simulate(loop, y, z0=z0, t_end=0.1)


def test_exotic_studies_lift_the_upper_bounds(monkeypatch):
    from hopsim.params import UNBOUNDED_ENV, unbounded

    with pytest.raises(ParameterError, match=r"g = 2000.0 .* hopsim.params.unbounded\(\)"):
        SLIP(g=2000.0)
    with unbounded():
        m = SLIP(g=2000.0)  # a neutron-star-free but heavy planet
    assert m.params.g == 2000.0
    with pytest.raises(ParameterError, match="must be finite"), unbounded():
        SLIP(g=np.inf)  # finiteness and lower bounds stay
    monkeypatch.setenv(UNBOUNDED_ENV, "1")
    assert SLIP(m=1e5).params.m == 1e5


@pytest.mark.parametrize("name", sorted(MODELS))
def test_every_parameter_states_an_upper_bound(name):
    """Found by the fuzz suite: the ASLIP took l0 = l_nat = 1e300 m and returned
    an infinite spring energy. A model added to the registry is checked too."""
    missing = [
        f.name for f in dataclasses.fields(MODELS[name].ParamsType) if f.metadata.get("max") is None
    ]
    assert missing == [], f"{name}: no upper bound on {', '.join(missing)}"


def test_a_run_that_blows_up_returns_only_finite_samples():
    """Found by the fuzz suite: a monopod stance at rtol = atol = 0.5 blows up;
    the outcome said non_finite but the samples held NaN. They now end before it."""
    m = Monopod()
    y0 = np.array([0.0, -0.003613125, m.params.r0, 0.0, 0.0, 0.015625, 0.0, 0.0, m.params.r0, 0.0])
    tr = simulate(m, y0, phase="stance", t_end=1.0, rtol=0.5, atol=0.5)
    assert tr.outcome.status == Status.NON_FINITE
    assert np.all(np.isfinite(tr.y)) and np.all(np.isfinite(tr.t)) and len(tr.t) == len(tr.y)


@pytest.mark.parametrize("backend", ["compiled", "reference"])
def test_step_budget_ends_a_phase_on_both_backends(backend):
    """``max_steps`` bounds a phase on the scipy path too (it had no budget: a
    stiff body-SLIP start in the long fuzz run kept scipy busy for minutes); a
    tight tolerance spends a budget of 3 steps in the first stance of the
    slip-stable gait."""
    sc = scenarios.load("slip-stable")
    m = SLIP(**sc.params)
    run = simulate(m, m.state(**sc.initial), t_end=1.0, rtol=1e-13, atol=1e-13,
                   max_steps=3, backend=backend)  # fmt: skip
    assert run.outcome.status == Status.STEP_LIMIT
    assert np.all(np.isfinite(run.y))
