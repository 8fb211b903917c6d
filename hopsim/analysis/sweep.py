"""Parameter sweeps in chunks, in parallel, with resume.

A sweep evaluates a *task* at every point of a :class:`Grid` (the cartesian
product of named axes, or an explicit list of points). A task is a module-level
function ``task(point: dict) -> dict`` of floats, ints, bools or strings; it may
carry a vectorised form ``task.batch(points: list[dict]) -> dict[str, array]``
(columns, one entry per point; see :func:`batched`) which the runner then calls
once per chunk, so compiled code can run the whole chunk in one loop.

The points are cut into chunks of ``chunk_size`` (the last one shorter) that run

* serially in this process (``workers=1``),
* on local processes (``workers=N``: this one and a ``spawn`` pool of N − 1
  workers, :mod:`hopsim.processes`, which a command may start before its own
  imports; this process computes chunks while the workers start, and every
  worker loads the compiled kernels from the kernel cache,
  :mod:`hopsim.hybrid.kernel_cache`, and keeps them; a worker imports the
  task's module and :mod:`.sweep_task`, not this one, and sends back columns,
  which this process makes tables and writes),
* on a Dask cluster (``scheduler="tcp://host:port"``; ``hopsim`` must be
  importable on the workers),
* or on any ``concurrent.futures.Executor`` passed as ``executor``.

Results folder (``out``)::

    manifest.json          the sweep spec (task, grid, constants, chunking) and its hash
    chunks/chunk-000012.parquet   one file per finished chunk
    results.parquet        all chunks in point order, written at the end

A chunk file is written under a temporary name and renamed into place when it is
complete, so a run killed at any moment (even by SIGKILL) never leaves a partial
chunk behind under its final name; its SHA-256 then goes into the manifest
(``chunk_sha256``, rewritten at most every :data:`MANIFEST_EVERY` seconds and at
the end; the manifest is synced to disk, chunk files are not: the check below
also finds a chunk torn by a crash of the machine). Started again with the same
spec, a sweep skips every chunk whose file is intact (its checksum matches, or,
for a chunk whose checksum was not recorded yet, it reads back whole) and
computes the rest: a corrupted chunk is reported on the ``hopsim`` logger and
recomputed, never trusted and never fatal. The combined table, replaced
atomically, equals that of an uninterrupted run. A different spec on the same
folder raises :class:`SweepMismatch` (choose another folder, or ``restart=True`` /
``--restart`` to discard the old results).
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import fcntl
import hashlib
import json
import logging
import math
import os
import sys
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any, TextIO

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from ..params import ParameterError
from ..processes import local_executor
from .sweep_task import INDEX, run_chunk, task_path
from .sweep_task import batched as batched  # re-exported: a task module may take it from here

FORMAT = "hopsim-sweep/1"
MANIFEST = "manifest.json"
RESULTS = "results.parquet"
CHUNK_DIR = "chunks"
LOCK = ".lock"
_META_HASH = b"hopsim.sweep.hash"
_META_CHUNK = b"hopsim.sweep.chunk"
MANIFEST_EVERY = 1.0  # s between rewrites of the manifest's chunk checksums

Scalar = float | int | str | bool
log = logging.getLogger("hopsim")


class SweepMismatch(ParameterError):
    """The results folder holds a different sweep."""


# --------------------------------------------------------------------------- grids


def _scalar(v: Any) -> Scalar:
    if isinstance(v, np.generic):
        v = v.item()
    if isinstance(v, bool | int | str):
        return v
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ParameterError(f"grid values must be finite, got {v!r}")
        return v
    raise ParameterError(f"grid values must be numbers or strings, got {v!r}")


@dataclass(frozen=True)
class Grid:
    """Points of a sweep, each a dict ``{name: value}``.

    ``Grid.product(a=[...], b=[...])``: the cartesian product, last axis fastest.
    ``Grid.from_points([{...}, ...])``: an explicit list (all with the same names).
    """

    names: tuple[str, ...]
    axes: tuple[tuple[Scalar, ...], ...] | None = None
    points: tuple[tuple[Scalar, ...], ...] | None = None

    @classmethod
    def product(
        cls, axes: Mapping[str, Sequence[Any]] | None = None, **more: Sequence[Any]
    ) -> Grid:
        named = {**(axes or {}), **more}
        if not named:
            raise ParameterError("a grid needs at least one axis")
        values = []
        for name, vals in named.items():
            vals = tuple(_scalar(v) for v in np.atleast_1d(np.asarray(vals, dtype=object)))
            if not vals:
                raise ParameterError(f"axis {name!r} has no values")
            values.append(vals)
        return cls(tuple(named), axes=tuple(values))

    @classmethod
    def from_points(cls, points: Sequence[Mapping[str, Any]]) -> Grid:
        if not points:
            raise ParameterError("a grid needs at least one point")
        names = tuple(points[0])
        rows = []
        for i, pt in enumerate(points):
            if tuple(pt) != names:
                raise ParameterError(
                    f"point {i} has the names {tuple(pt)}, point 0 has {names}; "
                    "every point must name the same coordinates in the same order"
                )
            rows.append(tuple(_scalar(pt[n]) for n in names))
        return cls(names, points=tuple(rows))

    @property
    def shape(self) -> tuple[int, ...]:
        if self.axes is not None:
            return tuple(len(a) for a in self.axes)
        return (len(self.points or ()),)

    def __len__(self) -> int:
        return math.prod(self.shape)

    def rows(self, start: int, stop: int) -> list[tuple[Scalar, ...]]:
        """Coordinates of the points ``start <= i < stop``."""
        stop = min(stop, len(self))
        if self.points is not None:
            return list(self.points[start:stop])
        assert self.axes is not None
        idx = np.unravel_index(np.arange(start, stop), self.shape)
        return [
            tuple(self.axes[a][int(idx[a][j])] for a in range(len(self.axes)))
            for j in range(stop - start)
        ]

    def spec(self) -> dict[str, Any]:
        if self.axes is not None:
            return {
                "kind": "product",
                "axes": dict(zip(self.names, map(list, self.axes), strict=True)),
            }
        return {
            "kind": "points",
            "names": list(self.names),
            "points": [list(p) for p in self.points],
        }

    @classmethod
    def from_spec(cls, spec: Mapping[str, Any]) -> Grid:
        if spec["kind"] == "product":
            return cls.product(spec["axes"])
        return cls.from_points([dict(zip(spec["names"], p, strict=True)) for p in spec["points"]])


def parse_values(text: str, name: str = "value") -> list[float]:
    """``"0.3,0.35,0.4"`` (a list), ``"2:4:100"`` (100 values from 2 to 4, ends
    included, as ``numpy.linspace``; START below STOP) or ``"0.35"``; pieces may
    be mixed with commas."""
    out: list[float] = []
    for piece in str(text).split(","):
        piece = piece.strip()
        if not piece:
            continue
        try:
            if ":" in piece:
                parts = piece.split(":")
                if len(parts) != 3:
                    raise ValueError
                a, b, n = float(parts[0]), float(parts[1]), int(parts[2])
                if n < 1:
                    raise ValueError
            else:
                out.append(float(piece))
                continue
        except ValueError:
            raise ParameterError(
                f"cannot read {name} {piece!r}: give numbers separated by commas, or "
                "START:STOP:COUNT (COUNT >= 1 values from START to STOP, ends included)"
            ) from None
        if n > 1 and not a < b:
            raise ParameterError(
                f"{name} {piece!r}: START must be below STOP in START:STOP:COUNT "
                f"(e.g. {parts[1]}:{parts[0]}:{n})"
            )
        out.extend(np.linspace(a, b, n).tolist())
    if not out:
        raise ParameterError(f"{name}: no values in {text!r}")
    if not all(math.isfinite(v) for v in out):
        raise ParameterError(f"{name}: values must be finite, got {text!r}")
    return out


# --------------------------------------------------------------------------- tasks
# (the worker side, which imports no pyarrow: :mod:`.sweep_task`)


def chunk_table(columns: Mapping[str, Any]) -> pa.Table:
    """The table of one chunk from the columns :func:`run_chunk` returns."""
    return pa.table({name: pa.array(values) for name, values in columns.items()})


# --------------------------------------------------------------------------- progress


def _hms(seconds: float) -> str:
    if not math.isfinite(seconds):
        return "--:--"
    s = round(seconds)
    h, s = divmod(s, 3600)
    m, s = divmod(s, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m:d}:{s:02d}"


class Progress:
    """One-line progress bar on a stream: done/total, rate, ETA (``\\r`` updates)."""

    def __init__(
        self,
        total: int,
        done: int = 0,
        label: str = "sweep",
        stream: TextIO | None = None,
        enabled: bool = True,
        width: int = 24,
        every: float = 0.2,
        unit: str = "points",
    ) -> None:
        self.total, self.done, self.start_done = total, done, done
        self.label, self.width, self.every, self.unit = label, width, every, unit
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.t0 = time.perf_counter()
        self._last = -math.inf
        self.draw(force=True)

    def update(self, points: int) -> None:
        self.done += points
        self.draw()

    def line(self) -> str:
        frac = self.done / self.total if self.total else 1.0
        filled = round(frac * self.width)
        dt = time.perf_counter() - self.t0
        new = self.done - self.start_done
        rate = new / dt if dt > 0 and new > 0 else 0.0
        eta = (self.total - self.done) / rate if rate > 0 else math.inf
        if self.done >= self.total:
            eta = 0.0
        # slow points (whole runs of a scenario scan) read better as seconds per point
        one = self.unit.removesuffix("s")
        speed = (
            f"{rate:,.0f} {self.unit}/s"
            if rate >= 1.0 or rate == 0.0
            else f"{1 / rate:.1f} s/{one}"
        )
        return (
            f"{self.label} [{'#' * filled}{'.' * (self.width - filled)}] "
            f"{self.done}/{self.total} {self.unit} {100 * frac:5.1f}%  "
            f"{speed}  elapsed {_hms(dt)}  ETA {_hms(eta)}"
        )

    def draw(self, force: bool = False) -> None:
        if not self.enabled:
            return
        now = time.perf_counter()
        if not force and now - self._last < self.every and self.done < self.total:
            return
        self._last = now
        self.stream.write("\r" + self.line() + "\033[K")
        self.stream.flush()

    def close(self) -> None:
        if self.enabled:
            self.draw(force=True)
            self.stream.write("\n")
            self.stream.flush()


# --------------------------------------------------------------------------- the runner


@dataclass
class SweepResult:
    """Outcome of :func:`run_sweep`: the combined table and what was done."""

    table: pa.Table
    out: Path
    spec_hash: str
    n_points: int
    n_chunks: int
    computed: list[int] = field(default_factory=list)  # chunks computed by this run
    skipped: int = 0  # chunks found complete and reused
    damaged: list[int] = field(default_factory=list)  # chunks whose checksum failed
    elapsed: float = 0.0  # wall seconds
    compute_seconds: float = 0.0  # sum over the computed chunks, as timed by the workers
    backend: str = "serial"

    def summary(self) -> dict[str, Any]:
        return {
            "out": str(self.out),
            "spec_hash": self.spec_hash,
            "points": self.n_points,
            "chunks": self.n_chunks,
            "chunks_computed": len(self.computed),
            "chunks_reused": self.skipped,
            "chunks_damaged": len(self.damaged),
            "backend": self.backend,
            "elapsed_s": round(self.elapsed, 3),
            "compute_s": round(self.compute_seconds, 3),
        }


def sweep_spec(
    task: Callable | str, grid: Grid, constants: Mapping[str, Any] | None, chunk_size: int
) -> dict[str, Any]:
    consts = {k: _scalar(v) for k, v in (constants or {}).items()}
    clash = sorted(set(consts) & set(grid.names))
    if clash:
        raise ParameterError(f"{', '.join(clash)} given both as a constant and as a grid axis")
    if INDEX in grid.names:
        raise ParameterError(f"{INDEX!r} is reserved for the point index; rename that axis")
    if int(chunk_size) < 1:
        raise ParameterError(f"chunk_size must be >= 1, got {chunk_size}")
    return {
        "format": FORMAT,
        "task": task_path(task),
        "grid": grid.spec(),
        "constants": consts,
        "chunk_size": int(chunk_size),
    }


def spec_hash(spec: Mapping[str, Any]) -> str:
    text = json.dumps(spec, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()


def _differences(old: Mapping[str, Any], new: Mapping[str, Any]) -> list[str]:
    out = []
    for key in sorted(set(old) | set(new)):
        a, b = old.get(key), new.get(key)
        if a == b:
            continue
        if isinstance(a, dict) and isinstance(b, dict):
            out += [f"{key}.{d}" for d in _differences(a, b)]
        else:
            out.append(key)
    return out


def chunk_path(out: Path, chunk: int) -> Path:
    return out / CHUNK_DIR / f"chunk-{chunk:06d}.parquet"


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _chunk_complete(path: Path, digest: str, chunk: int, rows: int, sha256: str | None) -> bool:
    """The chunk file is this sweep's chunk, whole: its footer names the sweep and
    the chunk, and its bytes match the recorded ``sha256`` (without a record,
    e.g. killed just after the rename, its data must read back)."""
    try:
        meta = pq.read_metadata(path)
        schema = pq.read_schema(path).metadata or {}
        if (
            meta.num_rows != rows
            or schema.get(_META_HASH) != digest.encode()
            or schema.get(_META_CHUNK) != str(chunk).encode()
        ):
            return False
        if sha256 is None:
            pq.read_table(path)
            return True
        return _sha256(path) == sha256
    except (OSError, pa.ArrowException):
        return False


def _write_atomic(table: pa.Table, path: Path, sync: bool = True) -> str:
    """Write ``table`` to ``path`` through a temporary file (synced to disk
    first if ``sync``); returns the SHA-256 of the bytes written."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    sink = pa.BufferOutputStream()
    pq.write_table(table, sink)
    data = sink.getvalue().to_pybytes()
    with open(tmp, "wb") as f:
        f.write(data)
        if sync:
            f.flush()
            os.fsync(f.fileno())
    os.replace(tmp, path)
    return hashlib.sha256(data).hexdigest()


