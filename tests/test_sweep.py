"""The sweep runner: grids, chunk files, resume after SIGKILL, mismatched
folders, and the same table serially, on local processes and on Dask."""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import io
import json
import logging
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from hopsim import ParameterError, processes
from hopsim.analysis.sweep import (
    CHUNK_DIR,
    Grid,
    Progress,
    SweepMismatch,
    _finished,
    batched,
    load_manifest,
    load_results,
    parse_values,
    run_sweep,
    same_table,
)
from hopsim.cli import main as hopsim_main
from hopsim.cli_sweep import register
from hopsim.processes import local_executor, start_early
from hopsim.studies.slip_basin import basin_task

HERE = Path(__file__).resolve().parent
# a basin grid with every outcome: converged, fell, not converged, foot below ground
GRID = Grid.product(
    alpha_TD=[0.3, 0.35], xd0=np.linspace(2.5, 3.9, 10), z0=np.linspace(0.22, 0.39, 8)
)
CONST = {"strides": 30, "tol": 1e-8}
SLOW = 0.1  # seconds per chunk of the killable sweep


def square(point: dict) -> dict:
    """A plain per-point task (no chunk form)."""
    return {"y": point["a"] ** 2 + point["c"], "label": f"b={point['b']}", "big": point["a"] > 1}


def _slow_columns(points: list[dict]) -> dict:
    time.sleep(SLOW)
    a = np.array([p["a"] for p in points])
    with np.errstate(invalid="ignore"):
        y = np.sqrt(a - 1.0)
    return {"y": y, "n": np.arange(len(points)), "sign": np.sign(a - 1.5) > 0}


@batched(_slow_columns)
def slow_task(point: dict) -> dict:
    """A chunked task slow enough to be killed halfway (NaN included: sqrt < 0)."""
    return {k: v[0] for k, v in _slow_columns([point]).items()}


KILL_GRID = Grid.product(a=np.linspace(0.0, 3.0, 16), b=[1, 2, 3, 4, 5])


