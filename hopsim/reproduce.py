"""The whole reproduction: every scenario run into one folder, judged and indexed.

``reproduce(names, out)`` runs each scenario into ``out/NAME/`` (its report
folder, with ``report.html``), and keeps ``out/reproduction.json`` and
``out/index.html`` up to date after every scenario: one entry per scenario
with its status, its worst relative difference, its wall time and the link to
its page. Resumable: a scenario already finished in ``out`` (not failed, its
summary there, and the scenario unchanged since) is kept, not run again.

A scenario's status follows from the verdicts of its thesis rows
(:mod:`hopsim.claims`): ``reproduces`` when every row reproduces,
``differs, explained`` when some rows differ and each names its reason,
``differs, unexplained`` when any row differs without one, and ``failed`` when
the run raised (its error is recorded).
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import fnmatch
import hashlib
import json
import logging
import os
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from . import __version__, scenarios
from . import report as reports
from .analysis.sweep import Progress, local_executor
from .claims import DIFFERS, EXPLAINED, REPRODUCES
from .html_report import PAGE, environment
from .params import ParameterError
from .runs.summary import rows_of

RECORD = "reproduction.json"
INDEX = "index.html"
UNEXPLAINED, FAILED = "differs, unexplained", "failed"
STATUSES = (REPRODUCES, EXPLAINED, UNEXPLAINED, FAILED)
# status → (css class, mark), as the thesis rows of report.html
MARKS = {
    REPRODUCES: ("ok", "✓"),
    EXPLAINED: ("explained", "⚠"),
    UNEXPLAINED: ("differs", "✗"),
    FAILED: ("failed", "‼"),
}


def select(pattern: str | None) -> list[str]:
    """The scenario names matching ``pattern`` (shell wildcards; several
    patterns separated by commas); all of them without one."""
    names = scenarios.names()
    if not pattern:
        return names
    chosen = [n for n in names if any(fnmatch.fnmatch(n, p.strip()) for p in pattern.split(","))]
    if not chosen:
        raise ParameterError(f"no scenario matches {pattern!r}; see 'hopsim list'")
    return chosen


def digest(name: str) -> str:
    """A fingerprint of the scenario as loaded: a changed scenario file runs again."""
    return hashlib.sha256(repr(scenarios.load(name)).encode()).hexdigest()[:16]


def status_of(rows: list[dict[str, Any]]) -> str:
    """The scenario's status from the verdicts of its rows."""
    verdicts = {r["verdict"] for r in rows}
    if DIFFERS in verdicts:
        return UNEXPLAINED
    return EXPLAINED if EXPLAINED in verdicts else REPRODUCES


def _entry(name: str, status: str, seconds: float, **fields: Any) -> dict[str, Any]:
    """One scenario's line of the reproduction; every line has the same keys."""
    sc = scenarios.load(name)
    return {
        "scenario": name,
        "title": sc.title,
        "source": sc.source,
        "kind": sc.kind,
        "status": status,
        "rows": 0,
        "verdicts": None,
        "worst_rel_diff": None,
        "worst_quantity": None,
        "reasons": [],
        "unexplained": [],
        "error": None,
        "wall_s": round(seconds, 2),
        "report": None,
        "digest": digest(name),
        **fields,
    }


def entry_of(name: str, summary: dict[str, Any], seconds: float) -> dict[str, Any]:
    """The line of a finished scenario, from its summary."""
    rows = rows_of(summary)
    # over rows that compare with a value (a bound's relative margin is no difference)
    valued = [r for r in rows if r["claim"] == "value" and r["rel_diff"] is not None]
    worst = max(valued, key=lambda r: r["rel_diff"], default=None)
    return _entry(
        name,
        status_of(rows),
        seconds,
        rows=len(rows),
        verdicts=summary["verdicts"],
        worst_rel_diff=worst["rel_diff"] if worst else None,
        worst_quantity=worst["quantity"] if worst else None,
        reasons=sorted({r["reason"] for r in rows if r["verdict"] == EXPLAINED}),
        unexplained=[r["quantity"] for r in rows if r["verdict"] == DIFFERS],
        report=f"{name}/{PAGE}",
    )


def failed_entry(name: str, error: str, seconds: float) -> dict[str, Any]:
    """The line of a scenario whose run raised."""
    return _entry(name, FAILED, seconds, error=error)