def _write_text_atomic(text: str, path: Path) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with open(tmp, "w") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


@contextlib.contextmanager
def _locked(out: Path) -> Iterator[None]:
    f = open(out / LOCK, "a+")  # noqa: SIM115 - held for the whole sweep
    try:
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise ParameterError(
                f"another sweep is running in {out}; wait for it or choose another folder"
            ) from None
        yield
    finally:
        f.close()  # releases the lock (so does the kernel if the process is killed)


def _clear(out: Path) -> None:
    for p in (out / CHUNK_DIR).glob("*chunk-*.parquet*"):
        p.unlink()
    for name in (RESULTS, MANIFEST):
        with contextlib.suppress(FileNotFoundError):
            (out / name).unlink()


def same_table(a: pa.Table, b: pa.Table) -> bool:
    """Same columns, types and values, bit for bit (NaN equal to NaN, unlike
    ``Table.equals``); chunk layout and metadata are ignored."""
    if a.schema.remove_metadata() != b.schema.remove_metadata() or a.num_rows != b.num_rows:
        return False
    for name in a.column_names:
        x = a.column(name).to_numpy(zero_copy_only=False)
        y = b.column(name).to_numpy(zero_copy_only=False)
        if x.dtype.kind == "f":
            x, y = x.view(f"i{x.dtype.itemsize}"), y.view(f"i{y.dtype.itemsize}")
        if not np.array_equal(x, y):
            return False
    return True