def run_killable(out: str):
    """The sweep the SIGKILL test interrupts and restarts (same arguments)."""
    return run_sweep(
        slow_task, KILL_GRID, out, constants={"c": 1.0}, chunk_size=5, workers=1, progress=False
    )


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The uninterrupted serial run."""
    res = run_sweep(
        basin_task,
        GRID,
        tmp_path_factory.mktemp("ref"),
        constants=CONST,
        chunk_size=20,
        workers=1,
        progress=False,
    )
    assert res.backend == "serial" and len(res.computed) == 8
    c = res.table.to_pydict()
    assert any(c["converged"]) and any(c["fell"]) and -1 in c["status"]
    rows = zip(c["converged"], c["fell"], c["status"], strict=True)
    assert any(not a and not b and s == 0 for a, b, s in rows)
    return res.table


# --------------------------------------------------------------------------- grids and tasks


def test_grid_product_and_points():
    g = Grid.product(a=[1, 2], b=["x", "y", "z"])
    assert len(g) == 6 and g.names == ("a", "b") and g.shape == (2, 3)
    assert g.rows(0, 4) == [(1, "x"), (1, "y"), (1, "z"), (2, "x")]
    assert g.rows(4, 100) == [(2, "y"), (2, "z")]
    assert Grid.from_spec(g.spec()) == g
    p = Grid.from_points([{"a": 1.5, "b": "q"}, {"a": 2.5, "b": "r"}])
    assert len(p) == 2 and p.rows(1, 2) == [(2.5, "r")] and Grid.from_spec(p.spec()) == p
    with pytest.raises(ParameterError, match="same coordinates"):
        Grid.from_points([{"a": 1}, {"b": 2}])
    with pytest.raises(ParameterError, match="finite"):
        Grid.product(a=[float("nan")])


def test_parse_values():
    assert parse_values("0.3,0.35, 0.4") == [0.3, 0.35, 0.4]
    assert parse_values("2:4:5") == [2.0, 2.5, 3.0, 3.5, 4.0]
    assert parse_values("1,2:3:2") == [1.0, 2.0, 3.0]
    assert parse_values("7") == [7.0]
    for bad in ("2:4", "a", "1:2:0", "", "inf"):
        with pytest.raises(ParameterError):
            parse_values(bad, "--xd")


def test_plain_task_and_chunk_files(tmp_path):
    g = Grid.product(a=[0.5, 1.0, 1.5, 2.0], b=[1, 2, 3])
    res = run_sweep(
        square, g, tmp_path, constants={"c": 10.0}, chunk_size=5, workers=1, progress=False
    )
    t = res.table.to_pydict()
    assert t["index"] == list(range(12)) and t["a"][:4] == [0.5, 0.5, 0.5, 1.0]
    assert t["y"] == [a * a + 10.0 for a in t["a"]] and t["label"][1] == "b=2"
    assert t["big"] == [a > 1 for a in t["a"]]
    assert sorted(p.name for p in (tmp_path / CHUNK_DIR).iterdir()) == [
        "chunk-000000.parquet",
        "chunk-000001.parquet",
        "chunk-000002.parquet",
    ]
    assert pq.read_metadata(tmp_path / CHUNK_DIR / "chunk-000002.parquet").num_rows == 2
    assert same_table(load_results(tmp_path), res.table)
    m = load_manifest(tmp_path)
    assert m["hash"] == res.spec_hash and m["chunks"] == 3 and m["points"] == 12
    assert m["spec"]["task"] == "test_sweep:square" and m["spec"]["constants"] == {"c": 10.0}
    again = run_sweep(
        square, g, tmp_path, constants={"c": 10.0}, chunk_size=5, workers=1, progress=False
    )
    assert again.computed == [] and again.skipped == 3 and same_table(again.table, res.table)


def test_tasks_must_be_importable(tmp_path):
    with pytest.raises(ParameterError, match="module-level"):
        run_sweep(lambda p: {"y": 1}, Grid.product(a=[1]), tmp_path, progress=False)
    with pytest.raises(ParameterError, match="both as a constant and as a grid axis"):
        run_sweep(square, Grid.product(a=[1]), tmp_path, constants={"a": 1}, progress=False)


def test_mismatch_and_restart(tmp_path):
    g = Grid.product(a=[1.0, 2.0], b=[1])
    run_sweep(square, g, tmp_path, constants={"c": 0.0}, workers=1, progress=False)
    with pytest.raises(SweepMismatch, match=r"constants\.c.*choose another folder.*--restart"):
        run_sweep(square, g, tmp_path, constants={"c": 1.0}, workers=1, progress=False)
    with pytest.raises(SweepMismatch, match=r"grid\.axes\.a"):
        run_sweep(
            square,
            Grid.product(a=[1.0, 3.0], b=[1]),
            tmp_path,
            constants={"c": 0.0},
            workers=1,
            progress=False,
        )
    with pytest.raises(SweepMismatch, match="chunk_size"):
        run_sweep(square, g, tmp_path, constants={"c": 0.0}, chunk_size=1, progress=False)
    res = run_sweep(
        square, g, tmp_path, constants={"c": 1.0}, workers=1, restart=True, progress=False
    )
    assert res.computed == [0] and res.table.column("y").to_pylist() == [2.0, 5.0]
    assert load_manifest(tmp_path)["spec"]["constants"] == {"c": 1.0}


def test_damaged_chunk_is_recomputed(tmp_path):
    g = Grid.product(a=[0.5, 1.0, 1.5, 2.0], b=[1, 2])
    first = run_sweep(
        square, g, tmp_path, constants={"c": 0.0}, chunk_size=3, workers=1, progress=False
    )
    chunks = tmp_path / CHUNK_DIR
    (chunks / "chunk-000001.parquet").write_bytes(b"PAR1 torn")  # not a complete file
    (chunks / ".chunk-000002.parquet.123.tmp").write_bytes(b"left by a killed run")
    res = run_sweep(
        square, g, tmp_path, constants={"c": 0.0}, chunk_size=3, workers=1, progress=False
    )
    assert res.computed == [1] and res.skipped == 2 and same_table(res.table, first.table)
    assert not list(chunks.glob(".*.tmp"))


def test_progress_line():
    buf = io.StringIO()
    bar = Progress(1000, done=250, label="basin", stream=buf, every=0.0)
    bar.update(250)
    bar.close()
    text = buf.getvalue()
    assert text.startswith("\r") and text.endswith("\n")
    assert "500/1000 points" in text and "50.0%" in text and "points/s" in text and "ETA" in text


def test_progress_line_of_slow_points():
    """Whole scenario runs per point: the rate reads as seconds per point."""
    bar = Progress(10, label="scan", stream=io.StringIO(), every=0.0)
    bar.t0 -= 12.0  # 12 s elapsed
    bar.done = 3
    assert "4.0 s/point" in bar.line() and "points/s" not in bar.line()


# --------------------------------------------------------------------------- backends


def test_two_local_workers_same_table(tmp_path, reference):
    res = run_sweep(
        basin_task, GRID, tmp_path, constants=CONST, chunk_size=20, workers=2, progress=False
    )
    assert res.backend == "2 local processes" and sorted(res.computed) == list(range(8))
    assert same_table(res.table, reference)


def test_this_process_computes_while_the_workers_start():
    """With ``here``, the runner computes payloads itself while no submitted one
    has finished (here: a worker that only answers once this process has
    computed one), and yields every payload's result once."""
    answered = threading.Event()

    def worker(payload):
        assert answered.wait(timeout=30), "this process never computed a chunk"
        return "worker", payload[-1]

    def here(payload):
        answered.set()
        return "here", payload[-1]

    payloads = iter([(c,) for c in range(10)])
    with cf.ThreadPoolExecutor(1) as pool:
        got = list(_finished(lambda pl: pool.submit(worker, pl), payloads, 2, here=here))
    assert sorted(c for _, c in got) == list(range(10))
    assert {who for who, _ in got} == {"here", "worker"}