def run_one(name: str, out: str, animation: bool) -> dict[str, Any]:
    """Run scenario ``name`` into ``out/name`` and return its entry; an error
    becomes a failed entry (so a worker process never raises)."""
    t0 = time.perf_counter()
    try:
        rep = reports.run_scenario(scenarios.load(name), Path(out) / name, animation=animation)
    except Exception as exc:
        return failed_entry(name, f"{type(exc).__name__}: {exc}", time.perf_counter() - t0)
    return entry_of(name, rep.summary, time.perf_counter() - t0)


def load_record(out: Path) -> dict[str, Any]:
    """``out/reproduction.json``, or an empty record."""
    path = out / RECORD
    return json.loads(path.read_text()) if path.exists() else {"scenarios": []}


def kept(out: Path, record: dict[str, Any], names: list[str]) -> dict[str, dict[str, Any]]:
    """The entries of ``names`` that need no new run: finished, their summary
    in ``out``, and their scenario unchanged."""
    return {
        e["scenario"]: e
        for e in record["scenarios"]
        if e["scenario"] in names
        and e["status"] != FAILED
        and (out / e["scenario"] / "summary.json").exists()
        and e["digest"] == digest(e["scenario"])
    }


def write_record(out: Path, entries: dict[str, dict[str, Any]], elapsed: float) -> None:
    """``reproduction.json`` and ``index.html``, from the entries so far."""
    rows = [entries[n] for n in sorted(entries)]
    record = {
        "hopsim": __version__,
        "counts": {s: sum(e["status"] == s for e in rows) for s in STATUSES},
        "elapsed_s": round(elapsed, 1),
        "scenarios": rows,
    }
    _write_atomic(out / RECORD, json.dumps(record, indent=2, allow_nan=False) + "\n")
    page = environment().get_template("index.html.j2").render(record=record, marks=MARKS)
    _write_atomic(out / INDEX, page)


def _write_atomic(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


@contextlib.contextmanager
def _quiet_stages() -> Iterator[None]:
    """Mute the per-stage log lines of runs in this process (the bar shows progress)."""
    log = logging.getLogger("hopsim")
    level = log.level
    log.setLevel(logging.WARNING)
    try:
        yield
    finally:
        log.setLevel(level)


def _results(
    names: list[str], out: Path, animation: bool, workers: int
) -> Iterator[dict[str, Any]]:
    """Each scenario's entry as it finishes: in this process, or on ``workers``
    spawned processes (a worker that dies fails its scenario)."""
    if workers <= 1 or len(names) <= 1:
        with _quiet_stages():
            for name in names:
                yield run_one(name, str(out), animation)
        return
    with local_executor(min(workers, len(names))) as pool:
        started = {pool.submit(run_one, n, str(out), animation): n for n in names}
        for fut in cf.as_completed(started):
            try:
                yield fut.result()
            except Exception as exc:  # the worker process itself broke
                yield failed_entry(started[fut], f"{type(exc).__name__}: {exc}", 0.0)


def describe(entry: dict[str, Any]) -> str:
    """One finished scenario in a line: status, worst difference, wall time."""
    worst = entry["worst_rel_diff"]
    diff = "" if worst is None else f", worst rel. diff {100 * worst:.3g} %"
    detail = f" ({entry['error']})" if entry["status"] == FAILED else diff
    return f"{entry['scenario']}: {entry['status']}{detail}, {entry['wall_s']:.1f} s"


def reproduce(
    names: list[str],
    out: Path,
    workers: int = 1,
    animation: bool = True,
    progress: bool = True,
    report: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """Run ``names`` into ``out`` (keeping the finished ones) and return the
    record; ``report`` is told one line per scenario as it finishes."""
    if workers < 1:
        raise ParameterError(f"--workers must be >= 1, got {workers}")
    t0 = time.perf_counter()
    out.mkdir(parents=True, exist_ok=True)
    previous = load_record(out)
    entries = {e["scenario"]: e for e in previous["scenarios"]}
    done = kept(out, previous, names)
    entries.update(done)
    pending = [n for n in names if n not in done]
    write_record(out, entries, 0.0)
    bar = Progress(len(names), len(done), "reproduce", enabled=progress, unit="scenarios")
    try:
        for entry in _results(pending, out, animation, workers):
            entries[entry["scenario"]] = entry
            write_record(out, entries, time.perf_counter() - t0)
            if report is not None:
                if progress:
                    sys.stderr.write("\r\033[K")
                report(describe(entry))
            bar.update(1)
    finally:
        bar.close()
    write_record(out, entries, time.perf_counter() - t0)
    return load_record(out)