def load_manifest(out: str | os.PathLike) -> dict[str, Any]:
    path = Path(out) / MANIFEST
    try:
        return json.loads(path.read_text())
    except FileNotFoundError:
        raise ParameterError(f"{out} holds no sweep (no {MANIFEST})") from None


def load_results(out: str | os.PathLike) -> pa.Table:
    """The combined table of a finished sweep."""
    path = Path(out) / RESULTS
    if not path.is_file():
        raise ParameterError(f"{out} holds no finished sweep (no {RESULTS}); run it to the end")
    return pq.read_table(path)


def _prepare(
    out: Path, spec: dict[str, Any], digest: str, restart: bool, meta: dict
) -> dict[str, Any]:
    """Clean the folder of a killed run's temporary files and return its manifest
    (written anew for a new sweep or ``restart``)."""
    (out / CHUNK_DIR).mkdir(parents=True, exist_ok=True)
    for pattern in (f"{CHUNK_DIR}/.chunk-*.tmp", f".{RESULTS}.*.tmp", f".{MANIFEST}.*.tmp"):
        for tmp in out.glob(pattern):
            tmp.unlink()  # left by a killed run: never counted
    path = out / MANIFEST
    if path.exists() and not restart:
        try:
            old = json.loads(path.read_text())
        except (OSError, ValueError):
            old = {}
        if old.get("hash") != digest:
            what = _differences(old.get("spec", {}), spec) or ["manifest unreadable"]
            raise SweepMismatch(
                f"results folder {out} holds a different sweep (differs in: {', '.join(what)}); "
                "choose another folder, or pass --restart (restart=True) to discard those results"
            )
        return old
    if restart:
        _clear(out)
    manifest = {
        "format": FORMAT,
        "hash": digest,
        "spec": spec,
        **meta,
        "created": datetime.now(UTC).isoformat(timespec="seconds"),
    }
    _write_text_atomic(json.dumps(manifest, indent=1) + "\n", path)
    return manifest


