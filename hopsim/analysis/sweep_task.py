"""The worker side of a sweep (:mod:`.sweep`): tasks, their chunk form, and
the evaluation of one chunk.

A worker process imports this module and the task's own, nothing of the
runner: it returns a chunk's columns as arrays and lists, and the process that
runs the sweep turns them into a table and writes it. So a worker does not
load pyarrow (about a tenth of a second of its start-up).
"""

from __future__ import annotations

import importlib
import time
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from ..params import ParameterError

INDEX = "index"  # column of the point's position in the grid


def batched(batch: Callable[[list[dict]], Mapping[str, Any]]):
    """Decorator: give a point task its chunk form ``batch(points) -> columns``.

    The runner calls ``batch`` once per chunk; it must return, for every result
    name, an array with one entry per point, equal to what the task gives."""

    def attach(task: Callable[[dict], dict]) -> Callable[[dict], dict]:
        task.batch = batch  # type: ignore[attr-defined]
        return task

    return attach


def task_path(task: Callable | str) -> str:
    """``module:qualname`` of a module-level task (checked importable)."""
    if isinstance(task, str):
        path = task
    else:
        mod, qual = getattr(task, "__module__", None), getattr(task, "__qualname__", "")
        if not mod or "<" in qual or mod == "__main__":
            raise ParameterError(
                f"sweep tasks must be module-level functions of an importable module "
                f"(workers import them by name), got {task!r}"
            )
        path = f"{mod}:{qual}"
    fn = _resolve(path)
    if not isinstance(task, str) and fn is not task:
        raise ParameterError(f"{path} does not name the task {task!r}")
    return path


_TASKS: dict[str, Callable] = {}


def _resolve(path: str) -> Callable:
    if path not in _TASKS:
        mod, _, qual = path.partition(":")
        try:
            obj: Any = importlib.import_module(mod)
            for part in qual.split("."):
                obj = getattr(obj, part)
        except (ImportError, AttributeError) as exc:
            raise ParameterError(f"cannot import the sweep task {path!r}: {exc}") from exc
        if not callable(obj):
            raise ParameterError(f"sweep task {path!r} is not callable")
        _TASKS[path] = obj
    return _TASKS[path]


def _column(name: str, values: Any, n: int) -> np.ndarray | list:
    """``values`` as a 1-D array or a list of Python scalars, checked to hold
    one entry per point."""
    if isinstance(values, np.ndarray):
        if values.ndim != 1:
            raise ValueError(f"sweep task returned {name!r} of shape {values.shape}, not 1-D")
    else:
        values = [v.item() if isinstance(v, np.generic) else v for v in values]
    if len(values) != n:
        raise ValueError(f"sweep task returned {len(values)} values of {name!r} for {n} points")
    return values


def run_chunk(payload: tuple) -> tuple[int, dict[str, np.ndarray | list], float]:
    """Evaluate one chunk; returns (chunk, columns, seconds), the columns the
    point index, the grid coordinates and the task's results
    (:func:`~hopsim.analysis.sweep.chunk_table` makes them a table)."""
    path, constants, names, rows, start, chunk = payload
    t0 = time.perf_counter()
    task = _resolve(path)
    points = [{**constants, **dict(zip(names, row, strict=True))} for row in rows]
    batch = getattr(task, "batch", None)
    if batch is not None:
        cols = dict(batch(points))
    else:
        results = [task(pt) for pt in points]
        keys = list(results[0]) if results else []
        for i, r in enumerate(results):
            if list(r) != keys:
                raise ValueError(
                    f"sweep task {path} returned keys {list(r)} at point {start + i}, "
                    f"{keys} at point {start}"
                )
        cols = {k: [r[k] for r in results] for k in keys}
    n = len(rows)
    clash = sorted(set(cols) & {INDEX, *names})
    if clash:
        raise ValueError(f"sweep task {path} returned columns named like the grid: {clash}")
    out: dict[str, np.ndarray | list] = {INDEX: np.arange(start, start + n, dtype=np.int64)}
    for j, name in enumerate(names):
        out[name] = [row[j] for row in rows]
    for k, v in cols.items():
        out[k] = _column(k, v, n)
    return chunk, out, time.perf_counter() - t0
