"""The page a person opens in a browser: ``report.html`` of a report folder.

The page is rendered from the finished folder alone, its ``summary.json`` and
the files that summary lists, so one function serves every kind of scenario:
title and source, the outcome and its reason, the thesis-vs-ours rows with
their verdicts, the parameters and starts, every figure, the animation and
links to the data files. Images are linked relative to the page, so the folder
is what one shares. The templates live in ``hopsim/templates`` (Jinja2).
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from jinja2 import Environment, PackageLoader

from .claims import DIFFERS, EXPLAINED, REPRODUCES

PAGE = "report.html"

# verdict → (css class, mark) of a thesis row
MARKS = {REPRODUCES: ("ok", "✓"), EXPLAINED: ("explained", "⚠"), DIFFERS: ("differs", "✗")}

# summary keys shown as name/value tables, with their headings
SETTINGS = (
    ("parameters", "Parameters"),
    ("initial_state", "Start"),
    ("disturbance", "Disturbance of the start"),
    ("run", "Run options"),
    ("controller", "Controller"),
    ("section", "Poincaré section"),
)
RESULTS = (("metrics", "Metrics"),)

BOUNDS = {"upper": "≤", "lower": "≥"}


def environment() -> Environment:
    """The Jinja2 environment of hopsim's page templates (HTML-escaped)."""
    env = Environment(
        loader=PackageLoader("hopsim", "templates"),
        autoescape=True,
        trim_blocks=True,
        lstrip_blocks=True,
    )
    env.filters["num"] = number
    env.filters["pct"] = percent
    return env


def number(x: Any) -> str:
    """A number to six significant digits; "—" for none; anything else as text."""
    if x is None:
        return "—"
    if isinstance(x, bool) or not isinstance(x, int | float):
        return x if isinstance(x, str) else json.dumps(x, ensure_ascii=False)
    return f"{x:.6g}" if math.isfinite(x) else str(x)


def percent(x: float | None) -> str:
    """A relative difference as a percentage; "—" for none."""
    return "—" if x is None else f"{100 * x:.3g} %"


def thesis_cell(row: dict[str, Any]) -> str:
    """What the thesis states: its number, a bound, or the qualitative claim."""
    if row["thesis_kind"] == "claim":
        return row["claim"]
    return f"{BOUNDS.get(row['claim'], '')} {number(row['thesis'])}".strip()


def difference_cell(row: dict[str, Any]) -> str:
    """The relative difference from a printed value; the absolute one from a
    bound (its margin); none for a qualitative claim."""
    if row["claim"] == "value" and row["rel_diff"] is not None:
        return percent(row["rel_diff"])
    return number(row["abs_diff"])


def table_row(row: dict[str, Any]) -> dict[str, Any]:
    """A thesis-vs-ours row with its cells as the page shows them."""
    css, mark = MARKS[row["verdict"]]
    return {
        **row,
        "thesis_cell": thesis_cell(row),
        "difference": difference_cell(row),
        "css": css,
        "mark": mark,
    }


def row_groups(summary: dict[str, Any]) -> list[tuple[str, list[dict[str, Any]]]]:
    """The thesis rows grouped as the summary nests them: its own, then each
    gait's and each variant's under its label (the rows of ``report.rows_of``)."""
    groups = [("", summary.get("comparison", []))]
    for part in (*summary.get("gaits", []), *summary.get("variants", [])):
        groups.append((part["label"], part["comparison"]))
    return [(label, [table_row(r) for r in rows]) for label, rows in groups if rows]