def _intact(out: Path, manifest: dict[str, Any], digest: str, chunk: int, rows: int) -> bool:
    """Whether chunk ``chunk`` can be reused; a file that exists but is not intact
    is reported and removed (it will be recomputed)."""
    path = chunk_path(out, chunk)
    sha = manifest.get("chunk_sha256", {}).get(str(chunk))
    if _chunk_complete(path, digest, chunk, rows, sha):
        return True
    if path.exists():
        log.warning("sweep chunk %d in %s is damaged or foreign; recomputing it", chunk, out)
        path.unlink()
    return False


def _note(chunk: int, exc: BaseException) -> None:
    exc.add_note(f"(in sweep chunk {chunk}; finished chunks are kept)")


def _finished(
    submit: Callable[[tuple], cf.Future],
    payloads: Iterator[tuple],
    in_flight: int,
    here: Callable[[tuple], tuple[int, dict, float]] | None = None,
) -> Iterator[tuple[int, dict, float]]:
    """Results of ``payloads`` as they finish, at most ``in_flight`` submitted
    at once. With ``here``, this process computes too: whenever no submitted
    payload has finished it runs the next one itself (``here(payload)``), so it
    works while the workers start instead of waiting for them, and at the end
    it takes back submitted payloads no worker has begun."""
    running: dict[cf.Future, tuple] = {}
    exhausted = False
    try:
        while True:
            while not exhausted and len(running) < in_flight:
                payload = next(payloads, None)
                if payload is None:
                    exhausted = True
                else:
                    running[submit(payload)] = payload
            done = {fut for fut in running if fut.done()}
            if not done and here is not None:
                payload = None
                if not exhausted:
                    payload = next(payloads, None)
                    exhausted = payload is None
                if payload is None:
                    payload = _take_back(running)
                if payload is not None:
                    try:
                        res = here(payload)
                    except Exception as exc:
                        _note(payload[-1], exc)
                        raise
                    yield res
                    continue
            if not running:
                return
            if not done:
                done, _ = cf.wait(running, return_when=cf.FIRST_COMPLETED)
            for fut in done:
                chunk = running.pop(fut)[-1]
                try:
                    res = fut.result()
                except Exception as exc:
                    _note(chunk, exc)
                    raise
                yield res
    finally:
        for fut in running:
            fut.cancel()