def test_this_process_takes_back_what_no_worker_began():
    """At the end, payloads submitted to a busy worker but not begun are
    computed here instead (each once)."""
    taken_back = threading.Event()

    def worker(payload):
        assert taken_back.wait(timeout=30), "payload 1 was never taken back"
        return "worker", payload[-1]

    def here(payload):
        if payload[-1] == 1:  # the last one taken back (newest first: 2, then 1)
            taken_back.set()
        return "here", payload[-1]

    payloads = iter([(c,) for c in range(6)])
    with cf.ThreadPoolExecutor(1) as pool:
        got = list(_finished(lambda pl: pool.submit(worker, pl), payloads, 3, here=here))
    assert sorted(got) == [("here", c) for c in range(1, 6)] + [("worker", 0)]


def test_a_chunk_failing_here_names_its_chunk():
    def here(payload):
        raise ValueError("bad point")

    busy = threading.Event()  # chunk 0 stays with the worker until the test ends
    with cf.ThreadPoolExecutor(1) as pool:
        with pytest.raises(ValueError) as err:
            list(_finished(lambda pl: pool.submit(busy.wait, 30), iter([(0,), (1,)]), 1, here=here))
        busy.set()
    assert "(in sweep chunk 1; finished chunks are kept)" in err.value.__notes__


def test_a_basin_worker_imports_only_what_it_runs():
    """A sweep worker imports the task's module and the worker side of the
    sweep: not pyarrow (the sweep's own process makes the tables), not
    scipy.integrate (exact Jacobians), not the other models; hopsim.models
    still lists every model when asked."""
    code = (
        "import sys, hopsim.studies.slip_basin, hopsim.analysis.sweep_task\n"
        "heavy = ('pyarrow', 'scipy.integrate', 'scipy.optimize', 'hopsim.analysis.sweep',\n"
        "         'hopsim.models.thumper', 'hopsim.models.aslip', 'hopsim.models.monopod')\n"
        "print(sorted(m for m in heavy if m in sys.modules))\n"
        "from hopsim.models import MODELS\n"
        "print({'slip', 'aslip', 'thumper'} <= set(MODELS), 'hopsim.models.aslip' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    loaded, models = out.stdout.splitlines()
    assert loaded == "[]"
    assert models == "True True"


def _imported(module: str) -> bool:
    return module in sys.modules


def test_a_pool_started_early_is_handed_over():
    """start_early's workers import the named module before any task; the next
    local_executor of that size is that pool, one of another size a new one."""
    start_early(1, "colorsys")
    pool = local_executor(1)
    try:
        assert pool.submit(_imported, "colorsys").result(timeout=120)
    finally:
        pool.shutdown()
    start_early(1, "colorsys")
    early = processes._early[1, "spawn"]
    other = local_executor(2)
    try:
        assert other is not early and not processes._early
        assert not other.submit(_imported, "colorsys").result(timeout=120)
    finally:
        other.shutdown()
        early.shutdown()


def test_dask_local_cluster_same_table(tmp_path, reference):
    distributed = pytest.importorskip(
        "distributed", reason="dask.distributed is not installed (pip install 'hopsim[cluster]')"
    )
    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        silence_logs=logging.ERROR,
    ) as cluster:
        res = run_sweep(
            basin_task,
            GRID,
            tmp_path,
            constants=CONST,
            chunk_size=20,
            scheduler=cluster.scheduler_address,
            progress=False,
        )
    assert res.backend.startswith("dask ") and sorted(res.computed) == list(range(8))
    assert same_table(res.table, reference)


