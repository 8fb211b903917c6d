"""A scenario kind: how a scenario of that ``kind`` is checked, run and shown.

Each kind is one module of :mod:`hopsim.runs` that defines ``KIND``; the
registry :data:`hopsim.runs.KINDS` lists them, the scenario loader checks a
scenario's tables with its kind's rules and hooks, the report runs it with
:attr:`Kind.run`, and the command line prints :attr:`Kind.show` of the summary.
A new kind is one module plus its scenario files.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ..scenarios import Scenario
    from .summary import Report

# run(scenario, out, backend, figures, animation) -> the report written into out
Runner = Callable[["Scenario", Path, str, bool, bool], "Report"]


def _unchanged(data: dict[str, Any], source: str) -> dict[str, Any]:
    return data


def _no_check(options: dict[str, Any], where: str, model: type) -> None:
    return None


@dataclass(frozen=True)
class Kind:
    """``name``: the scenario's ``kind``; ``run``: writes its report folder;
    ``show``: the lines the command line prints of its summary.

    Loading rules: ``table`` — the kind reads its own ``[name]`` table of
    options (``needs_table``: and it must be there), checked by ``check``
    (options, where, model class) when the scenario loads; ``gaits`` — it
    reads ``[[gait]]`` tables (``needs_gaits``: at least one); ``variants`` —
    it runs ``[[variant]]`` scenarios (its own tables are not one run's);
    ``prepare`` — rewrites the
    scenario's table before the common parsing (raise on what is missing)."""

    name: str
    run: Runner
    show: Callable[[dict[str, Any]], list[str]]
    table: bool = False
    needs_table: bool = False
    gaits: bool = False
    needs_gaits: bool = False
    variants: bool = False
    prepare: Callable[[dict[str, Any], str], dict[str, Any]] = _unchanged
    check: Callable[[dict[str, Any], str, type], None] = _no_check
