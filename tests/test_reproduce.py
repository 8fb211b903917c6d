"""``hopsim reproduce``: statuses, resume, a failed scenario, and index.html in Chromium."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from browser import Browser, chromium

from hopsim import reproduce as rp
from hopsim.claims import DIFFERS, EXPLAINED, REPRODUCES
from hopsim.cli import main

PATTERN = "slip-unstable*"  # two short scenarios: a simulation and a gait search


def rows(*verdicts: str) -> list[dict]:
    return [{"verdict": v} for v in verdicts]


def test_status_of_rows():
    assert rp.status_of(rows(REPRODUCES, REPRODUCES)) == REPRODUCES
    assert rp.status_of(rows(REPRODUCES, EXPLAINED)) == rp.EXPLAINED
    assert rp.status_of(rows(EXPLAINED, DIFFERS)) == rp.UNEXPLAINED


def test_select_patterns():
    assert rp.select("slip-unstable*") == ["slip-unstable", "slip-unstable-gait"]
    assert rp.select("slip-stable, hopper-d*") == ["hopper-damped", "slip-stable"]
    with pytest.raises(rp.ParameterError, match="no scenario matches"):
        rp.select("nothing-*")


@pytest.fixture(scope="module")
def folder(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("reproduction")
    assert main(["reproduce", "--only", PATTERN, "--out", str(out), "--no-animation"]) == 0
    return out


def test_one_row_per_scenario(folder):
    record = json.loads((folder / rp.RECORD).read_text())
    names = [e["scenario"] for e in record["scenarios"]]
    assert names == rp.select(PATTERN)
    for e in record["scenarios"]:
        assert e["status"] in rp.STATUSES and e["status"] != rp.FAILED
        assert (folder / e["report"]).exists() and e["wall_s"] > 0
    assert sum(record["counts"].values()) == len(names)


def test_resume_keeps_finished_and_records_failures(folder, monkeypatch, capsys):
    """A second run keeps both finished scenarios; a raising one is recorded as failed."""
    import hopsim.report

    def boom(*args, **kwargs):
        raise RuntimeError("no such luck")

    monkeypatch.setattr(hopsim.report, "run_scenario", boom)
    before = json.loads((folder / rp.RECORD).read_text())["scenarios"]
    only = f"{PATTERN},hopper-damped"
    assert main(["reproduce", "--only", only, "--out", str(folder), "--quiet"]) == 0
    assert "hopper-damped: failed (RuntimeError: no such luck)" in capsys.readouterr().out
    after = {e["scenario"]: e for e in json.loads((folder / rp.RECORD).read_text())["scenarios"]}
    assert [after[e["scenario"]] for e in before] == before
    assert after["hopper-damped"]["status"] == rp.FAILED
    assert "no such luck" in (folder / rp.INDEX).read_text()


def test_index_in_chromium(folder):
    if chromium() is None:
        pytest.skip("chromium is not installed (apt-get install chromium; .ci/run installs it)")
    with Browser() as browser:
        page = browser.load(
            folder / rp.INDEX,
            "Array.from(document.querySelectorAll('table.index tbody tr'))"
            ".map(tr => tr.querySelector('a')?.getAttribute('href') ?? null)",
        )
    record = json.loads((folder / rp.RECORD).read_text())
    assert page.errors == []
    assert page.value == [e["report"] for e in record["scenarios"]]  # one row per scenario
    assert all((folder / href).exists() for href in page.value if href)