def outcome_lines(summary: dict[str, Any]) -> list[str]:
    """The outcome of the run (or of each gait, variant or family) in words."""
    lines = []
    if "outcome" in summary:
        as_thesis = "as in the thesis" if summary["outcome_as_thesis"] else "DIFFERS from it"
        lines.append(
            f"{summary['outcome']['reason']}; {summary['steps']} steps. "
            f"Thesis outcome: {summary['expected_status']} ({as_thesis})."
        )
    if "open_loop_outcome" in summary:
        lines.append(f"Open loop from the same start: {summary['open_loop_outcome']['reason']}.")
    for g in summary.get("gaits", []):
        kind = "stable" if g["stable"] else "unstable"
        thesis = {None: "", True: ", as in the thesis", False: ", DIFFERS from the thesis"}
        lines.append(
            f"{g['label']}: {g['message']}; {kind} (max |λ| without the trivial one "
            f"{number(g['max_abs_without_trivial'])}{thesis[g['stability_as_thesis']]})."
        )
    for v in summary.get("variants", []):
        lines.append(f"{v['label']}: {v['outcome']['reason']}, {v['steps']} steps.")
    if "family" in summary:
        f = summary["family"]
        count = f.get("n_points", f.get("n_gaits"))
        lines.append(f"Gait family: {count} gaits, {f.get('n_stable', '?')} stable.")
    return lines


def name_value_tables(
    summary: dict[str, Any], keys: Iterable[tuple[str, str]]
) -> list[tuple[str, dict[str, Any]]]:
    """The summary's ``keys`` that hold something, as (heading, mapping)."""
    tables = []
    for key, heading in keys:
        value = summary.get(key)
        if isinstance(value, dict) and value:
            tables.append((heading, value))
        elif value not in (None, "", {}):
            tables.append((heading, {key: value}))
    return tables


def gait_starts(summary: dict[str, Any]) -> list[tuple[str, dict[str, Any]]]:
    """Each gait's reduced state, with the coordinates its search held."""
    return [
        (f"Gait “{g['label']}” (held: {', '.join(g['held']) or 'nothing'})", g["reduced_state"])
        for g in summary.get("gaits", [])
    ]


def basin_rows(summary: dict[str, Any]) -> list[dict[str, Any]]:
    """The per-touchdown-angle rows of a basin scenario (its flat columns)."""
    rows = summary.get("basin", {}).get("per_alpha", [])
    return [{k: v for k, v in r.items() if not isinstance(v, dict | list)} for r in rows]


def figure_groups(files: list[str]) -> list[tuple[str, list[str]]]:
    """The PNG figures, grouped by their folder (one per gait in a gait scenario)."""
    groups: dict[str, list[str]] = {}
    for f in files:
        if f.endswith(".png"):
            groups.setdefault(str(Path(f).parent), []).append(f)
    return list(groups.items())


def caption(path: str) -> str:
    """A figure's name in words: ``figures/phase_planes.png`` → "phase planes"."""
    return Path(path).stem.replace("_", " ")


def data_links(folder: Path, files: list[str]) -> list[dict[str, Any]]:
    """Links to the report's data files (not its images) with their sizes, and
    to the page of each sub-report (a comparison's variants)."""
    links = []
    for f in files:
        if f.endswith((".png", ".gif")) or f == PAGE:
            continue
        path = folder / f
        size = path.stat().st_size if path.is_file() else None
        links.append({"href": f, "size": size})
        page = Path(f).parent / PAGE
        if Path(f).name == "summary.json" and f != "summary.json" and (folder / page).exists():
            links.append({"href": str(page), "size": None})
    return links


def context(folder: Path, description: str = "") -> dict[str, Any]:
    """Everything ``report.html.j2`` shows, read from the finished ``folder``,
    with the scenario's ``description``."""
    summary = json.loads((folder / "summary.json").read_text())
    files = summary.get("files", [])
    return {
        "s": summary,
        "description": description,
        "outcome": outcome_lines(summary),
        "groups": row_groups(summary),
        "basin": basin_rows(summary),
        "settings": name_value_tables(summary, SETTINGS) + gait_starts(summary),
        "results": name_value_tables(summary, RESULTS),
        "figures": [(g, [(f, caption(f)) for f in fs]) for g, fs in figure_groups(files)],
        "animations": [f for f in files if f.endswith(".gif")],
        "data": data_links(folder, files),
        "marks": MARKS,
    }


def write_report(folder: Path, description: str = "") -> Path:
    """Render ``folder/report.html`` from the folder's summary and files and
    the scenario's ``description``."""
    page = folder / PAGE
    template = environment().get_template("report.html.j2")
    page.write_text(template.render(context(folder, description)))
    return page