def _take_back(running: dict[cf.Future, tuple]) -> tuple | None:
    """The payload of the last submitted future that no worker has begun
    (cancelled, so it is computed once), or None."""
    for fut in reversed(running):
        if fut.cancel():
            return running.pop(fut)
    return None


def run_sweep(
    task: Callable | str,
    grid: Grid,
    out: str | os.PathLike,
    *,
    constants: Mapping[str, Any] | None = None,
    chunk_size: int = 250,
    workers: int | None = None,
    scheduler: str | None = None,
    executor: cf.Executor | None = None,
    restart: bool = False,
    progress: bool = True,
    label: str = "sweep",
    meta: Mapping[str, Any] | None = None,
) -> SweepResult:
    """Evaluate ``task`` at every point of ``grid`` (with ``constants`` added to
    each point), writing chunk files to ``out``; resumes a matching sweep there.

    ``workers``: local processes computing chunks, this one included (default
    ``os.cpu_count()``; 1 runs serially in this process). ``scheduler``: a Dask
    scheduler address (needs ``dask[distributed]``). ``executor``: run on this
    executor instead (it is not shut down). ``meta``: extra JSON fields for the
    manifest (not hashed).
    """
    t_start = time.perf_counter()
    out = Path(out)
    spec = sweep_spec(task, grid, constants, chunk_size)
    digest = spec_hash(spec)
    path, consts, size = spec["task"], spec["constants"], spec["chunk_size"]
    n = len(grid)
    n_chunks = -(-n // size)
    if workers is None:
        workers = os.cpu_count() or 1
    if int(workers) < 1:
        raise ParameterError(f"workers must be >= 1, got {workers}")
    workers = int(workers)
    out.mkdir(parents=True, exist_ok=True)
    result = SweepResult(pa.table({}), out, digest, n, n_chunks)
    with _locked(out):
        manifest = _prepare(
            out, spec, digest, restart, {"points": n, "chunks": n_chunks, **(meta or {})}
        )
        checksums = manifest.setdefault("chunk_sha256", {})

        def rows_of(c: int) -> int:
            return min(size, n - c * size)

        pending = [c for c in range(n_chunks) if not _intact(out, manifest, digest, c, rows_of(c))]
        result.damaged = [c for c in pending if str(c) in checksums]
        result.skipped = n_chunks - len(pending)
        payloads = (
            (path, consts, grid.names, grid.rows(c * size, (c + 1) * size), c * size, c)
            for c in pending
        )
        bar = Progress(n, n - sum(rows_of(c) for c in pending), label, enabled=progress)
        close: Callable[[], None] = lambda: None  # noqa: E731
        computed: dict[int, pa.Table] = {}  # this run's chunks, as written
        recorded = time.perf_counter()  # when the manifest was last written
        try:
            if not pending:
                finished: Iterator = iter(())
            elif executor is not None:
                result.backend = "executor"
                finished = _finished(lambda pl: executor.submit(run_chunk, pl), payloads, 64)
            elif scheduler:
                result.backend = f"dask {scheduler}"
                client = _dask_client(scheduler)
                close = client.close
                ex = client.get_executor(pure=False)
                n_workers = max(1, sum(client.nthreads().values()))
                finished = _finished(lambda pl: ex.submit(run_chunk, pl), payloads, 2 * n_workers)
            elif workers > 1 and len(pending) > 1:
                # this process and workers - 1 others: it computes while they start
                spawned = min(workers, len(pending)) - 1
                result.backend = f"{spawned + 1} local processes"
                pool = local_executor(spawned)
                # not waiting for the workers to exit: they do while the results are combined
                close = lambda: pool.shutdown(wait=False, cancel_futures=True)  # noqa: E731
                finished = _finished(
                    lambda pl: pool.submit(run_chunk, pl), payloads, 4 * spawned, here=run_chunk
                )
            else:
                finished = (run_chunk(pl) for pl in payloads)
            for c, columns, seconds in finished:
                try:
                    table = computed[c] = chunk_table(columns)
                except pa.ArrowException as exc:
                    _note(c, exc)
                    raise
                table = table.replace_schema_metadata(
                    {_META_HASH: digest.encode(), _META_CHUNK: str(c).encode()}
                )
                checksums[str(c)] = _write_atomic(table, chunk_path(out, c), sync=False)
                if time.perf_counter() - recorded >= MANIFEST_EVERY:
                    _write_text_atomic(json.dumps(manifest, indent=1) + "\n", out / MANIFEST)
                    recorded = time.perf_counter()
                result.computed.append(c)
                result.compute_seconds += seconds
                bar.update(table.num_rows)
        finally:
            bar.close()
            close()
            if result.computed:  # the checksums of every chunk written
                _write_text_atomic(json.dumps(manifest, indent=1) + "\n", out / MANIFEST)
        tables = [
            computed[c] if c in computed else pq.read_table(chunk_path(out, c))
            for c in range(n_chunks)
        ]
        tables = [t.replace_schema_metadata(None) for t in tables]
        combined = pa.concat_tables(tables, promote_options="permissive")
        _write_atomic(
            combined.replace_schema_metadata({_META_HASH: digest.encode()}), out / RESULTS
        )
    result.table = combined
    result.elapsed = time.perf_counter() - t_start
    return result


def _dask_client(address: str):
    try:
        from dask.distributed import Client
    except ImportError:
        raise ParameterError(
            "a Dask scheduler needs dask.distributed: pip install 'hopsim[cluster]' "
            "(or 'dask[distributed]')"
        ) from None
    try:
        return Client(address, timeout=15)
    except (OSError, TimeoutError) as exc:
        raise ParameterError(f"cannot reach the Dask scheduler at {address}: {exc}") from exc