def test_sigkill_then_resume(tmp_path):
    out = tmp_path / "killed"
    chunks = out / CHUNK_DIR
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(HERE), os.environ.get("PYTHONPATH", "")]),
    }
    code = f"import test_sweep; test_sweep.run_killable({str(out)!r})"
    proc = subprocess.Popen(
        [sys.executable, "-c", code], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE
    )
    try:
        deadline = time.monotonic() + 60.0
        while len(list(chunks.glob("chunk-*.parquet"))) < 4:
            assert proc.poll() is None, proc.stderr.read().decode()
            assert time.monotonic() < deadline, "the sweep wrote no chunks in 60 s"
            time.sleep(0.01)
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        proc.stderr.close()
    assert proc.returncode == -signal.SIGKILL
    done = {int(p.stem.split("-")[1]): p.stat() for p in chunks.glob("chunk-*.parquet")}
    assert 4 <= len(done) < 16, "killed too late to test resuming"
    assert not (out / "results.parquet").exists()

    res = run_killable(str(out))  # the same arguments again
    assert res.skipped == len(done)
    assert sorted(res.computed) == sorted(set(range(16)) - set(done))  # finished ones reused
    for c, st in done.items():
        now = (chunks / f"chunk-{c:06d}.parquet").stat()
        assert (now.st_ino, now.st_mtime_ns) == (st.st_ino, st.st_mtime_ns)
    assert not list(chunks.glob(".*.tmp"))
    whole = run_sweep(
        slow_task,
        KILL_GRID,
        tmp_path / "whole",
        constants={"c": 1.0},
        chunk_size=5,
        workers=1,
        progress=False,
    )
    assert np.isnan(whole.table.column("y").to_numpy()).sum() == 25
    assert same_table(res.table, whole.table) and same_table(load_results(out), whole.table)
    assert not whole.table.equals(res.table)  # Table.equals: NaN != NaN; same_table is bitwise


# --------------------------------------------------------------------------- command line


def test_cli(tmp_path, capsys):
    out = tmp_path / "cli"
    argv = [
        "basin",
        "--alpha",
        "0.35",
        "--xd",
        "2.8:3.2:3",
        "--z",
        "0.25,0.3",
        "--workers",
        "1",
        "--chunk",
        "4",
        "--out",
        str(out),
        "--quiet",
        "--no-figures",
    ]
    assert hopsim_main(["sweep", *argv]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["points"] == 6 and s["chunks"] == 2 and s["chunks_computed"] == 2
    assert s["converged"] >= 1 and s["per_alpha"][0]["alpha_TD"] == 0.35
    assert json.loads((out / "summary.json").read_text()) == s
    assert (
        hopsim_main(["sweep", *argv]) == 0
        and json.loads(capsys.readouterr().out)["chunks_reused"] == 2
    )
    changed = [*argv[:6], "0.25,0.31", *argv[7:]]
    assert hopsim_main(["sweep", *changed]) == 2
    assert "choose another folder" in capsys.readouterr().err
    assert hopsim_main(["sweep", *changed, "--restart"]) == 0
    assert json.loads(capsys.readouterr().out)["chunks_computed"] == 2
    assert hopsim_main(["sweep", *argv[:4], "2:4", *argv[5:]]) == 2
    assert "START:STOP:COUNT" in capsys.readouterr().err


def test_register_adds_sweep_subcommand():
    ap = argparse.ArgumentParser(prog="hopsim")
    register(ap.add_subparsers(dest="command", required=True))
    args = ap.parse_args(["sweep", "basin", "--out", "x", "--scheduler", "tcp://h:8786"])
    assert callable(args.func) and args.scheduler == "tcp://h:8786" and args.strides == 30
