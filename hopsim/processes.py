"""Local worker processes: a ``spawn`` pool, startable before the heavy imports.

A spawned worker is a new interpreter that imports numpy, numba and the task's
modules and loads its compiled kernels, about a second of work. A command
that will run a sweep on local processes calls :func:`start_early` first
thing, so the workers do that while the command itself imports the same
modules; :func:`local_executor` then hands that pool over instead of starting
another. If the task's module defines ``warm_up()``, the workers call it after
the import, so that they also load the task's compiled kernels (numba's own
start, a few tenths of a second) before the first task arrives. This module
imports only the standard library, so calling it costs the command nothing.
"""

from __future__ import annotations

import atexit
import concurrent.futures as cf
import gc
import importlib
import multiprocessing
import os
import threading
import time

from .params import ParameterError

_early: dict[tuple[int, str], cf.ProcessPoolExecutor] = {}  # started by start_early


def _worker_init(parent: int) -> None:
    """Worker initializer: exit when the process that started the pool is gone
    (killed), so that no orphaned worker keeps computing; and at exit skip the
    interpreter's final garbage collection (a few tenths of a second with
    numba loaded, which the pool's owner would wait for: a worker's results
    have been sent by then)."""
    atexit.register(gc.freeze)

    def watch() -> None:
        while True:
            if os.getppid() != parent:
                os._exit(1)
            time.sleep(0.5)

    threading.Thread(target=watch, daemon=True, name="hopsim-worker-watchdog").start()


def _new_pool(workers: int, context: str) -> cf.ProcessPoolExecutor:
    if context not in ("spawn", "forkserver"):
        raise ParameterError(f"start method must be 'spawn' or 'forkserver', got {context!r}")
    ctx = multiprocessing.get_context(context)
    init = _worker_init if context == "spawn" else None
    return cf.ProcessPoolExecutor(
        max_workers=workers, mp_context=ctx, initializer=init, initargs=(os.getpid(),)
    )


def local_executor(workers: int, context: str = "spawn") -> cf.ProcessPoolExecutor:
    """A process pool of ``workers`` processes (``spawn`` or ``forkserver``; not
    ``fork``: numba and ``fork`` do not mix): the one :func:`start_early`
    started with that size, else a new one. Pools started early with another
    size are shut down."""
    pool = _early.pop((workers, context), None)
    for other in _early.values():
        other.shutdown(wait=False, cancel_futures=True)
    _early.clear()
    return pool if pool is not None else _new_pool(workers, context)


def _import(module: str) -> None:
    warm_up = getattr(importlib.import_module(module), "warm_up", None)
    if warm_up is not None:
        warm_up()


def start_early(workers: int, module: str, context: str = "spawn") -> None:
    """Start ``workers`` pool processes now, each importing ``module`` (the
    task's) and calling its ``warm_up()`` if it has one, for the next
    :func:`local_executor` of that size to take over."""
    if workers < 1 or (workers, context) in _early:
        return
    pool = _early[workers, context] = _new_pool(workers, context)
    for _ in range(workers):  # a spawn pool starts one process per submission
        pool.submit(_import, module)
